// The SIMBICON baseline for the biped (src/dyadic/control/simbicon.*, docs/biped.md): its balance
// law and its state machine on constructed measurements, and the walk in closed loop.
#include <gtest/gtest.h>

#include <any>
#include <cmath>
#include <string>
#include <vector>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/simbicon.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace {

using namespace dyadic;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

sim::Scenario simbicon_scenario() { return control::load_scenario_file(kExamples + "/biped/cases/simbicon.yaml"); }

/// What the sensors measure of `state` (every dof, no noise; the switches from the heights).
sim::Measurement measure(const sim::Scenario& sc, const model::State& state) {
  sim::Sensors sensors(sc.model, sc.measurement);
  sensors.reset(state);
  return sensors.measure(0.0, state, {});
}

double pitch(const ga::Spinor& r) { return 2.0 * std::atan2(r.b.z, r.a); }

}  // namespace

TEST(Simbicon, TheSwingHipTargetMovesWithTheCentreOfMassAsTheBalanceLawSays) {
  // theta_d = theta_d0 + c_d d + c_v v on the standing start (state 0: right stance, left swing),
  // and on the same posture moved 0.05 m forward and sliding forward at 0.4 m/s as a whole: v is
  // the centre of mass' velocity, d (centre of mass - stance ankle) does not change, and only the
  // hips' torques do, by kp c_v dv, the swing hip's so as to swing the thigh forward, the stance
  // hip's the opposite (their reactions on the torso cancel).
  const sim::Scenario sc = simbicon_scenario();
  control::SimbiconOptions o = std::any_cast<const control::SimbiconOptions&>(sc.controller.external);
  o.phases[0].swing_hip = 0.4, o.phases[0].c_d = 1.5, o.phases[0].c_v = 0.3;
  const model::Model& m = sc.model;

  model::State still = sim::initial_state(sc);
  sim::Scenario moved_sc = sc;
  for (const char* slide : {"ball_r.2.t1", "ball_l.2.t1"}) {
    const int d = m.dof_index(slide);
    ASSERT_GE(d, 0);
    moved_sc.initial_q[d] += 0.05;
    moved_sc.initial_qdot[d] = 0.4;
  }
  model::State moving = sim::initial_state(moved_sc);

  const int hip_r = m.dof_index("hip_r"), hip_l = m.dof_index("hip_l");
  const auto actuator = [&](int dof) {
    for (std::size_t a = 0; a < m.actuators.size(); ++a)
      if (m.actuators[a].drives[0].dof == dof) return a;
    return m.actuators.size();
  };
  std::vector<double> u0(m.actuators.size()), u1(m.actuators.size());
  control::SimbiconController c(m, sc.measurement.dofs, o);
  c.step(0.0, measure(sc, still), u0);
  ASSERT_EQ(c.state(), 0);
  const double d0 = c.d(), v0 = c.v(), th0 = c.theta_d();

  // d against the true centre of mass and the right ankle, 0.225 m below the shank's centre.
  double mass = 0.0, xc = 0.0;
  for (int b = 1; b <= m.num_bodies(); ++b) mass += m.bodies[b].mass, xc += m.bodies[b].mass * still.X[b].x;
  xc /= mass;
  const int shank_r = m.hinges[m.dofs[m.dof_index("knee_r")].hinge].alpha;
  const double ankle_x = (still.X[shank_r] + ga::rotate(still.R[shank_r], ga::Vec3{0.0, -0.225, 0.0})).x;
  EXPECT_NEAR(c.com_x(), xc, 1e-9);
  EXPECT_NEAR(c.stance_ankle_x(), ankle_x, 1e-9);
  EXPECT_NEAR(d0, xc - ankle_x, 1e-9);
  EXPECT_NEAR(v0, 0.0, 1e-12);
  EXPECT_NEAR(th0, 0.4 + 1.5 * d0, 1e-12);
  EXPECT_NEAR(c.torso_pitch(), pitch(still.R[1]), 1e-9);

  c.reset();
  c.step(0.0, measure(sc, moving), u1);
  ASSERT_EQ(c.state(), 0);
  EXPECT_NEAR(c.v(), 0.4, 1e-9);
  EXPECT_NEAR(c.d(), d0, 1e-9);
  EXPECT_NEAR(c.theta_d(), 0.4 + 1.5 * c.d() + 0.3 * c.v(), 1e-12);
  EXPECT_NEAR(c.theta_d() - th0, 0.3 * 0.4, 1e-9);
  EXPECT_NEAR(c.swing_target(2, 0.1, 0.2), 0.4 + 1.5 * 0.1 + 0.3 * 0.2, 1e-15);  // state 2 mirrors 0

  // hip = pitch_torso - pitch_thigh on this model: a forward (counter-clockwise) thigh needs u < 0.
  const double du = o.swing_hip.kp * 0.3 * 0.4;
  EXPECT_NEAR(u1[actuator(hip_l)] - u0[actuator(hip_l)], -du, 1e-6);
  EXPECT_NEAR(u1[actuator(hip_r)] - u0[actuator(hip_r)], du, 1e-6);
  for (std::size_t a = 0; a < m.actuators.size(); ++a)
    if (a != actuator(hip_l) && a != actuator(hip_r)) {
      EXPECT_NEAR(u1[a], u0[a], 1e-9) << m.actuators[a].name;
    }
}

