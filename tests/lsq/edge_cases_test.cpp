// Numerical edge cases of the solver, each with its defined behaviour: weights at the ends of the
// double range (1e-300, 1e300) in one problem, zero weights (under-determined: the epsilon rule of
// (4.36) still gives a solution: an undetermined unknown takes z_d), a row without entries, a
// column nobody uses, and what
// lsq::validate() rejects (NaN, inf, negative weights) before a solve could spread it. Every case is
// solved by the planned sparse program (natural and best) and the dense reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"

namespace dyadic::lsq {
namespace {

struct Solved {
  std::vector<double> z;
  double J;
};

// z and min J from the sparse program (both strategies, which must agree) and the dense reference.
std::vector<Solved> solve_all(const Pattern& p, const ProblemData& d) {
  std::vector<Solved> out;
  for (Strategy s : {Strategy::natural, Strategy::best}) {
    const Plan plan = analyze(p, {s});
    Workspace ws(plan);
    std::vector<double> z(p.cols());
    const double J = solve(plan, d.view(), ws, z);
    out.push_back({z, J});
  }
  const DenseSolution dense = solve_dense(p, d.view());
  out.push_back({dense.z, dense.min_objective});
  return out;
}

ProblemData values(const Pattern& p) {
  ProblemData d;
  d.a.assign(p.nnz(), 0.0), d.b.assign(p.rows(), 0.0), d.d1.assign(p.rows(), 1.0);
  d.zd.assign(p.cols(), 0.0), d.d0.assign(p.cols(), 0.0);
  return d;
}

TEST(SolverEdgeCases, WeightsAtBothEndsOfTheDoubleRange) {
  // z1 demanded 1 with D0 = 1e300, z2 free (D0 = 0), row z1 + z2 - 3 = 0 with D1 = 1, and a row
  // 1e-300-weighted z2 - 100 = 0 that must not matter: z = (1, 2) to the last digits.
  const std::vector<int> rows = {0, 0, 1}, cols = {0, 1, 1};
  const Pattern p = Pattern::from_coordinates(2, 2, rows, cols, {1, 1}, {1, 0});
  ProblemData d = values(p);
  d.a = {1.0, 1.0, 1.0}, d.b = {-3.0, -100.0}, d.d1 = {1.0, 1e-300};
  d.zd = {1.0, 0.0}, d.d0 = {1e300, 0.0};
  ASSERT_EQ(validate(p, d.view()), "");
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_NEAR(s.z[0], 1.0, 1e-15);
    EXPECT_NEAR(s.z[1], 2.0, 1e-14);
    EXPECT_TRUE(std::isfinite(s.J));
    EXPECT_NEAR(s.J, 0.5 * 1e-300 * 98.0 * 98.0, 1e-310);  // only the negligible row is left over
  }
}

TEST(SolverEdgeCases, TinyRowWeightsLeaveTheDemandsAndHugeOnesTheRows) {
  // Two unknowns demanded 0 (D0 = 1) against the row z1 - z2 - 2 = 0: with D1 = 1e-300 z stays at
  // its demand (to 1e-300); with D1 from 1e8 to 1e300 times D0 the row holds and z = (1, -1), the
  // demands split evenly. Beyond about 1e28 this needs the epsilon threshold to follow the row's
  // weight as the first step scales it down (follow_weight): set once from the loaded weight, it
  // refused the second step and z2's demand was lost, z = (2, 0) (docs/solver.md, "Epsilon rule").
  const std::vector<int> rows = {0, 0}, cols = {0, 1};
  const Pattern p = Pattern::from_coordinates(1, 2, rows, cols, {1}, {1, 1});
  ProblemData d = values(p);
  d.a = {1.0, -1.0}, d.b = {-2.0}, d.d0 = {1.0, 1.0};
  d.d1 = {1e-300};
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_NEAR(s.z[0], 0.0, 1e-299);
    EXPECT_NEAR(s.z[1], 0.0, 1e-299);
  }
  for (double d1 : {1e8, 1e16, 1e20, 1e30, 1e100, 1e300}) {
    d.d1 = {d1};
    for (const Solved& s : solve_all(p, d)) {
      EXPECT_NEAR(s.z[0], 1.0, 1e-8) << d1;
      EXPECT_NEAR(s.z[1], -1.0, 1e-8) << d1;
      EXPECT_NEAR(s.J, 1.0, 1e-7) << d1;  // 1/2 (1 + 1) from the demands
    }
  }
}

