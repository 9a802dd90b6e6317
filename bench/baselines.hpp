// Baseline solvers for the weighted least-squares problem of dyadic/lsq/problem.hpp, for the
// benchmarks and the accuracy report (docs/benchmarks.md):
//
//   normal equations  (D0 + A^T D1 A) z = D0 z_d - A^T D1 b   (Eigen dense LDLT, Eigen
//                     SimplicialLDLT, CHOLMOD simplicial LDL'),
//   orthogonal        [sqrt(D0); sqrt(D1) A] z = [sqrt(D0) z_d; -sqrt(D1) b] by SuiteSparseQR.
//
// Every solver follows the phased shape of the library: the constructor does everything that
// depends on the pattern only (normal-matrix pattern, scatter map, ordering, symbolic
// factorization); solve() takes one problem's values and does the numeric work, *including* the
// assembly of the matrix it factorizes. Objects are not copyable (they own library handles).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <memory>
#include <span>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::bench {

/// Fixed pattern of the normal matrix N = D0 + A^T D1 A: its upper triangle in CSC form (rows
/// sorted, diagonal always present), and the scatter map that accumulates A^T D1 A into it.
struct NormalPattern {
  int n = 0;
  std::vector<int> col_start;  ///< n + 1 CSC offsets
  std::vector<int> row_index;  ///< nnz(upper N) row indices, sorted within each column
  std::vector<int> diag;       ///< n: position of N(k, k)
  /// For row i of A with CSR entries s = row_start[i] .. row_start[i+1]: the positions of the
  /// products a_s a_t (s <= t, in loop order s outer, t inner) are
  /// pair_pos[pair_start[i] ..pair_start[i+1]).
  std::vector<int> pair_start;  ///< m + 1
  std::vector<int> pair_pos;
  int nnz() const { return static_cast<int>(row_index.size()); }
};

NormalPattern normal_pattern(const lsq::Pattern& pattern);

/// Writes the values of upper(N) (nnz, in NormalPattern order) and rhs = D0 z_d - A^T D1 b (n).
/// Per-solve work only: zeroing, then one multiply-add per pair of entries in a row of A.
void assemble_normal(const lsq::Pattern& pattern, const NormalPattern& np, const lsq::ProblemValues& v,
                     double* values, double* rhs);

/// Eigen::LDLT (dense, diagonal pivoting) of N, with N assembled densely (lower triangle) from the
/// sparse rows of A.
class EigenDenseLdlt {
 public:
  explicit EigenDenseLdlt(const lsq::Pattern& pattern);
  void solve(const lsq::ProblemValues& v, std::span<double> z);

 private:
  const lsq::Pattern& pattern_;
  Eigen::MatrixXd N_;
  Eigen::VectorXd rhs_, z_;
  Eigen::LDLT<Eigen::MatrixXd, Eigen::Lower> ldlt_;
};

/// Eigen::SimplicialLDLT (AMD ordering) on upper(N) stored in a fixed Eigen::SparseMatrix whose
/// values are overwritten per solve; analyzePattern once.
class EigenSimplicialLdlt {
 public:
  explicit EigenSimplicialLdlt(const lsq::Pattern& pattern);
  void solve(const lsq::ProblemValues& v, std::span<double> z);
  long factor_nnz() const;  ///< non-zeros of L after a factorization (diagonal excluded)

 private:
  const lsq::Pattern& pattern_;
  NormalPattern np_;
  Eigen::SparseMatrix<double> N_;
  Eigen::VectorXd rhs_, z_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt_;
};

/// CHOLMOD simplicial LDL' (Common->supernodal = CHOLMOD_SIMPLICIAL, AMD ordering): cholmod_analyze
/// once; per solve: assembly into the fixed cholmod_sparse, cholmod_factorize, cholmod_solve2 with
/// reused solution and workspace vectors (no allocation per solve after the first).
class Cholmod {
 public:
  explicit Cholmod(const lsq::Pattern& pattern);
  ~Cholmod();
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  void solve(const lsq::ProblemValues& v, std::span<double> z);
  double factor_nnz() const;  ///< Common->lnz of the analysis (diagonal included)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// SuiteSparseQR on the stacked weighted system [sqrt(D0); sqrt(D1) A] ((n + m) x n):
/// SuiteSparseQR_symbolic once; per solve: fill the stacked matrix and right-hand side,
/// SuiteSparseQR_numeric, Q^T rhs (SuiteSparseQR_qmult), R \ (E^T ...) (SuiteSparseQR_solve). The
/// last two allocate their result vectors (SPQR's API offers no reuse); freed in the same solve.
class Spqr {
 public:
  explicit Spqr(const lsq::Pattern& pattern);
  ~Spqr();
  Spqr(const Spqr&) = delete;
  Spqr& operator=(const Spqr&) = delete;
  void solve(const lsq::ProblemValues& v, std::span<double> z);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dyadic::bench