TEST(Simbicon, TheStateMachineSwitchesOnTimeAndOnTheSwingFootsStrike) {
  // 0 -> 1 after state_duration; 1 -> 2 when a switch of the swing (left) foot is on; 2 -> 3 after
  // state_duration whatever the switches; 3 -> 0 only once a right switch is on.
  const sim::Scenario sc = simbicon_scenario();
  const auto& o = std::any_cast<const control::SimbiconOptions&>(sc.controller.external);
  const double dt = o.state_duration;
  control::SimbiconController c(sc.model, sc.measurement.dofs, o);
  sim::Measurement y = measure(sc, sim::initial_state(sc));
  ASSERT_EQ(y.contact.size(), 4u);  // ball_r, heel_r, ball_l, heel_l
  std::vector<double> u(sc.model.actuators.size());
  const auto at = [&](double t, std::vector<char> contact) {
    y.contact = contact;
    c.step(t, y, u);
    return c.state();
  };
  EXPECT_EQ(at(0.0, {1, 1, 1, 1}), 0);
  EXPECT_EQ(at(dt - 0.01, {1, 1, 0, 0}), 0);
  EXPECT_EQ(at(dt + 0.001, {1, 1, 0, 0}), 1);
  EXPECT_EQ(at(dt + 0.1, {1, 1, 0, 0}), 1);       // the left foot in the air: no switch, however long
  EXPECT_EQ(at(dt + 5.0, {1, 1, 0, 0}), 1);
  const double t2 = dt + 5.1;
  EXPECT_EQ(at(t2, {0, 0, 0, 1}), 2);             // its heel strikes: left stance
  EXPECT_EQ(at(t2 + dt - 0.01, {1, 1, 1, 1}), 2);
  EXPECT_EQ(at(t2 + dt + 0.001, {0, 0, 1, 1}), 3);
  EXPECT_EQ(at(t2 + dt + 0.2, {0, 0, 1, 1}), 3);
  EXPECT_EQ(at(t2 + dt + 0.3, {1, 0, 1, 1}), 0);  // the right ball strikes
  for (double x : u) EXPECT_TRUE(std::isfinite(x));
}

TEST(Simbicon, NeedsEveryDofMeasured) {
  const std::string text = "version: 1\nmodel: " + kExamples +
                           "/biped/biped.yaml\nduration: 1\nsampling_period: 0.001\n"
                           "measurement: {dofs: [hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1, shoulder_2, elbow_2]}\n"
                           "controller: {type: simbicon}\n";
  try {
    control::load_scenario_string(text, "s.yaml");
    FAIL() << "expected an error";
  } catch (const model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not measured"), std::string::npos) << e.what();
  }
}

TEST(Simbicon, WalksTenStepsAtOneKilohertz) {
  // examples/biped/cases/simbicon.yaml (native plant, 1 kHz, the standing start of walk_0.5) for
  // 12 s: at least 10 strikes, no fall, a mean velocity above 0.2 m/s after 5 s.
  sim::Scenario sc = simbicon_scenario();
  sc.periods = sim::sampling_periods(12.0, sc.sampling_period);
  auto plant = sim::make_plant("native", sc);
  auto c = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::WalkRecorder walk(sc.model);
  sim::run(*plant, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &walk);
  const sim::WalkMetrics w = walk.metrics();
  EXPECT_FALSE(w.fell) << w.fall_cause << " at " << w.t_fall.value_or(-1);
  EXPECT_GE(w.steps, 10);
  ASSERT_TRUE(w.mean_velocity.has_value());
  EXPECT_GT(*w.mean_velocity, 0.2);
}

TEST(Simbicon, WalksThroughATwentyNewtonSecondPushOnBothPlantsButNotFourHundred) {
  // simbicon.yaml with an impulse on the torso at t = 3 s (scenario `disturbances`; the controller
  // is told nothing), on each plant: -20 N s is walked through to 6 s, -400 N s falls (measured:
  // native 3.75 s, MuJoCo 3.21 s; the bisected thresholds are in docs/biped.md, "Pushes").
  for (const char* backend : {"native", "mujoco"}) {
    if (!sim::plant_available(backend)) continue;
    for (const double p : {-20.0, -400.0}) {
      sim::Scenario sc = simbicon_scenario();
      sc.periods = sim::sampling_periods(6.0, sc.sampling_period);
      sim::Disturbance d;
      d.t = 3.0, d.value = {p, 0.0, 0.0};
      for (int b = 1; b <= sc.model.num_bodies(); ++b)
        if (sc.model.bodies[b].name == "torso") d.body = b;
      sc.disturbances = {d};
      auto plant = sim::make_plant(backend, sc);
      auto c = sim::make_controller(sc);
      sim::Sensors sensors(sc.model, sc.measurement);
      sim::WalkRecorder walk(sc.model);
      const sim::RunSummary r = sim::run(*plant, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &walk);
      if (r.plant_failed()) walk.plant_failed(r.ended_t);
      ASSERT_EQ(r.disturbances.size(), 1u) << backend;
      const sim::WalkMetrics w = walk.metrics();
      if (p == -20.0) {
        EXPECT_FALSE(w.fell) << backend << ": " << w.fall_cause << " at " << w.t_fall.value_or(-1);
      } else {
        EXPECT_TRUE(w.fell) << backend;
        EXPECT_GT(w.t_fall.value_or(0.0), 3.0) << backend;  // after the push, not before
      }
    }
  }
}
