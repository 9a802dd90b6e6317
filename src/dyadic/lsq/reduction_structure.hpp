// Symbolic dyadic reduction: the structure of B~ = [[U, -z~_d], [0, b~]] evolving step by step
// (4.43)-(4.45), the cost of a step (Table 4.1) and the thesis' cost index J(p, r) (4.49)-(4.55).
// Works on the pattern alone; no values.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dyadic/lsq/flops.hpp"
#include "dyadic/lsq/problem.hpp"

namespace dyadic::lsq {

/// One reduction step: p row p (0..n-1, column index after permutation) and r row r (0..m-1, row of A).
struct Step {
  int p = 0, r = 0;
  friend bool operator==(const Step&, const Step&) = default;
};

class ReductionStructure {
 public:
  /// perm[k] = original unknown placed at column k (empty = identity).
  ReductionStructure(const Pattern& pattern, std::span<const int> perm = {});

  int n() const { return n_; }
  int m() const { return m_; }
  /// Sorted non-zero columns of row i of B (i < n: p rows, diagonal included; i >= n: r row i - n).
  /// Column n is the last column of B (-z_d and b).
  const std::vector<int>& row(int i) const { return rows_[i]; }
  /// Leading column of r row r, or n when only the last column (or nothing) is left.
  int lead(int r) const;
  bool done() const { return pending_ == 0; }
  /// r rows whose leading column is < n.
  int pending() const { return pending_; }

  /// Table 4.1 cost of step (p, r) in the current structure.
  FlopCount cost(int p, int r) const;
  /// Cost index J(p, r) of (4.55) in the current structure.
  std::int64_t cost_index(int p, int r) const;
  /// Applies step (p, r) (requires lead(r) == p): rows p and r both get the union of their columns
  /// right of p (4.44)-(4.45), row r loses column p. Returns the Table 4.1 cost.
  FlopCount apply(Step s);
  /// r rows having a non-zero in column c (unordered).
  const std::vector<int>& rows_in_column(int c) const { return col_rows_[c]; }

 private:
  int n_ = 0, m_ = 0, pending_ = 0;
  std::vector<std::vector<int>> rows_;      // n + m sorted column lists
  std::vector<std::vector<int>> col_rows_;  // n + 1 lists of r rows (0..m-1)
  std::vector<int> scratch_;
};

}  // namespace dyadic::lsq
