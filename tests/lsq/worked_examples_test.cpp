// The thesis' worked examples of chapter 4.3 as known-answer tests.
#include <gtest/gtest.h>

#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/reduction_structure.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "dyadic/lsq/step_sequence.hpp"

namespace dyadic::lsq {
namespace {

// Steps are written 1-based as in the thesis: (p, r) with r counted over all rows of B.
std::vector<Step> thesis_steps(int n, std::initializer_list<std::pair<int, int>> s) {
  std::vector<Step> out;
  for (auto [p, r] : s) out.push_back({p - 1, r - 1 - n});
  return out;
}

// Example 4.9 / 4.10: n = 2, rows of A [x x], [x 0]; b = [x, x] (4.47) or [x, 0] (4.56).
Pattern example_4_9(bool b4) {
  std::vector<int> rows{0, 0, 1}, cols{0, 1, 0};
  return Pattern::from_coordinates(2, 2, rows, cols, {1, static_cast<char>(b4)}, {0, 0});
}

TEST(WorkedExamples, Example4_7_TwoSteps) {
  std::vector<int> rows{0, 0}, cols{0, 1};
  Pattern pat = Pattern::from_coordinates(1, 2, rows, cols, {1}, {0, 0});
  auto steps = natural_sequence(pat);
  ASSERT_EQ(steps, thesis_steps(2, {{1, 3}, {2, 3}}));
  ReductionStructure s(pat);
  s.apply(steps[0]);
  EXPECT_EQ(s.row(0), (std::vector<int>{0, 1, 2}));  // [1 x x]
  EXPECT_EQ(s.row(2), (std::vector<int>{1, 2}));     // [0 x x]
  s.apply(steps[1]);
  EXPECT_EQ(s.row(1), (std::vector<int>{1, 2}));  // [0 1 x]
  EXPECT_EQ(s.row(2), (std::vector<int>{2}));     // [0 0 x]
  EXPECT_TRUE(s.done());
}

TEST(WorkedExamples, Example4_8_TwoStagesWithTwoProcessors) {
  // Rows of A: [x x | x], [0 x | x].
  std::vector<int> rows{0, 0, 1}, cols{0, 1, 1};
  Pattern pat = Pattern::from_coordinates(2, 2, rows, cols, {1, 1}, {0, 0});
  Plan serial = plan_from_sequence(pat, {}, thesis_steps(2, {{1, 3}, {2, 3}, {2, 4}}));  // (4.41)
  EXPECT_EQ(serial.stages, 3);
  Plan parallel = plan_from_sequence(pat, {}, thesis_steps(2, {{1, 3}, {2, 4}, {2, 3}}));  // (4.42)
  EXPECT_EQ(parallel.stages, 2);
  EXPECT_EQ(parallel.step_stage, (std::vector<int>{0, 0, 1}));
}

TEST(WorkedExamples, Table4_2_CostsOfStepSequences) {
  Pattern pat = example_4_9(true);
  // (4.48) serial: (1,3), (2,3), (1,4), (2,4) -> 10, 3, 21, 8.
  const auto seq48 = thesis_steps(2, {{1, 3}, {2, 3}, {1, 4}, {2, 4}});
  EXPECT_EQ(sequence_cost(pat, {0, 1}, seq48), (FlopCount{10, 3, 21, 8}));
  // (4.48) on two processors: (1,3), then (1,4) beside (2,3), then (2,4). The longer path
  // (1,3), (1,4), (2,4) costs 8, 3, 17, 6 — costs taken in the structure of the whole sequence.
  Plan p48 = plan_from_sequence(pat, {}, seq48);
  EXPECT_EQ(p48.stages, 3);
  EXPECT_EQ(p48.critical_path, (FlopCount{8, 3, 17, 6}));
  // (4.47): (1,4), (1,3), (2,3). The thesis prints 6, 1, 13, 6; Table 4.1 applied step by step
  // gives 7, 1, 14, 6 (docs/solver.md shows the count), and the executed program agrees.
  const auto seq47 = thesis_steps(2, {{1, 4}, {1, 3}, {2, 3}});
  EXPECT_EQ(sequence_cost(pat, {0, 1}, seq47), (FlopCount{7, 1, 14, 6}));
}

TEST(WorkedExamples, Table4_3_CostIndex) {
  Pattern pat = example_4_9(false);  // structure (4.56)
  ReductionStructure s(pat);
  EXPECT_EQ(s.cost_index(0, 0), 12);  // J(1, 3)
  EXPECT_EQ(s.cost_index(0, 1), 0);   // J(1, 4)
  auto steps = cost_index_sequence(pat);
  EXPECT_EQ(steps.front(), (Step{0, 1}));  // "step (1, 4) is by far the better choice"
}

TEST(WorkedExamples, Example4_11_RowWiseSparseFormat) {
  // (4.59): a12; no entries in row 2; a31, a33, a34. (4.60): i_A = [0 1 1 4], j_A = [2 1 3 4].
  std::vector<int> rows{2, 0, 2, 2}, cols{2, 1, 0, 3};  // given out of order on purpose
  Pattern pat = Pattern::from_coordinates(3, 4, rows, cols);
  EXPECT_EQ(std::vector<int>(pat.row_start().begin(), pat.row_start().end()), (std::vector<int>{0, 1, 1, 4}));
  std::vector<int> one_based;
  for (int c : pat.col_index()) one_based.push_back(c + 1);
  EXPECT_EQ(one_based, (std::vector<int>{2, 1, 3, 4}));
  EXPECT_EQ(pat.find(2, 2), 2);  // a33 is the 3rd stored element
  EXPECT_EQ(pat.find(1, 0), -1);
}

TEST(WorkedExamples, SparseBackSubstitutionLayout) {
  // Example 4.13 stores the off-diagonal entries of U row-wise with -z_d last in each row
  // (4.72)-(4.74). Its U (u12, u14, u23, u24 but no u34) cannot come out of a reduction — U has
  // the pattern of a Cholesky factor, and u23, u24 force u34 — so we check the same layout on the
  // reachable neighbour: A rows [x x 0 x], [0 x x 0], all of z_d non-zero.
  std::vector<int> rows{0, 0, 0, 1, 1}, cols{0, 1, 3, 1, 2};
  Pattern pat = Pattern::from_coordinates(2, 4, rows, cols, {1, 1}, {1, 1, 1, 1});
  Plan plan = analyze(pat, {Strategy::natural});
  // p rows: 1: u12 u14 -zd1 | 2: u23 u24 -zd2 | 3: u34 -zd3 | 4: -zd4
  EXPECT_EQ(std::vector<int>(plan.row_start.begin(), plan.row_start.begin() + 5), (std::vector<int>{0, 3, 6, 8, 9}));
  EXPECT_EQ(std::vector<int>(plan.slot_col.begin(), plan.slot_col.begin() + 9), (std::vector<int>{1, 3, 4, 2, 3, 4, 3, 4, 4}));
  EXPECT_EQ(plan.u_nnz, 5);
  EXPECT_EQ(plan.back_substitution, (FlopCount{0, 5, 5, 0}));
}

}  // namespace
}  // namespace dyadic::lsq
