// report::find_threshold on predicates whose threshold is known.
#include <gtest/gtest.h>

#include <stdexcept>

#include "dyadic/report/threshold.hpp"

namespace {

using dyadic::report::find_threshold;
using dyadic::report::ThresholdSearch;

TEST(Threshold, BracketsAKnownThresholdUpwardWithinTheTolerance) {
  const ThresholdSearch s{0.5, 0.1, 3.0, 0.01};
  const auto t = find_threshold(s, [](double v) { return v < 1.234; });
  ASSERT_TRUE(t.nominal_passes);
  ASSERT_TRUE(t.failed.has_value());
  EXPECT_LT(t.passed, 1.234);
  EXPECT_GE(*t.failed, 1.234);
  EXPECT_LE(*t.failed - t.passed, 0.01);
  // Doubling first: 0.5, 0.6, 0.7, 0.9, 1.3 (fails), then halving.
  ASSERT_GE(t.tried.size(), 5u);
  EXPECT_DOUBLE_EQ(t.tried[3].first, 0.9);
  EXPECT_DOUBLE_EQ(t.tried[4].first, 1.3);
  EXPECT_FALSE(t.tried[4].second);
}

TEST(Threshold, SearchesDownwardWithANegativeStep) {
  const auto t = find_threshold({0.0, -10.0, -320.0, 2.0}, [](double p) { return p > -47.0; });
  ASSERT_TRUE(t.failed.has_value());
  EXPECT_GT(t.passed, -47.0);
  EXPECT_LE(*t.failed, -47.0);
  EXPECT_LE(t.passed - *t.failed, 2.0);
}

TEST(Threshold, StopsAtTheLimitWhenNothingFails) {
  const auto t = find_threshold({0.0, 0.05, 0.9, 0.01}, [](double) { return true; });
  EXPECT_FALSE(t.failed.has_value());
  EXPECT_DOUBLE_EQ(t.passed, 0.9);
  EXPECT_DOUBLE_EQ(t.tried.back().first, 0.9);  // the limit itself was tried
}

TEST(Threshold, ANominalThatFailsIsTheResult) {
  int calls = 0;
  const auto t = find_threshold({1.0, 0.1, 2.0, 0.01}, [&](double) { return ++calls, false; });
  EXPECT_FALSE(t.nominal_passes);
  EXPECT_EQ(calls, 1);
  EXPECT_DOUBLE_EQ(t.failed.value(), 1.0);
}

TEST(Threshold, TheFirstFailureFromBelowCountsWhereSuccessIsNotMonotone) {
  // Fails in [0.3, 0.35] and from 0.7: the doubling trials 0.1, 0.2, 0.4 step over the hole, 0.8
  // fails, and the halving between 0.4 and 0.8 finds 0.7: the threshold is the first failure on
  // the sequence of trials, not the smallest failing value.
  const auto t = find_threshold({0.0, 0.1, 2.0, 0.01}, [](double v) { return !(v >= 0.3 && v <= 0.35) && v < 0.7; });
  ASSERT_TRUE(t.failed.has_value());
  EXPECT_NEAR(*t.failed, 0.7, 0.011);
  bool hole_seen = false;
  for (const auto& [x, ok] : t.tried) hole_seen |= (x >= 0.3 && x <= 0.35);
  EXPECT_FALSE(hole_seen);  // the sequence stepped over the hole: said in the docs
}

TEST(Threshold, RejectsABadSearch) {
  const auto any = [](double) { return true; };
  EXPECT_THROW(find_threshold({0.0, 0.0, 1.0, 0.01}, any), std::invalid_argument);
  EXPECT_THROW(find_threshold({0.0, 0.1, 1.0, 0.0}, any), std::invalid_argument);
  EXPECT_THROW(find_threshold({0.0, 0.1, -1.0, 0.01}, any), std::invalid_argument);
}

}  // namespace
