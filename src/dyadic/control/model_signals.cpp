#include "dyadic/control/model_signals.hpp"

#include <stdexcept>

namespace dyadic::control {

std::vector<int> pin_spinors(const model::Model& m) {
  std::vector<int> out(m.dofs.size(), -1);
  for (const auto& h : m.hinges)
    for (const auto& link : h.links)
      if (link.rotation == model::RotationKind::pin) out[link.rotation_dofs[0]] = link.spinor;
  return out;
}

int column_of(const mechanics::Task& task, const std::string& name, const std::string& node) {
  for (int c = 0; c < task.n(); ++c)
    if (task.column_name(c) == name) return c;
  std::string known;
  for (int c = 0; c < task.n(); ++c) known += (c ? ", " : "") + task.column_name(c);
  throw std::invalid_argument(node + ": no column '" + name + "' (columns: " + known + ")");
}

}  // namespace dyadic::control
