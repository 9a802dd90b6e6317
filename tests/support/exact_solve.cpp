#include "exact_solve.hpp"

#include <cmath>
#include <stdexcept>

namespace dyadic::testing {

std::vector<mpq_class> exact_solve(const lsq::Pattern& pattern, const lsq::ProblemValues& v) {
  const int n = pattern.cols(), m = pattern.rows();
  const auto rs = pattern.row_start();
  const auto col = pattern.col_index();
  // N is symmetric; eliminate on its upper triangle only (row k holds N(k, k..n-1)).
  std::vector<mpq_class> N(static_cast<size_t>(n) * n), rhs(n);
  auto at = [&](int r, int c) -> mpq_class& { return N[static_cast<size_t>(r) * n + c]; };
  for (int k = 0; k < n; ++k) {
    at(k, k) = mpq_class(v.d0[k]);
    if (pattern.zd_nonzero()[k]) rhs[k] = mpq_class(v.d0[k]) * mpq_class(v.zd[k]);
  }
  for (int i = 0; i < m; ++i) {
    const mpq_class d(v.d1[i]);
    for (int s = rs[i]; s < rs[i + 1]; ++s) {
      const mpq_class ds = d * mpq_class(v.a[s]);
      for (int t = s; t < rs[i + 1]; ++t) at(col[s], col[t]) += ds * mpq_class(v.a[t]);
      if (pattern.b_nonzero()[i]) rhs[col[s]] -= ds * mpq_class(v.b[i]);
    }
  }
  // Symmetric Gaussian elimination without pivoting (N is SPD when D0 > 0; exact arithmetic needs
  // only non-zero pivots), skipping structural and exact zeros.
  std::vector<int> nz;
  for (int k = 0; k < n; ++k) {
    const mpq_class& pivot = at(k, k);
    if (sgn(pivot) == 0) throw std::runtime_error("exact_solve: zero pivot (singular normal matrix)");
    nz.clear();
    for (int j = k + 1; j < n; ++j)
      if (sgn(at(k, j)) != 0) nz.push_back(j);
    for (int i : nz) {
      const mpq_class l = at(k, i) / pivot;  // N(i, k) = N(k, i)
      for (int j : nz)
        if (j >= i) at(i, j) -= l * at(k, j);
      rhs[i] -= l * rhs[k];
    }
  }
  std::vector<mpq_class> z(n);
  for (int k = n - 1; k >= 0; --k) {
    mpq_class s = rhs[k];
    for (int j = k + 1; j < n; ++j)
      if (sgn(at(k, j)) != 0) s -= at(k, j) * z[j];
    z[k] = s / at(k, k);
  }
  return z;
}

double relative_error(std::span<const double> z, const std::vector<mpq_class>& z_exact) {
  double err2 = 0.0, ref2 = 0.0;
  for (size_t k = 0; k < z_exact.size(); ++k)
    if (!std::isfinite(z[k])) return INFINITY;  // mpq_class(NaN) is undefined
  for (size_t k = 0; k < z_exact.size(); ++k) {
    const mpq_class diff = mpq_class(z[k]) - z_exact[k];
    const double e = diff.get_d(), r = z_exact[k].get_d();
    err2 += e * e, ref2 += r * r;
  }
  return std::sqrt(err2) / std::sqrt(ref2);
}

}  // namespace dyadic::testing
