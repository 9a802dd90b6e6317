// Tests of the walking scores (src/dyadic/sim/walk_metrics.*): the biped standing and falling on the
// native plant, and hand-made sequences of samples whose strikes, cost of transport, penetration
// and falls are known.
#include "dyadic/sim/walk_metrics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "dyadic/sim/basic_controllers.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::sim {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;

Scenario standing() { return load_scenario_file(kExamples + "/scenarios/biped_standing.yaml"); }

int body(const model::Model& m, const std::string& name) {
  for (int b = 1; b <= m.num_bodies(); ++b)
    if (m.bodies[b].name == name) return b;
  ADD_FAILURE() << "no body " << name;
  return 0;
}

void record_walk(const Scenario& sc, Controller& controller, WalkRecorder& rec) {
  auto plant = make_plant("native", sc);
  Sensors sensors(sc.model, sc.measurement);
  run(*plant, controller, sensors, initial_state(sc), run_setup(sc), &rec);
}

WalkMetrics run_walk(const Scenario& sc, Controller& controller) {
  WalkRecorder rec(sc.model);
  record_walk(sc, controller, rec);
  return rec.metrics();
}

TEST(WalkRecorder, FindsTheBipedsFeetAndTorso) {
  const Scenario sc = standing();
  EXPECT_TRUE(WalkRecorder::applies(sc.model));
  const WalkRecorder rec(sc.model);
  EXPECT_EQ(rec.torso(), body(sc.model, "torso"));
  EXPECT_EQ(rec.feet(), (std::vector<int>{body(sc.model, "foot_r"), body(sc.model, "foot_l")}));
  EXPECT_FALSE(WalkRecorder::applies(load_scenario_file(kExamples + "/scenarios/cartpole_end_stop.yaml").model));
  EXPECT_THROW(WalkRecorder(sc.model, {.torso = "foot_r"}), std::invalid_argument);
  EXPECT_THROW(WalkRecorder(sc.model, {.torso = "head"}), std::invalid_argument);
}

// PD-held standing for 2 s: upright, in place, feet down throughout, no penetration.
TEST(WalkRecorder, StandingBipedNeitherFallsNorSteps) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const Scenario sc = standing();
  const auto controller = make_controller(sc);
  const WalkMetrics m = run_walk(sc, *controller);
  EXPECT_FALSE(m.fell) << m.fall_cause;
  EXPECT_FALSE(m.t_fall.has_value());
  EXPECT_EQ(m.steps, 0);
  EXPECT_LT(std::abs(m.distance), 0.01);
  EXPECT_LT(m.max_penetration, 1e-6);
  EXPECT_GE(m.max_penetration, 0.0);
  EXPECT_GT(m.work, 0.0);  // the PD laws do work while the stance settles
  // 2 s is shorter than the 5 s before the gait is measured; no distance, no cost of transport.
  EXPECT_FALSE(m.mean_velocity || m.step_length || m.step_frequency || m.cost_of_transport);
}

// A run the plant ends early is a fall at its end unless the robot had fallen before.
TEST(WalkRecorder, APlantThatFailsEndsTheWalkAsAFall) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const Scenario sc = standing();
  const auto controller = make_controller(sc);
  WalkRecorder walk(sc.model);
  record_walk(sc, *controller, walk);
  ASSERT_FALSE(walk.metrics().fell);
  walk.plant_failed(1.25);
  const WalkMetrics m = walk.metrics();
  EXPECT_TRUE(m.fell);
  EXPECT_EQ(m.fall_cause, "plant failed");
  ASSERT_TRUE(m.t_fall.has_value());
  EXPECT_DOUBLE_EQ(*m.t_fall, 1.25);
  walk.plant_failed(1.5);  // the first end stands
  EXPECT_DOUBLE_EQ(*walk.metrics().t_fall, 1.25);
}

// Without torques the joints fold and the biped collapses.
TEST(WalkRecorder, UnactuatedBipedFalls) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const Scenario sc = standing();
  ZeroController zero;
  const WalkMetrics m = run_walk(sc, zero);
  EXPECT_TRUE(m.fell);
  ASSERT_TRUE(m.t_fall.has_value());
  EXPECT_GT(*m.t_fall, 0.0);
  EXPECT_LE(*m.t_fall, 2.0);
  EXPECT_FALSE(m.fall_cause.empty());
}

// ---- hand-made samples of the biped --------------------------------------------------------------

/// A sample of the biped built by hand: the standing scenario's initial state, changed at will.
struct HandSample {
  const model::Model& m;
  model::State st;
  std::vector<double> q, qdot, u, f;
  std::vector<char> held;

