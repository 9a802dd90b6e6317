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

/// The coordinate a dof's bounds refer to: b'_ajk = sin(phi/2) of its link spinor taken with
/// a' >= 0 (rotations, Table 6.6), or s'_ajk (translations).
double bound_coordinate(const model::Model& model, const model::State& state, int dof);

/// The rate of a dof: theta'_ajk (rotations) or sdot'_ajk (translations).
double dof_rate(const model::Model& model, const model::State& state, int dof);

/// Where a dof is relative to its bounds. Rotations (pins): the bound is on b'_ajk = sin(phi/2) of
/// the link spinor taken with a' >= 0 (Table 6.6); ball dofs have no bounds. Translations: s'_ajk.
BoundState bound_state(const model::Model& model, const model::State& state, int dof);

/// Sets D0 = `weight` and z_d = 0 on the column of every dof at a bound (other entries untouched),
/// for any of the three tasks. Returns the number of dofs at a bound.
int apply_bound_weights(const model::Model& model, const model::State& state, const Task& task, double weight,
                        std::span<double> d0, std::span<double> zd);

}  // namespace dyadic::mechanics
