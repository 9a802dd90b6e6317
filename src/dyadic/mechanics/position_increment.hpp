// Applies the solution z of a positional task (5.13) to a state: body rotations and link spinors
// by the spinor update of (3.47) (increments d theta in world / link-frame components), body
// positions and slide coordinates by addition. Used by the information processing level
// (Positional Constraints) and by projections onto the positional constraints.
#pragma once

#include <span>

#include "dyadic/mechanics/task.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::mechanics {

/// state += z (z in the column order of `layout`, a positional task's layout). No allocation.
void apply_position_increment(const model::Model& model, const Layout& layout, std::span<const double> z,
                              model::State& state);

}  // namespace dyadic::mechanics