TEST(SolverEdgeCases, ZeroWeightsStillGiveAFiniteSolution) {
  // Every weight 0: nothing determines z. The epsilon rule of (4.36) skips the steps and every
  // undetermined unknown takes its z_d; J = 0. No NaN, no division by zero.
  const std::vector<int> rows = {0, 0, 1}, cols = {0, 1, 1};
  const Pattern p = Pattern::from_coordinates(2, 3, rows, cols, {1, 1}, {1, 1, 1});
  ProblemData d = values(p);
  d.a = {2.0, -1.0, 3.0}, d.b = {1.0, -4.0}, d.d1 = {0.0, 0.0}, d.zd = {5.0, 6.0, 7.0};
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_EQ(s.z, d.zd);
    EXPECT_EQ(s.J, 0.0);
  }
  // Only the rows weighted: the two rows fix z2 = 4/3 and then z1 = (z2 - 1) / 2; z3 (in no row,
  // D0 = 0) is undetermined and takes its z_d.
  d.d1 = {1.0, 1.0};
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_NEAR(s.z[1], 4.0 / 3.0, 1e-14);
    EXPECT_NEAR(s.z[0], (4.0 / 3.0 - 1.0) / 2.0, 1e-14);
    EXPECT_EQ(s.z[2], 7.0);
    EXPECT_NEAR(s.J, 0.0, 1e-28);
  }
}

TEST(SolverEdgeCases, ARowWithoutEntriesOnlyAddsItsResidualToJ) {
  // Row 2 has no entries of A and b = 3 with D1 = 2: z is that of the other rows, J grows by
  // 1/2 2 3^2 = 9.
  const std::vector<int> rows = {0}, cols = {0};
  const Pattern p = Pattern::from_coordinates(2, 1, rows, cols, {1, 1}, {0});
  ProblemData d = values(p);
  d.a = {2.0}, d.b = {-4.0, 3.0}, d.d1 = {1.0, 2.0};
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_NEAR(s.z[0], 2.0, 1e-15);
    EXPECT_NEAR(s.J, 9.0, 1e-13);
  }
}