  explicit HandSample(const Scenario& sc)
      : m(sc.model), st(initial_state(sc)), q(m.dofs.size()), qdot(m.dofs.size()), u(m.actuators.size()),
        f(m.dofs.size()), held(m.dofs.size()) {}
  void slide(const std::string& dof, double s) { st.s[m.dofs[m.dof_index(dof)].index_in_kind] = s; }
  /// Both contact points of a foot ("r" or "l") at height h.
  void foot(const std::string& side, double h) {
    slide("ball_" + side + ".2.t2", h);
    slide("heel_" + side + ".2.t2", h);
  }
  Sample at(long long k, double t) {
    for (std::size_t d = 0; d < m.dofs.size(); ++d) q[d] = dof_coordinate(m, st, static_cast<int>(d));
    Sample s;
    s.k = k, s.t = t, s.state = &st, s.q = q, s.qdot = qdot, s.u_demanded = u, s.u_applied = u, s.dof_forces = f;
    s.held = held;
    return s;
  }
};

// Strikes: a foot with no contact point on the ground that gets one down (s' <= 1e-6 or held).
// Cost of transport: actuator power |u qdot| held over each sampling period, by hand.
TEST(WalkRecorder, CountsTheStrikesAndTheCostOfTransportOfHandMadeSamples) {
  const Scenario sc = standing();
  const model::Model& m = sc.model;
  HandSample h(sc);
  const int torso = body(m, "torso");
  const double x0 = h.st.X[torso].x;
  WalkOptions options;
  options.settle = 0.25;
  options.min_swing = 0.05;  // the samples are 0.1 s apart: every foot up for a sample swung
  WalkRecorder rec(m, options);
  // u1 drives hip_r, u2 knee_r (coefficient 1): 10 N m at 2 rad/s and -5 N m at 1 rad/s = 25 W.
  h.u[0] = 10.0, h.qdot[m.dof_index("hip_r")] = 2.0;
  h.u[1] = -5.0, h.qdot[m.dof_index("knee_r")] = 1.0;
  const auto step = [&](long long k) {
    h.st.X[torso].x = x0 + 0.1 * static_cast<double>(k);  // 1 m/s
    rec.on_sample(h.at(k, 0.1 * static_cast<double>(k)));
  };
  step(0);               // both feet down: not strikes
  h.foot("l", 0.05);
  step(1);               // left foot up
  h.slide("heel_l.2.t2", 0.0);
  step(2);               // left heel down: strike 1 (before the settle time 0.25 s)
  h.foot("l", 0.0), h.foot("r", 0.02);
  step(3);               // left flat, right up; t = 0.3: the settle sample
  h.slide("ball_r.2.t2", 1e-5);
  h.held[m.dof_index("ball_r.2.t2")] = 1;
  step(4);               // right ball held at 1e-5 m: strike 2
  h.held[m.dof_index("ball_r.2.t2")] = 0;
  h.foot("r", -0.003), h.foot("l", 0.01);
  step(5);               // right foot 3 mm into the ground, left up
  h.foot("r", 0.0), h.slide("ball_l.2.t2", 5e-7);
  h.u[0] = 1000.0;       // the last sample's input holds over no period: no work
  step(6);               // left ball within 1e-6 m: strike 3

  const WalkMetrics w = rec.metrics();
  EXPECT_FALSE(w.fell) << w.fall_cause;
  EXPECT_EQ(w.steps, 3);
  EXPECT_NEAR(w.distance, 0.6, 1e-12);
  EXPECT_NEAR(w.work, 6 * 25.0 * 0.1, 1e-9);
  // m_total = 47 + 2 (9 + 5 + 1.6) + 4 * 2.35 = 87.6 kg (Table 6.4).
  ASSERT_TRUE(w.cost_of_transport.has_value());
  EXPECT_NEAR(*w.cost_of_transport, 15.0 / (87.6 * 9.81 * 0.6), 1e-12);
  EXPECT_NEAR(w.max_penetration, 0.003, 1e-12);
  // After the settle sample (t = 0.3): strikes 2 and 3 and 0.3 m in 0.3 s.
  ASSERT_TRUE(w.mean_velocity && w.step_length && w.step_frequency);
  EXPECT_NEAR(*w.mean_velocity, 1.0, 1e-9);
  EXPECT_NEAR(*w.step_length, 0.15, 1e-9);
  EXPECT_NEAR(*w.step_frequency, 2 / 0.3, 1e-9);

  const nlohmann::ordered_json j = rec.to_json();
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"fell", "t_fall", "fall_cause", "steps", "distance", "mean_velocity",
                                            "step_length", "step_frequency", "cost_of_transport",
                                            "max_penetration"}));
  EXPECT_EQ(j["steps"], 3);
  EXPECT_TRUE(j["t_fall"].is_null());
  EXPECT_TRUE(j["fall_cause"].is_null());
  EXPECT_EQ(j["fell"], false);
}

