#include "dyadic/lsq/dense_reduction.hpp"

#include <algorithm>
#include <cmath>

#include "dyadic/lsq/flops.hpp"

namespace dyadic::lsq {

FlopCount dense_reduction_cost(std::int64_t n, std::int64_t m) {
  FlopCount f;
  for (std::int64_t p = 1; p <= n; ++p) {
    const std::int64_t w = n + 1 - p;  // columns right of p, last column included
    FlopCount s = step_cost(w, w);
    f += FlopCount{s.add * m, s.sub * m, s.mul * m, s.div * m};
  }
  const std::int64_t upper = n * (n - 1) / 2;  // back substitution (4.30)
  f += FlopCount{0, upper, upper, 0};
  return f;
}

void dense_reduction_step(int p, std::span<double> bp, std::span<double> br, double& dp, double& dr, double& eps_r) {
  const double brp = br[p];
  const double dp_new = dp + dr * brp * brp;  // (4.36)
  double c = 1.0, kr = 0.0;
  if (dp_new > eps_r) {
    c = dp / dp_new;
    kr = dr / dp_new * brp;
  }
  dr = c * dr;
  dp = dp_new;
  eps_r = follow_weight(eps_r, c);
  // (4.37) and (4.38) fused, both from the old rows: b~_pj = c b_pj + k_r b_rj equals (4.38)'s
  // b_pj + k_r b~_rj because 1 - k_r b_rp = c, but does not cancel when c << 1 (see header).
  const int cols = static_cast<int>(bp.size());
  for (int j = p + 1; j < cols; ++j) {
    const double ro = br[j], po = bp[j];
    br[j] = ro - brp * po;
    bp[j] = c * po + kr * ro;
  }
  br[p] = 0.0;
}

DenseSolution solve_dense(const Pattern& pattern, const ProblemValues& v) {
  const int n = pattern.cols(), m = pattern.rows(), w = n + 1;
  // B = [[E, -z_d], [A, b]] (4.16), D = diag(D0, D1) (4.17).
  std::vector<double> B(static_cast<size_t>(n + m) * w, 0.0), d(n + m);
  auto row = [&](int i) { return std::span<double>(B.data() + static_cast<size_t>(i) * w, w); };
  for (int k = 0; k < n; ++k) {
    row(k)[k] = 1.0;
    row(k)[n] = pattern.zd_nonzero()[k] ? -v.zd[k] : 0.0;
    d[k] = v.d0[k];
  }
  for (int i = 0; i < m; ++i) {
    for (int e = pattern.row_start()[i]; e < pattern.row_start()[i + 1]; ++e) row(n + i)[pattern.col_index()[e]] = v.a[e];
    row(n + i)[n] = pattern.b_nonzero()[i] ? v.b[i] : 0.0;
    d[n + i] = v.d1[i];
  }
  std::vector<double> eps(n + m);
  for (int r = n; r < n + m; ++r) {
    double big = 0.0;
    for (double x : row(r)) big = std::max(big, std::abs(x));
    eps[r] = pivot_threshold(d[r], big);
  }
  for (int p = 0; p < n; ++p)
    for (int r = n; r < n + m; ++r)
      if (row(r)[p] != 0.0) dense_reduction_step(p, row(p), row(r), d[p], d[r], eps[r]);  // Remark 4.2
  DenseSolution s{std::vector<double>(n), 0.0};
  for (int k = n - 1; k >= 0; --k) {  // (4.30): U z = z~_d
    double zk = -row(k)[n];
    for (int j = k + 1; j < n; ++j) zk -= row(k)[j] * s.z[j];
    s.z[k] = zk;
  }
  for (int r = n; r < n + m; ++r) s.min_objective += d[r] * row(r)[n] * row(r)[n];  // (4.29)
  s.min_objective *= 0.5;
  return s;
}

}  // namespace dyadic::lsq
