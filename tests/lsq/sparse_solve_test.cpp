// The sparse program of every strategy and the dense reference against an independent reference:
// Householder QR (Eigen, long double) of the stacked weighted system.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "problems.hpp"

namespace dyadic::lsq {
namespace {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// min |W^(1/2) (M z - c)|: rows sqrt(d0) (z - z_d) and sqrt(d1) (A z + b), solved by complete
// orthogonal decomposition (minimum-norm for rank-deficient problems; J is unique regardless).
std::vector<double> reference_solve(const Pattern& pat, const ProblemValues& v, bool* unique) {
  const int n = pat.cols(), m = pat.rows();
  MatL M = MatL::Zero(n + m, n);
  VecL c = VecL::Zero(n + m);
  for (int k = 0; k < n; ++k) {
    const long double w = std::sqrt(static_cast<long double>(v.d0[k]));
    M(k, k) = w;
    c(k) = w * (pat.zd_nonzero()[k] ? v.zd[k] : 0.0);
  }
  for (int i = 0; i < m; ++i) {
    const long double w = std::sqrt(static_cast<long double>(v.d1[i]));
    for (int e = pat.row_start()[i]; e < pat.row_start()[i + 1]; ++e) M(n + i, pat.col_index()[e]) = w * v.a[e];
    c(n + i) = -w * (pat.b_nonzero()[i] ? v.b[i] : 0.0);
  }
  Eigen::CompleteOrthogonalDecomposition<MatL> cod(M);
  cod.setThreshold(1e-14L);
  *unique = cod.rank() == n;
  VecL z = cod.solve(c);
  return std::vector<double>(z.data(), z.data() + n);
}

double rel_diff(const std::vector<double>& x, const std::vector<double>& y) {
  double num = 0, den = 0;
  for (size_t k = 0; k < x.size(); ++k) num += (x[k] - y[k]) * (x[k] - y[k]), den += y[k] * y[k];
  return std::sqrt(num / std::max(den, 1e-300));
}

struct Case {
  const char* name;
  int n, m;
  bool chain;
  double density;
  double zero_d0;
};

class RandomProblems : public ::testing::TestWithParam<Case> {};

TEST_P(RandomProblems, AllSolversAgreeWithReference) {
  const Case c = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Pattern pat = c.chain ? testing::banded_pattern(c.n, c.m, 3, seed) : testing::random_pattern(c.n, c.m, c.density, seed);
    testing::ValueOptions opt;
    opt.zero_d0_fraction = c.zero_d0;
    ProblemData data = testing::random_values(pat, 100 + seed, opt);
    ProblemValues v = data.view();
    ASSERT_EQ(validate(pat, v), "");
    bool unique = false;
    const std::vector<double> zref = reference_solve(pat, v, &unique);
    const double Jref = objective(pat, v, zref);

    DenseSolution dense = solve_dense(pat, v);
    const double Jtol = 1e-10 * std::max(1.0, std::abs(Jref));
    EXPECT_NEAR(dense.min_objective, Jref, Jtol) << c.name << " seed " << seed;
    EXPECT_NEAR(objective(pat, v, dense.z), Jref, Jtol);
    if (unique) {
      EXPECT_LT(rel_diff(dense.z, zref), 1e-10) << c.name << " seed " << seed;
    }

    for (Strategy s : {Strategy::natural, Strategy::thesis, Strategy::best}) {
      Plan plan = analyze(pat, {s});
      Workspace ws(plan);
      std::vector<double> z(pat.cols());
      const double J = solve(plan, v, ws, z);
      EXPECT_NEAR(J, Jref, Jtol) << c.name << " " << to_string(s) << " seed " << seed;
      EXPECT_NEAR(objective(pat, v, z), Jref, Jtol) << c.name << " " << to_string(s);
      if (unique) {
        EXPECT_LT(rel_diff(z, zref), 1e-10) << c.name << " " << to_string(s) << " seed " << seed;
        // Every strategy reduces the same problem: the sparse program matches the dense reference.
        EXPECT_LT(rel_diff(z, dense.z), 1e-11);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Lsq, RandomProblems,
    ::testing::Values(Case{"square", 40, 40, false, 0.1, 0.0}, Case{"over", 30, 80, false, 0.1, 0.0},
                      Case{"under", 60, 20, false, 0.1, 0.0}, Case{"under_singular_d0", 60, 20, false, 0.1, 0.5},
                      Case{"rank_deficient", 50, 30, false, 0.05, 1.0}, Case{"chain_square", 55, 56, true, 0, 0.0},
                      Case{"chain_over", 107, 97, true, 0, 0.2}, Case{"chain_large", 300, 280, true, 0, 0.0},
                      Case{"random_large", 150, 170, false, 0.02, 0.0}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace dyadic::lsq
