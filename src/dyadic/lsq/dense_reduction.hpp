// Dense reference implementation of dyadic reduction (4.36)-(4.38), back substitution (4.30) and
// the minimum (4.29). Clear and slow on purpose: the yardstick for the sparse program and codegen.
#pragma once

#include <span>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::lsq {

/// Threshold of the epsilon rule in (4.36). d~_p = d_p + d_r b_rp^2 is a sum of non-negative
/// weights, and both quotients of (4.36) are bounded by it (d_p/d~_p <= 1, d_r b_rp/d~_p <=
/// 1/|b_rp|), so any positive normal d~_p is safe to divide by; weights that matter span 1e-19..1e8
/// and must not be cut off by a relative test. The rule therefore only catches d~_p that is exactly
/// zero or subnormal (a row pair with no weight at all), where the step keeps d_r and sets k_r = 0.
inline constexpr double kEpsilon = 2.2250738585072014e-308;  // DBL_MIN

struct DenseSolution {
  std::vector<double> z;  ///< n unknowns
  double min_objective;   ///< (4.29): 1/2 sum_r d~_r b~_{r,n+1}^2
};

/// Solves the problem by dense dyadic reduction in the natural step sequence (p = 1..n, each row r
/// in turn), skipping exact zeros b_rp (Remark 4.2).
DenseSolution solve_dense(const Pattern& pattern, const ProblemValues& values);

/// One reduction step (p, r) on dense rows bp, br (length n+1, both zero left of p, bp[p] = 1) with
/// weights dp, dr: (4.36), (4.37), (4.38).
void dense_reduction_step(int p, std::span<double> bp, std::span<double> br, double& dp, double& dr);

}  // namespace dyadic::lsq