TEST(SolverEdgeCases, StoredZeroRowsAndColumnsChangeNothing) {
  // A row and a column whose entries are in the pattern but all 0.0 (a task row or an unknown a
  // configuration switches off). Rows z1 + z2 - 3 = 0 and z2 - z1 - 1 = 0 fix z = (1, 2); row 2
  // has stored zeros on all three unknowns and b = 2; column 3 has stored zeros in rows 2 and 3.
  // The epsilon rule: with b_rp = 0, d~_p = d_p, and whichever branch (4.36) takes (d~_p > eps_r
  // or not) it gives c = 1 and k_r = 0: a step on a stored zero leaves both rows exactly as they
  // were. So the zero row keeps its b, adding 1/2 D1 b^2 to J, the zero column's unknown takes
  // its z_d (D0 = 0: undetermined; D0 > 0: demanded, and nothing pulls it away), and no 0/0
  // appears, also with D1 = 1e300 on the zero row (eps_r = 5e-29 D1 b^2 = 2e272 there: the
  // second branch). The planned program (which takes the steps on stored entries; the dense
  // reference skips exact zeros, Remark 4.2) gives bit for bit what it gives without the stored
  // zeros in the pattern (natural order, the same steps otherwise).
  const std::vector<int> rows = {0, 0, 1, 1, 1, 2, 2, 2}, cols = {0, 1, 0, 1, 2, 0, 1, 2};
  const Pattern p = Pattern::from_coordinates(3, 3, rows, cols, {1, 1, 1}, {1, 1, 1});
  ASSERT_EQ(p.nnz(), 8);
  ProblemData d = values(p);
  const auto set = [&](int i, int j, double v) {
    ASSERT_GE(p.find(i, j), 0);
    d.a[p.find(i, j)] = v;
  };
  set(0, 0, 1.0), set(0, 1, 1.0), set(2, 0, -1.0), set(2, 1, 1.0);  // row 1 and column 2 stay 0.0
  d.b = {-3.0, 2.0, -1.0}, d.zd = {-5.0, 9.0, 7.0};
  for (const double d0_col : {0.0, 3.0})
    for (const double d1_row : {4.0, 1e300}) {
      d.d1 = {1.0, d1_row, 1.0}, d.d0 = {0.0, 0.0, d0_col};
      ASSERT_EQ(validate(p, d.view()), "");
      const double j_expected = 0.5 * d1_row * 2.0 * 2.0;  // the zero row's residual b = 2, nothing else
      for (const Solved& s : solve_all(p, d)) {
        SCOPED_TRACE("D0 of the zero column " + std::to_string(d0_col) + ", D1 of the zero row " + std::to_string(d1_row));
        EXPECT_NEAR(s.z[0], 1.0, 1e-14);
        EXPECT_NEAR(s.z[1], 2.0, 1e-14);
        EXPECT_EQ(s.z[2], 7.0);  // its z_d exactly
        EXPECT_TRUE(std::isfinite(s.J));
        EXPECT_NEAR(s.J, j_expected, 1e-14 * j_expected);
        EXPECT_NEAR(objective(p, d.view(), s.z), j_expected, 1e-14 * j_expected);
      }
    }
  // Without the stored zeros: the same numbers bit for bit (natural order).
  {
    const std::vector<int> r2 = {0, 0, 2, 2}, c2 = {0, 1, 0, 1};
    const Pattern q = Pattern::from_coordinates(3, 3, r2, c2, {1, 1, 1}, {1, 1, 1});
    ProblemData e = values(q);
    e.a = {1.0, 1.0, -1.0, 1.0}, e.b = d.b, e.zd = d.zd, e.d1 = {1.0, 4.0, 1.0}, e.d0 = {0.0, 0.0, 3.0};
    d.d1 = e.d1, d.d0 = e.d0;
    const Plan pa = analyze(p, {Strategy::natural}), pb = analyze(q, {Strategy::natural});
    Workspace wa(pa), wb(pb);
    std::vector<double> za(3), zb(3);
    const double ja = solve(pa, d.view(), wa, za), jb = solve(pb, e.view(), wb, zb);
    EXPECT_EQ(za, zb);
    EXPECT_EQ(ja, jb);
    EXPECT_GT(pa.steps.size(), pb.steps.size());  // the stored zeros' steps are taken
  }
  // The same values with the zero row's b = 0 and the zero column demanded: J = 0 exactly from the
  // zero row, however heavy.
  d.b[1] = 0.0, d.d1 = {1.0, 1e300, 1.0}, d.d0 = {0.0, 0.0, 3.0};
  for (const Solved& s : solve_all(p, d)) {
    EXPECT_NEAR(s.z[0], 1.0, 1e-14);
    EXPECT_NEAR(s.z[1], 2.0, 1e-14);
    EXPECT_EQ(s.z[2], 7.0);
    EXPECT_NEAR(s.J, 0.0, 1e-28);
  }
}

TEST(SolverEdgeCases, ValidateNamesWhatASolveWouldSpread) {
  // solve() does not check its values (the control cycle pays nothing for it); validate() does,
  // and the CLI runs it (`dyadic solve` exits 1 with the file and entry).
  const std::vector<int> rows = {0, 0}, cols = {0, 1};
  const Pattern p = Pattern::from_coordinates(1, 2, rows, cols, {1}, {1, 1});
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto problem = [&](auto change) {
    ProblemData d = values(p);
    d.a = {1.0, 1.0}, d.d0 = {1.0, 1.0};
    change(d);
    return validate(p, d.view());
  };
  EXPECT_EQ(problem([](ProblemData&) {}), "");
  EXPECT_NE(problem([&](ProblemData& d) { d.a[1] = nan; }), "");
  EXPECT_NE(problem([&](ProblemData& d) { d.b[0] = inf; }), "");
  EXPECT_NE(problem([&](ProblemData& d) { d.d0[0] = -1.0; }), "");
  EXPECT_NE(problem([&](ProblemData& d) { d.d1[0] = inf; }), "");
  EXPECT_NE(problem([&](ProblemData& d) { d.zd[1] = nan; }), "");
  const std::string msg = problem([&](ProblemData& d) { d.d0[1] = nan; });
  EXPECT_NE(msg.find("2"), std::string::npos) << msg;  // names the entry
}

}  // namespace
}  // namespace dyadic::lsq
