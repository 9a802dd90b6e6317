#include "dyadic/control/model_signals.hpp"

#include <stdexcept>

namespace dyadic::control {

void pack_accelerations(const model::Model& m, const mechanics::Accelerations& acc, std::span<double> v) {
  const int N = m.num_bodies();
  for (int b = 1; b <= N; ++b)
    for (int k = 0; k < 3; ++k) v[3 * (b - 1) + k] = acc.omegadot[b][k], v[3 * N + 3 * (b - 1) + k] = acc.Xddot[b][k];
  for (size_t d = 0; d < m.dofs.size(); ++d) v[6 * N + d] = acc.qddot[d];
}

double dof_rate(const model::Model& m, const model::State& s, int d) {
  const model::Dof& dof = m.dofs[d];
  return dof.kind == model::DofKind::rotation ? s.theta[dof.index_in_kind] : s.sdot[dof.index_in_kind];
}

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
