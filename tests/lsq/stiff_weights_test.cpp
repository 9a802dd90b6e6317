// Stiff weights (Table G.3 style: D0 from 1e-19 to 1e2, some D1 = 1e8): dyadic reduction, which
// never forms D0 + A'D1A, stays accurate where Cholesky of the normal equations loses digits.
// Reference: the exact rational solution (GMP).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "exact_solve.hpp"
#include "problems.hpp"

namespace dyadic::lsq {
namespace {

std::vector<double> normal_equations_ldlt(const Pattern& pat, const ProblemValues& v) {
  const int n = pat.cols();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) N(k, k) = v.d0[k], rhs(k) = pat.zd_nonzero()[k] ? v.d0[k] * v.zd[k] : 0.0;
  for (int i = 0; i < pat.rows(); ++i)
    for (int s = pat.row_start()[i]; s < pat.row_start()[i + 1]; ++s) {
      for (int t = pat.row_start()[i]; t < pat.row_start()[i + 1]; ++t)
        N(pat.col_index()[s], pat.col_index()[t]) += v.d1[i] * v.a[s] * v.a[t];
      if (pat.b_nonzero()[i]) rhs(pat.col_index()[s]) -= v.d1[i] * v.a[s] * v.b[i];
    }
  Eigen::VectorXd z = N.ldlt().solve(rhs);
  return std::vector<double>(z.data(), z.data() + n);
}

TEST(StiffWeights, DyadicReductionKeepsDigitsNormalEquationsLose) {
  testing::ValueOptions opt;
  opt.d0_min = 1e-19, opt.d0_max = 1e2, opt.stiff_d1_fraction = 1.0 / 3.0, opt.stiff_d1 = 1e8;
  double worst_dyadic = 0, worst_gap = 1e300;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Pattern pat = testing::banded_pattern(40, 36, 3, 500 + seed);
    const ProblemData data = testing::random_values(pat, 900 + seed, opt);
    const ProblemValues v = data.view();
    const auto exact = testing::exact_solve(pat, v);
    const Plan plan = analyze(pat, {Strategy::best});
    Workspace ws(plan);
    std::vector<double> z(pat.cols());
    solve(plan, v, ws, z);
    const double e_dyadic = testing::relative_error(z, exact);
    const double e_dense = testing::relative_error(solve_dense(pat, v).z, exact);
    const double e_normal = testing::relative_error(normal_equations_ldlt(pat, v), exact);
    std::printf("seed %llu: relative error dyadic (best) %.2e, dense reference %.2e, normal-equation LDLT %.2e\n",
                static_cast<unsigned long long>(seed), e_dyadic, e_dense, e_normal);
    EXPECT_LT(e_dyadic, 1e-9) << "seed " << seed;
    EXPECT_LT(e_dense, 1e-9) << "seed " << seed;
    EXPECT_GT(e_normal, 1e3 * e_dyadic) << "seed " << seed;
    worst_dyadic = std::max(worst_dyadic, e_dyadic);
    worst_gap = std::min(worst_gap, e_normal / std::max(e_dyadic, 1e-17));
  }
  std::printf("worst dyadic error %.2e; normal equations at least %.0fx worse\n", worst_dyadic, worst_gap);
}

}  // namespace
}  // namespace dyadic::lsq
