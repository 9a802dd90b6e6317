// dyadic::report::cartpole (cartpole_robustness.hpp): the conditions applied to a scenario, the
// random starts, the threshold search, the tuning set (disjoint from the report's, the same on 1
// and 2 threads) and one sign combination's model-error threshold of ours (section 6.1.3).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/cartpole_robustness.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace {

using namespace dyadic;
namespace rb = report::cartpole;

const std::string kCases = std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cases/";

rb::Setup setup(int jobs = 1) {
  const sim::Scenario c7 = control::load_scenario_file(kCases + "case7.yaml");
  return {.noise_sigma_q = c7.measurement.sigma_q, .noise_sigma_qdot = c7.measurement.sigma_qdot, .duration = 20.0, .jobs = jobs};
}

TEST(CartpoleRobustness, ApplySetsTheStartTheModelErrorThePeriodAndTheNoise) {
  const sim::Scenario base = control::load_scenario_file(kCases + "nominal.yaml");
  const rb::Setup s = setup();
  const rb::Condition c{.start = {.x = -2.0, .phi = 0.3, .xdot = 0.5, .phidot = -1.0},
                        .signs = {-1, 1, -1}, .error = 0.4, .period = 0.05, .noise_seed = 7};
  const sim::Scenario sc = rb::apply(base, c, s);
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(sc.model);
  EXPECT_EQ(sc.initial_q[d.x], -2.0);
  EXPECT_EQ(sc.initial_q[d.phi], 0.3);
  EXPECT_EQ(sc.initial_qdot[d.x], 0.5);
  EXPECT_EQ(sc.initial_qdot[d.phi], -1.0);
  EXPECT_EQ(sc.sampling_period, 0.05);
  EXPECT_EQ(sc.periods, 400);
  EXPECT_EQ(sc.measurement.seed, 7u);
  EXPECT_EQ(sc.measurement.sigma_q, s.noise_sigma_q);
  ASSERT_FALSE(s.noise_sigma_q.empty());
  ASSERT_TRUE(sc.controller_model_override.has_value());
  const sim::Scenario expect = [&] {
    sim::Scenario e = base;
    e.controller_model_override = sim::scale_cartpole(base.model, 0.6, 1.4, 0.6);
    return e;
  }();
  for (size_t b = 0; b < sc.model.bodies.size(); ++b)
    EXPECT_DOUBLE_EQ(sc.controller_model().bodies[b].mass, expect.controller_model().bodies[b].mass) << b;
  // The plant keeps its model; without noise the sigmas are cleared.
  for (size_t b = 0; b < sc.model.bodies.size(); ++b) EXPECT_EQ(sc.model.bodies[b].mass, base.model.bodies[b].mass);
  EXPECT_TRUE(rb::apply(base, {}, s).measurement.sigma_q.empty());
  EXPECT_FALSE(rb::apply(base, {}, s).controller_model_override.has_value());
  EXPECT_THROW(rb::apply(base, {.start = {}, .error = 1.0}, s), std::invalid_argument);
}

TEST(CartpoleRobustness, RandomStartsAreDeterministicAndWithinTheTrack) {
  const auto a = rb::random_starts(100, 1), b = rb::random_starts(100, 1), c = rb::random_starts(100, 2);
  ASSERT_EQ(a.size(), 100u);
  double lo = 0, hi = 0, th_lo = 0, th_hi = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].phi, b[i].phi);
    EXPECT_EQ(a[i].xdot, b[i].xdot);
    EXPECT_EQ(a[i].phidot, b[i].phidot);
    EXPECT_NE(a[i].x, c[i].x);
    EXPECT_LE(std::abs(a[i].x), 3.0);  // the track is +-5 m
    EXPECT_LE(std::abs(a[i].xdot), 1.0);
    EXPECT_LE(std::abs(a[i].phidot), 3.0);
    const double th = a[i].phi - 0.5 * std::numbers::pi;
    EXPECT_GE(th, -std::numbers::pi);
    EXPECT_LT(th, std::numbers::pi);
    lo = std::min(lo, a[i].x), hi = std::max(hi, a[i].x), th_lo = std::min(th_lo, th), th_hi = std::max(th_hi, th);
  }
  // They fill the box (a generator stuck near one value would not).
  EXPECT_LT(lo, -2.5);
  EXPECT_GT(hi, 2.5);
  EXPECT_LT(th_lo, -2.8);
  EXPECT_GT(th_hi, 2.8);
}

