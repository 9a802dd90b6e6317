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
