// Numeric phase: runs a Plan's sparse program (4.3.4) on one problem's values. No allocation:
// everything lives in a Workspace made once per plan.
#pragma once

#include <span>
#include <vector>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/problem.hpp"

namespace dyadic::lsq {

/// Per-solve scratch of a Plan: the value array B~*, the weights d~ and the permuted solution.
struct Workspace {
  explicit Workspace(const Plan& plan)
      : values(plan.num_slots),
        weights(plan.n + plan.m),
        threshold(plan.m),
        z(plan.n),
        zero_weight(plan.n + plan.m),
        tail_values(plan.tail_slots),
        tail_weights(plan.tail_rows.size()),
        tail_threshold(plan.tail_r.size()) {
    steps.reserve(plan.steps.size()), zeroed.reserve(plan.num_slots), spent.reserve(plan.steps.size());
  }
  std::vector<double> values;   ///< B~* (num_slots)
  std::vector<double> weights;  ///< d~ of the p rows (n) then the r rows (m)
  std::vector<double> threshold;  ///< eps_r of the epsilon rule per r row (m), see pivot_threshold
  std::vector<double> z;        ///< solution in permuted order (n)
  // The steps that did work in the last solve that ran the whole program, with the weights that
  // were zero then (sparse_solve.cpp): solves with zeros in the same places replay only those.
  // Capacity reserved here: no allocation in a solve.
  const int* specialised_for = nullptr;  ///< Plan::program.data() of the plan recorded
  std::vector<char> zero_weight;  ///< per row of B (D0, then D1): its weight was 0
  std::vector<int> steps;         ///< offsets in Plan::program of the steps that did work
  std::vector<int> zeroed;        ///< p-row slots filled by idle steps (set to 0)
  std::vector<int> spent;         ///< rows that idled: their weight must still be 0 at the end
  int tail_replay = 0;            ///< index in `steps` of the first tail step (Plan::tail_step)
  // The checkpoint of a plan with a tail: Plan::tail_rows as they were before the first tail step
  // of the last solve (slots, weights, thresholds of the r rows), where resolve_tail restarts.
  // Keeping it costs a copy per solve; the caller may skip it when it expects no re-solve.
  bool keep_checkpoint = true;
  const int* checkpoint_for = nullptr;  ///< Plan::program.data() of the last solve, if it kept one
  std::vector<double> tail_values, tail_weights, tail_threshold;
};

/// Solves the problem of `values` (laid out for the pattern the plan was made from) by the plan's
/// sparse dyadic reduction: z (n, original order) and the minimum of J (4.29).
/// Sizes are the caller's responsibility (validate() checks them outside the hot path).
double solve(const Plan& plan, const ProblemValues& values, Workspace& ws, std::span<double> z);

/// The same as solve(plan, values, ws, z) — z and J bit for bit — for values that differ from
/// those of the last solve in this workspace only in the rows the plan's tail was made for
/// (AnalyzeOptions::tail_unknowns, tail_rows): restarts from that solve's checkpoint, reloads the
/// marked rows and runs the tail steps only (docs/solver.md "Re-solving the tail"). Without a
/// checkpoint (no tail in the plan, no solve before, or Workspace::keep_checkpoint off) it is
/// solve(). Leaves the replay record
/// of `ws` (Workspace::steps) as the last solve made it, and the checkpoint too: several
/// re-solves may follow one solve. No allocation.
double resolve_tail(const Plan& plan, const ProblemValues& values, Workspace& ws, std::span<double> z);

}  // namespace dyadic::lsq
