// The reports' scores and statements of constructed runs, without the command line: the cart-pole
// report's success (up, and held the last 5 s; cartpole_report.hpp) and its words, the biped report's
// ending as the agreement rule sees it and its words (biped_report.hpp), and the load of a report
// list checked to be the benchmark's (cases.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/biped_report.hpp"
#include "dyadic/report/cartpole_report.hpp"
#include "dyadic/report/cases.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace {

using namespace dyadic;
namespace rc = report::cartpole;
namespace rbp = report::biped;

constexpr double kUp = std::numbers::pi / 2, kDown = -std::numbers::pi / 2;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

/// A recorder of the nominal case's model filled with a constructed run: samples every 0.1 s to
/// t_end, the pole at the angle of the last (from, phi) switch at or before t.
sim::SwingUpRecorder recorded(const std::vector<std::pair<double, double>>& phases, double t_end) {
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/cartpole/cases/nominal.yaml");
  sim::SwingUpRecorder rec(sc.model);
  for (int k = 0; k * 0.1 <= t_end + 1e-9; ++k) {
    const double t = 0.1 * k;
    double phi = kDown;
    for (const auto& [from, p] : phases)
      if (t >= from - 1e-9) phi = p;
    rec.t.push_back(t), rec.phi.push_back(phi), rec.x.push_back(0.5);
    rec.u_demanded.push_back(30.0), rec.u_applied.push_back(20.0);
  }
  return rec;
}

sim::RunSummary demand(double u) {
  sim::RunSummary r;
  r.max_abs_u_demanded = u;
  return r;
}

TEST(CartpoleScore, UpAndHeldTheLastFiveSecondsSucceeds) {
  const rc::Score s = rc::score(recorded({{2.0, kUp}}, 10.0));
  EXPECT_TRUE(s.success);
  EXPECT_NEAR(s.m.time_to_upright, 2.0, 1e-9);
  EXPECT_EQ(s.m.swings, 1);
  EXPECT_EQ(s.m.falls, 0);
  EXPECT_DOUBLE_EQ(s.m.in_band_last, 1.0);
  EXPECT_EQ(rc::statement(s, demand(30.4)), "up in the 1st try after 2.00 s, peak demand 30 N");
}

TEST(CartpoleScore, UpTooLateToHoldFiveSecondsFails) {
  // Up from 6 s on in a 10 s run: time_to_upright is finite, but not held for kHold.
  const rc::Score s = rc::score(recorded({{6.0, kUp}}, 10.0));
  EXPECT_FALSE(s.success);
  EXPECT_NEAR(s.m.time_to_upright, 6.0, 1e-9);
  EXPECT_EQ(rc::statement(s, demand(61.0)), "not up within the run (peak demand 61 N)");
  // Held exactly kHold: a success.
  EXPECT_TRUE(rc::score(recorded({{5.0, kUp}}, 10.0)).success);
}

TEST(CartpoleScore, NeverUpFails) {
  const rc::Score s = rc::score(recorded({}, 10.0));
  EXPECT_FALSE(s.success);
  EXPECT_TRUE(std::isinf(s.m.time_to_upright));
  EXPECT_DOUBLE_EQ(s.m.in_band_last, 0.0);
}

TEST(CartpoleScore, CountsTriesAndFallsInTheStatement) {
  // Up at 1, down at 2, up at 3, down at 4, up for good at 5: the 3rd try, 2 falls.
  const rc::Score s = rc::score(recorded({{1, kUp}, {2, kDown}, {3, kUp}, {4, kDown}, {5, kUp}}, 12.0));
  ASSERT_TRUE(s.success);
  EXPECT_EQ(s.m.swings, 3);
  EXPECT_EQ(s.m.falls, 2);
  EXPECT_EQ(rc::statement(s, demand(252.0)), "up in the 3rd try after 5.00 s (2 falls), peak demand 252 N");
  const rc::Score s4 = rc::score(recorded({{1, kUp}, {2, kDown}, {3, kUp}, {4, kDown}, {5, kUp}, {6, kDown}, {7, kUp}}, 14.0));
  EXPECT_EQ(rc::statement(s4, demand(9.6)), "up in the 4th try after 7.00 s (3 falls), peak demand 10 N");
  const rc::Score s2 = rc::score(recorded({{1, kUp}, {2, kDown}, {3, kUp}}, 9.0));
  EXPECT_EQ(rc::statement(s2, demand(1.0)), "up in the 2nd try after 3.00 s (1 fall), peak demand 1 N");
}