// Walking backwards costs as walking forwards: the distance either way (abs) divides the work.
TEST(WalkRecorder, TheCostOfTransportOfABackwardWalkUsesTheDistanceTravelled) {
  const Scenario sc = standing();
  const model::Model& m = sc.model;
  HandSample h(sc);
  const int torso = body(m, "torso");
  const double x0 = h.st.X[torso].x;
  WalkRecorder rec(m, WalkOptions{});
  h.u[0] = 10.0, h.qdot[m.dof_index("hip_r")] = 2.0;  // 20 W, held over six periods of 0.1 s
  for (long long k = 0; k <= 6; ++k) {
    h.st.X[torso].x = x0 - 0.1 * static_cast<double>(k);  // -1 m/s
    rec.on_sample(h.at(k, 0.1 * static_cast<double>(k)));
  }
  const WalkMetrics w = rec.metrics();
  EXPECT_NEAR(w.distance, -0.6, 1e-12);
  ASSERT_TRUE(w.cost_of_transport.has_value());
  EXPECT_NEAR(*w.cost_of_transport, 6 * 20.0 * 0.1 / (87.6 * 9.81 * 0.6), 1e-12);
}

// A foot down again within min_swing (0.1 s) of leaving the ground bounced: not a new strike.
TEST(WalkRecorder, ABounceIsNotAStrike) {
  const Scenario sc = standing();
  HandSample h(sc);
  WalkRecorder rec(sc.model);
  long long k = 0;
  const auto sample = [&] { rec.on_sample(h.at(k, 0.01 * static_cast<double>(k))), ++k; };
  sample();  // both feet down at the start
  h.foot("l", 0.02);
  for (int i = 0; i < 20; ++i) sample();  // a swing of 0.2 s
  h.foot("l", 0.0);
  sample();  // strike 1
  h.foot("l", 0.002);
  sample(), sample();  // up for 0.02 s
  h.foot("l", 0.0);
  sample();  // a bounce
  h.foot("r", 0.02);
  for (int i = 0; i < 10; ++i) sample();  // 0.1 s
  h.foot("r", 0.0);
  sample();  // strike 2
  EXPECT_EQ(rec.metrics().steps, 2);
}

// The metrics stop at the fall: a fallen robot's tumbling adds no distance, strikes, work or
// penetration (a walk_1.0 run reported 113 m and a cost of transport of 6e4 from its last samples).
TEST(WalkRecorder, TheWalkEndsAtTheFall) {
  const Scenario sc = standing();
  const model::Model& m = sc.model;
  HandSample h(sc);
  const int torso = body(m, "torso");
  WalkRecorder rec(m);
  const double x0 = h.st.X[torso].x, y0 = h.st.X[torso].y;
  h.u[0] = 10.0, h.qdot[m.dof_index("hip_r")] = 2.0;  // 20 W
  rec.on_sample(h.at(0, 0.0));
  h.st.X[torso].x = x0 + 0.1;
  rec.on_sample(h.at(1, 0.1));
  h.st.X[torso].y = 0.5 * y0;  // fallen at t = 0.2
  h.st.X[torso].x = x0 + 0.2;
  rec.on_sample(h.at(2, 0.2));
  h.st.X[torso].x = x0 + 50.0, h.foot("l", -0.1), h.u[0] = 1e4;  // the plant blowing up afterwards
  rec.on_sample(h.at(3, 0.3));
  h.foot("l", 0.0);
  rec.on_sample(h.at(4, 0.4));
  const WalkMetrics w = rec.metrics();
  EXPECT_TRUE(w.fell);
  EXPECT_EQ(w.t_fall, std::optional<double>(0.2));
  EXPECT_NEAR(w.distance, 0.2, 1e-12);
  EXPECT_NEAR(w.work, 20.0 * 0.2, 1e-9);
  EXPECT_EQ(w.steps, 0);
  EXPECT_NEAR(w.max_penetration, 0.0, 1e-9);
}

