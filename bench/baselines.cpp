#include "baselines.hpp"

#include <SuiteSparseQR.hpp>
#include <algorithm>
#include <cholmod.h>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dyadic::bench {

// ---------------------------------------------------------------------------------------------
// Normal-matrix pattern and assembly

NormalPattern normal_pattern(const lsq::Pattern& pattern) {
  const int n = pattern.cols(), m = pattern.rows();
  const auto rs = pattern.row_start();
  const auto col = pattern.col_index();
  std::vector<std::vector<int>> rows_of(n);  // rows r <= c of column c of upper(N)
  for (int k = 0; k < n; ++k) rows_of[k].push_back(k);
  for (int i = 0; i < m; ++i)
    for (int s = rs[i]; s < rs[i + 1]; ++s)
      for (int t = s + 1; t < rs[i + 1]; ++t) rows_of[col[t]].push_back(col[s]);  // col[s] < col[t]
  NormalPattern np;
  np.n = n;
  np.col_start.assign(n + 1, 0);
  for (int c = 0; c < n; ++c) {
    auto& r = rows_of[c];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    np.col_start[c + 1] = np.col_start[c] + static_cast<int>(r.size());
    np.row_index.insert(np.row_index.end(), r.begin(), r.end());
  }
  auto position = [&](int r, int c) {
    const auto first = np.row_index.begin() + np.col_start[c], last = np.row_index.begin() + np.col_start[c + 1];
    return static_cast<int>(std::lower_bound(first, last, r) - np.row_index.begin());
  };
  np.diag.resize(n);
  for (int k = 0; k < n; ++k) np.diag[k] = position(k, k);
  np.pair_start.assign(m + 1, 0);
  for (int i = 0; i < m; ++i) {
    for (int s = rs[i]; s < rs[i + 1]; ++s)
      for (int t = s; t < rs[i + 1]; ++t) np.pair_pos.push_back(position(col[s], col[t]));
    np.pair_start[i + 1] = static_cast<int>(np.pair_pos.size());
  }
  return np;
}

