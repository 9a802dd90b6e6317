#include "dyadic/lsq/reduction_structure.hpp"

#include <algorithm>
#include <iterator>
#include <numeric>
#include <stdexcept>

namespace dyadic::lsq {

namespace {
// Number of columns of a sorted list strictly right of p.
std::int64_t count_right(const std::vector<int>& row, int p) {
  return row.end() - std::upper_bound(row.begin(), row.end(), p);
}
bool contains(const std::vector<int>& row, int c) { return std::binary_search(row.begin(), row.end(), c); }
}  // namespace

ReductionStructure::ReductionStructure(const Pattern& pattern, std::span<const int> perm)
    : n_(pattern.cols()), m_(pattern.rows()), rows_(n_ + m_), col_rows_(n_ + 1) {
  std::vector<int> inv(n_);
  if (perm.empty()) {
    std::iota(inv.begin(), inv.end(), 0);
  } else {
    if (static_cast<int>(perm.size()) != n_) throw std::invalid_argument("column permutation has wrong length");
    std::vector<int> seen(n_, 0);
    for (int k = 0; k < n_; ++k) {
      if (perm[k] < 0 || perm[k] >= n_ || seen[perm[k]]++) throw std::invalid_argument("invalid column permutation");
      inv[perm[k]] = k;
    }
  }
  for (int k = 0; k < n_; ++k) {  // B0 = [E, -z_d] (4.16)
    rows_[k].push_back(k);
    if (pattern.zd_nonzero()[perm.empty() ? k : perm[k]]) rows_[k].push_back(n_);
  }
  for (int i = 0; i < m_; ++i) {  // B1 = [A, b]
    auto& row = rows_[n_ + i];
    for (int e = pattern.row_start()[i]; e < pattern.row_start()[i + 1]; ++e) row.push_back(inv[pattern.col_index()[e]]);
    if (pattern.b_nonzero()[i]) row.push_back(n_);
    std::sort(row.begin(), row.end());
    for (int c : row) col_rows_[c].push_back(i);
    if (lead(i) < n_) ++pending_;
  }
}

int ReductionStructure::lead(int r) const {
  const auto& row = rows_[n_ + r];
  return row.empty() ? n_ : row.front();
}

FlopCount ReductionStructure::cost(int p, int r) const {
  const auto& sp = rows_[p];
  const auto& sr = rows_[n_ + r];
  // |union of both rows right of p|: the r row after the step (4.45).
  std::int64_t vp = count_right(sp, p), vr = count_right(sr, p), both = 0;
  auto a = std::upper_bound(sp.begin(), sp.end(), p), b = std::upper_bound(sr.begin(), sr.end(), p);
  while (a != sp.end() && b != sr.end()) {
    if (*a < *b) ++a;
    else if (*b < *a) ++b;
    else ++both, ++a, ++b;
  }
  return step_cost(vp, vp + vr - both);
}

std::int64_t ReductionStructure::cost_index(int p, int r) const {
  const auto& sp = rows_[p];
  const auto& sr = rows_[n_ + r];
  // New non-zeros right of p in row p (from row r) and in row r (from row p), (4.49).
  std::vector<int> dp_cols, dr_cols;
  auto fp = std::upper_bound(sp.begin(), sp.end(), p), fr = std::upper_bound(sr.begin(), sr.end(), p);
  std::set_difference(fr, sr.end(), fp, sp.end(), std::back_inserter(dp_cols));
  std::set_difference(fp, sp.end(), fr, sr.end(), std::back_inserter(dr_cols));
  const std::int64_t dvp = static_cast<std::int64_t>(dp_cols.size());
  auto tail = [](std::int64_t dvi, std::int64_t dvi_last) {  // (4.54) second term, integer-exact
    return (dvi - dvi_last) * 5 + (dvi - dvi_last) * (dvi - 1 + dvi_last) / 2;
  };
  std::int64_t J = static_cast<std::int64_t>(dr_cols.size());  // Delta v_r
  for (int i : col_rows_[p]) {  // rows with v_ip = 1; all others contribute nothing
    const auto& si = rows_[n_ + i];
    std::int64_t dvi, dvi_last;
    if (i == r) {
      dvi = static_cast<std::int64_t>(dr_cols.size());
      dvi_last = !dr_cols.empty() && dr_cols.back() == n_;
    } else {  // fill the new p-row entries bring into row i when it is reduced by row p later
      dvi = 0;
      dvi_last = 0;
      for (int c : dp_cols)
        if (!contains(si, c)) ++dvi, dvi_last += (c == n_);
    }
    const std::int64_t vi = count_right(si, p);
    J += dvp + (1 + vi) * dvi + tail(dvi, dvi_last);  // (4.55)
  }
  return J;
}

FlopCount ReductionStructure::apply(Step s) {
  const int p = s.p, r = s.r;
  if (p < 0 || p >= n_ || r < 0 || r >= m_ || lead(r) != p)
    throw std::logic_error("reduction step (p, r) requires the r row to lead in column p");
  const FlopCount c = cost(p, r);
  auto& sp = rows_[p];
  auto& sr = rows_[n_ + r];
  scratch_.clear();
  std::set_union(sp.begin() + 1, sp.end(), sr.begin() + 1, sr.end(), std::back_inserter(scratch_));
  // Column bookkeeping: r leaves column p, joins the columns it gains.
  auto& cp = col_rows_[p];
  cp.erase(std::find(cp.begin(), cp.end(), r));
  {
    auto old = sr.begin() + 1;
    for (int col : scratch_) {
      while (old != sr.end() && *old < col) ++old;
      if (old == sr.end() || *old != col) col_rows_[col].push_back(r);
    }
  }
  sr = scratch_;
  sp.resize(1);
  sp.insert(sp.end(), scratch_.begin(), scratch_.end());
  if (lead(r) >= n_) --pending_;
  return c;
}

}  // namespace dyadic::lsq
