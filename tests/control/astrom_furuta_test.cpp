// Tests of the Åström–Furuta baseline (src/dyadic/control/astrom_furuta.*): the model-derived
// parameters, the cart-pole equations, the linearisation and discretisation against independent
// numerics, the discrete LQR, the energy against the plant's, and swing-ups on the native plant
// from the benchmark's starts A and B, nominal and with model errors. The measurements of
// docs/baseline.md are tools/baseline_measurements.cpp.
#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/control/astrom_furuta_run.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;
constexpr double kMinimumTime = 1.12;  // bang-bang swing-up to upright at rest under ±20 N [s]

model::Model cartpole() { return model::load_model_file(kExamples + "/cartpole/cartpole.yaml"); }

/// The thesis' "worst direction" with uniform error e: m1 (1 - e), m2 (1 + e), l (1 + e).
model::Model uniform_error(double e) { return sim::cartpole_with_error(cartpole(), e); }

struct Start {
  const char* name;
  double x;
};
constexpr Start kA{"A", 1.0}, kB{"B", 0.0};

using Outcome = AstromFurutaRun;
Outcome swing_up(const AstromFurutaParams& prm, const Start& start, const model::Model& controller_model, double T = 0.01) {
  return run_astrom_furuta(prm, cartpole(), controller_model, start.x, T);
}
Outcome swing_up(const AstromFurutaParams& prm, const Start& start, double T = 0.01) {
  return swing_up(prm, start, cartpole(), T);
}

// ---- the controller's model ------------------------------------------------------------------

TEST(CartPoleParams, ComeFromTheModel) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  EXPECT_EQ(m.dofs[d.x].name, "x");
  EXPECT_EQ(m.dofs[d.phi].name, "phi");
  const CartPoleParams p = cartpole_params(m, d);
  EXPECT_DOUBLE_EQ(p.m1, 1.0);
  EXPECT_DOUBLE_EQ(p.m2, 0.1);
  EXPECT_DOUBLE_EQ(p.l, 1.0);
  EXPECT_DOUBLE_EQ(p.inertia, 0.0);
  EXPECT_DOUBLE_EQ(p.g, 9.81);
  const CartPoleParams q = cartpole_params(sim::scale_cartpole(m, 0.8, 1.2, 1.2), d);
  EXPECT_DOUBLE_EQ(q.m1, 0.8);
  EXPECT_DOUBLE_EQ(q.m2, 0.12);
  EXPECT_DOUBLE_EQ(q.l, 1.2);
  EXPECT_THROW(sim::find_cartpole_dofs(m, "y"), std::invalid_argument);
  EXPECT_THROW(AstromFurutaController(m, {d.x}, 0.01, AstromFurutaParams::fragile()), std::invalid_argument);
}

// ---- equations, linearisation, discretisation, LQR -------------------------------------------

// The force for a demanded cart acceleration is the exact inverse of the ODE's cart row.
TEST(CartPoleParams, ForceForAccelerationInvertsTheDynamics) {
  const CartPoleParams p{1.0, 0.1, 1.0, 0.02, 9.81};
  for (double phi : {-1.5, -0.3, 0.4, 1.2, 2.9})
    for (double phidot : {-4.0, 0.0, 2.5})
      for (double a : {-15.0, 0.0, 7.0}) {
        const double u = p.force_for_cart_acceleration(phi, phidot, a);
        const Eigen::Vector2d acc = p.accelerations(phi, phidot, u);
        EXPECT_NEAR(acc(0), a, 1e-12) << phi << " " << phidot;
        // and the pole's row: J phiddot = m2 l (sin phi xddot - g cos phi)
        EXPECT_NEAR(p.J() * acc(1), p.m2 * p.l * (std::sin(phi) * a - p.g * std::cos(phi)), 1e-12);
      }
}

// A, B against central differences of the nonlinear ODE about upright at rest.
TEST(Lqr, LinearisationMatchesFiniteDifferencesOfTheOde) {
  for (const CartPoleParams& p : {CartPoleParams{}, CartPoleParams{0.8, 0.12, 1.2, 0.0, 9.81}, CartPoleParams{1.2, 0.3, 0.7, 0.01, 9.81}}) {
    const LinearModel c = linearise_upright(p);
    // f(z, u) with z = (x, theta, xdot, thetadot), phi = theta + pi/2.
    auto f = [&](const Eigen::Vector4d& z, double u) {
      const Eigen::Vector2d acc = p.accelerations(z(1) + 0.5 * kPi, z(3), u);
      return Eigen::Vector4d(z(2), z(3), acc(0), acc(1));
    };
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d dz = Eigen::Vector4d::Zero();
      dz(j) = h;
      const Eigen::Vector4d col = (f(dz, 0.0) - f(-dz, 0.0)) / (2 * h);
      EXPECT_LT((col - c.A.col(j)).cwiseAbs().maxCoeff(), 1e-7) << j;
    }
    const Eigen::Vector4d b = (f(Eigen::Vector4d::Zero(), h) - f(Eigen::Vector4d::Zero(), -h)) / (2 * h);
    EXPECT_LT((b - c.B).cwiseAbs().maxCoeff(), 1e-7);
  }
}