void assemble_normal(const lsq::Pattern& pattern, const NormalPattern& np, const lsq::ProblemValues& v,
                     double* values, double* rhs) {
  const int n = pattern.cols(), m = pattern.rows();
  const int* rs = pattern.row_start().data();
  const int* col = pattern.col_index().data();
  const char* b_nz = pattern.b_nonzero().data();
  const char* zd_nz = pattern.zd_nonzero().data();
  std::fill(values, values + np.nnz(), 0.0);
  for (int k = 0; k < n; ++k) {
    values[np.diag[k]] = v.d0[k];
    rhs[k] = zd_nz[k] ? v.d0[k] * v.zd[k] : 0.0;
  }
  const int* pos = np.pair_pos.data();
  const double* a = v.a.data();
  for (int i = 0; i < m; ++i) {
    const double d = v.d1[i];
    for (int s = rs[i]; s < rs[i + 1]; ++s) {
      const double ds = d * a[s];
      for (int t = s; t < rs[i + 1]; ++t) values[*pos++] += ds * a[t];
    }
    if (b_nz[i]) {
      const double db = d * v.b[i];
      for (int s = rs[i]; s < rs[i + 1]; ++s) rhs[col[s]] -= a[s] * db;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Eigen dense LDLT

EigenDenseLdlt::EigenDenseLdlt(const lsq::Pattern& pattern)
    : pattern_(pattern),
      N_(pattern.cols(), pattern.cols()),
      rhs_(pattern.cols()),
      z_(pattern.cols()),
      ldlt_(pattern.cols()) {}

void EigenDenseLdlt::solve(const lsq::ProblemValues& v, std::span<double> z) {
  const int n = pattern_.cols(), m = pattern_.rows();
  const auto rs = pattern_.row_start();
  const auto col = pattern_.col_index();
  const auto b_nz = pattern_.b_nonzero();
  const auto zd_nz = pattern_.zd_nonzero();
  N_.setZero();
  for (int k = 0; k < n; ++k) {
    N_(k, k) = v.d0[k];
    rhs_[k] = zd_nz[k] ? v.d0[k] * v.zd[k] : 0.0;
  }
  for (int i = 0; i < m; ++i) {
    const double d = v.d1[i];
    for (int s = rs[i]; s < rs[i + 1]; ++s) {
      const double ds = d * v.a[s];
      for (int t = s; t < rs[i + 1]; ++t) N_(col[t], col[s]) += ds * v.a[t];  // lower: col[t] >= col[s]
    }
    if (b_nz[i])
      for (int s = rs[i]; s < rs[i + 1]; ++s) rhs_[col[s]] -= v.a[s] * d * v.b[i];
  }
  ldlt_.compute(N_);
  z_.noalias() = ldlt_.solve(rhs_);
  std::copy(z_.data(), z_.data() + n, z.begin());
}

// ---------------------------------------------------------------------------------------------
// Eigen SimplicialLDLT

EigenSimplicialLdlt::EigenSimplicialLdlt(const lsq::Pattern& pattern)
    : pattern_(pattern), np_(normal_pattern(pattern)), rhs_(pattern.cols()), z_(pattern.cols()) {
  const int n = pattern.cols();
  std::vector<Eigen::Triplet<double>> entries;
  for (int c = 0; c < n; ++c)
    for (int p = np_.col_start[c]; p < np_.col_start[c + 1]; ++p) entries.emplace_back(np_.row_index[p], c, 1.0);
  N_.resize(n, n);
  N_.setFromTriplets(entries.begin(), entries.end());
  N_.makeCompressed();
  // The scatter map addresses N_.valuePtr() directly: the storage must be exactly ours.
  if (N_.nonZeros() != np_.nnz() || !std::equal(np_.col_start.begin(), np_.col_start.end(), N_.outerIndexPtr()) ||
      !std::equal(np_.row_index.begin(), np_.row_index.end(), N_.innerIndexPtr()))
    throw std::logic_error("EigenSimplicialLdlt: Eigen's storage differs from the normal pattern");
  ldlt_.analyzePattern(N_);
}

void EigenSimplicialLdlt::solve(const lsq::ProblemValues& v, std::span<double> z) {
  assemble_normal(pattern_, np_, v, N_.valuePtr(), rhs_.data());
  ldlt_.factorize(N_);
  z_.noalias() = ldlt_.solve(rhs_);
  std::copy(z_.data(), z_.data() + pattern_.cols(), z.begin());
}

long EigenSimplicialLdlt::factor_nnz() const { return static_cast<long>(ldlt_.matrixL().nestedExpression().nonZeros()); }

// ---------------------------------------------------------------------------------------------
// CHOLMOD simplicial LDL'

struct Cholmod::Impl {
  const lsq::Pattern& pattern;
  NormalPattern np;
  cholmod_common c;
  cholmod_sparse* N = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;

  explicit Impl(const lsq::Pattern& p) : pattern(p), np(normal_pattern(p)) {
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SIMPLICIAL;
    c.final_ll = 0;  // keep LDL'
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_AMD;
    c.postorder = 1;
    const int n = p.cols();
    N = cholmod_allocate_sparse(n, n, np.nnz(), /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL, &c);
    B = cholmod_zeros(n, 1, CHOLMOD_REAL, &c);
    if (!N || !B) throw std::runtime_error("CHOLMOD: allocation failed");
    std::copy(np.col_start.begin(), np.col_start.end(), static_cast<int*>(N->p));
    std::copy(np.row_index.begin(), np.row_index.end(), static_cast<int*>(N->i));
    L = cholmod_analyze(N, &c);
    if (!L || c.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD: cholmod_analyze failed");
  }
  ~Impl() {
    cholmod_free_factor(&L, &c);
    cholmod_free_sparse(&N, &c);
    for (auto** d : {&B, &X, &Y, &E}) cholmod_free_dense(d, &c);
    cholmod_finish(&c);
  }
};

Cholmod::Cholmod(const lsq::Pattern& pattern) : impl_(std::make_unique<Impl>(pattern)) {}
Cholmod::~Cholmod() = default;

void Cholmod::solve(const lsq::ProblemValues& v, std::span<double> z) {
  Impl& s = *impl_;
  assemble_normal(s.pattern, s.np, v, static_cast<double*>(s.N->x), static_cast<double*>(s.B->x));
  cholmod_factorize(s.N, s.L, &s.c);
  cholmod_solve2(CHOLMOD_A, s.L, s.B, nullptr, &s.X, nullptr, &s.Y, &s.E, &s.c);
  const double* x = static_cast<const double*>(s.X->x);
  std::copy(x, x + s.pattern.cols(), z.begin());
}

double Cholmod::factor_nnz() const { return impl_->c.lnz; }

// ---------------------------------------------------------------------------------------------
// SuiteSparseQR

struct Spqr::Impl {
  using Long = SuiteSparse_long;
  const lsq::Pattern& pattern;
  cholmod_common c;
  cholmod_sparse* K = nullptr;  ///< [sqrt(D0); sqrt(D1) A], (n + m) x n, CSC
  cholmod_dense* B = nullptr;   ///< [sqrt(D0) z_d; -sqrt(D1) b]
  SuiteSparseQR_factorization<double>* QR = nullptr;
  std::vector<Long> diag_pos;  ///< n: position of sqrt(d0_j) in K
  std::vector<Long> a_pos;     ///< nnz: position of entry e (CSR order) of A in K
  std::vector<double> sqrt_d1;

  explicit Impl(const lsq::Pattern& p) : pattern(p), sqrt_d1(p.rows()) {
    cholmod_l_start(&c);
    const int n = p.cols(), m = p.rows(), nnz = p.nnz();
    const auto rs = p.row_start();
    const auto col = p.col_index();
    K = cholmod_l_allocate_sparse(n + m, n, n + nnz, 1, 1, 0, CHOLMOD_REAL, &c);
    B = cholmod_l_zeros(n + m, 1, CHOLMOD_REAL, &c);
    if (!K || !B) throw std::runtime_error("SPQR: allocation failed");
    Long* Kp = static_cast<Long*>(K->p);
    Long* Ki = static_cast<Long*>(K->i);
    std::vector<Long> count(n, 1);  // the D0 row of every column
    for (int e = 0; e < nnz; ++e) ++count[col[e]];
    Kp[0] = 0;
    for (int j = 0; j < n; ++j) Kp[j + 1] = Kp[j] + count[j];
    std::vector<Long> next(Kp, Kp + n);
    diag_pos.resize(n);
    for (int j = 0; j < n; ++j) diag_pos[j] = next[j], Ki[next[j]++] = j;
    a_pos.resize(nnz);
    for (int i = 0; i < m; ++i)  // rows ascending: row indices stay sorted in every column
      for (int e = rs[i]; e < rs[i + 1]; ++e) a_pos[e] = next[col[e]], Ki[next[col[e]]++] = n + i;
    std::fill(static_cast<double*>(K->x), static_cast<double*>(K->x) + n + nnz, 1.0);
    QR = SuiteSparseQR_symbolic<double>(SPQR_ORDERING_DEFAULT, /*allow_tol=*/0, K, &c);
    if (!QR) throw std::runtime_error("SPQR: SuiteSparseQR_symbolic failed");
  }
  ~Impl() {
    SuiteSparseQR_free<double>(&QR, &c);
    cholmod_l_free_sparse(&K, &c);
    cholmod_l_free_dense(&B, &c);
    cholmod_l_finish(&c);
  }
};

Spqr::Spqr(const lsq::Pattern& pattern) : impl_(std::make_unique<Impl>(pattern)) {}
Spqr::~Spqr() = default;

void Spqr::solve(const lsq::ProblemValues& v, std::span<double> z) {
  Impl& s = *impl_;
  const int n = s.pattern.cols(), m = s.pattern.rows();
  const auto zd_nz = s.pattern.zd_nonzero();
  const auto b_nz = s.pattern.b_nonzero();
  double* Kx = static_cast<double*>(s.K->x);
  double* Bx = static_cast<double*>(s.B->x);
  for (int j = 0; j < n; ++j) {
    const double w = std::sqrt(v.d0[j]);
    Kx[s.diag_pos[j]] = w;
    Bx[j] = zd_nz[j] ? w * v.zd[j] : 0.0;
  }
  for (int i = 0; i < m; ++i) {
    s.sqrt_d1[i] = std::sqrt(v.d1[i]);
    Bx[n + i] = b_nz[i] ? -s.sqrt_d1[i] * v.b[i] : 0.0;
  }
  const auto rs = s.pattern.row_start();
  for (int i = 0; i < m; ++i)
    for (int e = rs[i]; e < rs[i + 1]; ++e) Kx[s.a_pos[e]] = s.sqrt_d1[i] * v.a[e];
  SuiteSparseQR_numeric<double>(SPQR_DEFAULT_TOL, s.K, s.QR, &s.c);
  cholmod_dense* Y = SuiteSparseQR_qmult<double>(SPQR_QTX, s.QR, s.B, &s.c);
  cholmod_dense* X = SuiteSparseQR_solve<double>(SPQR_RETX_EQUALS_B, s.QR, Y, &s.c);
  if (X) {
    const double* x = static_cast<const double*>(X->x);
    std::copy(x, x + n, z.begin());
  } else {
    std::fill(z.begin(), z.end(), std::nan(""));
  }
  cholmod_l_free_dense(&X, &s.c);
  cholmod_l_free_dense(&Y, &s.c);
}

}  // namespace dyadic::bench
