// Dense reference implementation of dyadic reduction (4.36)-(4.38), back substitution (4.30) and
// the minimum (4.29). Clear and slow on purpose: the yardstick for the sparse program and codegen.
#pragma once

#include <span>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::lsq {

/// The epsilon rule of (4.36). The thesis leaves epsilon to "the accuracy of the computing
/// device"; an absolute threshold cannot be right when weights span 1e-19..1e8 (Table G.3), so the
/// threshold is per r row and relative to that row's own weighted scale as loaded:
///
///   eps_r = kPivotTolerance * d_r * max_j |b_rj|^2,  floored at DBL_MIN,
///
/// and step (p, r) takes the first branch iff d~_p = d_p + d_r b_rp^2 > eps_r. With d_p = 0 (an
/// unknown with no explicit equation) this refuses to pivot on a b_rp that is only round-off left
/// after cancellation — |b_rp| below 64 units of round-off of the row — which would otherwise
/// scale noise by 1/b_rp into the p row (the "misfits close to singularities" of 4.3). Such a
/// row is dependent on the ones already reduced and keeps its weight; the unknown, if nothing else
/// determines it, takes z_d. Any other positive d~_p is safe: (4.36)'s quotients are bounded,
/// d_p/d~_p <= 1 and |k_r| <= 1/|b_rp|.
inline constexpr double kPivotTolerance = 5.0e-29;  // (64 * 2^-53)^2
inline constexpr double kEpsilonFloor = 2.2250738585072014e-308;  // DBL_MIN

/// A threshold never below DBL_MIN.
inline double floored(double t) { return t > kEpsilonFloor ? t : kEpsilonFloor; }

/// eps_r of one r row: weight d_r, largest magnitude in the row (A entries and b).
inline double pivot_threshold(double d_r, double row_max_abs) { return floored(kPivotTolerance * d_r * row_max_abs * row_max_abs); }

/// eps_r after a step that scaled the r row's weight by c = d_p / d~_p: the threshold follows
/// the weight it was set from, so a row that outweighs its unknowns by any factor still takes its
/// later steps.
inline double follow_weight(double eps_r, double c) { return floored(c * eps_r); }

struct DenseSolution {
  std::vector<double> z;  ///< n unknowns
  double min_objective;   ///< (4.29): 1/2 sum_r d~_r b~_{r,n+1}^2
};

/// Solves the problem by dense dyadic reduction in the natural step sequence (p = 1..n, each row r
/// in turn), skipping exact zeros b_rp (Remark 4.2).
DenseSolution solve_dense(const Pattern& pattern, const ProblemValues& values);

/// One reduction step (p, r) on dense rows bp, br (length n+1, both zero left of p, bp[p] = 1) with
/// weights dp, dr and the r row's threshold eps_r (updated with dr: follow_weight): (4.36), (4.37), (4.38).
///
/// (4.38) is evaluated as b~_pj = c b_pj + k_r b_rj with c = d_p / d~_p, from the rows before the
/// step, not as the thesis writes it (b_pj + k_r b~_rj, its form E4). Both are equal in exact
/// arithmetic (1 - k_r b_rp = c), but E4 forms c b_pj as b_pj - (1 - c) b_pj and loses the digits
/// of c when the r row dominates (c << 1, a heavy row reduced into a light p row); this is the
/// form Gentleman (1973) recommends for that case. It costs one x more per column of the p row.
void dense_reduction_step(int p, std::span<double> bp, std::span<double> br, double& dp, double& dr, double& eps_r);

}  // namespace dyadic::lsq