// The zero-order-hold discretisation against RK4 integration of the linear ODE over one period.
TEST(Lqr, DiscretisationMatchesIntegration) {
  const LinearModel c = linearise_upright(CartPoleParams{});
  for (double T : {0.01, 0.06}) {
    const LinearModel d = discretise(c, T);
    const int n = 2000;
    const double h = T / n;
    auto rk4 = [&](Eigen::Vector4d z, double u) {
      auto f = [&](const Eigen::Vector4d& v) -> Eigen::Vector4d { return c.A * v + c.B * u; };
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
        z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      return z;
    };
    for (int j = 0; j < 4; ++j)
      EXPECT_LT((rk4(Eigen::Vector4d::Unit(j), 0.0) - d.A.col(j)).cwiseAbs().maxCoeff(), 1e-12) << T << " " << j;
    EXPECT_LT((rk4(Eigen::Vector4d::Zero(), 1.0) - d.B).cwiseAbs().maxCoeff(), 1e-12) << T;
  }
}

// The gain solves the discrete Riccati equation, P is symmetric positive definite, and the
// closed loop Ad - Bd K is stable, for both presets and the periods of the sweeps; the residual is
// recomputed here, not taken from the solver.
TEST(Lqr, GainSolvesTheDiscreteRiccatiEquationAndStabilises) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  for (const AstromFurutaParams& prm : {AstromFurutaParams::fragile(), AstromFurutaParams::robust()})
    for (double T : {0.01, 0.03, 0.06}) {
      const AstromFurutaController c(m, {d.x, d.phi}, T, prm);
      const LinearModel& dm = c.discrete_model();
      const Eigen::Matrix4d Q = prm.q_weights.asDiagonal();
      const Eigen::Matrix4d& P = c.lqr().P;
      const double scale = std::max(1.0, P.cwiseAbs().maxCoeff());
      EXPECT_LT(riccati_residual(dm, Q, prm.r_weight, P) / scale, 1e-9) << T;
      // K = (R + B'PB)^-1 B'PA
      const Eigen::RowVector4d K = dm.B.transpose() * P * dm.A / (prm.r_weight + dm.B.dot(P * dm.B));
      EXPECT_LT((K - c.lqr().K).cwiseAbs().maxCoeff(), 1e-9 * K.cwiseAbs().maxCoeff());
      EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * scale);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(P).eigenvalues().minCoeff(), 0.0);
      const Eigen::Matrix4d Acl = dm.A - dm.B * c.lqr().K;
      const double rho = Eigen::EigenSolver<Eigen::Matrix4d>(Acl).eigenvalues().cwiseAbs().maxCoeff();
      EXPECT_LT(rho, 1.0) << T;
      // The open loop is unstable (the inverted pole), so the stabilisation is the LQR's doing.
      EXPECT_GT(Eigen::EigenSolver<Eigen::Matrix4d>(dm.A).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    }
}

// ---- energy ------------------------------------------------------------------------------------

// The controller's pole energy (relative to upright at rest, cart frame) equals the plant's: with
// the cart at rest the plant's energy minus m2 g l; moving, minus the cart-frame terms as well.
TEST(Energy, ControllerEnergyEqualsThePlantsPoleEnergy) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  const AstromFurutaController c(m, {d.x, d.phi}, 0.01, AstromFurutaParams::fragile());
  const CartPoleParams p{};
  for (double xdot : {0.0, 1.3})
    for (double phi : {-0.5 * kPi, -0.2, 0.9, 2.0})
      for (double phidot : {0.0, -2.0, 3.5}) {
        sim::Scenario sc;
        sc.model = m;
        sc.initial_q.assign(m.dofs.size(), 0.0);
        sc.initial_qdot.assign(m.dofs.size(), 0.0);
        sc.initial_q[d.x] = 0.7;
        sc.initial_q[d.phi] = phi;
        sc.initial_qdot[d.x] = xdot;
        sc.initial_qdot[d.phi] = phidot;
        sim::NativePlant plant(m);
        plant.reset(sim::initial_state(sc));
        // Plant: 1/2 m1 xdot^2 + 1/2 m2 |v_pole|^2 + m2 g l sin phi, v_pole = (xdot - l sin phi phidot, l cos phi phidot).
        const double cart_terms = 0.5 * (p.m1 + p.m2) * xdot * xdot - p.m2 * p.l * std::sin(phi) * xdot * phidot;
        const double plant_pole = plant.energy() - cart_terms - p.m2 * p.g * p.l;
        EXPECT_NEAR(c.energy(phi, phidot), plant_pole, 1e-9) << phi << " " << phidot << " " << xdot;
      }
  // Hanging at rest: -2 m2 g l; upright at rest: 0.
  EXPECT_NEAR(c.energy(-0.5 * kPi, 0.0), -2 * 0.1 * 9.81, 1e-12);
  EXPECT_NEAR(c.energy(0.5 * kPi + 2 * kPi, 0.0), 0.0, 1e-12);
}

