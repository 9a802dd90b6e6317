// Forward and inverse dynamics (Remark 5.4): energy conservation of a passive double pendulum,
// inverse(forward(u)) = u, Newton-Euler balance of every body of the four-bar with the computed
// hinge forces, and no allocation per call.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "dyadic/mechanics/dynamics.hpp"
#include "dyadic/mechanics/energy.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "mechanics_support.hpp"

// Counts heap allocations while `counting` is set (the no-allocation test). The replacement
// operators pair malloc with free; GCC cannot see that and warns about new/free mismatches.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<bool> counting{false};
static std::atomic<long> allocations{0};
void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// Every form the library may use, so that nothing pairs ASan's operator new with this free
// (std::stable_sort's temporary buffer takes the nothrow form).
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (counting) ++allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace dyadic::mechanics {
namespace {

using ga::Vec3;

double energy(const model::Model& m, const model::State& s) { return kinetic_and_gravity_energy(m, s); }

// Hinge coordinates as the integrated state: link spinors, s', theta', sdot'.
struct Coordinates {
  std::vector<ga::Spinor> S;
  std::vector<double> s, theta, sdot;
};

Coordinates coordinates(const model::State& st) { return {st.link_spinor, st.s, st.theta, st.sdot}; }

void set_coordinates(model::State& st, const Coordinates& c) {
  st.link_spinor = c.S, st.s = c.s, st.theta = c.theta, st.sdot = c.sdot;
}

// dc/dt: dS'/dt = 1/2 S' i theta'_link (frame j + 1), ds'/dt = sdot', and the accelerations.
Coordinates derivative(const model::Model& m, const Coordinates& c, const Accelerations& acc) {
  Coordinates d = c;
  for (const auto& h : m.hinges)
    for (const auto& link : h.links) {
      if (link.spinor < 0) continue;
      Vec3 w;
      for (int dof : link.rotation_dofs) w += c.theta[m.dofs[dof].index_in_kind] * m.dofs[dof].axis;
      d.S[link.spinor] = 0.5 * ga::times_i(c.S[link.spinor], w);
    }
  d.s = c.sdot;
  for (size_t k = 0; k < m.dofs.size(); ++k) {
    const int i = m.dofs[k].index_in_kind;
    if (m.dofs[k].kind == model::DofKind::rotation) d.theta[i] = acc.qddot[k];
    else d.sdot[i] = acc.qddot[k];
  }
  return d;
}

Coordinates axpy(const Coordinates& c, double h, const Coordinates& d) {
  Coordinates r = c;
  for (size_t i = 0; i < c.S.size(); ++i) r.S[i] = c.S[i] + h * d.S[i];
  for (size_t i = 0; i < c.s.size(); ++i) r.s[i] += h * d.s[i], r.sdot[i] += h * d.sdot[i];
  for (size_t i = 0; i < c.theta.size(); ++i) r.theta[i] += h * d.theta[i];
  return r;
}

TEST(Dynamics, PassiveDoublePendulumConservesEnergyUnderRK4) {
  const model::Model m = testing::example("double_pendulum.yaml");
  Dynamics dyn(m);
  Kinematics kin(m);
  const auto tree = spanning_tree(m);
  model::State st(m);
  st.link_spinor[0] = ga::from_axis_angle({0, 0, 1}, 1.2);
  st.link_spinor[1] = ga::from_axis_angle({0, 0, 1}, -0.7);
  st.theta = {0.3, -0.4};
  complete_state(m, tree, st, kin);
  const std::vector<double> u(m.actuators.size(), 0.0);
  auto f = [&](const Coordinates& c) {
    model::State s = st;
    set_coordinates(s, c);
    complete_state(m, tree, s, kin);
    return derivative(m, c, dyn.forward(s, u).acc);
  };
  const double E0 = energy(m, st), dt = 1e-3;
  double drift = 0;
  Coordinates c = coordinates(st);
  for (int step = 0; step < 10000; ++step) {  // 10 s
    const Coordinates k1 = f(c), k2 = f(axpy(c, dt / 2, k1)), k3 = f(axpy(c, dt / 2, k2)), k4 = f(axpy(c, dt, k3));
    c = axpy(axpy(axpy(axpy(c, dt / 6, k1), dt / 3, k2), dt / 3, k3), dt / 6, k4);
    for (auto& S : c.S) S = ga::normalized(S);
    set_coordinates(st, c);
    complete_state(m, tree, st, kin);
    drift = std::max(drift, std::abs(energy(m, st) - E0));
  }
  std::printf("double pendulum, RK4 dt = 1e-3, 10 s: max |E - E0| / |E0| = %.2e (E0 = %.6f J)\n", drift / std::abs(E0), E0);
  EXPECT_LT(drift / std::abs(E0), 1e-8);
  EXPECT_GT(std::abs(st.theta[0]) + std::abs(st.theta[1]), 0.1);  // it did move
}

TEST(Dynamics, InverseOfForwardGivesBackTheInputs) {
  std::mt19937_64 rng(31);
  for (const char* name : {"pendulum.yaml", "double_pendulum.yaml", "cartpole/cartpole.yaml", "spatial_chain.yaml", "biped/biped.yaml"}) {
    const model::Model m = testing::example(name);
    Dynamics dyn(m), inv(m);
    Kinematics kin(m);
    std::vector<char> skip(m.hinges.size(), 0);
    std::vector<int> given;
    if (std::string(name) == "biped/biped.yaml") {  // feet free: the foot-ground hinges left out
      for (int a = 0; a < m.num_hinges(); ++a) skip[a] = m.hinges[a].alpha == 0;
      given.push_back(1);
    }
    const auto tree = spanning_tree(m, skip, given);
    for (int trial = 0; trial < 3; ++trial) {
      model::State st = testing::random_state(m, rng);
      complete_state(m, tree, st, kin);
      std::vector<double> u(m.actuators.size());
      std::normal_distribution<double> g(0.0, 5.0);
      for (auto& x : u) x = g(rng);
      Accelerations acc = dyn.forward(st, u).acc;
      const DynamicsResult& r = inv.inverse(st, acc);
      for (size_t p = 0; p < u.size(); ++p) EXPECT_NEAR(r.u[p], u[p], 1e-9 * (1 + std::abs(u[p]))) << name;
    }
  }
}

// In the four-bar the hinge forces are redundant, but the ones computed must balance every body:
// m Xddot = sum of hinge forces + m g, J omegadot = sum of torques about the centre of mass.
TEST(Dynamics, FourBarHingeForcesSatisfyNewtonEuler) {
  const model::Model m = testing::example("four_bar.yaml");
  Dynamics dyn(m);
  Kinematics kin(m);
  std::mt19937_64 rng(32);
  model::State st = testing::random_state(m, rng);
  std::vector<double> u(m.actuators.size(), 1.5);
  const DynamicsResult& r = dyn.forward(st, u);
  kin.update(m, st);
  for (int b = 1; b <= m.num_bodies(); ++b) {
    Vec3 F = m.bodies[b].mass * m.gravity, T;
    for (int a = 0; a < m.num_hinges(); ++a) {  // (3.90), (3.91): alpha gets -f at s_a, beta +f at its centre
      const auto& h = m.hinges[a];
      if (h.beta == b) F += r.f[a], T += r.tau[a];
      if (h.alpha == b) F -= r.f[a], T -= r.tau[a] + ga::cross(kin.end(a).s - st.X[b], r.f[a]);
    }
    const Vec3 lhs = m.bodies[b].mass * r.acc.Xddot[b];
    EXPECT_LT(ga::norm(lhs - F), 1e-9 * (1 + ga::norm(F))) << "body " << b;
    EXPECT_NEAR(m.bodies[b].inertia.z * r.acc.omegadot[b].z, T.z, 1e-9 * (1 + std::abs(T.z))) << "body " << b;
  }
}

TEST(Dynamics, ForwardAndInverseAllocateNothing) {
  const model::Model m = testing::example("biped/biped.yaml");
  Dynamics dyn(m);
  std::mt19937_64 rng(33);
  const model::State st = testing::random_state(m, rng);
  const std::vector<double> u(m.actuators.size(), 1.0);
  const Accelerations acc(m);
  dyn.forward(st, u);
  allocations = 0;
  counting = true;
  dyn.forward(st, u);
  dyn.inverse(st, acc);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
}

}  // namespace
}  // namespace dyadic::mechanics