TEST(CartpoleRobustnessSetup, IsCaseSevensNoise) {
  const rc::Setup s = rc::robustness_setup(kExamples + "/cartpole/cases", 3);
  const sim::Scenario c7 = control::load_scenario_file(kExamples + "/cartpole/cases/case7.yaml");
  EXPECT_EQ(s.noise_sigma_q, c7.measurement.sigma_q);
  EXPECT_EQ(s.noise_sigma_qdot, c7.measurement.sigma_qdot);
  EXPECT_FALSE(s.noise_sigma_q.empty());
  EXPECT_EQ(s.duration, 20.0);
  EXPECT_EQ(s.jobs, 3);
}

sim::WalkMetrics walked(double v, long long steps = 12) {
  sim::WalkMetrics w;
  w.steps = steps, w.distance = 4.2, w.mean_velocity = v;
  return w;
}

TEST(BipedEnding, FallOrFailedRunFailsAndHalfTheDemandSucceeds) {
  sim::RunSummary done;
  done.t_end = 10.0, done.ended_t = 10.0;
  EXPECT_TRUE(rbp::ending(walked(0.26), done, 0.5).succeeded);
  EXPECT_FALSE(rbp::ending(walked(0.26), done, 0.5).failed);
  // Below half the demanded velocity: neither (a case stated as walking does not agree).
  EXPECT_FALSE(rbp::ending(walked(0.24), done, 0.5).succeeded);
  EXPECT_FALSE(rbp::ending(walked(0.24), done, 0.5).failed);
  sim::WalkMetrics fell = walked(0.4, 3);
  fell.fell = true, fell.t_fall = 3.2, fell.fall_cause = "torso low";
  EXPECT_TRUE(rbp::ending(fell, done, 0.5).failed);
  EXPECT_FALSE(rbp::ending(fell, done, 0.5).succeeded);
  sim::RunSummary ended = done;
  ended.ending = sim::RunEnding::plant_failed, ended.ended_t = 7.5, ended.t_end = 7.5;
  EXPECT_TRUE(rbp::ending(walked(0.5), ended, 0.5).failed);
  sim::RunSummary stopped = ended;  // stop_after_fall: the fall decides, not the early end
  stopped.ending = sim::RunEnding::stopped;
  EXPECT_TRUE(rbp::ending(fell, stopped, 0.5).failed);
  EXPECT_FALSE(rbp::ending(walked(0.5), stopped, 0.5).failed);
  // Standing (demanded 0) without a mean velocity: no success.
  sim::WalkMetrics stood;
  EXPECT_FALSE(rbp::ending(stood, done, 0.0).succeeded);
}

TEST(BipedStatement, SaysHowTheRunEnded) {
  sim::RunSummary done;
  done.t_end = 10.0, done.ended_t = 10.0;
  EXPECT_EQ(rbp::statement(walked(0.456), done, 10.0),
            "up for 10 s: 12 steps, torso moved 4.20 m, mean velocity after 5 s 0.46 m/s");
  sim::WalkMetrics fell = walked(0.4, 1);
  fell.fell = true, fell.t_fall = 3.2, fell.fall_cause = "torso low";
  EXPECT_EQ(rbp::statement(fell, done, 10.0), "fell at t = 3.20 s (torso low) after 1 step");
  sim::WalkMetrics stood;
  stood.distance = 0.004;
  EXPECT_EQ(rbp::statement(stood, done, 10.0), "stood 10 s without a step, torso moved 0.00 m");
  sim::RunSummary ended = done;
  ended.ending = sim::RunEnding::plant_failed, ended.ended_t = 7.5;
  EXPECT_EQ(rbp::statement(stood, ended, 10.0),
            "did not fall, but the run ended at t = 7.50 s; the plant failed at t = 7.50 s of 10 s");
  sim::RunSummary stopped = ended;  // stop_after_fall: 0.5 s after a fall at 3.2 s
  stopped.ending = sim::RunEnding::stopped, stopped.ended_t = stopped.t_end = 3.7;
  EXPECT_EQ(rbp::statement(fell, stopped, 10.0), "fell at t = 3.20 s (torso low) after 1 step; the run stopped at t = 3.70 s of 10 s");
}

TEST(ReportCases, ListOfAnotherBenchmarkIsAnError) {
  EXPECT_EQ(report::load_benchmark_list(kExamples + "/biped/report.yaml", "biped").benchmark, "biped");
  EXPECT_THROW(report::load_benchmark_list(kExamples + "/biped/report.yaml", "cartpole"), std::invalid_argument);
}

TEST(ReportCases, SetPeriodAndDurationKeepTheOther) {
  sim::Scenario sc = report::load_case(kExamples + "/cartpole/cases", "nominal");
  report::set_period(sc, 0.05);
  EXPECT_EQ(sc.sampling_period, 0.05);
  EXPECT_EQ(sc.periods, sim::sampling_periods(sc.duration, 0.05));
  report::set_duration(sc, 3.0);
  EXPECT_EQ(sc.duration, 3.0);
  EXPECT_EQ(sc.periods, 60);
}

}  // namespace