// ---- swing-ups on the native plant ----------------------------------------------------------

void expect_on_track(const Outcome& o, const std::string& what) {
  EXPECT_FALSE(o.metrics.hit_stop) << what;
  EXPECT_LT(o.metrics.max_abs_x, 5.0) << what;
  EXPECT_LE(o.metrics.max_abs_u_applied, 20.0 + 1e-12) << what;
}

void report(const std::string& what, const Outcome& o) {
  std::printf("  %-34s %s\n", what.c_str(), describe(o).c_str());
}

TEST(SwingUp, FragileReachesUprightFastFromAAndB) {
  for (const Start& s : {kA, kB}) {
    const Outcome o = swing_up(AstromFurutaParams::fragile(), s);
    report(std::string("fragile from ") + s.name, o);
    EXPECT_TRUE(o.metrics.success()) << s.name;
    EXPECT_LT(o.metrics.time_to_upright, 1.6) << s.name;
    EXPECT_GT(o.metrics.time_to_upright, kMinimumTime - 0.1) << s.name;  // nothing beats bang-bang
    EXPECT_EQ(o.switches, 1) << s.name;  // one switch into the catch, no chatter
    expect_on_track(o, s.name);
  }
}

TEST(SwingUp, RobustReachesUprightFromAAndB) {
  for (const Start& s : {kA, kB}) {
    const Outcome o = swing_up(AstromFurutaParams::robust(), s);
    report(std::string("robust from ") + s.name, o);
    EXPECT_TRUE(o.metrics.success()) << s.name;
    EXPECT_LT(o.metrics.time_to_upright, 2.3) << s.name;
    EXPECT_GT(o.metrics.time_to_upright, kMinimumTime - 0.1) << s.name;
    EXPECT_EQ(o.switches, 1) << s.name;
    expect_on_track(o, s.name);
  }
}

// ±20 % in the controller's m1, m2, l: both worst directions (m1 low with m2, l high, and the
// reverse) and every other corner, from A and B.
TEST(SwingUp, RobustSucceedsWithTwentyPercentModelErrors) {
  for (double f1 : {0.8, 1.2})
    for (double f2 : {0.8, 1.2})
      for (double fl : {0.8, 1.2})
        for (const Start& s : {kA, kB}) {
          const Outcome o = swing_up(AstromFurutaParams::robust(), s, sim::scale_cartpole(cartpole(), f1, f2, fl));
          char what[64];
          std::snprintf(what, sizeof what, "robust %s m1 x%.1f m2 x%.1f l x%.1f", s.name, f1, f2, fl);
          report(what, o);
          EXPECT_TRUE(o.metrics.success()) << what;
          expect_on_track(o, what);
        }
}

// The fragile tuning with uniform errors of 20 % (docs/baseline.md): e = +0.2 (the controller
// believes m1 = 0.8, m2 = 0.12, l = 1.2) fails from A and B; e = -0.2 swings up from both, later
// than nominal (1.83 s and 1.71 s measured) and with more track.
TEST(SwingUp, FragileFailsWithPlusTwentyPercentAndSucceedsWithMinusTwenty) {
  for (const Start& s : {kA, kB}) {
    const Outcome plus = swing_up(AstromFurutaParams::fragile(), s, uniform_error(0.2));
    report(std::string("fragile e = +0.2 from ") + s.name, plus);
    EXPECT_FALSE(plus.metrics.success()) << s.name;
    const Outcome minus = swing_up(AstromFurutaParams::fragile(), s, uniform_error(-0.2));
    report(std::string("fragile e = -0.2 from ") + s.name, minus);
    EXPECT_TRUE(minus.metrics.success()) << s.name;
    EXPECT_GT(minus.metrics.time_to_upright, 1.6) << s.name;
    EXPECT_LT(minus.metrics.time_to_upright, 2.0) << s.name;
    expect_on_track(minus, s.name);
  }
}

}  // namespace
}  // namespace dyadic::control
