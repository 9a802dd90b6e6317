#include "dyadic/mechanics/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dyadic::mechanics {

double bound_gap(const model::Model& m, const model::State& st, int d, int side, double bound) {
  const model::Dof& dof = m.dofs[d];
  if (dof.kind == model::DofKind::translation) return side < 0 ? st.s[dof.index_in_kind] - bound : bound - st.s[dof.index_in_kind];
  const ga::Spinor& S = st.link_spinor[m.hinges[dof.hinge].links[dof.link].spinor];
  const auto unit = [](double b) {  // the spinor (cos, sin) of phi / 2 for b' = sin(phi / 2), cos >= 0
    const double c = std::clamp(b, -1.0, 1.0);
    return std::pair{std::sqrt(1.0 - c * c), c};
  };
  const auto [al, bl] = unit(dof.lower);
  const auto [au, bu] = unit(dof.upper);
  const auto [ab, bb] = unit(bound);
  double a = S.a, b = ga::dot(S.b, dof.axis);
  if (a * (al + au) + b * (bl + bu) < 0) a = -a, b = -b;  // S and -S are one rotation: the one near the range
  return side < 0 ? b * ab - a * bb : a * bb - b * ab;
}

double dof_rate(const model::Model& m, const model::State& st, int d) {
  const model::Dof& dof = m.dofs[d];
  return dof.kind == model::DofKind::rotation ? st.theta[dof.index_in_kind] : st.sdot[dof.index_in_kind];
}

BoundState bound_state(const model::Model& m, const model::State& st, int d) {
  const model::Dof& dof = m.dofs[d];
  if (dof.kind == model::DofKind::rotation && m.hinges[dof.hinge].links[dof.link].rotation != model::RotationKind::pin)
    return BoundState::free;
  if (std::isfinite(dof.lower) && bound_gap(m, st, d, -1, dof.lower) <= 0) return BoundState::lower;
  if (std::isfinite(dof.upper) && bound_gap(m, st, d, +1, dof.upper) <= 0) return BoundState::upper;
  return BoundState::free;
}

int apply_bound_weights(const model::Model& m, const model::State& st, const Task& task, double weight,
                        std::span<double> d0, std::span<double> zd) {
  int count = 0;
  for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d) {
    if (bound_state(m, st, d) == BoundState::free) continue;
    const int col = task.layout().col_dof(m, d);
    d0[col] = weight, zd[col] = 0.0;
    ++count;
  }
  return count;
}

}  // namespace dyadic::mechanics
