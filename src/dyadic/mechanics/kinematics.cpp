#include "dyadic/mechanics/kinematics.hpp"

namespace dyadic::mechanics {

using ga::cross;
using ga::Vec3;

Kinematics::Kinematics(const model::Model& model) : axis_(model.dofs.size()), arm_(model.dofs.size()) {
  int total = 0;
  for (const auto& h : model.hinges) first_.push_back(total), total += static_cast<int>(h.links.size()) + 1;
  frames_.resize(total);
}

void Kinematics::update(const model::Model& model, const model::State& st) { recurse<true>(model, st, 0, model.num_hinges()); }

void Kinematics::update_positions(const model::Model& model, const model::State& st) {
  recurse<false>(model, st, 0, model.num_hinges());
}

void Kinematics::update_hinge(const model::Model& model, const model::State& st, int a) { recurse<true>(model, st, a, a + 1); }

template <bool Rates>
void Kinematics::recurse(const model::Model& model, const model::State& st, int begin, int end) {
  for (int a = begin; a < end; ++a) {
    const model::Hinge& hinge = model.hinges[a];
    const int n = static_cast<int>(hinge.links.size());
    LinkFrame* F = frames_.data() + first_[a];
    if constexpr (Rates) F[n] = {st.R[hinge.alpha], st.X[hinge.alpha], st.omega[hinge.alpha], {}, {}};  // j = n_a + 1
    else F[n].S = st.R[hinge.alpha], F[n].s = st.X[hinge.alpha];
    for (int j = n - 1; j >= 0; --j) {
      const model::Link& link = hinge.links[j];
      const LinkFrame& P = F[j + 1];
      Vec3 offset = link.offset, rate;  // s'_aj (3.7) in frame j + 1 and sdot'_aj in world
      for (int d : link.translation) {
        const model::Dof& dof = model.dofs[d];
        const int i = dof.index_in_kind;
        offset += st.s[i] * dof.axis;
        axis_[d] = ga::rotate(P.S, dof.axis);  // (5.10)
        if constexpr (Rates) rate += st.sdot[i] * axis_[d];
      }
      const Vec3 dj = ga::rotate(P.S, offset);  // ^{j+1}S_a s'_aj
      Vec3 w;  // theta'_aj in world: sum_k theta'_ajk b_ajk (3.53)
      for (int d : link.rotation_dofs) {
        const model::Dof& dof = model.dofs[d];
        axis_[d] = ga::rotate(P.S, dof.axis);  // (5.9)
        if constexpr (Rates) w += st.theta[dof.index_in_kind] * axis_[d];
      }
      const ga::Spinor Sp = link.rotation == model::RotationKind::fixed ? link.fixed_rotation : st.link_spinor[link.spinor];
      LinkFrame& C = F[j];
      C.S = Sp * P.S;                                            // (5.4)
      C.s = P.s + dj;                                            // (5.5)
      if constexpr (Rates) {
        C.theta = P.theta + w;                                   // (5.6)
        C.g = P.g + cross(P.theta, w);                           // (5.7)
        C.h = P.h + cross(P.g, dj) + cross(P.theta, cross(P.theta, dj) + 2.0 * rate);  // (5.8)
      }
    }
    for (int j = 0; j < n; ++j)
      for (int d : hinge.links[j].rotation_dofs) arm_[d] = F[0].s - F[j].s;
  }
}

bool constant_orientation(const model::Model& model, int hinge, int j) {
  const model::Hinge& h = model.hinges[hinge];
  if (h.alpha != 0) return false;
  for (int i = j; i < static_cast<int>(h.links.size()); ++i)
    if (h.links[i].rotation != model::RotationKind::fixed) return false;
  return true;
}

}  // namespace dyadic::mechanics
