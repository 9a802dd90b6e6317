// analyze() emits its steps in parallel-stage order (in_stage_order): every step keeps its place
// relative to the steps on its p row and its r row, so the solution must not change by a bit
// against the same column order and steps in the order of their sequence rule.
#include <gtest/gtest.h>

#include <algorithm>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "problems.hpp"
#include "solve_fresh.hpp"

namespace dyadic::lsq {
namespace {

using dyadic::testing::Solved;
using dyadic::testing::solve_fresh;

TEST(StageOrder, SameSolutionBitForBit) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Pattern& pat : {testing::banded_pattern(107, 97, 3, seed), testing::chain_pattern(15),
                               testing::random_pattern(60, 50, 0.08, seed)}) {
      testing::ValueOptions opt;
      opt.zero_d0_fraction = 0.3;  // rows spent on D0 = 0: idle steps (sparse_solve.cpp) too
      const ProblemData data = testing::random_values(pat, 500 + seed, opt);
      for (Strategy s : {Strategy::natural, Strategy::thesis, Strategy::best}) {
        const Plan plan = analyze(pat, {s});
        for (size_t k = 1; k < plan.step_stage.size(); ++k) ASSERT_LE(plan.step_stage[k - 1], plan.step_stage[k]);
        // The same steps column by column: every row's steps in the same order (a row's leading
        // column only grows), so this is the sequence before in_stage_order up to independent steps.
        std::vector<Step> by_column = plan.steps;
        std::stable_sort(by_column.begin(), by_column.end(), [](const Step& a, const Step& b) { return a.p < b.p; });
        if (s == Strategy::best) {
          EXPECT_NE(by_column, plan.steps);  // the order did change
        }
        const Plan sequential = plan_from_sequence(pat, plan.perm, by_column);
        EXPECT_EQ(plan.total(), sequential.total());
        EXPECT_EQ(plan.stages, sequential.stages);
        const Solved a = solve_fresh(plan, data.view()), b = solve_fresh(sequential, data.view());
        EXPECT_EQ(a.z, b.z) << to_string(s) << " seed " << seed;
        EXPECT_EQ(a.J, b.J);
      }
    }
  }
}

TEST(StageOrder, NeighbouringStepsAreIndependent) {
  // On the dynamics-shaped chain most neighbours share neither row: that is what lets their
  // divisions overlap. Counted, not timed.
  const Plan plan = analyze(testing::chain_pattern(15));
  int independent = 0;
  for (size_t k = 1; k < plan.steps.size(); ++k) {
    const Step& a = plan.steps[k - 1];
    const Step& b = plan.steps[k];
    independent += a.p != b.p && a.r != b.r;
  }
  EXPECT_GT(independent, static_cast<int>(plan.steps.size()) / 2);
}

}  // namespace
}  // namespace dyadic::lsq