// Each fall criterion on its own, at the sample where it first holds (later samples do not move t_fall).
TEST(WalkRecorder, ReportsTheFirstSampleOfEachKindOfFall) {
  const Scenario sc = standing();
  const model::Model& m = sc.model;
  const int torso = body(m, "torso"), shank = body(m, "shank_r");
  struct Case {
    const char* cause;
    std::function<void(model::State&)> change;
  };
  const double y0 = initial_state(sc).X[torso].y;
  const std::vector<Case> cases = {
      {"torso low", [&](model::State& s) { s.X[torso].y = 0.59 * y0; }},
      {"torso tilted", [&](model::State& s) { s.R[torso] = s.R[torso] * ga::from_axis_angle(ga::unit(2), 0.8); }},
      {"torso tilted", [&](model::State& s) { s.R[torso] = s.R[torso] * ga::from_axis_angle(ga::unit(2), -0.8); }},
      {"shank_r on the ground", [&](model::State& s) { s.X[shank].y = -0.01; }},
      // The shank upside down with its centre 0.1 m up: the knee (0.225 m along it) is below ground.
      {"knee_r on the ground", [&](model::State& s) {
         s.X[shank].y = 0.1;
         s.R[shank] = ga::from_axis_angle(ga::unit(2), kPi);
       }},
  };
  for (const Case& c : cases) {
    HandSample h(sc);
    WalkRecorder rec(m);
    rec.on_sample(h.at(0, 0.0));
    rec.on_sample(h.at(1, 0.01));
    c.change(h.st);
    rec.on_sample(h.at(2, 0.02));
    rec.on_sample(h.at(3, 0.03));
    const WalkMetrics w = rec.metrics();
    EXPECT_TRUE(w.fell) << c.cause;
    EXPECT_EQ(w.t_fall, std::optional<double>(0.02)) << c.cause;
    EXPECT_EQ(w.fall_cause, c.cause);
    EXPECT_EQ(rec.to_json()["t_fall"], 0.02) << c.cause;
  }
  // Within the limits: 0.61 of the height, 40 degrees of pitch.
  HandSample h(sc);
  WalkRecorder rec(m);
  rec.on_sample(h.at(0, 0.0));
  h.st.X[torso].y = 0.61 * y0;
  h.st.R[torso] = h.st.R[torso] * ga::from_axis_angle(ga::unit(2), 40 * kPi / 180);
  rec.on_sample(h.at(1, 0.01));
  EXPECT_FALSE(rec.metrics().fell) << rec.metrics().fall_cause;
}


// On a ground profile the heights are measured from the ground under the point (WalkOptions::ground):
// the ground raised by 0.1 m under the standing biped makes a torso 0.59 of its clearance above
// it low and a shank 5 cm above it on the ground, neither of which is a fall on the flat ground;
// a foot on the raised ground is on it, not 0.1 m deep.
TEST(WalkRecorder, OnAGroundProfileHeightsAreMeasuredFromTheGroundUnderTheRobot) {
  const Scenario sc = standing();
  const model::Model& m = sc.model;
  const int torso = body(m, "torso"), shank = body(m, "shank_r");
  const double y0 = initial_state(sc).X[torso].y;
  WalkOptions raised;
  raised.ground = {{-5.0, 5.0}, {0.1, 0.1}};
  struct Case {
    const char* cause;
    std::function<void(model::State&)> change;
  };
  const std::vector<Case> cases = {
      {"torso low", [&](model::State& s) { s.X[torso].y = 0.1 + 0.59 * (y0 - 0.1); }},
      {"shank_r on the ground", [&](model::State& s) { s.X[shank].y = 0.05; }},
  };
  for (const Case& c : cases) {
    for (const bool on_profile : {true, false}) {
      HandSample h(sc);
      h.foot("r", 0.1), h.foot("l", 0.1);  // the feet on the raised ground
      WalkRecorder rec(m, on_profile ? raised : WalkOptions{});
      rec.on_sample(h.at(0, 0.0));
      c.change(h.st);
      rec.on_sample(h.at(1, 0.01));
      const WalkMetrics w = rec.metrics();
      EXPECT_EQ(w.fell, on_profile) << c.cause;
      if (on_profile) {
        EXPECT_EQ(w.fall_cause, c.cause);
      }
    }
  }
  HandSample h(sc);
  h.foot("r", 0.1), h.foot("l", 0.08);  // the left foot 2 cm into the raised ground
  WalkRecorder rec(m, raised);
  rec.on_sample(h.at(0, 0.0));
  EXPECT_NEAR(rec.metrics().max_penetration, 0.02, 1e-12);
}

}  // namespace
}  // namespace dyadic::sim
