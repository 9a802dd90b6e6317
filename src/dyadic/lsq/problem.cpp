#include "dyadic/lsq/problem.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dyadic::lsq {

Pattern Pattern::from_coordinates(int m, int n, std::span<const int> rows, std::span<const int> cols,
                                  std::vector<char> b_nonzero, std::vector<char> zd_nonzero) {
  if (m < 0 || n < 0) throw std::invalid_argument("pattern: negative dimension");
  if (rows.size() != cols.size()) throw std::invalid_argument("pattern: row and column lists differ in length");
  if (b_nonzero.empty()) b_nonzero.assign(m, 0);
  if (zd_nonzero.empty()) zd_nonzero.assign(n, 0);
  if (static_cast<int>(b_nonzero.size()) != m) throw std::invalid_argument("pattern: b structure must have m entries");
  if (static_cast<int>(zd_nonzero.size()) != n) throw std::invalid_argument("pattern: z_d structure must have n entries");
  std::vector<std::pair<int, int>> entries;
  entries.reserve(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k] < 0 || rows[k] >= m || cols[k] < 0 || cols[k] >= n)
      throw std::invalid_argument("pattern: entry (" + std::to_string(rows[k] + 1) + ", " + std::to_string(cols[k] + 1) +
                                  ") outside the " + std::to_string(m) + " x " + std::to_string(n) + " matrix");
    entries.emplace_back(rows[k], cols[k]);
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  Pattern p;
  p.m_ = m;
  p.n_ = n;
  p.row_start_.assign(m + 1, 0);
  p.col_.reserve(entries.size());
  for (auto [i, j] : entries) {
    ++p.row_start_[i + 1];
    p.col_.push_back(j);
  }
  std::partial_sum(p.row_start_.begin(), p.row_start_.end(), p.row_start_.begin());
  p.b_nz_ = std::move(b_nonzero);
  p.zd_nz_ = std::move(zd_nonzero);
  return p;
}

Pattern Pattern::with_zd_nonzero(std::vector<char> zd_nonzero) const {
  if (static_cast<int>(zd_nonzero.size()) != n_) throw std::invalid_argument("pattern: z_d structure must have n entries");
  Pattern p = *this;
  p.zd_nz_ = std::move(zd_nonzero);
  return p;
}

int Pattern::find(int i, int j) const {
  auto first = col_.begin() + row_start_[i], last = col_.begin() + row_start_[i + 1];
  auto it = std::lower_bound(first, last, j);
  return (it != last && *it == j) ? static_cast<int>(it - col_.begin()) : -1;
}

double row_residual(const Pattern& pattern, std::span<const double> a, std::span<const double> b,
                    std::span<const double> z, int i) {
  double r = pattern.b_nonzero()[i] ? b[i] : 0.0;
  for (int e = pattern.row_start()[i]; e < pattern.row_start()[i + 1]; ++e) r += a[e] * z[pattern.col_index()[e]];
  return r;
}

double objective(const Pattern& pattern, const ProblemValues& v, std::span<const double> z) {
  double j0 = 0.0, j1 = 0.0;
  for (int k = 0; k < pattern.cols(); ++k) {
    const double zd = pattern.zd_nonzero()[k] ? v.zd[k] : 0.0;
    j0 += v.d0[k] * (z[k] - zd) * (z[k] - zd);
  }
  for (int i = 0; i < pattern.rows(); ++i) {
    const double r = row_residual(pattern, v.a, v.b, z, i);
    j1 += v.d1[i] * r * r;
  }
  return 0.5 * (j0 + j1);
}

std::string validate(const Pattern& pattern, const ProblemValues& v) {
  const size_t m = pattern.rows(), n = pattern.cols(), nnz = pattern.nnz();
  if (v.a.size() != nnz) return "A has " + std::to_string(v.a.size()) + " values, pattern has " + std::to_string(nnz);
  if (v.b.size() != m) return "b has " + std::to_string(v.b.size()) + " entries, expected m = " + std::to_string(m);
  if (v.d1.size() != m) return "w1 has " + std::to_string(v.d1.size()) + " entries, expected m = " + std::to_string(m);
  if (v.zd.size() != n) return "zd has " + std::to_string(v.zd.size()) + " entries, expected n = " + std::to_string(n);
  if (v.d0.size() != n) return "w0 has " + std::to_string(v.d0.size()) + " entries, expected n = " + std::to_string(n);
  auto check = [](std::span<const double> x, const char* name, bool weight) -> std::string {
    for (size_t k = 0; k < x.size(); ++k) {
      if (!std::isfinite(x[k])) return std::string(name) + " entry " + std::to_string(k + 1) + " is not finite";
      if (weight && x[k] < 0) return std::string(name) + " entry " + std::to_string(k + 1) + " is negative";
    }
    return {};
  };
  for (auto msg : {check(v.a, "A", false), check(v.b, "b", false), check(v.zd, "zd", false), check(v.d1, "w1", true),
                   check(v.d0, "w0", true)})
    if (!msg.empty()) return msg;
  return {};
}

}  // namespace dyadic::lsq
