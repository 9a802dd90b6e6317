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
      : values(plan.num_slots), weights(plan.n + plan.m), threshold(plan.m), z(plan.n), zero_weight(plan.n + plan.m) {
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
};

/// Solves the problem of `values` (laid out for the pattern the plan was made from) by the plan's
/// sparse dyadic reduction: z (n, original order) and the minimum of J (4.29).
/// Sizes are the caller's responsibility (validate() checks them outside the hot path).
double solve(const Plan& plan, const ProblemValues& values, Workspace& ws, std::span<double> z);

}  // namespace dyadic::lsq
