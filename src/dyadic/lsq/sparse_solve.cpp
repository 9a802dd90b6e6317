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

// Loads r row i (row i of A: its entries, b_i, D1_i, eps_i) and p row k (-z_d, D0) into the
// layout (4.61).
inline void load_r_row(const Plan& plan, const ProblemValues& v, Workspace& ws, int i) {
  double* B = ws.values.data();
  const int* a_slot = plan.a_slot.data();
  double big = 0.0;
  if (plan.b_slot[i] >= 0) B[plan.b_slot[i]] = v.b[i], big = std::abs(v.b[i]);
  for (int e = plan.a_row_start[i]; e < plan.a_row_start[i + 1]; ++e) B[a_slot[e]] = v.a[e], big = std::max(big, std::abs(v.a[e]));
  ws.weights[plan.n + i] = v.d1[i];
  ws.threshold[i] = pivot_threshold(v.d1[i], big);
}

inline void load_p_row(const Plan& plan, const ProblemValues& v, Workspace& ws, int k) {
  const int orig = plan.perm[k];
  if (plan.zd_slot[k] >= 0) ws.values[plan.zd_slot[k]] = -v.zd[orig];
  ws.weights[k] = v.d0[orig];
}

// Loads B = [[E, -z_d], [A, b]] and D = diag(D0, D1) into the layout (4.61). The other slots are
// structural zeros, written first by the step that fills them (Plan::program).
void load(const Plan& plan, const ProblemValues& v, Workspace& ws) {
  for (int i = 0; i < plan.m; ++i) load_r_row(plan, v, ws, i);
  for (int k = 0; k < plan.n; ++k) load_p_row(plan, v, ws, k);
}

// Keeps the tail rows (Plan::tail_rows) as they are now, before the first tail step, and puts
// them back.
void save_checkpoint(const Plan& plan, Workspace& ws) {
  const double* B = ws.values.data();
  double* out = ws.tail_values.data();
  for (size_t k = 0; k < plan.tail_ranges.size(); k += 2)
    for (int e = plan.tail_ranges[k], end = plan.tail_ranges[k + 1]; e < end; ++e) *out++ = B[e];
  for (size_t j = 0; j < plan.tail_rows.size(); ++j) ws.tail_weights[j] = ws.weights[plan.tail_rows[j]];
  for (size_t j = 0; j < plan.tail_r.size(); ++j) ws.tail_threshold[j] = ws.threshold[plan.tail_r[j]];
  ws.checkpoint_for = plan.program.data();
}

void restore_checkpoint(const Plan& plan, Workspace& ws) {
  double* B = ws.values.data();
  const double* in = ws.tail_values.data();
  for (size_t k = 0; k < plan.tail_ranges.size(); k += 2)
    for (int e = plan.tail_ranges[k], end = plan.tail_ranges[k + 1]; e < end; ++e) B[e] = *in++;
  for (size_t j = 0; j < plan.tail_rows.size(); ++j) ws.weights[plan.tail_rows[j]] = ws.tail_weights[j];
  for (size_t j = 0; j < plan.tail_r.size(); ++j) ws.threshold[plan.tail_r[j]] = ws.tail_threshold[j];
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
  const int* tail = prog + plan.tail_program;
  const bool keep = !plan.changes.empty() && ws.keep_checkpoint;
  for (const int *h = prog, *end = prog + plan.program.size(); h != end;) {
    if (h == tail) {
      ws.tail_replay = static_cast<int>(ws.steps.size());
      if (keep) save_checkpoint(plan, ws);
    }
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
  if (tail == prog + plan.program.size()) {
    ws.tail_replay = static_cast<int>(ws.steps.size());
    if (keep) save_checkpoint(plan, ws);
  }
  std::sort(ws.spent.begin(), ws.spent.end());
  ws.spent.erase(std::unique(ws.spent.begin(), ws.spent.end()), ws.spent.end());
}

// Back substitution (4.30), (4.71): z_k = z~_d,k - sum_j u_kj z_j; returns min J (4.29).
double finish(const Plan& plan, Workspace& ws, std::span<double> z) {
  const int n = plan.n, m = plan.m;
  const double* B = ws.values.data();
  const double* d = ws.weights.data();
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

}  // namespace

double solve(const Plan& plan, const ProblemValues& v, Workspace& ws, std::span<double> z) {
  const int n = plan.n, m = plan.m;
  load(plan, v, ws);
  ws.checkpoint_for = nullptr;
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
    const int* s = ws.steps.data();
    for (const int* e = s + ws.tail_replay; s != e; ++s) reduction_step(prog + *s, B, d, eps, n);
    if (!plan.changes.empty() && ws.keep_checkpoint) save_checkpoint(plan, ws);
    for (const int* e = ws.steps.data() + ws.steps.size(); s != e; ++s) reduction_step(prog + *s, B, d, eps, n);
    for (int r : ws.spent) replay = replay && d[r] == 0.0;
    if (!replay) load(plan, v, ws);
  }
  if (!replay) run_and_record(plan, ws);
  return finish(plan, ws, z);
}

double resolve_tail(const Plan& plan, const ProblemValues& v, Workspace& ws, std::span<double> z) {
  if (ws.checkpoint_for != plan.program.data()) return solve(plan, v, ws, z);
  restore_checkpoint(plan, ws);
  for (int i : plan.reload_r) load_r_row(plan, v, ws, i);
  for (int k : plan.reload_p) load_p_row(plan, v, ws, k);
  // Every tail step, as run_and_record runs them (a step on a row of weight 0 idles and zeroes the
  // p row's fill), without recording: the replay record stays that of the first solve.
  double* B = ws.values.data();
  double* d = ws.weights.data();
  double* eps = ws.threshold.data();
  const int* prog = plan.program.data();
  for (const int *h = prog + plan.tail_program, *end = prog + plan.program.size(); h != end;) {
    if (d[h[2]] == 0.0) {
      const int* q = h + 6 + 2 * (h[3] + h[4]);
      h = q + 2 * h[5];
      for (; q != h; q += 2) B[q[0]] = 0.0;
    } else {
      h = reduction_step(h, B, d, eps, plan.n);
    }
  }
  return finish(plan, ws, z);
}

}  // namespace dyadic::lsq
