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
      : values(plan.num_slots), weights(plan.n + plan.m), threshold(plan.m), z(plan.n) {}
  std::vector<double> values;   ///< B~* (num_slots)
  std::vector<double> weights;  ///< d~ of the p rows (n) then the r rows (m)
  std::vector<double> threshold;  ///< eps_r of the epsilon rule per r row (m), see pivot_threshold
  std::vector<double> z;        ///< solution in permuted order (n)
};

/// Solves the problem of `values` (laid out for the pattern the plan was made from) by the plan's
/// sparse dyadic reduction: z (n, original order) and the minimum of J (4.29).
/// Sizes are the caller's responsibility (validate() checks them outside the hot path).
double solve(const Plan& plan, const ProblemValues& values, Workspace& ws, std::span<double> z);

}  // namespace dyadic::lsq
