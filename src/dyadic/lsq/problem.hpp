// The weighted least-squares problem solved by dyadic reduction (thesis 4.2.3, (4.18)-(4.20), (4.26)):
//
//   min_z  J(z) = 1/2 (z - z_d)^T D0 (z - z_d) + 1/2 (A z + b)^T D1 (A z + b),
//
// D0 (n x n) and D1 (m x m) diagonal and >= 0, D0 possibly singular, A sparse (m x n).
// The *pattern* (which entries of A, b and z_d may be non-zero) is fixed and is all the symbolic
// analysis sees; the *values* are supplied per solve.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace dyadic::lsq {

/// Structure of a problem: the positions of the entries of A, b and z_d that may be non-zero.
/// Immutable once built; entries of A are stored row-wise (CSR), columns sorted and unique.
class Pattern {
 public:
  Pattern() = default;

  /// Builds a pattern from coordinate lists (0-based). Duplicates are merged.
  /// b_nonzero has m entries, zd_nonzero n entries (empty vector = all structurally zero).
  /// Throws std::invalid_argument on indices out of range or wrong vector sizes.
  static Pattern from_coordinates(int m, int n, std::span<const int> rows, std::span<const int> cols,
                                  std::vector<char> b_nonzero = {}, std::vector<char> zd_nonzero = {});

  int rows() const { return m_; }  ///< m: number of implicit rows (rows of A)
  int cols() const { return n_; }  ///< n: number of unknowns
  int nnz() const { return static_cast<int>(col_.size()); }

  /// CSR of A: entries of row i are col_index()[row_start()[i] .. row_start()[i+1]).
  std::span<const int> row_start() const { return row_start_; }
  std::span<const int> col_index() const { return col_; }
  /// Position in the value array of entry (i, j), or -1 if (i, j) is not in the pattern.
  int find(int i, int j) const;

  /// The same A and b structure (same entry order) with other z_d flags (n entries).
  Pattern with_zd_nonzero(std::vector<char> zd_nonzero) const;

  std::span<const char> b_nonzero() const { return b_nz_; }    ///< m flags
  std::span<const char> zd_nonzero() const { return zd_nz_; }  ///< n flags

 private:
  int m_ = 0, n_ = 0;
  std::vector<int> row_start_{0};
  std::vector<int> col_;
  std::vector<char> b_nz_, zd_nz_;
};

/// Values of one problem instance, laid out for a Pattern. Non-owning views.
/// a: nnz values in pattern (CSR) order; b, d1: m; zd, d0: n.
/// Entries of b or z_d outside the pattern are ignored (they are structural zeros).
struct ProblemValues {
  std::span<const double> a, b, d1, zd, d0;
};

/// Owning storage for ProblemValues (tests, CLI, benchmarks).
struct ProblemData {
  std::vector<double> a, b, d1, zd, d0;
  ProblemValues view() const { return {a, b, d1, zd, d0}; }
};

/// Row i of A z + b at z (b_i taken only where the pattern has it). a: nnz values, b: m.
double row_residual(const Pattern& pattern, std::span<const double> a, std::span<const double> b,
                    std::span<const double> z, int i);

/// Objective J(z) of (4.18) evaluated directly at z (1/2 factors included).
double objective(const Pattern& pattern, const ProblemValues& v, std::span<const double> z);

/// Checks sizes and that weights are finite and >= 0 and all values finite.
/// Returns an empty string when valid, else a description of the first problem found.
std::string validate(const Pattern& pattern, const ProblemValues& v);

}  // namespace dyadic::lsq
