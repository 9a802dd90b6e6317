#include "dyadic/lsq/sparse_solve.hpp"

#include <algorithm>
#include <cmath>

#include "dyadic/lsq/dense_reduction.hpp"

namespace dyadic::lsq {

double solve(const Plan& plan, const ProblemValues& v, Workspace& ws, std::span<double> z) {
  const int n = plan.n, m = plan.m;
  double* B = ws.values.data();
  double* d = ws.weights.data();
  // Load B = [[E, -z_d], [A, b]] and D = diag(D0, D1) into the layout (4.61). The other slots are
  // structural zeros, written first by the step that fills them (Plan::program).
  for (size_t e = 0; e < plan.a_slot.size(); ++e) B[plan.a_slot[e]] = v.a[e];
  double* eps = ws.threshold.data();
  for (int i = 0; i < m; ++i) {
    double big = 0.0;
    if (plan.b_slot[i] >= 0) B[plan.b_slot[i]] = v.b[i], big = std::abs(v.b[i]);
    for (int e = plan.a_row_start[i]; e < plan.a_row_start[i + 1]; ++e) big = std::max(big, std::abs(v.a[e]));
    d[n + i] = v.d1[i];
    eps[i] = pivot_threshold(v.d1[i], big);
  }
  for (int k = 0; k < n; ++k) {
    const int orig = plan.perm[k];
    if (plan.zd_slot[k] >= 0) B[plan.zd_slot[k]] = -v.zd[orig];
    d[k] = v.d0[orig];
  }
  // Reduction steps (4.36)-(4.38) with the indices of (4.62)-(4.64).
  const int* pc = plan.program.data();
  const size_t nsteps = plan.steps.size();
  for (size_t s = 0; s < nsteps; ++s) {
    const int rp = pc[0], p = pc[1], r = pc[2], n_both = pc[3], n_rfill = pc[4], n_pfill = pc[5];
    const int* pairs = pc + 6;
    pc = pairs + 2 * (n_both + n_rfill + n_pfill);
    const double dp = d[p], dr = d[r];
    if (dr == 0.0) {
      // A row of weight zero (released by D1 = 0, or spent on a pivot of weight zero, c = 0
      // below) would give c = 1, kr = 0: the p row stays as it is, only its fill is zeroed. The r
      // row keeps weight 0 for good, so its values are never needed.
      for (const int* q = pairs + 2 * (n_both + n_rfill); q != pc; q += 2) B[q[0]] = 0.0;
      continue;
    }
    const double brp = B[rp];
    const double t = dr * brp;
    const double dp_new = dp + t * brp;  // (4.36)
    double c = 1.0, kr = 0.0;
    if (dp_new > eps[r - n]) {
      c = dp / dp_new;
      kr = t / dp_new;
    }
    d[r] = c * dr;
    d[p] = dp_new;
    const int* q = pairs;
    for (const int* e = q + 2 * n_both; q != e; q += 2) {  // (4.37), (4.38) fused on the p row's columns
      const double ro = B[q[1]], po = B[q[0]];
      B[q[1]] = ro - brp * po;
      B[q[0]] = c * po + kr * ro;
    }
    for (const int* e = q + 2 * n_rfill; q != e; q += 2) {  // the same where the r row is filled (b_rj = 0)
      const double po = B[q[0]];
      B[q[1]] = -brp * po;
      B[q[0]] = c * po;
    }
    for (; q != pc; q += 2) B[q[0]] = kr * B[q[1]];  // (4.38) where the p row is filled
  }
  // Back substitution (4.30), (4.71): z_k = z~_d,k - sum_j u_kj z_j.
  double* zp = ws.z.data();
  for (int k = n - 1; k >= 0; --k) {
    const int first = plan.row_start[k], last = plan.row_start[k + 1];
    const int end = plan.last_slot[k] >= 0 ? last - 1 : last;
    double zk = plan.last_slot[k] >= 0 ? -B[last - 1] : 0.0;
    for (int e = first; e < end; ++e) zk -= B[e] * zp[plan.slot_col[e]];
    zp[k] = zk;
  }
  for (int k = 0; k < n; ++k) z[plan.perm[k]] = zp[k];
  double J = 0.0;  // (4.29)
  for (int i = n; i < n + m; ++i)
    if (plan.last_slot[i] >= 0 && d[i] != 0.0) J += d[i] * B[plan.last_slot[i]] * B[plan.last_slot[i]];
  return 0.5 * J;
}

}  // namespace dyadic::lsq
