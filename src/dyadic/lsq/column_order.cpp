#include "dyadic/lsq/column_order.hpp"

#include <amd.h>
#include <ccolamd.h>
#include <colamd.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace dyadic::lsq {

const char* to_string(ColumnOrder o) {
  switch (o) {
    case ColumnOrder::natural: return "natural";
    case ColumnOrder::colamd: return "colamd";
    case ColumnOrder::amd: return "amd";
    case ColumnOrder::ccolamd: return "ccolamd";
  }
  return "?";
}

namespace {

// COLAMD, or with `cmember` (constraint set per column) CCOLAMD: set 0 first, then set 1.
std::vector<int> colamd_ordering(const Pattern& pat, std::vector<int>* cmember = nullptr) {
  const int m = pat.rows(), n = pat.cols(), nnz = pat.nnz();
  // COLAMD takes A column-wise (row indices per column) in a workspace of its recommended size.
  std::vector<int> col_start(n + 1, 0);
  for (int c : pat.col_index()) ++col_start[c + 1];
  std::partial_sum(col_start.begin(), col_start.end(), col_start.begin());
  const size_t alen = cmember ? ccolamd_recommended(nnz, m, n) : colamd_recommended(nnz, m, n);
  std::vector<int> Ai(std::max<size_t>(alen, 1)), next(col_start.begin(), col_start.end() - 1);
  for (int i = 0; i < m; ++i)
    for (int e = pat.row_start()[i]; e < pat.row_start()[i + 1]; ++e) Ai[next[pat.col_index()[e]]++] = i;
  std::vector<int> p(col_start);
  if (cmember) {
    double knobs[CCOLAMD_KNOBS];
    int stats[CCOLAMD_STATS];
    ccolamd_set_defaults(knobs);
    if (!ccolamd(m, n, static_cast<int>(alen), Ai.data(), p.data(), knobs, stats, cmember->data()))
      throw std::runtime_error("ccolamd failed");
  } else {
    double knobs[COLAMD_KNOBS];
    int stats[COLAMD_STATS];
    colamd_set_defaults(knobs);
    if (!colamd(m, n, static_cast<int>(alen), Ai.data(), p.data(), knobs, stats))
      throw std::runtime_error("colamd failed");
  }
  p.resize(n);
  return p;
}

std::vector<int> amd_ordering(const Pattern& pat) {
  const int n = pat.cols();
  // Pattern of A^T A (without the diagonal): unknowns sharing a row are coupled.
  std::vector<std::vector<int>> adj(n);
  for (int i = 0; i < pat.rows(); ++i)
    for (int e = pat.row_start()[i]; e < pat.row_start()[i + 1]; ++e)
      for (int f = pat.row_start()[i]; f < pat.row_start()[i + 1]; ++f)
        if (e != f) adj[pat.col_index()[e]].push_back(pat.col_index()[f]);
  std::vector<int> Ap(n + 1, 0), Ai;
  for (int j = 0; j < n; ++j) {
    std::sort(adj[j].begin(), adj[j].end());
    adj[j].erase(std::unique(adj[j].begin(), adj[j].end()), adj[j].end());
    Ai.insert(Ai.end(), adj[j].begin(), adj[j].end());
    Ap[j + 1] = static_cast<int>(Ai.size());
  }
  if (Ai.empty()) Ai.push_back(0);
  std::vector<int> P(n);
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  if (::amd_order(n, Ap.data(), Ai.data(), P.data(), control, info) != AMD_OK) throw std::runtime_error("amd failed");
  return P;
}

}  // namespace

std::vector<int> column_order(const Pattern& pattern, ColumnOrder order, const std::vector<int>& last) {
  if (order == ColumnOrder::natural || pattern.cols() == 0) {
    std::vector<int> p(pattern.cols());
    std::iota(p.begin(), p.end(), 0);
    return p;
  }
  if (order == ColumnOrder::ccolamd) {
    std::vector<int> cmember(pattern.cols(), 0);
    for (int c : last) {
      if (c < 0 || c >= pattern.cols()) throw std::invalid_argument("column order: unknown out of range");
      cmember[c] = 1;
    }
    return colamd_ordering(pattern, &cmember);
  }
  return order == ColumnOrder::colamd ? colamd_ordering(pattern) : amd_ordering(pattern);
}

}  // namespace dyadic::lsq
