// The native plant: conservation and constraint drift of passive systems (bilateral hinges kept
// by projection), rigid bounds with plastic impacts.
#include <gtest/gtest.h>

#include <cmath>

#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/native_plant.hpp"

namespace dyadic::sim {
namespace {

model::Model example(const std::string& f) { return model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/" + f); }

model::State pins_at(const model::Model& m, std::initializer_list<double> angles) {
  model::State s(m);
  auto it = angles.begin();
  for (const auto& h : m.hinges)
    for (const auto& link : h.links)
      if (link.rotation == model::RotationKind::pin && it != angles.end()) s.link_spinor[link.spinor] = ga::from_axis_angle(m.dofs[link.rotation_dofs[0]].axis, *it++);
  return s;
}

struct Drift {
  double energy = 0, constraint = 0;
};

Drift run_passive(const model::Model& m, const model::State& s0, double duration, double tol) {
  NativePlantOptions o;
  o.rtol = tol, o.atol = tol;
  NativePlant plant(m, o);
  plant.reset(s0);
  const std::vector<double> u(m.actuators.size(), 0.0);
  plant.set_input(u);
  const double E0 = plant.energy();
  Drift d;
  for (int k = 1; k <= static_cast<int>(duration / 0.01 + 0.5); ++k) {
    plant.advance(0.01 * k);
    d.energy = std::max(d.energy, std::abs(plant.energy() - E0) / std::abs(E0));
    d.constraint = std::max(d.constraint, plant.constraint_residual());
  }
  const auto st = plant.statistics();
  std::printf("  steps %ld rejected %ld rhs %ld projections %ld\n", st.steps, st.rejected, st.rhs_evaluations, st.projections);
  return d;
}

TEST(NativePlant, PassiveSystemsConserveEnergyAndKeepTheirConstraints) {
  struct Case {
    const char* file;
    model::State (*state)(const model::Model&);
  };
  const Case cases[] = {
      {"double_pendulum.yaml", [](const model::Model& m) { auto s = pins_at(m, {1.2, -0.7}); s.theta = {0.5, -1.0}; return s; }},
      {"spatial_chain.yaml", [](const model::Model& m) {
         model::State s(m);
         for (size_t l = 0; l < s.link_spinor.size(); ++l) s.link_spinor[l] = ga::from_axis_angle(ga::normalized(ga::Spinor{0, {1.0, 0.5 * l, 0.3}}).b, 0.6);
         for (size_t k = 0; k < s.theta.size(); ++k) s.theta[k] = 0.3 * std::sin(1.0 + k);
         return s;
       }},
      {"four_bar.yaml", [](const model::Model& m) {  // the assembled configuration listed in the file
         auto s = pins_at(m, {std::acos(-1.0) / 2, -1.0226484, 1.9151557, -1.3670078});
         s.theta[0] = 3.0;
         return s;
       }},
  };
  for (const Case& c : cases) {
    const model::Model m = example(c.file);
    const Drift d = run_passive(m, c.state(m), 10.0, 1e-10);
    std::printf("%-22s 10 s at tol 1e-10: max |E - E0|/|E0| = %.2e, max constraint residual = %.2e\n", c.file, d.energy, d.constraint);
    EXPECT_LT(d.energy, 1e-7) << c.file;
    EXPECT_LT(d.constraint, 1e-9) << c.file;
  }
}

model::Model test_model(const std::string& f) { return model::load_model_file(std::string(DYADIC_SIM_TEST_MODELS_DIR) + "/" + f); }

double pin_angle(const ga::Spinor& S) { return 2.0 * std::atan2(S.b.z, S.a); }

// Plastic: the pendulum that falls onto its stop stays there, at rest, pressing on it; the impact
// takes energy out, nothing puts it back.
TEST(NativePlant, PendulumFallingOntoItsStopStaysThere) {
  const model::Model m = test_model("pendulum_stop.yaml");
  NativePlant plant(m);
  plant.reset(pins_at(m, {std::acos(-1.0) - 0.1}));
  plant.set_input(std::vector<double>{});
  double E_prev = plant.energy(), impact_t = -1;
  for (int k = 1; k <= 300; ++k) {
    plant.advance(0.01 * k);
    for (const PlantEvent& e : plant.take_events())
      if (e.what == "lower bound reached" && impact_t < 0) {
        impact_t = e.t;
        EXPECT_LT(e.value, -1.0);  // the approach rate
      }
    EXPECT_LE(plant.energy(), E_prev + 1e-9) << "t = " << plant.time();
    E_prev = plant.energy();
  }
  ASSERT_GT(impact_t, 0.0);
  EXPECT_TRUE(plant.dof_held()[0]);
  EXPECT_NEAR(pin_angle(plant.state().link_spinor[0]), std::acos(-1.0) / 2, 1e-9);
  EXPECT_NEAR(plant.state().theta[0], 0.0, 1e-9);
  // The stop pushes (torque along +e3 at the lower bound) against gravity's m g l/2 on the rod.
  EXPECT_NEAR(plant.constraint_forces()[0], 1.0 * 9.81 * 0.5, 1e-6);
}

// A stop at phi = -pi (b' = -1, Table 6.6's elbows): b' only touches -1 there and, taken with
// a' >= 0, jumps to +1 beyond it, so a gap measured on b' never fires; the plant measured it so
// until session 12, and a biped's elbow folding onto its stop was instead "caught" by the upper
// stop at 0 and snapped through half a turn. Swung over the top, the rod must stop at -pi.
TEST(NativePlant, PendulumSwungOntoAStopAtMinusPiStopsThere) {
  const model::Model m = test_model("pendulum_stop_pi.yaml");
  NativePlant plant(m);
  model::State s0 = pins_at(m, {-std::acos(-1.0) + 0.3});
  s0.theta[0] = -6.0;  // towards the stop, with energy to spare over the top
  plant.reset(s0);
  plant.set_input(std::vector<double>{});
  std::vector<PlantEvent> events;
  double prev = pin_angle(plant.state().link_spinor[0]);
  for (int k = 1; k <= 100; ++k) {
    plant.advance(0.001 * k);
    for (const PlantEvent& e : plant.take_events()) events.push_back(e);
    const double phi = pin_angle(plant.state().link_spinor[0]);
    // pin_angle is atan2-based, so -pi may read as +pi: compare on the circle.
    const double step = std::remainder(phi - prev, 2.0 * std::acos(-1.0));
    EXPECT_LT(std::abs(step), 0.02) << "the angle jumped at t = " << plant.time();
    prev = phi;
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().what, "lower bound reached");
  EXPECT_LT(events.front().value, -5.0);  // the approach rate
  EXPECT_TRUE(plant.dof_held()[0]);
  EXPECT_NEAR(std::abs(pin_angle(plant.state().link_spinor[0])), std::acos(-1.0), 1e-9);
  EXPECT_NEAR(plant.state().theta[0], 0.0, 1e-9);
}

// The cart driven into the +5 m stop stops with zero velocity and the stop's force on it; pushed
// back, it leaves the stop.
TEST(NativePlant, CartDrivenIntoItsStopStopsAndLeavesWhenPushedBack) {
  const model::Model m = example("cartpole/cartpole.yaml");
  NativePlant plant(m);
  model::State s = pins_at(m, {-std::acos(-1.0) / 2});  // pole hanging
  s.s[0] = 4.0;
  plant.reset(s);
  const int x = m.num_rotation_dofs;  // the track's slide
  plant.set_input(std::vector<double>{10.0});
  bool reached = false;
  for (int k = 1; k <= 200 && !reached; ++k) {
    plant.advance(0.01 * k);
    for (const PlantEvent& e : plant.take_events()) reached = reached || (e.dof == x && e.what == "upper bound reached");
  }
  ASSERT_TRUE(reached);
  const double t_hit = plant.time();
  for (int k = 1; k <= 50; ++k) plant.advance(t_hit + 0.01 * k);
  EXPECT_TRUE(plant.dof_held()[x]);
  EXPECT_NEAR(plant.state().s[0], 5.0, 1e-12);
  EXPECT_NEAR(plant.state().sdot[0], 0.0, 1e-9);
  EXPECT_NEAR(plant.dof_forces()[x], 0.0, 0.2);          // the joint transmits ~nothing: the cart is at rest
  EXPECT_LT(plant.constraint_forces()[x], -9.0);        // the stop pushes back against the +10 N
  EXPECT_GT(plant.constraint_forces()[x], -11.0);
  plant.set_input(std::vector<double>{-10.0});
  const double t_back = plant.time();
  for (int k = 1; k <= 50; ++k) plant.advance(t_back + 0.01 * k);
  EXPECT_FALSE(plant.dof_held()[x]);
  EXPECT_LT(plant.state().s[0], 5.0 - 1e-3);
  EXPECT_LT(plant.state().sdot[0], 0.0);
}

// Coulomb friction on a slope: below tan(slope) = mu the block sticks (f_t = m g sin, f_n = m g
// cos); above it slides down with g (sin - mu cos).
TEST(NativePlant, BlockOnASlopeSticksBelowTheFrictionAngleAndSlidesAbove) {
  const double g = 9.81, mu = 0.5, m_block = 2.0;
  for (int deg : {20, 35}) {
    const model::Model m = test_model("slope_block_" + std::to_string(deg) + ".yaml");
    const double a = deg * std::acos(-1.0) / 180;
    NativePlant plant(m);
    plant.reset(model::State(m));
    plant.set_input(std::vector<double>{});
    const int along = m.num_rotation_dofs, off = along + 1;
    for (int k = 1; k <= 100; ++k) plant.advance(0.01 * k);
    EXPECT_TRUE(plant.dof_held()[off]) << deg;
    EXPECT_NEAR(plant.state().s[1], 0.0, 1e-12) << deg;                              // no penetration, no lift
    EXPECT_NEAR(plant.constraint_forces()[off], m_block * g * std::cos(a), 1e-6) << deg;  // normal force
    if (std::tan(a) < mu) {
      EXPECT_TRUE(plant.dof_held()[along]);
      EXPECT_NEAR(plant.state().s[0], 0.0, 1e-12);
      EXPECT_NEAR(std::abs(plant.constraint_forces()[along]), m_block * g * std::sin(a), 1e-6);
    } else {
      EXPECT_FALSE(plant.dof_held()[along]);
      const double acc = -g * (std::sin(a) - mu * std::cos(a));  // e1 of the slope points uphill
      EXPECT_NEAR(plant.state().sdot[0], acc * 1.0, 1e-8);
      EXPECT_NEAR(plant.state().s[0], 0.5 * acc * 1.0, 1e-8);
    }
  }
}

// A foot dropped tilted lands on its heel, rotates onto its ball and rests on both: no
// penetration, energy never increases, both contacts held at the end.
TEST(NativePlant, DroppedFootLandsOnHeelAndBallWithoutPenetration) {
  const model::Model m = test_model("foot.yaml");
  NativePlant plant(m);
  model::State s(m);
  s.link_spinor[0] = ga::from_axis_angle({0, 0, 1}, 0.15);  // toes up: the heel lands first
  s.s[1] = 0.3;                                              // the ball 0.3 m above the ground
  s.sdot[0] = 0.2;                                           // and moving forward
  // The heel hinge's coordinates of the same pose: heel = ball - R(0.15) 0.2 e1 (s'_1 offset -0.1).
  s.link_spinor[1] = s.link_spinor[0];
  s.s[2] = -0.1 - 0.2 * std::cos(0.15) + 0.1, s.s[3] = 0.3 - 0.2 * std::sin(0.15);
  plant.reset(s);
  plant.set_input(std::vector<double>{});
  const int n_ball = m.num_rotation_dofs + 1, n_heel = m.num_rotation_dofs + 3;
  double E_prev = plant.energy(), lowest = 1.0;
  std::vector<std::string> order;
  for (int k = 1; k <= 200; ++k) {
    plant.advance(0.01 * k);
    lowest = std::min({lowest, plant.state().s[1], plant.state().s[3]});
    EXPECT_LE(plant.energy(), E_prev + 1e-9) << "t = " << plant.time();
    E_prev = plant.energy();
    for (const PlantEvent& e : plant.take_events())
      if (e.what == "lower bound reached") order.push_back(m.dofs[e.dof].hinge == 0 ? "ball" : "heel");
  }
  std::printf("foot: contacts made in the order");
  for (const auto& o : order) std::printf(" %s", o.c_str());
  std::printf("; lowest normal coordinate %.2e m\n", lowest);
  ASSERT_GE(order.size(), 2u);
  EXPECT_EQ(order[0], "heel");
  EXPECT_GT(lowest, -1e-9);
  EXPECT_TRUE(plant.dof_held()[n_ball]);
  EXPECT_TRUE(plant.dof_held()[n_heel]);
  EXPECT_TRUE(plant.dof_held()[n_ball - 1] || plant.dof_held()[n_heel - 1]);  // at rest: friction holds
  EXPECT_LT(std::abs(plant.state().sdot[0]) + std::abs(plant.state().sdot[1]) + std::abs(plant.state().theta[0]), 1e-9);
  EXPECT_NEAR(plant.constraint_forces()[n_ball] + plant.constraint_forces()[n_heel], 1.6 * 9.81, 1e-6);
}

// ---- disturbances (Plant::set_external_force, apply_impulse)

using ga::Vec3;

// One planar body, free: slides along x and y and a pin, all to the ground (gravity -9.81 e2).
const std::string kFreeBody = "name: free_body\nspace: planar\nbodies:\n  - {name: box, mass: 2.0, inertia: 0.05}\nhinges:\n"
                              "  - name: free\n    alpha: ground\n    beta: box\n    links:\n"
                              "      - {rotation: pin, slides: [{axis: [1, 0]}, {axis: [0, 1]}]}\n";

model::State moving_free_body(const model::Model& m) {
  model::State s(m);
  s.theta[0] = 0.7, s.sdot[0] = 0.3, s.sdot[1] = -0.2;
  return s;
}

TEST(NativePlantDisturbances, AnImpulseOnAFreeBodyChangesItsMomentumByItself) {
  const model::Model m = model::load_model_string(kFreeBody, "free_body.yaml");
  NativePlant plant(m);
  plant.reset(moving_free_body(m));
  plant.set_input(std::vector<double>{});
  plant.advance(0.137);
  const Vec3 v0 = plant.state().Xdot[1];
  const double w0 = plant.state().omega[1].z;
  const Vec3 p{3.0, -1.5, 0.0};
  plant.apply_impulse(1, p);
  EXPECT_EQ(plant.time(), 0.137);
  const Vec3 dP = 2.0 * (plant.state().Xdot[1] - v0);
  std::printf("  free body, impulse (3, -1.5): momentum change - p = (%.2e, %.2e), omega change %.2e\n", dP.x - p.x, dP.y - p.y,
              plant.state().omega[1].z - w0);
  EXPECT_NEAR(dP.x, p.x, 1e-9);
  EXPECT_NEAR(dP.y, p.y, 1e-9);
  EXPECT_NEAR(plant.state().omega[1].z, w0, 1e-9);  // at the centre of mass: no spin
  EXPECT_NEAR(plant.state().sdot[0], v0.x + p.x / 2.0, 1e-9);  // the hinge rates follow
  plant.advance(0.3);  // and it flies on with them
  EXPECT_NEAR(plant.state().Xdot[1].x, v0.x + p.x / 2.0, 1e-9);
  EXPECT_NEAR(plant.state().Xdot[1].y, v0.y + p.y / 2.0 - 9.81 * (0.3 - 0.137), 1e-9);
  EXPECT_THROW(plant.apply_impulse(2, p), std::invalid_argument);
  EXPECT_THROW(plant.set_external_force(0, p), std::invalid_argument);
  EXPECT_THROW(plant.apply_impulse(1, {std::nan(""), 0, 0}), std::invalid_argument);
}

TEST(NativePlantDisturbances, AForceOverADurationGivesTheSameMomentumAsItsImpulse) {
  const model::Model m = model::load_model_string(kFreeBody, "free_body.yaml");
  NativePlant plant(m);
  plant.reset(moving_free_body(m));
  plant.set_input(std::vector<double>{});
  const Vec3 v0 = plant.state().Xdot[1];
  const Vec3 F{4.0, 2.5, 0.0};
  plant.advance(0.2);
  plant.set_external_force(1, F);
  plant.advance(0.33);  // a sampling instant inside the force changes nothing
  plant.advance(0.45);
  plant.set_external_force(1, {});
  plant.advance(0.6);
  const Vec3 v = plant.state().Xdot[1];
  // m (v - v0) = F d + m g t over the whole run
  const double ex = 2.0 * (v.x - v0.x) - F.x * 0.25, ey = 2.0 * (v.y - v0.y) - F.y * 0.25 + 2.0 * 9.81 * 0.6;
  std::printf("  free body, force (4, 2.5) over 0.25 s: momentum change - F d - m g t = (%.2e, %.2e)\n", ex, ey);
  EXPECT_NEAR(ex, 0.0, 1e-9);
  EXPECT_NEAR(ey, 0.0, 1e-9);
  EXPECT_NEAR(plant.state().omega[1].z, 0.7, 1e-9);
  // Position: the force's effect is the exact double integral too.
  EXPECT_NEAR(plant.state().X[1].x, v0.x * 0.6 + 0.5 * F.x / 2.0 * 0.25 * 0.25 + F.x / 2.0 * 0.25 * 0.15, 1e-9);
}

TEST(NativePlantDisturbances, AnImpulseOnAPendulumChangesItsAngularMomentumAboutThePinByRCrossP) {
  const model::Model m = example("pendulum.yaml");  // rod 1 kg, I = 1/12, centre 0.5 m from the pin at the origin
  NativePlant plant(m);
  model::State s = pins_at(m, {0.7});
  s.theta[0] = 0.3;
  plant.reset(s);
  plant.set_input(std::vector<double>{0.0});
  plant.advance(0.1);
  const auto L = [&] {  // about the pin: I w + r x m Xdot
    const model::State& x = plant.state();
    return x.omega[1].z / 12.0 + ga::cross(x.X[1], x.Xdot[1]).z;
  };
  const double L0 = L();
  const Vec3 r = plant.state().X[1], p{0.8, 0.5, 0.0};
  plant.apply_impulse(1, p);
  const double dL = L() - L0, want = ga::cross(r, p).z;
  std::printf("  pendulum, impulse (0.8, 0.5): angular momentum change %.12f, r x p %.12f (difference %.2e)\n", dL, want, dL - want);
  EXPECT_NEAR(dL, want, 1e-9);
  EXPECT_NEAR(plant.state().theta[0], plant.state().omega[1].z, 1e-12);
  EXPECT_LT(plant.constraint_residual(), 1e-10);
}

// A foot resting on the ground (heel and ball held, sticking): an impulse up lifts it off (both
// contacts' shares would pull: released); one along the ground slides it (no normal impulse, so no
// friction impulse), and friction then brakes it at mu g.
TEST(NativePlantDisturbances, AnImpulseReleasesTheContactsItWouldPullOrSlides) {
  const model::Model m = test_model("foot.yaml");  // 1.6 kg, mu = 0.5
  model::State s(m);
  s.s[2] = -0.2;  // the heel hinge's slide of the pose at rest (heel 0.2 m behind the ball)
  const int n_ball = m.num_rotation_dofs + 1, n_heel = m.num_rotation_dofs + 3;
  {
    NativePlant plant(m);
    plant.reset(s);
    plant.set_input(std::vector<double>{});
    plant.advance(0.05);
    ASSERT_TRUE(plant.dof_held()[n_ball] && plant.dof_held()[n_heel]);
    plant.take_events();
    plant.apply_impulse(1, {0.0, 4.0, 0.0});
    EXPECT_FALSE(plant.dof_held()[n_ball]);
    EXPECT_FALSE(plant.dof_held()[n_heel]);
    EXPECT_NEAR(plant.state().Xdot[1].y, 4.0 / 1.6, 1e-9);
    EXPECT_NEAR(plant.state().Xdot[1].x, 0.0, 1e-9);
    int released = 0;
    for (const PlantEvent& e : plant.take_events()) released += e.what == "bound released";
    EXPECT_EQ(released, 2);
    plant.advance(0.3);  // in flight
    EXPECT_NEAR(plant.state().Xdot[1].y, 2.5 - 9.81 * 0.25, 1e-9);
  }
  {
    NativePlant plant(m);
    plant.reset(s);
    plant.set_input(std::vector<double>{});
    plant.advance(0.05);
    const double x0 = plant.state().X[1].x;
    plant.apply_impulse(1, {-0.8, 0.0, 0.0});
    EXPECT_TRUE(plant.dof_held()[n_ball] && plant.dof_held()[n_heel]);  // still on the ground ...
    EXPECT_FALSE(plant.dof_held()[n_ball - 1] || plant.dof_held()[n_heel - 1]);  // ... sliding
    EXPECT_NEAR(plant.state().Xdot[1].x, -0.5, 1e-9);
    plant.advance(0.1);  // braked at mu g
    EXPECT_NEAR(plant.state().Xdot[1].x, -0.5 + 0.5 * 9.81 * 0.05, 1e-6);
    plant.advance(0.3);  // stopped after 0.5 / (mu g) = 0.102 s, sticking again
    EXPECT_NEAR(plant.state().Xdot[1].x, 0.0, 1e-9);
    EXPECT_TRUE(plant.dof_held()[n_ball - 1] || plant.dof_held()[n_heel - 1]);
    EXPECT_NEAR(plant.state().X[1].x - x0, -0.5 * 0.5 / (2 * 0.5 * 9.81), 1e-6);  // v^2 / (2 mu g) behind
  }
}

}  // namespace
}  // namespace dyadic::sim

// ---- numerical edge cases (docs/reliability.md) ----------------------------------------------

namespace dyadic::sim {
namespace {

model::Model pendulum(double mass, double length) {
  return model::load_model_string("name: pendulum\nspace: planar\ngravity: [0, -9.81]\nbodies:\n  - {name: bob, mass: " +
                                      std::to_string(mass) + ", inertia: 0}\nhinges:\n  - name: pivot\n    alpha: ground\n"
                                      "    beta: bob\n    links:\n      - offset: [0, -" + std::to_string(length) +
                                      "]\n      - rotation: pin\n        dof: {name: phi}\n",
                                  "pendulum.yaml");
}

TEST(NativePlantEdgeCases, ThePendulumPeriodIsTheSameFromAGramToTenTonnes) {
  // A 1 g bob on 1 cm and a 10 t bob on 10 m (and 1 kg on 1 m): the period of a 0.05 rad swing is
  // 2 pi sqrt(l / g) (1 + theta0^2 / 16) whatever the mass, and energy is conserved relatively.
  for (const auto& [mass, length] : {std::pair{1e-3, 0.01}, std::pair{1.0, 1.0}, std::pair{1e4, 10.0}}) {
    const model::Model m = pendulum(mass, length);
    NativePlant plant(m);
    plant.reset(pins_at(m, {0.05}));
    plant.set_input(std::vector<double>{});
    const double E0 = plant.energy(), T_exact = 2.0 * M_PI * std::sqrt(length / 9.81) * (1.0 + 0.05 * 0.05 / 16.0);
    const double dt = T_exact / 2000.0;
    std::vector<double> crossings;  // downward zero crossings of phi
    double prev = 0.05, drift = 0.0;
    for (int k = 1; k <= 7000; ++k) {
      plant.advance(k * dt);
      const ga::Spinor& r = plant.state().link_spinor[m.hinges[0].links[1].spinor];
      const double phi = 2.0 * std::atan2(r.b.z, r.a);  // the pin's angle
      if (prev > 0 && phi <= 0) crossings.push_back((k - 1) * dt + dt * prev / (prev - phi));
      prev = phi;
      drift = std::max(drift, std::abs(plant.energy() - E0) / std::abs(E0));
    }
    ASSERT_GE(crossings.size(), 3u) << mass;
    const double T = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    EXPECT_NEAR(T / T_exact, 1.0, 1e-6) << "mass " << mass << " length " << length;
    EXPECT_LT(drift, 1e-6) << "mass " << mass;
  }
}

TEST(NativePlantEdgeCases, AToleranceItCannotMeetIsAClearErrorWithTheTime) {
  // rtol = atol = 1e-300: only steps too small to change the state pass the error test. The plant
  // stops after NativePlantOptions::max_steps of them (0.1 s here, 12 s with the integrator's own
  // limit of 10^7) with an error naming the time and the tolerance.
  const model::Model m = pendulum(1.0, 1.0);
  NativePlantOptions o;
  o.rtol = o.atol = 1e-300;
  NativePlant plant(m, o);
  plant.reset(pins_at(m, {0.5}));
  plant.set_input(std::vector<double>{});
  try {
    plant.advance(0.01);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("integration failed at t = 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dyadic::sim
