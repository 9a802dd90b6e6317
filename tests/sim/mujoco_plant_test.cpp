// The MuJoCo plant (src/dyadic/sim/mujoco_plant.hpp): our state in and out of MuJoCo, exact
// landing on the sampling instants, a passive pendulum against its closed-form period, inputs,
// joint limits, ground contacts (MuJoCo's, soft) against Coulomb's law, and MuJoCo's warnings
// (an instability stops the run with the time and the dof, or is counted; nothing is logged).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/mujoco_plant.hpp"

namespace dyadic::sim {
namespace {

using ga::Vec3;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

model::Model example(const std::string& file) { return model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/" + file); }

int dof(const model::Model& m, const std::string& name) {
  for (std::size_t d = 0; d < m.dofs.size(); ++d)
    if (m.dofs[d].name == name) return static_cast<int>(d);
  throw std::invalid_argument("no dof " + name);
}

// Our state with the pin `name` at angle phi (rate phidot) and the bodies completed along the tree.
void set_pin(const model::Model& m, model::State& s, const std::string& name, double phi, double phidot = 0.0) {
  const model::Dof& d = m.dofs[dof(m, name)];
  s.link_spinor[m.hinges[d.hinge].links[d.link].spinor] = ga::from_axis_angle(d.axis, phi);
  s.theta[d.index_in_kind] = phidot;
}
void complete(const model::Model& m, model::State& s) {
  mechanics::Kinematics kin(m);
  mechanics::complete_state(m, mechanics::spanning_tree(m), s, kin);
}

double pin_angle(const model::Model& m, const model::State& s, const std::string& name) {
  const model::Dof& d = m.dofs[dof(m, name)];
  const ga::Spinor r = s.link_spinor[m.hinges[d.hinge].links[d.link].spinor];
  return 2 * std::atan2(ga::dot(r.b, d.axis), r.a);
}

// A planar box (the biped's foot, 2 kg) on two ground-contact hinges like the biped's ball and
// heel: contact points at +-0.1 e1 of its centre, mu = 0.5.
std::string contact_hinge(const std::string& name, double x) {
  const std::string n = "{name: " + name;
  return "  - name: " + name + "\n    alpha: ground\n    beta: box\n    links:\n      - offset: [" + std::to_string(-x) +
         ", 0]\n      - {offset: [-0.1, 0], rotation: pin, dof: " + n + ".phi}, slides: [{axis: [1, 0], name: " + name +
         ".t, friction: 0.5}, {axis: [0, 1], name: " + name + ".n, contact: true, limits: [0, ~]}]}\n";
}
const std::string kBox = "name: box\nspace: planar\nbodies:\n  - {name: box, mass: 2.0, inertia: 0.02}\nhinges:\n" +
                         contact_hinge("ball", 0.1) + contact_hinge("heel", -0.1);

// ---- state in and out -----------------------------------------------------------------------

// Largest difference of the hinge coordinates of the tree hinges (all hinges: `all_hinges`) and,
// with `bodies`, of the body coordinates (rotations up to the spinor's sign).
double difference(const model::Model& m, const model::MjcfLayout& L, const model::State& a, const model::State& b,
                  bool bodies, bool all_hinges = false) {
  double err = 0;
  for (const model::Dof& f : m.dofs) {
    if (!all_hinges && L.hinge_role[f.hinge] != model::MjcfHingeRole::tree) continue;
    const int i = f.index_in_kind;
    if (f.kind == model::DofKind::translation) {
      err = std::max({err, std::abs(a.s[i] - b.s[i]), std::abs(a.sdot[i] - b.sdot[i])});
    } else {
      const int sp = m.hinges[f.hinge].links[f.link].spinor;
      err = std::max({err, std::sqrt(ga::norm2(a.link_spinor[sp] - b.link_spinor[sp])), std::abs(a.theta[i] - b.theta[i])});
    }
  }
  for (int k = 1; bodies && k <= m.num_bodies(); ++k) {
    err = std::max({err, std::sqrt(std::min(ga::norm2(a.R[k] - b.R[k]), ga::norm2(a.R[k] + b.R[k]))), ga::norm(a.X[k] - b.X[k]),
                    ga::norm(a.omega[k] - b.omega[k]), ga::norm(a.Xdot[k] - b.Xdot[k])});
  }
  return err;
}

TEST(MujocoPlant, ResetThenStateGivesBackOurState) {
  struct Case {
    std::string file;
    MujocoPlantOptions options;
  };
  const std::vector<Case> cases = {{"pendulum.yaml", {}},
                                   {"double_pendulum.yaml", {}},
                                   {"cartpole/cartpole.yaml", {}},
                                   {"spatial_chain.yaml", {}},
                                   {"biped/biped.yaml", {}}};  // contacts: a floating torso
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (const Case& c : cases) {
    const model::Model m = example(c.file);
    MujocoPlant plant(m, c.options);
    const model::MjcfLayout& L = plant.mujoco().layout();
    for (int trial = 0; trial < 5; ++trial) {
      model::State s(m);
      for (const model::Hinge& h : m.hinges)
        for (const model::Link& l : h.links) {
          if (l.rotation == model::RotationKind::pin) {
            s.link_spinor[l.spinor] = ga::from_axis_angle(m.dofs[l.rotation_dofs[0]].axis, 2.5 * uni(rng));
          } else if (l.rotation == model::RotationKind::ball) {
            s.link_spinor[l.spinor] = ga::normalized(ga::Spinor{uni(rng), {uni(rng), uni(rng), uni(rng)}});
          }
        }
      for (double& x : s.s) x = 0.3 * uni(rng);
      for (double& x : s.theta) x = 2 * uni(rng);
      for (double& x : s.sdot) x = uni(rng);
      complete(m, s);
      plant.reset(s, 0.25);
      EXPECT_EQ(plant.time(), 0.25);
      // Tree hinges: exactly ours. Bodies: ours where the tree is MuJoCo's (the biped's feet hinges
      // are random here, so its left leg is not where our spanning tree put it).
      const bool all_tree = std::all_of(L.hinge_role.begin(), L.hinge_role.end(),
                                        [](model::MjcfHingeRole r) { return r == model::MjcfHingeRole::tree; });
      EXPECT_LT(difference(m, L, plant.state(), s, all_tree), 1e-12) << c.file << " trial " << trial;
      // A consistent state (MuJoCo's) comes back entirely, the feet hinges of the biped included.
      const model::State consistent = plant.state();
      plant.reset(consistent, 0.5);
      EXPECT_LT(difference(m, L, plant.state(), consistent, true, true), 1e-12) << c.file << " trial " << trial;
    }
  }
}

TEST(MujocoPlant, AdvanceLandsExactlyOnTEnd) {
  MujocoPlant plant(example("pendulum.yaml"));  // timestep 1e-4
  model::State s(plant.model());
  set_pin(plant.model(), s, "phi", 1.0);
  complete(plant.model(), s);
  plant.reset(s, 0.0);
  plant.advance(0.01);  // a multiple of the timestep: 100 steps of exactly 1e-4
  EXPECT_EQ(plant.time(), 0.01);
  EXPECT_EQ(plant.steps(), 100);
  EXPECT_EQ(plant.mujoco().mj_model()->opt.timestep, 0.01 / 100);
  for (const double t_end : {0.0123456, 1.0 / 3.0, 0.5, 0.5}) {
    const long before = plant.steps();
    const double span = t_end - plant.time();
    plant.advance(t_end);
    EXPECT_EQ(plant.time(), t_end);
    EXPECT_EQ(plant.mj_data()->time, t_end);
    EXPECT_EQ(plant.steps() - before, static_cast<long>(std::ceil(span / 1e-4 * (1 - 1e-12))));
    EXPECT_LE(plant.mujoco().mj_model()->opt.timestep, 1e-4 * (1 + 1e-15));
  }
  EXPECT_THROW(plant.advance(0.4), std::invalid_argument);
}

// ---- physics ------------------------------------------------------------------------------

TEST(MujocoPlant, PassivePendulumSwingsWithTheExactPeriod) {
  // Rod of 1 m, 1 kg, pivot 0.5 m from the centre, released from horizontal (phi = pi/2):
  // T = 4 sqrt(I_p / (m g d)) K(sin(phi0 / 2)), I_p = 1/12 + 1/4.
  const model::Model m = example("pendulum.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  set_pin(m, s, "phi", kPi / 2);
  complete(m, s);
  plant.reset(s);
  const double period = 4 * std::sqrt((1.0 / 3.0) / (kG * 0.5)) * std::comp_ellint_1(std::sin(kPi / 4));
  const double E0 = plant.energy();
  EXPECT_NEAR(E0, 0.0, 1e-12);  // horizontal, at rest: the centre at the pivot's height
  double drift = 0;
  for (int k = 1; 0.01 * k < period; ++k) {
    plant.advance(0.01 * k);
    drift = std::max(drift, std::abs(plant.energy() - E0));
  }
  plant.advance(period);
  const double phi = pin_angle(m, plant.state(), "phi"), rate = plant.state().theta[0];
  std::printf("pendulum after one exact period T = %.9f s: phi - pi/2 = %.1e, theta = %.1e, energy drift %.1e J\n",
              period, phi - kPi / 2, rate, drift);
  EXPECT_NEAR(phi, kPi / 2, 1e-9);
  EXPECT_NEAR(rate, 0.0, 1e-8);
  EXPECT_LT(drift, 1e-10);  // RK4 at 1e-4 s
  EXPECT_EQ(plant.dof_held()[0], 0);
  EXPECT_TRUE(plant.take_events().empty());
}

TEST(MujocoPlant, InputsAreApplied) {
  // Cart-pole at rest with the pole hanging (phi = -pi/2), a constant force u on the cart: the
  // horizontal momentum grows at u, so the centre of mass accelerates at u / (m_cart + m_pole).
  const model::Model m = example("cartpole/cartpole.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  set_pin(m, s, "phi", -kPi / 2);
  complete(m, s);
  plant.reset(s);
  const auto com_x = [&](const model::State& st) { return (1.0 * st.X[1].x + 0.1 * st.X[2].x) / 1.1; };
  const double x0 = com_x(plant.state()), u = 2.0;
  plant.set_input(std::vector<double>{u});
  for (int k = 1; k <= 50; ++k) plant.advance(0.01 * k);
  const double t = 0.5, expected = x0 + 0.5 * u / 1.1 * t * t;
  EXPECT_NEAR(com_x(plant.state()), expected, 1e-10);
  EXPECT_NEAR((1.0 * plant.state().Xdot[1].x + 0.1 * plant.state().Xdot[2].x) / 1.1, u / 1.1 * t, 1e-10);
  EXPECT_DOUBLE_EQ(plant.dof_forces()[dof(m, "x")], u);  // the actuator force along the track
  EXPECT_GT(plant.state().s[0], expected - x0);          // the cart leads, the pole lags behind
}

TEST(MujocoPlant, JointLimitStopsAPin) {
  // The pendulum with a stop at phi = pi/6, released from horizontal: it swings down onto the
  // stop and stays there, the stop holding the gravity torque m g d sin(pi/6).
  model::Model m = example("pendulum.yaml");
  m.dofs[0].lower = std::sin(kPi / 12);  // b' = sin(phi/2)
  MujocoPlant plant(m);
  model::State s(m);
  set_pin(m, s, "phi", kPi / 2);
  complete(m, s);
  plant.reset(s);
  std::vector<PlantEvent> events;
  for (int k = 1; k <= 200; ++k) {
    plant.advance(0.01 * k);
    for (const PlantEvent& e : plant.take_events()) events.push_back(e);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].what, "bound reached");
  EXPECT_EQ(events[0].dof, 0);
  EXPECT_LT(events[0].value, -1.0);  // approach velocity [rad/s]
  // The time to fall from pi/2 to pi/6: t = integral dphi / sqrt(2 m g d (cos phi - cos phi0) / I_p).
  double t_hit = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {  // midpoint rule in u = sqrt(pi/2 - phi) (removes the endpoint singularity)
    const double umax = std::sqrt(kPi / 2 - kPi / 6), uu = (i + 0.5) / n * umax, phi = kPi / 2 - uu * uu;
    t_hit += 2 * uu / std::sqrt(2 * kG * 0.5 * std::cos(phi) * 3.0) * umax / n;
  }
  std::printf("stop reached at t = %.5f s (closed form %.5f s); %zu events\n", events[0].t, t_hit, events.size());
  for (const PlantEvent& e : events) std::printf("  %.5f %s %g\n", e.t, e.what.c_str(), e.value);
  EXPECT_NEAR(events[0].t, t_hit, 2e-4);
  EXPECT_EQ(plant.dof_held()[0], 1);
  const double phi = pin_angle(m, plant.state(), "phi");
  std::printf("at rest on the stop: phi - pi/6 = %.2e rad, torque %.9f N m (m g d sin(pi/6) = %.9f)\n", phi - kPi / 6,
              plant.dof_forces()[0], kG * 0.5 * 0.5);
  EXPECT_NEAR(phi, kPi / 6, 1e-6);
  EXPECT_NEAR(plant.state().theta[0], 0.0, 1e-6);
  EXPECT_NEAR(plant.dof_forces()[0], kG * 0.5 * std::sin(phi), 1e-6);
}

// ---- contacts ------------------------------------------------------------------------------

TEST(MujocoPlant, ContactHingesBecomeSpheresOnAPlane) {
  const model::Model m = example("biped/biped.yaml");
  MujocoPlant plant(m);
  const model::MjcfLayout& L = plant.mujoco().layout();
  ASSERT_EQ(L.contacts.size(), 4u);
  ASSERT_EQ(L.planes.size(), 1u);
  EXPECT_NEAR(L.planes[0].offset, 0.0, 1e-15);
  for (const model::MjcfContact& c : L.contacts) {
    EXPECT_EQ(L.hinge_role[c.hinge], model::MjcfHingeRole::dropped);
    EXPECT_DOUBLE_EQ(c.friction, 0.5);
    EXPECT_NEAR(std::abs(c.point.x), 0.1, 1e-15);  // ball +0.1 e1, heel -0.1 e1 of the foot's centre
    EXPECT_EQ(c.point.x > 0, m.hinges[c.hinge].name.rfind("ball", 0) == 0);
    EXPECT_EQ(c.normal, (Vec3{0, 1, 0}));
  }
  const mjModel* mm = plant.mujoco().mj_model();
  EXPECT_EQ(mm->npair, 4);
  EXPECT_EQ(mm->opt.cone, mjCONE_ELLIPTIC);
  for (int p = 0; p < mm->npair; ++p) {
    EXPECT_EQ(mm->pair_dim[p], 3);
    EXPECT_DOUBLE_EQ(mm->pair_friction[5 * p], 0.5);
    EXPECT_DOUBLE_EQ(mm->pair_solref[2 * p], 1e-3);  // MujocoPlantOptions::contact_timeconst
  }
  // Without contacts the feet hinges close loops: refused, as before.
  MujocoPlantOptions off;
  off.contacts = false;
  EXPECT_THROW(MujocoPlant(m, off), std::invalid_argument);
  off.drop_hinges = {"ball_r", "heel_r", "ball_l", "heel_l"};
  EXPECT_EQ(MujocoPlant(m, off).mujoco().mj_model()->npair, 0);
}

TEST(MujocoPlant, DroppedBoxComesToRestOnTheGround) {
  const model::Model m = model::load_model_string(kBox, "box.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  s.s[m.dofs[dof(m, "ball.n")].index_in_kind] = 0.05;  // 5 cm above the ground, level
  complete(m, s);
  plant.reset(s);
  const double E0 = plant.energy();
  std::vector<PlantEvent> events;
  double deepest = 0;
  for (int k = 1; k <= 100; ++k) {
    plant.advance(0.01 * k);
    for (const PlantEvent& e : plant.take_events()) events.push_back(e);
    deepest = std::max(deepest, plant.penetration());
  }
  const model::State& st = plant.state();
  const double fall = std::sqrt(2 * 0.05 / kG);
  std::printf("box: penetration at rest %.2e m, deepest %.2e m; normal forces %.6f + %.6f N (m g = %.6f N)\n",
              plant.penetration(), deepest, plant.dof_forces()[dof(m, "ball.n")], plant.dof_forces()[dof(m, "heel.n")], 2 * kG);
  EXPECT_LT(plant.penetration(), 1e-6);
  EXPECT_LT(deepest, 1e-4);
  EXPECT_NEAR(st.X[1].y, 0.0, 1e-6);
  EXPECT_LT(ga::norm(st.Xdot[1]) + ga::norm(st.omega[1]), 1e-6);
  EXPECT_LT(plant.energy(), E0 - 0.9 * 2 * kG * 0.05);  // the impact dissipates (MuJoCo: no bounce)
  for (const char* n : {"ball.n", "heel.n", "ball.t", "heel.t"}) EXPECT_EQ(plant.dof_held()[dof(m, n)], 1) << n;
  EXPECT_NEAR(plant.dof_forces()[dof(m, "ball.n")] + plant.dof_forces()[dof(m, "heel.n")], 2 * kG, 1e-6);
  EXPECT_NEAR(plant.state().s[m.dofs[dof(m, "ball.n")].index_in_kind], 0.0, 1e-6);  // our contact dof: s' = 0
  const auto first = std::find_if(events.begin(), events.end(), [](const PlantEvent& e) { return e.what == "bound reached"; });
  ASSERT_NE(first, events.end());
  EXPECT_TRUE(m.dofs[first->dof].contact_normal);
  EXPECT_NEAR(first->t, fall, 2e-4);
  EXPECT_NEAR(first->value, -kG * fall, 0.01);  // approach velocity
}

TEST(MujocoPlant, SlidingBoxStopsAtTheCoulombDistance) {
  // On the ground at 1 m/s: friction decelerates it at mu g until it sticks after v / (mu g),
  // having slid v^2 / (2 mu g). While it slides the friction force is mu times the normal force.
  // MuJoCo's convex contact model lets a sliding contact hop (here about 0.3 mm): the box is in
  // contact only part of the time, with larger forces, and the mean deceleration is still mu g.
  const model::Model m = model::load_model_string(kBox, "box.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  s.sdot[m.dofs[dof(m, "ball.t")].index_in_kind] = 1.0;
  complete(m, s);
  plant.reset(s);
  std::vector<PlantEvent> stick;
  double coulomb = 0;  // worst | |f_t| / (mu f_n) - 1 | while sliding
  int sliding = 0;
  double hop = 0;
  for (int k = 1; k <= 50; ++k) {
    plant.advance(0.005 * k);
    if (plant.time() < 0.19) hop = std::max(hop, plant.state().s[m.dofs[dof(m, "ball.n")].index_in_kind]);
    for (const PlantEvent& e : plant.take_events())
      if (e.what == "stick") stick.push_back(e);
    for (const char* c : {"ball", "heel"}) {
      const int n = dof(m, std::string(c) + ".n"), t = dof(m, std::string(c) + ".t");
      if (!plant.dof_held()[n] || plant.dof_held()[t]) continue;
      ++sliding;
      EXPECT_LT(plant.dof_forces()[t], 0.0);  // against the motion
      coulomb = std::max(coulomb, std::abs(std::abs(plant.dof_forces()[t]) / (0.5 * plant.dof_forces()[n]) - 1));
    }
  }
  const double x = plant.state().X[1].x - s.X[1].x, t_stop = 1.0 / (0.5 * kG);
  std::printf("box slid %.6f m (Coulomb %.6f m), stuck at t = %.4f s (%.4f s); |f_t| / (mu f_n) - 1 <= %.1e in the %d "
              "samples in sliding contact (of 76); highest hop %.1e m\n", x, 1.0 / (2 * 0.5 * kG), stick.empty() ? -1.0 : stick.back().t,
              t_stop, coulomb, sliding, hop);
  EXPECT_NEAR(x, 1.0 / (2 * 0.5 * kG), 1e-4);
  EXPECT_GE(sliding, 3);
  EXPECT_LT(hop, 1e-3);
  EXPECT_LT(coulomb, 1e-6);
  ASSERT_FALSE(stick.empty());
  EXPECT_NEAR(stick.back().t, t_stop, 2e-3);
  EXPECT_EQ(plant.dof_held()[dof(m, "ball.t")], 1);
  EXPECT_EQ(plant.dof_held()[dof(m, "heel.t")], 1);
  EXPECT_LT(std::abs(plant.state().Xdot[1].x), 1e-6);
}

// ---- disturbances -----------------------------------------------------------------------------

// One planar body, free: slides along x and y and a pin, all to the ground (gravity -9.81 e2).
const std::string kFreeBody = "name: free_body\nspace: planar\nbodies:\n  - {name: box, mass: 2.0, inertia: 0.05}\nhinges:\n"
                              "  - name: free\n    alpha: ground\n    beta: box\n    links:\n"
                              "      - {rotation: pin, slides: [{axis: [1, 0]}, {axis: [0, 1]}]}\n";

// The free body turned by 0.7 rad and moving at (0.3, -0.2) m/s, in a MuJoCo plant at t = 0.
struct MovingFreeBody {
  model::Model m = model::load_model_string(kFreeBody, "free_body.yaml");
  MujocoPlant plant{m};
  model::State start{m};
  MovingFreeBody() {
    start.theta[0] = 0.7, start.sdot[0] = 0.3, start.sdot[1] = -0.2;
    complete(m, start);
    plant.reset(start);
  }
};

// An impulse is a force p / h over the next advance's first step: the momentum jumps by p, plus
// gravity's m g over the advance (exact for a free body: the forces are constant in each step).
TEST(MujocoPlant, AnImpulseOnAFreeBodyChangesItsMomentumByItself) {
  MovingFreeBody body;
  MujocoPlant& plant = body.plant;
  plant.advance(0.137);
  const Vec3 v0 = plant.state().Xdot[1];
  const double w0 = plant.state().omega[1].z;
  const Vec3 p{3.0, -1.5, 0.0};
  plant.apply_impulse(1, p);
  EXPECT_EQ(plant.state().Xdot[1], v0);  // pending until the next advance
  plant.advance(0.15);
  const Vec3 dP = 2.0 * (plant.state().Xdot[1] - v0);
  const double ex = dP.x - p.x, ey = dP.y - p.y + 2.0 * kG * (0.15 - 0.137);
  std::printf("MuJoCo free body, impulse (3, -1.5): momentum change - p - m g t = (%.2e, %.2e), omega change %.2e\n", ex, ey,
              plant.state().omega[1].z - w0);
  EXPECT_NEAR(ex, 0.0, 1e-9);
  EXPECT_NEAR(ey, 0.0, 1e-9);
  EXPECT_NEAR(plant.state().omega[1].z, w0, 1e-9);
  plant.advance(0.3);  // applied once
  EXPECT_NEAR(plant.state().Xdot[1].x, v0.x + p.x / 2.0, 1e-9);
  EXPECT_THROW(plant.apply_impulse(2, p), std::invalid_argument);
  EXPECT_THROW(plant.set_external_force(1, {0, std::nan(""), 0}), std::invalid_argument);
}

// An impulse just before a sampling instant (a disturbance at t = 2.8 s, the sample at
// 280 * 0.01 = 2.8000000000000003 s) is not spread over the 4e-16 s left: as p / h it stopped the
// plant with MuJoCo's bad-qacc warning. It waits for the next advance instead.
TEST(MujocoPlant, AnImpulseJustBeforeASampleWaitsForTheNextAdvance) {
  MovingFreeBody body;
  MujocoPlant& plant = body.plant;
  const double t = 2.8, t_next = 280 * 0.01;
  ASSERT_GT(t_next, t);
  plant.advance(t);
  const Vec3 v0 = plant.state().Xdot[1];
  const Vec3 p{-5.0, 0.0, 0.0};
  plant.apply_impulse(1, p);
  plant.advance(t_next);
  EXPECT_NEAR(plant.state().Xdot[1].x, v0.x, 1e-9);  // still pending
  plant.advance(t_next + 0.01);
  EXPECT_NEAR(2.0 * (plant.state().Xdot[1].x - v0.x), p.x, 1e-9);  // then applied, once
}

TEST(MujocoPlant, AForceOverADurationGivesTheSameMomentumAsItsImpulse) {
  MovingFreeBody body;
  MujocoPlant& plant = body.plant;
  const Vec3 v0 = plant.state().Xdot[1], F{4.0, 2.5, 0.0};
  plant.advance(0.2);
  plant.set_external_force(1, F);
  plant.advance(0.33);
  plant.advance(0.45);
  plant.set_external_force(1, {});
  plant.advance(0.6);
  const Vec3 v = plant.state().Xdot[1];
  const double ex = 2.0 * (v.x - v0.x) - F.x * 0.25, ey = 2.0 * (v.y - v0.y) - F.y * 0.25 + 2.0 * kG * 0.6;
  std::printf("MuJoCo free body, force (4, 2.5) over 0.25 s: momentum change - F d - m g t = (%.2e, %.2e)\n", ex, ey);
  EXPECT_NEAR(ex, 0.0, 1e-9);
  EXPECT_NEAR(ey, 0.0, 1e-9);
  EXPECT_NEAR(plant.state().omega[1].z, 0.7, 1e-9);
  plant.reset(body.start);  // a reset clears the force
  plant.advance(0.1);
  EXPECT_NEAR(plant.state().Xdot[1].x, v0.x, 1e-9);
}

// The angular momentum about the pin jumps by r x p, up to what the pendulum's rotation during the
// one step h = 1e-4 s of the impulse and gravity's torque over it change (measured 1e-6 relative).
TEST(MujocoPlant, AnImpulseOnAPendulumChangesItsAngularMomentumAboutThePinByRCrossP) {
  const model::Model m = example("pendulum.yaml");  // rod 1 kg, I = 1/12, centre 0.5 m from the pin at the origin
  MujocoPlant plant(m);
  model::State s(m);
  set_pin(m, s, "phi", 0.7, 0.3);
  complete(m, s);
  plant.reset(s);
  plant.advance(0.1);
  const auto L = [&] {
    const model::State& x = plant.state();
    return x.omega[1].z / 12.0 + ga::cross(x.X[1], x.Xdot[1]).z;
  };
  const double L0 = L();
  const Vec3 r = plant.state().X[1], p{0.8, 0.5, 0.0};
  plant.apply_impulse(1, p);
  plant.advance(0.1 + 1e-4);  // the one step
  const double gravity = ga::cross(r, Vec3{0, -kG, 0}).z * 1e-4;
  const double dL = L() - L0 - gravity, want = ga::cross(r, p).z;
  std::printf("MuJoCo pendulum, impulse (0.8, 0.5): angular momentum change %.9f (less gravity's), r x p %.9f "
              "(difference %.2e)\n", dL, want, dL - want);
  EXPECT_NEAR(dL, want, 1e-5 * std::abs(want));
}

TEST(MujocoPlant, BipedStandsOnItsFeet) {
  // The biped in its reference configuration, feet on the ground, at rest, no torques: at first
  // it stands, its weight on the four contacts.
  const model::Model m = example("biped/biped.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  complete(m, s);
  plant.reset(s);
  for (int k = 1; k <= 5; ++k) plant.advance(0.01 * k);
  double weight = 0, fn = 0;
  for (const model::Body& b : m.bodies) weight += b.mass * kG;
  for (const model::MjcfContact& c : plant.mujoco().layout().contacts) {
    EXPECT_EQ(plant.dof_held()[c.normal_dof], 1) << m.hinges[c.hinge].name;
    fn += plant.dof_forces()[c.normal_dof];
  }
  std::printf("biped standing: sum of normal forces %.3f N, weight %.3f N, penetration %.2e m\n", fn, weight,
              plant.penetration());
  EXPECT_NEAR(fn, weight, 0.02 * weight);
  EXPECT_LT(plant.penetration(), 1e-5);
}

// ---- MuJoCo's warnings ----------------------------------------------------------------------

// A pendulum on a spring of 1e6 N m/rad (omega = 1732 rad/s) stepped by semi-implicit Euler at
// 10 ms (omega dt = 17, far beyond Euler's 2): |phi| grows about 300-fold per step, and MuJoCo
// finds a huge qacc after a few steps.
const std::string kStiffPendulum =
    "name: stiff\nspace: planar\nbodies:\n  - {name: rod, mass: 1.0, inertia: 1/12}\nhinges:\n"
    "  - name: pivot\n    alpha: ground\n    beta: rod\n    links:\n      - offset: [0, -0.5]\n"
    "      - {rotation: pin, dof: {name: swing, spring: {stiffness: 1e6}}}\n";
// The stiff pendulum released 0.1 rad from its rest: the start of every instability test.
model::State released(const model::Model& m) {
  model::State s(m);
  set_pin(m, s, "swing", 0.1);
  complete(m, s);
  return s;
}
MujocoPlantOptions unstable_options(MujocoPlantOptions::OnWarning on_warning) {
  MujocoPlantOptions o;
  o.timestep = 0.01, o.integrator = "Euler", o.on_warning = on_warning;
  return o;
}

// Runs f with the working directory a fresh temp dir; returns whether MUJOCO_LOG.TXT appeared.
template <class F>
bool wrote_mujoco_log(F f) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dyadic_mujoco_log_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  try {
    f();
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(cwd);
  const bool wrote = fs::exists(dir / "MUJOCO_LOG.TXT");
  fs::remove_all(dir);
  return wrote;
}

TEST(MujocoPlant, InstabilityStopsTheRunNamingTheTimeAndTheDof) {
  const model::Model m = model::load_model_string(kStiffPendulum);
  std::string message;
  double t_last = 0.0;  // the last instant the plant reached
  long warnings = -1, bad_qacc = -1;
  EXPECT_FALSE(wrote_mujoco_log([&] {
    MujocoPlant plant(m, unstable_options(MujocoPlantOptions::OnWarning::stop));
    plant.reset(released(m));
    try {
      for (int k = 1; k <= 100; ++k) plant.advance(0.01 * k), t_last = plant.time();
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    warnings = plant.warning_count(), bad_qacc = plant.warnings()[mjWARN_BADQACC];
  }));
  std::printf("%s\n", message.c_str());
  ASSERT_FALSE(message.empty()) << "the run went on after t = " << t_last;
  EXPECT_LT(t_last, 0.2);  // it blows up within a few steps
  EXPECT_NE(message.find("unstable"), std::string::npos) << message;
  EXPECT_NE(message.find("dof 'swing'"), std::string::npos) << message;
  EXPECT_NE(message.find("[bad_qacc]"), std::string::npos) << message;
  // The time is the start of the step MuJoCo failed in: the instant the plant last reached.
  const std::size_t at = message.find("t = ");
  ASSERT_NE(at, std::string::npos) << message;
  EXPECT_NEAR(std::stod(message.substr(at + 4)), t_last, 1e-9) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(warnings, 1);
  EXPECT_EQ(bad_qacc, 1);
}

TEST(MujocoPlant, CountedInstabilityGoesOnAsMuJoCoDoes) {
  const model::Model m = model::load_model_string(kStiffPendulum);
  long warnings = 0, bad_qacc = 0;
  EXPECT_FALSE(wrote_mujoco_log([&] {
    MujocoPlant plant(m, unstable_options(MujocoPlantOptions::OnWarning::count));
    plant.reset(released(m));
    for (int k = 1; k <= 100; ++k) plant.advance(0.01 * k);
    EXPECT_EQ(plant.time(), 1.0);
    warnings = plant.warning_count(), bad_qacc = plant.warnings()[mjWARN_BADQACC];
  }));
  // Released from 0.1 rad it blows up once: MuJoCo's reset leaves it at rest at qpos0, the
  // spring's rest, where it stays.
  EXPECT_EQ(bad_qacc, 1);
  EXPECT_EQ(warnings, bad_qacc);
  // Released again every 20 steps: five resets, each counted (MuJoCo's own count restarts at
  // every reset, so the plant sums them).
  MujocoPlant plant(m, unstable_options(MujocoPlantOptions::OnWarning::count));
  const model::State s = released(m);
  for (int k = 0; k < 5; ++k) {
    plant.reset(s, 0.2 * k);
    for (int j = 1; j <= 20; ++j) plant.advance(0.2 * k + 0.01 * j);
  }
  EXPECT_EQ(plant.warnings()[mjWARN_BADQACC], 5);
}

TEST(MujocoPlant, NormalRunsHaveNoWarningsAndLogNothing) {
  long warnings = -1;
  EXPECT_FALSE(wrote_mujoco_log([&] {
    const model::Model m = example("biped/biped.yaml");
    MujocoPlant plant(m);
    model::State s(m);
    complete(m, s);
    plant.reset(s);
    for (int k = 1; k <= 20; ++k) plant.advance(0.01 * k);
    warnings = plant.warning_count();
  }));
  EXPECT_EQ(warnings, 0);
}

TEST(MujocoPlant, NanInputStopsTheRun) {
  const model::Model m = example("pendulum.yaml");
  MujocoPlant plant(m);
  model::State s(m);
  complete(m, s);
  plant.reset(s);
  plant.advance(0.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plant.set_input(std::vector<double>{nan});
  try {
    plant.advance(0.02);
    ADD_FAILURE() << "a NaN torque went unnoticed";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("t = 0.01 s"), std::string::npos) << what;
    EXPECT_NE(what.find("actuator 'tau'"), std::string::npos) << what;
  }
  // MuJoCo raises it at each of RK4's four evaluations of the step: all counted, nothing else.
  EXPECT_GE(plant.warnings()[mjWARN_BADCTRL], 1);
  EXPECT_EQ(plant.warning_count(), plant.warnings()[mjWARN_BADCTRL]);
}

// The handlers are MuJoCo's global function pointers: a plant leaves them as it found them, and
// plants on two threads at once each get their own warnings.
int caller_warnings = 0;
void count_warning(const char*) { ++caller_warnings; }
TEST(MujocoPlant, HandlersAreRestoredAndPerThread) {
  void (*const before)(const char*) = mju_user_warning;
  mju_user_warning = count_warning;
  const model::Model stiff = model::load_model_string(kStiffPendulum), pendulum = example("pendulum.yaml");
  std::string unstable_error, stable_error = "none";
  long stable_warnings = -1;
  std::thread a([&] {
    MujocoPlant plant(stiff, unstable_options(MujocoPlantOptions::OnWarning::stop));
    plant.reset(released(stiff));
    try {
      for (int k = 1; k <= 100; ++k) plant.advance(0.01 * k);
    } catch (const std::runtime_error& e) {
      unstable_error = e.what();
    }
  });
  std::thread b([&] {
    try {
      MujocoPlant plant(pendulum);
      model::State s(pendulum);
      set_pin(pendulum, s, "phi", 1.0);
      complete(pendulum, s);
      plant.reset(s);
      for (int k = 1; k <= 50; ++k) plant.advance(0.01 * k);
      stable_warnings = plant.warning_count();
    } catch (const std::exception& e) {
      stable_error = e.what();
    }
  });
  a.join(), b.join();
  EXPECT_NE(unstable_error.find("dof 'swing'"), std::string::npos) << unstable_error;
  EXPECT_EQ(stable_warnings, 0) << stable_error;
  EXPECT_EQ(mju_user_warning, count_warning);  // restored
  EXPECT_EQ(caller_warnings, 0);               // the plants' warnings stayed with the plants
  mju_warning("outside any plant call");
  EXPECT_EQ(caller_warnings, 1);
  mju_user_warning = before;
}

}  // namespace
}  // namespace dyadic::sim
