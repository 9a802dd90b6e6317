#include "problems.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace dyadic::testing {

lsq::Pattern chain_pattern(int bodies) {
  const int nv = 7, nr = 6;
  std::vector<int> rows, cols;
  auto add = [&](int r, int c) { rows.push_back(r), cols.push_back(c); };
  enum { ax, ay, aw, fx, fy, tau, phi };
  for (int k = 0; k < bodies; ++k) {
    const int v = nv * k, r = nr * k, child = v + nv;  // the child's hinge force acts on body k too
    const bool has_child = k + 1 < bodies;
    // Newton-Euler of body k: m a = f_k - f_child + m g; J w' = tau_k - tau_child + moments.
    for (int row : {r, r + 1}) add(row, v + (row == r ? ax : ay)), add(row, v + (row == r ? fx : fy));
    if (has_child) add(r, child + fx), add(r + 1, child + fy);
    add(r + 2, v + aw), add(r + 2, v + tau), add(r + 2, v + fx), add(r + 2, v + fy);
    if (has_child) add(r + 2, child + tau), add(r + 2, child + fx), add(r + 2, child + fy);
    // Hinge k acceleration constraint: body k's hinge point moves with the parent's.
    for (int row : {r + 3, r + 4}) {
      add(row, v + (row == r + 3 ? ax : ay)), add(row, v + aw);
      if (k > 0) add(row, v - nv + (row == r + 3 ? ax : ay)), add(row, v - nv + aw);
    }
    add(r + 5, v + aw), add(r + 5, v + phi);
    if (k > 0) add(r + 5, v - nv + aw);
  }
  std::vector<char> b(nr * bodies, 0), zd(nv * bodies, 0);
  for (int k = 0; k < bodies; ++k) {
    b[nr * k + 1] = b[nr * k + 2] = b[nr * k + 3] = b[nr * k + 4] = 1;  // gravity, centripetal terms
    zd[nv * k + tau] = zd[nv * k + phi] = 1;                            // demanded torque, acceleration
  }
  return lsq::Pattern::from_coordinates(nr * bodies, nv * bodies, rows, cols, b, zd);
}

lsq::Pattern banded_pattern(int n, int m, int band, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> rows, cols;
  for (int i = 0; i < m; ++i) {
    const int centre = m > 1 ? static_cast<int>(static_cast<long>(i) * (n - 1) / (m - 1)) : 0;
    const int lo = std::max(0, centre - band), hi = std::min(n - 1, centre + band);
    const int count = std::min(hi - lo + 1, 2 + static_cast<int>(rng() % 4));
    std::vector<int> window;
    for (int c = lo; c <= hi; ++c) window.push_back(c);
    std::shuffle(window.begin(), window.end(), rng);
    for (int k = 0; k < count; ++k) rows.push_back(i), cols.push_back(window[k]);
  }
  std::vector<char> b(m), zd(n);
  for (auto& x : b) x = (rng() % 2) != 0;
  for (auto& x : zd) x = (rng() % 3) != 0;
  return lsq::Pattern::from_coordinates(m, n, rows, cols, b, zd);
}

lsq::Pattern random_pattern(int n, int m, double density, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> rows, cols;
  for (int i = 0; i < m; ++i) {
    bool any = false;
    for (int j = 0; j < n; ++j)
      if (u(rng) < density) rows.push_back(i), cols.push_back(j), any = true;
    if (!any && n > 0) rows.push_back(i), cols.push_back(static_cast<int>(rng() % n));
  }
  std::vector<char> b(m), zd(n);
  for (auto& x : b) x = u(rng) < 0.7;
  for (auto& x : zd) x = u(rng) < 0.7;
  return lsq::Pattern::from_coordinates(m, n, rows, cols, b, zd);
}

lsq::ProblemData random_values(const lsq::Pattern& pattern, std::uint64_t seed, const ValueOptions& o) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  auto loguniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  lsq::ProblemData d;
  const int m = pattern.rows(), n = pattern.cols();
  d.a.resize(pattern.nnz());
  for (auto& x : d.a) x = u(rng);
  d.b.assign(m, 0.0);
  d.d1.resize(m);
  for (int i = 0; i < m; ++i) {
    if (pattern.b_nonzero()[i]) d.b[i] = u(rng);
    d.d1[i] = unit(rng) < o.stiff_d1_fraction ? o.stiff_d1 : loguniform(o.d1_min, o.d1_max);
  }
  d.zd.assign(n, 0.0);
  d.d0.resize(n);
  for (int k = 0; k < n; ++k) {
    if (pattern.zd_nonzero()[k]) d.zd[k] = u(rng);
    d.d0[k] = unit(rng) < o.zero_d0_fraction ? 0.0 : loguniform(o.d0_min, o.d0_max);
  }
  return d;
}

}  // namespace dyadic::testing
