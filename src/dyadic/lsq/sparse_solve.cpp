#include "dyadic/lsq/sparse_solve.hpp"

#include <algorithm>
#include <cmath>

#include "dyadic/lsq/dense_reduction.hpp"

namespace dyadic::lsq {

namespace {

// One reduction step (4.36)-(4.38) of the program at h (Plan::program) with the indices of
// (4.62)-(4.64). Returns the next step's header.
inline const int* reduction_step(const int* h, double* B, double* d, double* eps, int n) {
  const int rp = h[0], p = h[1], r = h[2], n_both = h[3], n_rfill = h[4], n_pfill = h[5];
  const int* q = h + 6;
  const int* next = q + 2 * (n_both + n_rfill + n_pfill);
  const double brp = B[rp];
  const double dp = d[p], dr = d[r];
  const double t = dr * brp;
  const double dp_new = dp + t * brp;  // (4.36)
  double c = 1.0, kr = 0.0;
  if (dp_new > eps[r - n]) {
    c = dp / dp_new;
    kr = t / dp_new;
  }
  d[r] = c * dr;
  d[p] = dp_new;
  eps[r - n] = follow_weight(eps[r - n], c);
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
  for (; q != next; q += 2) B[q[0]] = kr * B[q[1]];  // (4.38) where the p row is filled
  return next;
}

// Loads B = [[E, -z_d], [A, b]] and D = diag(D0, D1) into the layout (4.61). The other slots are
// structural zeros, written first by the step that fills them (Plan::program).
void load(const Plan& plan, const ProblemValues& v, Workspace& ws) {
  const int n = plan.n, m = plan.m;
  double* B = ws.values.data();
  double* d = ws.weights.data();
  double* eps = ws.threshold.data();
  const int* a_slot = plan.a_slot.data();
  for (int i = 0; i < m; ++i) {
    double big = 0.0;
    if (plan.b_slot[i] >= 0) B[plan.b_slot[i]] = v.b[i], big = std::abs(v.b[i]);
    for (int e = plan.a_row_start[i]; e < plan.a_row_start[i + 1]; ++e) B[a_slot[e]] = v.a[e], big = std::max(big, std::abs(v.a[e]));
    d[n + i] = v.d1[i];
    eps[i] = pivot_threshold(v.d1[i], big);
  }
  for (int k = 0; k < n; ++k) {
    const int orig = plan.perm[k];
    if (plan.zd_slot[k] >= 0) B[plan.zd_slot[k]] = -v.zd[orig];
    d[k] = v.d0[orig];
  }
}

// The whole program, step by step, recording which steps did work. A step on a row of weight
// zero gives c = 1, kr = 0: the p row stays as it is (only its fill is zeroed), so it is skipped.
// Such rows come from D1 = 0 (released rows) and from pivots of weight zero (D0 = 0 in forward
// dynamics: an exact row determines the unknown, c = 0 spends the row); a row of weight zero
// keeps it for good, and its values are never needed again (not in J either).
void run_and_record(const Plan& plan, Workspace& ws) {
  double* B = ws.values.data();
  double* d = ws.weights.data();
  double* eps = ws.threshold.data();
  ws.specialised_for = plan.program.data();
  ws.steps.clear(), ws.zeroed.clear(), ws.spent.clear();
  for (int i = 0; i < plan.n + plan.m; ++i) ws.zero_weight[i] = d[i] == 0.0;
  const int* prog = plan.program.data();
  for (const int *h = prog, *end = prog + plan.program.size(); h != end;) {
    const int r = h[2];
    if (d[r] == 0.0) {
      const int* q = h + 6 + 2 * (h[3] + h[4]);
      h = q + 2 * h[5];
      for (; q != h; q += 2) B[q[0]] = 0.0, ws.zeroed.push_back(q[0]);
      if (ws.spent.empty() || ws.spent.back() != r) ws.spent.push_back(r);
    } else {
      ws.steps.push_back(static_cast<int>(h - prog));
      h = reduction_step(h, B, d, eps, plan.n);
    }
  }
  std::sort(ws.spent.begin(), ws.spent.end());
  ws.spent.erase(std::unique(ws.spent.begin(), ws.spent.end()), ws.spent.end());
}

}  // namespace

double solve(const Plan& plan, const ProblemValues& v, Workspace& ws, std::span<double> z) {
  const int n = plan.n, m = plan.m;
  load(plan, v, ws);
  double* B = ws.values.data();
  double* d = ws.weights.data();
  // Reduction (4.36)-(4.38). The steps that did work in the last recorded run do it again if the
  // weights are zero where they were then (nothing else decides which steps idle) — unless the
  // epsilon rule turned out differently: a row that idled must still have weight 0 at the end
  // (steps on it after the first idle one are skipped, so its weight is that of then).
  bool replay = ws.specialised_for == plan.program.data();
  for (int i = 0; i < n + m && replay; ++i) replay = (d[i] == 0.0) == (ws.zero_weight[i] != 0);
  if (replay) {
    for (int e : ws.zeroed) B[e] = 0.0;
    const int* prog = plan.program.data();
    double* eps = ws.threshold.data();
    for (int s : ws.steps) reduction_step(prog + s, B, d, eps, n);
    for (int r : ws.spent) replay = replay && d[r] == 0.0;
    if (!replay) load(plan, v, ws);
  }
  if (!replay) run_and_record(plan, ws);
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
