#include "dyadic/control/model_signals.hpp"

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

}  // namespace dyadic::control
