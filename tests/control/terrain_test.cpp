// Terrain (issue 12): the biped over the scenario `ground:` profiles of examples/biped/cases — a
// 3 cm step up and down walked over by the hierarchical controller, a 5 % slope up and down by
// the SIMBICON baseline (the other cases, and why they fail: docs/biped.md, "Terrain"). Neither
// controller is told anything of the ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "dyadic/control/biped_controller.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace {

using namespace dyadic;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

struct Walked {
  sim::WalkMetrics walk;
  sim::RunSummary run;
};

sim::Scenario load_case(const std::string& name) {
  return control::load_scenario_file(kExamples + "/biped/cases/" + name + ".yaml");
}

// The scenario's first `seconds` on `plant`, scored on its ground.
Walked walk_scenario(sim::Scenario sc, double seconds, const std::string& plant_name = "native") {
  sc.periods = sim::sampling_periods(seconds, sc.sampling_period);
  auto plant = sim::make_plant(plant_name, sc);
  auto c = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::WalkOptions o;
  o.ground = sc.ground;
  sim::WalkRecorder walk(sc.model, o);
  Walked w{{}, sim::run(*plant, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &walk)};
  if (w.run.plant_failed()) walk.plant_failed(w.run.ended_t);
  w.walk = walk.metrics();
  return w;
}

// The case's first `seconds` on the native plant, its controller's options changed by `change`.
Walked walk_case(const std::string& name, double seconds, void (*change)(control::BipedControllerOptions&) = nullptr) {
  sim::Scenario sc = load_case(name);
  if (change) change(std::any_cast<control::BipedControllerOptions&>(sc.controller.external));
  return walk_scenario(std::move(sc), seconds);
}

// The four contact points (x, height) at the end of a run: x = s'_t - 0.1 (examples/biped/biped.yaml).
struct Feet {
  double min_x = 1e9, min_y = 1e9;
};
Feet feet(const sim::Scenario& sc, const sim::RunSummary& r) {
  Feet f;
  for (const char* c : {"ball_r", "heel_r", "ball_l", "heel_l"}) {
    f.min_x = std::min(f.min_x, r.final_q[sc.model.dof_index(std::string(c) + ".2.t1")] - 0.1);
    f.min_y = std::min(f.min_y, r.final_q[sc.model.dof_index(std::string(c) + ".2.t2")]);
  }
  return f;
}

}  // namespace

// The test: a step up of 3 cm (a 1 cm ramp at x = 2 m) is walked over — by the
// hierarchical controller (the SIMBICON baseline trips on it: docs/biped.md). After 20 s: no
// fall, both feet beyond the step and none of their points below its top (measured over the 30 s
// of the case: 13.2 m, 20 strikes; the swing foot is caught at the step's edge from 3.1 to 10.2 s,
// the robot standing on the other foot, before it steps up; without the mean-velocity correction,
// mean_gain 0, it did not catch: 19.9 m, 29 strikes).
TEST(BipedTerrain, AStepUpOfThreeCentimetresIsWalkedOver) {
  const Walked w = walk_case("step_up_3cm", 20.0);
  EXPECT_TRUE(w.run.completed());
  EXPECT_FALSE(w.walk.fell) << w.walk.fall_cause << " at " << w.walk.t_fall.value_or(-1);
  EXPECT_GE(w.walk.steps, 8);
  const Feet f = feet(load_case("step_up_3cm"), w.run);
  EXPECT_GT(f.min_x, 2.01);
  EXPECT_GT(f.min_y, 0.03 - 1e-9);
  EXPECT_LT(w.walk.max_penetration, 1e-9);
}

