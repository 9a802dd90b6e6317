// Force and torque rows (3.73), (3.74) of every dof (F6.3), (F6.4): what a joint transmits along
// its axis equals the actuators' share (3.26)-(3.30) plus the passive force.
#include <cmath>

#include "dyadic/mechanics/task_rows.hpp"

namespace dyadic::mechanics::detail {

using ga::cross;
using ga::Vec3;

namespace {

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
bool has_passive(const model::Dof& d) { return d.stiffness != 0.0 || d.damping != 0.0 || d.coulomb != 0.0; }

void actuator_entries(const model::Model&, const Layout& L, int dof, RowSink& sink, int row) {
  for (int k = L.drive_start[dof]; k < L.drive_start[dof + 1]; ++k)
    sink.add(row, L.col_u(L.drive_actuator[k]), -L.drive_coefficient[k]);  // -B1u / -B2u
}

}  // namespace

void joint_force_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                      std::span<const double> rest_a, std::span<const double> rest_b, std::span<const double> sliding,
                      std::span<const double> slope, RowSink& sink, int& row) {
  for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d, ++row)
    joint_force_row(m, L, st, kin, rest_a, rest_b, sliding, slope, d, sink, row);
}

void joint_force_row(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                     std::span<const double> rest_a, std::span<const double> rest_b, std::span<const double> sliding,
                     std::span<const double> slope, int d, RowSink& sink, int row) {
  const model::Dof& dof = m.dofs[d];
  const model::Hinge& h = m.hinges[dof.hinge];
  const model::Link& link = h.links[dof.link];
  const Vec3& e = kin.axis(d);
  if (dof.kind == model::DofKind::rotation) {  // (3.73): tau_a . b + f_a . (b x (s_a - ^js_a))
    for (int k = 0; k < L.nr; ++k) {
      const double v = e[L.rot_comp[k]];
      if (!(L.constant_axis[d] && v == 0.0)) sink.add(row, L.col_torque(dof.hinge, k), v);
    }
    if (dof.link > 0) {
      const Vec3 lever = cross(e, kin.arm(d));
      for (int c = 0; c < L.nt; ++c) sink.add(row, L.col_force(dof.hinge, c), lever[L.trans_comp[c]]);
    }
    actuator_entries(m, L, d, sink, row);
    if (has_passive(dof)) {
      const double rate = st.theta[dof.index_in_kind];
      double q = 0.0;  // 2 sin((phi - rest)/2) of a pin, from its spinor and the rest spinor
      if (link.rotation == model::RotationKind::pin) {
        const ga::Spinor& S = st.link_spinor[link.spinor];
        q = 2.0 * (ga::dot(S.b, dof.axis) * rest_a[dof.index_in_kind] - S.a * rest_b[dof.index_in_kind]);
      }
      const double tau_p = -dof.stiffness * q - dof.damping * rate - dof.coulomb * sgn(rate);
      sink.rhs(row, -tau_p);
    }
  } else if (dof.friction > 0.0 && dof.friction_normal >= 0) {
    // Tangential contact dof: f_a . (s_t + mu sgn(v) s_n), every component in the pattern since
    // the sliding term couples the normal direction in (Coulomb friction while sliding).
    const double sigma = sliding.empty() ? 0.0 : sliding[d], hs = slope.empty() ? 0.0 : slope[d];
    Vec3 w = e + (dof.friction * sigma) * kin.axis(dof.friction_normal);
    if (hs != 0.0) {  // on a slope h' of a ground profile: t = (e + h' e_n), n = (e_n - h' e), normalised
      const Vec3& en = kin.axis(dof.friction_normal);
      w = (1.0 / std::sqrt(1.0 + hs * hs)) * ((e + hs * en) + (dof.friction * sigma) * (en - hs * e));
    }
    for (int c = 0; c < L.nt; ++c) sink.add(row, L.col_force(dof.hinge, c), w[L.trans_comp[c]]);
    actuator_entries(m, L, d, sink, row);
    if (has_passive(dof)) {
      const int i = dof.index_in_kind;
      sink.rhs(row, dof.stiffness * (st.s[i] - dof.rest) + dof.damping * st.sdot[i] + dof.coulomb * sgn(st.sdot[i]));
    }
  } else {  // (3.74): f_a . s_ajk
    for (int c = 0; c < L.nt; ++c) {
      const double v = e[L.trans_comp[c]];
      if (!(L.constant_axis[d] && v == 0.0)) sink.add(row, L.col_force(dof.hinge, c), v);
    }
    actuator_entries(m, L, d, sink, row);
    if (has_passive(dof)) {
      const int i = dof.index_in_kind;
      const double f_p = -dof.stiffness * (st.s[i] - dof.rest) - dof.damping * st.sdot[i] - dof.coulomb * sgn(st.sdot[i]);
      sink.rhs(row, -f_p);
    }
  }
}

}  // namespace dyadic::mechanics::detail