TEST(CartpoleRobustness, ThresholdIsTheLastSuccessOfTheGridRefinedByBisection) {
  const rb::Threshold t = rb::threshold([](double v) { return v < 0.62; }, 0.05, 0.95, 3);
  EXPECT_NEAR(t.value, 0.61875, 1e-12);  // 0.6 ok, 0.65 fails; 0.625 fails, 0.6125 and 0.61875 succeed
  ASSERT_TRUE(t.failed_at.has_value());
  EXPECT_NEAR(*t.failed_at, 0.625, 1e-12);
  EXPECT_EQ(t.tried.size(), 13u + 3u);
  // Every grid point below the threshold succeeded: the search stops at the first failure, even
  // where a later one would succeed again.
  const rb::Threshold u = rb::threshold([](double v) { return std::abs(v - 0.3) > 0.01; }, 0.05, 0.95, 0);
  EXPECT_NEAR(u.value, 0.25, 1e-12);
  EXPECT_NEAR(*u.failed_at, 0.3, 1e-12);
  // Every point succeeds: no upper bracket.
  const rb::Threshold w = rb::threshold([](double) { return true; }, 0.05, 0.95, 3);
  EXPECT_NEAR(w.value, 0.95, 1e-12);
  EXPECT_FALSE(w.failed_at.has_value());
}

TEST(CartpoleRobustness, TheTuningSetIsDisjointFromTheReportsAndTheSameOnTwoThreads) {
  const sim::Scenario base = control::load_scenario_file(kCases + "nominal.yaml");
  const rb::json one = rb::tuning_set(base, setup(1)), two = rb::tuning_set(base, setup(2));
  EXPECT_EQ(one.dump(), two.dump());
  ASSERT_EQ(one["runs"].size(), 37u);
  EXPECT_GT(one["score"].get<double>(), 0.0);
  // The report's points: starts A (x = 1) and B (x = 0) hanging; errors and periods on dyadic
  // fractions of their grids (0.05 / 8, 0.01 / 8); seeds 1-20; random starts of seed 1.
  const auto on_grid = [](double v, double step) { return std::abs(v / (step / 8) - std::round(v / (step / 8))) < 1e-9; };
  const auto report_random = rb::random_starts(100, 1);
  for (const auto& r : one["runs"]) {
    const double x = r["start"]["x"];
    EXPECT_NE(x, 1.0);
    EXPECT_NE(x, 0.0);
    for (const rb::Start& s : report_random) EXPECT_NE(x, s.x);
    if (r.contains("error")) {
      EXPECT_FALSE(on_grid(r["error"], 0.05)) << r.dump();
    }
    if (r.contains("period")) {
      EXPECT_FALSE(on_grid(r["period"], 0.01)) << r.dump();
    }
    if (r.contains("seed")) {
      EXPECT_GT(r["seed"].get<int>(), 20);
    }
  }
}

TEST(CartpoleRobustness, OursThresholdInTheWorstDirectionIsMonotoneUpToItsBracket) {
  // The documented 0.75 of the worst direction m1 (1 - e), m2 (1 + e), l (1 + e) from start A.
  const sim::Scenario base = control::load_scenario_file(kCases + "nominal.yaml");
  const rb::Setup s = setup();
  const auto ok = [&](double e) { return rb::run(rb::apply(base, {.start = {.x = 1.0}, .signs = {-1, 1, 1}, .error = e}, s)).success; };
  const rb::Threshold t = rb::threshold(ok, 0.05, 0.95, 2);
  EXPECT_GE(t.value, 0.75);
  ASSERT_TRUE(t.failed_at.has_value());
  EXPECT_LT(*t.failed_at, 0.85);
  // Below the bracket every value tried (grid and bisection) succeeded; its upper end fails again.
  for (const auto& [e, success] : t.tried) EXPECT_EQ(success, e <= t.value) << e;
  for (double e : {0.1, 0.33, 0.57, t.value}) EXPECT_TRUE(ok(e)) << e;
  EXPECT_FALSE(ok(*t.failed_at));
}

}  // namespace
