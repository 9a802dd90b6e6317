#include "dyadic/mechanics/dynamics.hpp"

#include <algorithm>
#include <stdexcept>

namespace dyadic::mechanics {

Dynamics::Dynamics(const model::Model& model, lsq::Strategy strategy, bool body_forces, bool contact_rows)
    : model_(&model),
      task_(model, TaskKind::dynamics, body_forces, contact_rows),
      plan_(lsq::analyze(task_.pattern(), {strategy})),
      ws_(plan_),
      kin_(model),
      z_(task_.n()),
      result_(model) {
  const int n = task_.n(), m = task_.m();
  values_.a.assign(task_.pattern().nnz(), 0.0);
  values_.b.assign(m, 0.0);
  values_.d1.assign(m, 1.0);
  values_.zd.assign(n, 0.0);
  values_.d0.assign(n, 0.0);
}

void Dynamics::fill(const model::State& state, std::span<const double> sliding, std::span<const ga::Vec3> body_force,
                    std::span<const double> slope) {
  kin_.update(*model_, state);
  task_.fill(state, kin_, values_.a, values_.b, sliding, body_force, slope);
}

void Dynamics::solve() {
  result_.J = lsq::solve(plan_, values_.view(), ws_, z_);
  const model::Model& m = *model_;
  const Layout& L = task_.layout();
  for (size_t p = 0; p < m.actuators.size(); ++p) result_.u[p] = z_[L.col_u(static_cast<int>(p))];
  for (int b = 1; b <= m.num_bodies(); ++b) {
    for (int k = 0; k < L.nr; ++k) result_.acc.omegadot[b][L.rot_comp[k]] = z_[L.col_rot(b, k)];
    for (int k = 0; k < L.nt; ++k) result_.acc.Xddot[b][L.trans_comp[k]] = z_[L.col_trans(b, k)];
  }
  for (int a = 0; a < m.num_hinges(); ++a) {
    for (int k = 0; k < L.nr; ++k) result_.tau[a][L.rot_comp[k]] = z_[L.col_torque(a, k)];
    for (int k = 0; k < L.nt; ++k) result_.f[a][L.trans_comp[k]] = z_[L.col_force(a, k)];
  }
  for (size_t d = 0; d < m.dofs.size(); ++d) result_.acc.qddot[d] = z_[L.col_dof(m, static_cast<int>(d))];
}

void Dynamics::reset_weights() {
  std::fill(values_.d0.begin(), values_.d0.end(), 0.0);
  std::fill(values_.zd.begin(), values_.zd.end(), 0.0);
  std::fill(values_.d1.begin(), values_.d1.end(), 1.0);
  for (std::size_t d = 0; d < model_->dofs.size(); ++d)  // contact rows: off unless hold() uses them
    if (const int r = task_.contact_row(static_cast<int>(d)); r >= 0) values_.d1[r] = 0.0;
}

// Held dofs: explicit row "acceleration (or jump) = target" and the joint-force row released.
// A held contact normal with a contact row whose tangential dof is not held (sliding): the
// contact row n . sddot' = 0 (jump: n . jump = -n . sdot') instead.
void Dynamics::hold(std::span<const char> held, const model::State& state, bool jump) {
  const model::Model& m = *model_;
  const auto rate_of = [&](int d) {
    const model::Dof& dof = m.dofs[d];
    return dof.kind == model::DofKind::rotation ? state.theta[dof.index_in_kind] : state.sdot[dof.index_in_kind];
  };
  for (size_t d = 0; d < held.size(); ++d) {
    if (!held[d]) continue;
    const int col = task_.layout().col_dof(m, static_cast<int>(d));
    if (const int r = task_.contact_row(static_cast<int>(d)); r >= 0 && !held[m.friction_dof(static_cast<int>(d))]) {
      values_.d1[r] = 1.0;
      if (jump) {  // b = n . sdot' over the row's two entries
        const lsq::Pattern& p = task_.pattern();
        double v = 0.0;
        for (int e = p.row_start()[r]; e < p.row_start()[r + 1]; ++e)
          v += values_.a[e] * (p.col_index()[e] == col ? rate_of(static_cast<int>(d)) : rate_of(m.friction_dof(static_cast<int>(d))));
        values_.b[r] = v;
      }
      values_.d1[task_.joint_row(static_cast<int>(d))] = 0.0;
      continue;
    }
    const double rate = rate_of(static_cast<int>(d));
    values_.d0[col] = 1.0, values_.zd[col] = jump ? -rate : 0.0;
    values_.d1[task_.joint_row(static_cast<int>(d))] = 0.0;
  }
}

const DynamicsResult& Dynamics::forward(const model::State& state, std::span<const double> u, std::span<const char> held,
                                        std::span<const double> sliding, std::span<const ga::Vec3> body_force,
                                        std::span<const double> slope) {
  fill(state, sliding, body_force, slope);
  const Layout& L = task_.layout();
  reset_weights();
  for (size_t p = 0; p < u.size(); ++p) values_.d0[L.col_u(static_cast<int>(p))] = 1.0, values_.zd[L.col_u(static_cast<int>(p))] = u[p];
  hold(held, state, false);
  solve();
  return result_;
}

const DynamicsResult& Dynamics::impulse(const model::State& state, std::span<const char> held,
                                        std::span<const ga::Vec3> body_impulse, std::span<const double> sliding,
                                        std::span<const double> slope) {
  fill(state, sliding, {}, slope);
  std::fill(values_.b.begin(), values_.b.end(), 0.0);
  const Layout& L = task_.layout();
  if (!body_impulse.empty()) {
    if (!task_.body_forces()) throw std::logic_error("Dynamics::impulse: body impulses need body_forces");
    for (int b = 1; b <= model_->num_bodies(); ++b)  // b2dyn = -p, as an external force enters forward()
      for (int k = 0; k < L.nt; ++k) values_.b[task_.newton_row(b, k)] = -body_impulse[b][L.trans_comp[k]];
  }
  reset_weights();
  for (size_t p = 0; p < model_->actuators.size(); ++p) values_.d0[L.col_u(static_cast<int>(p))] = 1.0;  // u = 0
  hold(held, state, true);
  solve();
  return result_;
}

double Dynamics::constraint_force(int d) const {
  return lsq::row_residual(task_.pattern(), values_.a, values_.b, z_, task_.joint_row(d));
}

double Dynamics::dof_force(int d) const {
  const model::Dof& dof = model_->dofs[d];
  const ga::Vec3& e = kin_.axis(d);
  if (dof.kind == model::DofKind::translation) return ga::dot(result_.f[dof.hinge], e);
  return ga::dot(result_.tau[dof.hinge], e) + ga::dot(result_.f[dof.hinge], ga::cross(e, kin_.arm(d)));
}

const DynamicsResult& Dynamics::inverse(const model::State& state, const Accelerations& demanded) {
  fill(state);
  const model::Model& m = *model_;
  const Layout& L = task_.layout();
  reset_weights();
  auto demand = [&](int col, double v) { values_.d0[col] = 1.0, values_.zd[col] = v; };
  for (int b = 1; b <= m.num_bodies(); ++b) {
    for (int k = 0; k < L.nr; ++k) demand(L.col_rot(b, k), demanded.omegadot[b][L.rot_comp[k]]);
    for (int k = 0; k < L.nt; ++k) demand(L.col_trans(b, k), demanded.Xddot[b][L.trans_comp[k]]);
  }
  for (size_t d = 0; d < m.dofs.size(); ++d) demand(L.col_dof(m, static_cast<int>(d)), demanded.qddot[d]);
  solve();
  return result_;
}

}  // namespace dyadic::mechanics
