// A re-solve from the checkpoint (resolve_tail) must give z and J bit for bit as a full solve of the
// same values with the same plan, and a plan with a tail (head_then_tail) the same reduction as its
// steps column by column.
#include <gtest/gtest.h>

#include <algorithm>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "dyadic/lsq/tail.hpp"
#include "problems.hpp"
#include "solve_fresh.hpp"

namespace dyadic::lsq {
namespace {

using dyadic::testing::Solved;
using dyadic::testing::solve_fresh;

// Changes the values of the marked unknowns and rows: new z_d, D0 (some to or from 0), entries of
// A, b and D1 (some to or from 0).
ProblemData changed(const Pattern& pat, ProblemData v, const AnalyzeOptions& o, int variant) {
  for (size_t i = 0; i < o.tail_unknowns.size(); ++i) {
    const int c = o.tail_unknowns[i];
    v.zd[c] = 0.25 * variant - 0.5 * static_cast<double>(i);
    v.d0[c] = (variant + static_cast<int>(i)) % 3 == 0 ? 0.0 : 1.0 + variant;
  }
  for (size_t i = 0; i < o.tail_rows.size(); ++i) {
    const int r = o.tail_rows[i];
    for (int e = pat.row_start()[r]; e < pat.row_start()[r + 1]; ++e) v.a[e] = 0.3 * variant - v.a[e];
    v.b[r] += 0.5;
    v.d1[r] = (variant + static_cast<int>(i)) % 2 == 0 ? 0.0 : 2.0;
  }
  return v;
}

TEST(ResolveTail, EqualsAFullSolveBitForBit) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Pattern& pat : {testing::banded_pattern(107, 97, 3, seed), testing::chain_pattern(15),
                               testing::random_pattern(60, 50, 0.08, seed)}) {
      AnalyzeOptions o;
      o.tail_unknowns = {pat.cols() / 3, pat.cols() - 2};
      o.tail_rows = {pat.rows() / 2, pat.rows() - 1};
      for (double zero_d0 : {0.0, 0.3}) {
        testing::ValueOptions vo;
        vo.zero_d0_fraction = zero_d0;  // rows spent on D0 = 0: idle steps and the replay record too
        const ProblemData first = testing::random_values(pat, 700 + seed, vo);
        for (Strategy s : {Strategy::natural, Strategy::best}) {
          o.strategy = s;
          const Plan plan = analyze(pat, o);
          ASSERT_FALSE(plan.changes.empty());
          ASSERT_LT(plan.tail_step, static_cast<int>(plan.steps.size()));
          Workspace ws(plan);
          std::vector<double> z(plan.n);
          for (int round = 0; round < 2; ++round) {  // the second: the first solve replays its record
            const double J0 = solve(plan, first.view(), ws, z);
            const Solved a = solve_fresh(plan, first.view());
            EXPECT_EQ(z, a.z);
            EXPECT_EQ(J0, a.J);
            for (int variant = 1; variant <= 3; ++variant) {  // several re-solves from one checkpoint
              const ProblemData next = changed(pat, first, o, variant);
              const double J = resolve_tail(plan, next.view(), ws, z);
              const Solved b = solve_fresh(plan, next.view());
              EXPECT_EQ(z, b.z) << to_string(s) << " seed " << seed << " variant " << variant;
              EXPECT_EQ(J, b.J);
            }
          }
        }
      }
    }
  }
}

TEST(ResolveTail, HeadThenTailIsTheSameReduction) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Pattern pat = testing::banded_pattern(107, 97, 3, seed);
    AnalyzeOptions o;
    o.tail_unknowns = {10, 50};
    o.tail_rows = {40};
    const Plan plan = analyze(pat, o);
    std::vector<Step> by_column = plan.steps;
    std::stable_sort(by_column.begin(), by_column.end(), [](const Step& a, const Step& b) { return a.p < b.p; });
    const Plan sequential = plan_from_sequence(pat, plan.perm, by_column);
    EXPECT_EQ(plan.total(), sequential.total());
    testing::ValueOptions vo;
    vo.zero_d0_fraction = 0.3;
    const ProblemData data = testing::random_values(pat, 900 + seed, vo);
    const Solved a = solve_fresh(plan, data.view()), b = solve_fresh(sequential, data.view());
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.J, b.J);
    // Out of order (a head step after the tail) is refused.
    if (plan.tail_step > 0 && plan.tail_step < static_cast<int>(plan.steps.size())) {
      std::vector<Step> bad = plan.steps;
      std::rotate(bad.begin(), bad.begin() + 1, bad.begin() + plan.tail_step + 1);
      EXPECT_THROW(plan_from_sequence(pat, plan.perm, bad, plan.changes), std::invalid_argument);
    }
  }
}

TEST(ResolveTail, WithoutCheckpointIsASolve) {
  const Pattern pat = testing::chain_pattern(5);
  const ProblemData data = testing::random_values(pat, 11);
  const Plan plan = analyze(pat);  // no tail
  EXPECT_TRUE(plan.changes.empty());
  EXPECT_EQ(plan.tail_step, static_cast<int>(plan.steps.size()));
  Workspace ws(plan);
  std::vector<double> z(plan.n);
  const double J = resolve_tail(plan, data.view(), ws, z);
  const Solved a = solve_fresh(plan, data.view());
  EXPECT_EQ(z, a.z);
  EXPECT_EQ(J, a.J);
}

TEST(ResolveTail, ACheckpointNotKeptIsASolve) {
  const Pattern pat = testing::chain_pattern(8);
  AnalyzeOptions o;
  o.tail_unknowns = {5};
  o.tail_rows = {7};
  const Plan plan = analyze(pat, o);
  const ProblemData first = testing::random_values(pat, 13), next = changed(pat, first, o, 1);
  Workspace ws(plan);
  ws.keep_checkpoint = false;
  std::vector<double> z(plan.n);
  solve(plan, first.view(), ws, z);
  EXPECT_EQ(ws.checkpoint_for, nullptr);
  const double J = resolve_tail(plan, next.view(), ws, z);
  const Solved b = solve_fresh(plan, next.view());
  EXPECT_EQ(z, b.z);
  EXPECT_EQ(J, b.J);
}

TEST(ResolveTail, CcolamdPutsTheMarkedColumnsLast) {
  const Pattern pat = testing::chain_pattern(10);
  const std::vector<int> last = {3, 17, 40};
  const std::vector<int> perm = column_order(pat, ColumnOrder::ccolamd, last);
  ASSERT_EQ(static_cast<int>(perm.size()), pat.cols());
  std::vector<int> tail(perm.end() - 3, perm.end());
  std::sort(tail.begin(), tail.end());
  EXPECT_EQ(tail, last);
}

}  // namespace
}  // namespace dyadic::lsq