// The same step on the MuJoCo plant, with walk_0.5_mujoco.yaml's switches: a touch taken at once
// and a release after two samples. Switches that need two samples for a touch too miss the
// swing ball's single-sample touches (it bounces on MuJoCo's contacts) and the robot falls
// (measured: 30 s walks, 29 strikes, 16.3 m; debounced both ways it falls at 4.4 s).
TEST(BipedTerrain, AStepUpOfThreeCentimetresIsWalkedOverOnTheMujocoPlant) {
  if (!sim::plant_available("mujoco")) GTEST_SKIP() << "the MuJoCo plant is not part of this build";
  sim::Scenario sc = load_case("step_up_3cm");
  const sim::SensorOptions as_mujoco = load_case("walk_0.5_mujoco").measurement;
  ASSERT_EQ(as_mujoco.contact_debounce_on, 1);
  ASSERT_EQ(as_mujoco.contact_debounce_off, 2);
  sc.measurement.contact_debounce_on = 1, sc.measurement.contact_debounce_off = 2;
  const Walked w = walk_scenario(sc, 20.0, "mujoco");
  EXPECT_TRUE(w.run.completed());
  EXPECT_FALSE(w.walk.fell) << w.walk.fall_cause << " at " << w.walk.t_fall.value_or(-1);
  EXPECT_GE(w.walk.steps, 8);
  const Feet f = feet(sc, w.run);
  EXPECT_GT(f.min_x, 2.01);
  EXPECT_GT(f.min_y, 0.03 - 1e-3);  // MuJoCo's soft contacts: within a millimetre of the top
  sc.measurement.contact_debounce_on = 2;
  const Walked both = walk_scenario(sc, 10.0, "mujoco");
  EXPECT_TRUE(both.walk.fell);
}

TEST(BipedTerrain, AStepDownOfThreeCentimetresIsWalkedOver) {
  const Walked w = walk_case("step_down_3cm", 10.0);
  EXPECT_FALSE(w.walk.fell) << w.walk.fall_cause << " at " << w.walk.t_fall.value_or(-1);
  EXPECT_GE(w.walk.steps, 8);
  const Feet f = feet(control::load_scenario_file(kExamples + "/biped/cases/step_down_3cm.yaml"), w.run);
  EXPECT_GT(f.min_x, 2.01);
  EXPECT_NEAR(f.min_y, -0.03, 1e-9);  // the stance foot on the lower level
}

// The 5 % slopes (from x = 2 m on): the SIMBICON baseline walks up and down them (measured over
// the 30 s of the cases: 23.0 m up, 30.8 m down, no fall; the hierarchical controller stops at
// the foot of the slope up and runs away down the slope down).
TEST(BipedTerrain, TheSimbiconBaselineWalksUpAndDownAFivePercentSlope) {
  for (const char* c : {"simbicon_slope_up_5pct", "simbicon_slope_down_5pct"}) {
    const Walked w = walk_case(c, 10.0);
    EXPECT_TRUE(w.run.completed()) << c;
    EXPECT_FALSE(w.walk.fell) << c << ": " << w.walk.fall_cause << " at " << w.walk.t_fall.value_or(-1);
    EXPECT_GT(w.walk.distance, 5.0) << c;  // 3 m and more on the slope
    EXPECT_LT(w.walk.max_penetration, 1e-9) << c;
  }
}

// Ours beyond the thesis (session 14, docs/biped.md "Terrain"): the hierarchical controller on the
// 5 % slopes. Up: the rear heel given up in double support (toe_off) lets the torso pass over the
// front foot; measured over 30 s: no fall, 19 strikes, 11.1 m (of which 9.1 m up the slope);
// without toe_off and heel_roll it stood on the slope after 4.3 m. Down: a foot on its heel alone
// is rolled onto its ball (heel_roll); measured: no fall, 29 strikes; without it the robot ran
// away down the slope and fell at 15.8 s.
TEST(BipedTerrain, TheHierarchicalControllerWalksUpAndDownAFivePercentSlope) {
  const Walked up = walk_case("slope_up_5pct", 30.0);
  EXPECT_FALSE(up.walk.fell) << up.walk.fall_cause << " at " << up.walk.t_fall.value_or(-1);
  EXPECT_GE(up.walk.steps, 15);
  EXPECT_GT(up.walk.distance, 9.0);
  const Walked up_thesis = walk_case("slope_up_5pct", 30.0, [](control::BipedControllerOptions& o) { o.toe_off = 0, o.heel_roll = 0; });
  EXPECT_LT(up_thesis.walk.distance, 6.0);
  const Walked down = walk_case("slope_down_5pct", 30.0);
  EXPECT_FALSE(down.walk.fell) << down.walk.fall_cause << " at " << down.walk.t_fall.value_or(-1);
  EXPECT_GE(down.walk.steps, 20);
  const Walked down_thesis = walk_case("slope_down_5pct", 30.0, [](control::BipedControllerOptions& o) { o.heel_roll = 0; });
  EXPECT_TRUE(down_thesis.walk.fell);
}
