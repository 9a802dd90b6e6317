#include "dyadic/mechanics/position_increment.hpp"

namespace dyadic::mechanics {

void apply_position_increment(const model::Model& m, const Layout& L, std::span<const double> z, model::State& s) {
  for (int b = 1; b <= m.num_bodies(); ++b) {
    ga::Vec3 dt, dx;
    for (int k = 0; k < L.nr; ++k) dt[L.rot_comp[k]] = z[L.col_rot(b, k)];
    for (int k = 0; k < L.nt; ++k) dx[L.trans_comp[k]] = z[L.col_trans(b, k)];
    s.R[b] = ga::update(s.R[b], dt), s.X[b] += dx;  // (3.47)
  }
  for (const auto& h : m.hinges)
    for (const auto& link : h.links) {
      if (link.spinor < 0) continue;
      ga::Vec3 w;  // increment about the link's axes, in the frame of link j + 1
      for (int d : link.rotation_dofs) w += z[L.col_dof(m, d)] * m.dofs[d].axis;
      s.link_spinor[link.spinor] = ga::update(s.link_spinor[link.spinor], w);
    }
  for (int d = m.num_rotation_dofs; d < static_cast<int>(m.dofs.size()); ++d) s.s[m.dofs[d].index_in_kind] += z[L.col_dof(m, d)];
}

}  // namespace dyadic::mechanics
