// Boundary constraints (3.48), (3.49), (3.57), (3.58), (3.65), (3.66): a dof at one of its bounds
// gets the explicit equation "increment / rate / acceleration of this dof = 0". In the tasks these
// are the explicit rows z_k = z_d,k = 0 of the dof's column, switched on by a large D0 weight
// (Example 5.3); no rows of A are added, so the patterns stay fixed.
#pragma once

#include <span>

#include "dyadic/mechanics/task.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::mechanics {

enum class BoundState { free, lower, upper };

/// How far a dof is inside one of its bounds (side -1: the lower, +1: the upper), positive inside,
/// zero on it, negative beyond: s' - lower or upper - s' (translations); for pins
/// sin((phi - phi_l) / 2) = b' a_l - a' b_l, resp. sin((phi_u - phi) / 2), with the bound's spinor
/// (a, b) = (sqrt(1 - b^2), b) and the link spinor signed towards the middle of the range. Unlike
/// b' - b_l it crosses zero transversally also at a bound of b' = +-1 (phi = +-pi: Table 6.6's
/// elbows, sin(-pi/2), and knees and ankles, sin(pi/2)), where b' has its extreme: there b' only
/// touches the bound, and taken with a' >= 0 it jumps to the other end of the range.
double bound_gap(const model::Model& model, const model::State& state, int dof, int side, double bound);

/// The rate of a dof: theta'_ajk (rotations) or sdot'_ajk (translations).
double dof_rate(const model::Model& model, const model::State& state, int dof);

/// Where a dof is relative to its bounds, by bound_gap: rotations (pins) on b'_ajk = sin(phi/2) of
/// the link spinor (Table 6.6), translations on s'_ajk; ball dofs have no bounds.
BoundState bound_state(const model::Model& model, const model::State& state, int dof);

/// Sets D0 = `weight` and z_d = 0 on the column of every dof at a bound (other entries untouched),
/// for any of the three tasks. Returns the number of dofs at a bound.
int apply_bound_weights(const model::Model& model, const model::State& state, const Task& task, double weight,
                        std::span<double> d0, std::span<double> zd);

}  // namespace dyadic::mechanics
