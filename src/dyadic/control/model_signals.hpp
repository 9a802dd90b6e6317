// Signals that carry a model's state and accelerations between the standard nodes:
//   state         mechanics::StateVector layout (coordinates, then rates)
//   accelerations [omegadot_alpha (3) x N][Xddot_alpha (3) x N][qddot per dof (Model::dofs)]
#pragma once

#include <string>
#include <vector>

#include "dyadic/mechanics/task.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

inline int accelerations_width(const model::Model& m) { return 6 * m.num_bodies() + static_cast<int>(m.dofs.size()); }

/// Per dof: the State::link_spinor index of its link if it is a pin's, else -1.
std::vector<int> pin_spinors(const model::Model& m);

/// The column of `task` named `name` (Task::column_name). Throws std::invalid_argument, from
/// `node`, listing the columns if there is none.
int column_of(const mechanics::Task& task, const std::string& name, const std::string& node);

}  // namespace dyadic::control
