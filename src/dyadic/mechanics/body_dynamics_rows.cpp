// Newton-Euler rows of every body (3.92), (3.93) in matrix form (F7.5), (F7.6).
#include <array>

#include "dyadic/mechanics/task_rows.hpp"

namespace dyadic::mechanics::detail {

using ga::cross;
using ga::Vec3;

namespace {

bool isotropic(const Vec3& I) { return I.x == I.y && I.y == I.z; }

// World inertia tensor (F7.1): Mat(R) diag(I) Mat(R)^T, entry (w, v), for M = Mat(R).
double world_inertia(const std::array<std::array<double, 3>, 3>& M, const Vec3& I, int w, int v) {
  return I.x * M[w][0] * M[v][0] + I.y * M[w][1] * M[v][1] + I.z * M[w][2] * M[v][2];
}

}  // namespace

void body_dynamics_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                        bool body_forces, std::span<const ga::Vec3> body_force, RowSink& sink, int& row) {
  const int N = m.num_bodies();
  const bool spatial = m.space == model::Space::spatial;
  for (int b = 1; b <= N; ++b) {  // (3.92): J omegadot + omega x J omega + sum(c tau + c+ (s_a - X) x f) = 0
    const model::Body& body = m.bodies[b];
    const bool iso = isotropic(body.inertia);
    const auto M = spatial && !iso ? ga::matrix(st.R[b]) : std::array<std::array<double, 3>, 3>{};  // once per body
    Vec3 Iw;  // J omega, for the gyroscopic term
    if (spatial && !iso)
      for (int w = 0; w < 3; ++w)
        for (int v = 0; v < 3; ++v) Iw[w] += world_inertia(M, body.inertia, w, v) * st.omega[b][v];
    const Vec3 gyro = cross(st.omega[b], Iw);
    for (int k = 0; k < L.nr; ++k, ++row) {
      const int w = L.rot_comp[k];
      if (!spatial) {
        if (body.inertia.z != 0.0) sink.add(row, L.col_rot(b, k), body.inertia.z);
      } else if (iso) {
        if (body.inertia.x != 0.0) sink.add(row, L.col_rot(b, k), body.inertia.x);
      } else {
        for (int k2 = 0; k2 < L.nr; ++k2) sink.add(row, L.col_rot(b, k2), world_inertia(M, body.inertia, w, L.rot_comp[k2]));
      }
      for (int e = L.body_hinge_start[b]; e < L.body_hinge_start[b + 1]; ++e) {
        const int a = L.body_hinge[e];
        if (a >= 0) {  // alpha
          sink.add(row, L.col_torque(a, k), 1.0);  // C1
          const Vec3 r = kin.end(a).s - st.X[b];
          for (int c = 0; c < L.nt; ++c)  // C2: (s_a - X_alpha) x f_a
            if (L.trans_comp[c] != w) sink.add(row, L.col_force(a, c), cross(r, ga::unit(L.trans_comp[c]))[w]);
        } else {  // beta
          sink.add(row, L.col_torque(-1 - a, k), -1.0);
        }
      }
      if (spatial && !iso) sink.rhs(row, gyro[w]);  // b1dyn (F7.4)
    }
  }
  for (int b = 1; b <= N; ++b) {  // (3.93): m Xddot + sum c f - F_g - F_ext = 0
    const model::Body& body = m.bodies[b];
    for (int c = 0; c < L.nt; ++c, ++row) {
      const int t = L.trans_comp[c];
      sink.add(row, L.col_trans(b, c), body.mass);
      for (int e = L.body_hinge_start[b]; e < L.body_hinge_start[b + 1]; ++e) {
        const int a = L.body_hinge[e];
        if (a >= 0) sink.add(row, L.col_force(a, c), 1.0);  // C3
        else sink.add(row, L.col_force(-1 - a, c), -1.0);
      }
      if (body_forces) {  // b2dyn = -F_g - F_ext, structurally nonzero in every component
        sink.rhs(row, -body.mass * m.gravity[t] - (body_force.empty() ? 0.0 : body_force[b][t]));
      } else if (m.gravity[t] != 0.0) {
        sink.rhs(row, -body.mass * m.gravity[t]);  // b2dyn = -F_g
      }
    }
  }
}

}  // namespace dyadic::mechanics::detail
