#include "dyadic/mechanics/task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dyadic/mechanics/task_rows.hpp"

namespace dyadic::mechanics {

const char* to_string(TaskKind k) {
  switch (k) {
    case TaskKind::position: return "pos";
    case TaskKind::velocity: return "vel";
    case TaskKind::dynamics: return "dyn";
  }
  return "?";
}

namespace {

Layout make_layout(const model::Model& m, TaskKind kind) {
  Layout L;
  const bool planar = m.space == model::Space::planar;
  L.nr = m.n_rot(), L.nt = m.n_trans(), L.ns = planar ? 2 : 4;
  for (int k = 0; k < 3; ++k) L.rot_comp[k] = planar ? 2 : k, L.trans_comp[k] = k;
  const int spin_planar[4] = {0, 3, 0, 0};
  for (int c = 0; c < 4; ++c) L.spin_comp[c] = planar ? spin_planar[c] : c;
  const int N = m.num_bodies(), H = m.num_hinges();
  int col = 0;
  if (kind == TaskKind::dynamics) L.u = col, col += static_cast<int>(m.actuators.size());
  L.rot = col, col += N * L.nr;
  L.trans = col, col += N * L.nt;
  if (kind == TaskKind::dynamics) L.torque = col, col += H * L.nr, L.force = col, col += H * L.nt;
  L.dof_rot = col, col += m.num_rotation_dofs;
  L.dof_trans = col, col += m.num_translation_dofs();
  L.n = col;
  L.constant_axis.assign(m.dofs.size(), 0);
  for (size_t d = 0; d < m.dofs.size(); ++d)
    L.constant_axis[d] = constant_orientation(m, m.dofs[d].hinge, m.dofs[d].link + 1);
  for (int a = 0; a < m.num_hinges(); ++a) L.h_zero.push_back(constant_orientation(m, a, 1));
  L.drive_start.push_back(0);
  for (size_t d = 0; d < m.dofs.size(); ++d) {
    for (size_t p = 0; p < m.actuators.size(); ++p)
      for (const auto& drive : m.actuators[p].drives)
        if (drive.dof == static_cast<int>(d)) L.drive_actuator.push_back(static_cast<int>(p)), L.drive_coefficient.push_back(drive.coefficient);
    L.drive_start.push_back(static_cast<int>(L.drive_actuator.size()));
  }
  L.body_hinge_start.push_back(0);
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    for (int a = 0; a < m.num_hinges(); ++a)
      if (m.hinges[a].alpha == static_cast<int>(b)) L.body_hinge.push_back(a);
      else if (m.hinges[a].beta == static_cast<int>(b)) L.body_hinge.push_back(-1 - a);
    L.body_hinge_start.push_back(static_cast<int>(L.body_hinge.size()));
  }
  return L;
}

int row_count(const model::Model& m, const Layout& L, TaskKind kind, int contact_rows) {
  const int N = m.num_bodies(), H = m.num_hinges();
  switch (kind) {
    case TaskKind::position: return H * (L.ns + L.nt);
    case TaskKind::velocity: return H * (L.nr + L.nt);
    case TaskKind::dynamics: return N * (L.nr + L.nt) + H * (L.nr + L.nt) + static_cast<int>(m.dofs.size()) + contact_rows;
  }
  return 0;
}

// The rows of a task in the order of the header, into any sink.
void emit(const model::Model& m, const Layout& L, TaskKind kind, const model::State& st, const Kinematics& kin,
          std::span<const double> rest_a, std::span<const double> rest_b, std::span<const double> sliding,
          bool body_forces, std::span<const ga::Vec3> body_force, std::span<const double> slope,
          std::span<const int> contact_tangent, detail::RowSink& sink) {
  int row = 0;
  switch (kind) {
    case TaskKind::position:
      detail::spinor_rows(m, L, st, kin, sink, row);
      detail::translation_rows(m, L, st, kin, detail::Level::position, sink, row);
      break;
    case TaskKind::velocity:
      detail::rotation_rows(m, L, kin, detail::Level::velocity, sink, row);
      detail::translation_rows(m, L, st, kin, detail::Level::velocity, sink, row);
      break;
    case TaskKind::dynamics:
      detail::body_dynamics_rows(m, L, st, kin, body_forces, body_force, sink, row);
      detail::rotation_rows(m, L, kin, detail::Level::acceleration, sink, row);
      detail::translation_rows(m, L, st, kin, detail::Level::acceleration, sink, row);
      detail::joint_force_rows(m, L, st, kin, rest_a, rest_b, sliding, slope, sink, row);
      // Contact rows: n . (sddot'_t, sddot'_d) + b = 0, n = (-h', 1) / |(-h', 1)| (b: the caller's).
      for (int d = 0; d < static_cast<int>(contact_tangent.size()); ++d) {
        const int t = contact_tangent[d];
        if (t < 0) continue;
        const double s = slope.empty() ? 0.0 : slope[d], inv = 1.0 / std::sqrt(1.0 + s * s);
        sink.add(row, L.col_dof(m, t), -s * inv);
        sink.add(row, L.col_dof(m, d), inv);
        sink.rhs(row, 0.0);
        ++row;
      }
      break;
  }
}

const char* axis_name(int k) { return k == 0 ? "x" : (k == 1 ? "y" : "z"); }

}  // namespace

Task::Task(const model::Model& model, TaskKind kind, bool body_forces, bool contact_rows)
    : model_(&model), kind_(kind), body_forces_(body_forces && kind == TaskKind::dynamics), layout_(make_layout(model, kind)) {
  const model::Model& m = model;
  const Layout& L = layout_;
  int n_contact = 0;
  if (contact_rows && kind == TaskKind::dynamics) {
    contact_row_.assign(m.dofs.size(), -1), contact_tangent_.assign(m.dofs.size(), -1);
    for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d) {
      const int t = m.dofs[d].contact_normal ? m.friction_dof(d) : -1;
      if (t < 0 || m.dofs[t].link != m.dofs[d].link || m.dofs[t].kind != model::DofKind::translation ||
          m.dofs[d].kind != model::DofKind::translation)
        continue;
      contact_tangent_[d] = t, contact_row_[d] = n_contact++;  // offset by joint_row0_ + dofs below
    }
  }
  for (const model::Dof& d : m.dofs)
    if (d.friction > 0.0 && d.friction_normal >= 0 && m.dofs[d.friction_normal].hinge != d.hinge)
      throw std::invalid_argument("dof '" + d.name + "': its friction's normal dof must belong to the same hinge");
  for (const model::Dof& d : m.dofs) {
    const bool spring = d.kind == model::DofKind::rotation;
    rest_a_.push_back(spring ? std::cos(0.5 * d.rest) : 0.0);
    rest_b_.push_back(spring ? std::sin(0.5 * d.rest) : 0.0);
  }
  rest_a_.resize(m.num_rotation_dofs), rest_b_.resize(m.num_rotation_dofs);

  // Symbolic pass on the reference state: which entries exist depends on the model only (constant
  // axes are the same numbers in every state).
  const model::State ref(m);
  Kinematics kin(m);
  kin.update(m, ref);
  const int rows = row_count(m, L, kind, n_contact);
  joint_row0_ = rows - n_contact - static_cast<int>(m.dofs.size());
  for (int& r : contact_row_)
    if (r >= 0) r += joint_row0_ + static_cast<int>(m.dofs.size());
  detail::RowSink rec(rows);
  emit(m, L, kind, ref, kin, rest_a_, rest_b_, {}, body_forces_, {}, {}, contact_tangent_, rec);
  std::vector<char> zd(L.n, 0);
  if (kind == TaskKind::velocity) zd.assign(L.n, 1);  // estimates of every unknown (5.18)
  if (kind == TaskKind::dynamics)                      // demanded u and accelerations (5.29)
    for (int c = 0; c < L.n; ++c) zd[c] = L.torque < 0 || c < L.torque || c >= L.dof_rot;
  pattern_ = lsq::Pattern::from_coordinates(rows, L.n, rec.rows, rec.cols, rec.b_nz, zd);
  if (pattern_.nnz() != static_cast<int>(rec.rows.size())) throw std::logic_error("task: duplicate entries");
  slot_.resize(rec.rows.size());
  for (size_t e = 0; e < rec.rows.size(); ++e) slot_[e] = pattern_.find(rec.rows[e], rec.cols[e]);
  if (kind == TaskKind::dynamics) {  // the joint rows come last but for the contact rows, each row's entries in a run
    const int nd = static_cast<int>(m.dofs.size()), first = joint_row(0);
    joint_emit_.assign(nd, static_cast<int>(rec.rows.size()));
    for (int e = static_cast<int>(rec.rows.size()) - 1; e >= 0; --e) {
      const int r = rec.rows[e];
      if (r >= first + nd) continue;  // a ground profile's contact rows, emitted after the joint rows
      if (r < first) break;
      joint_emit_[r - first] = e;
    }
    for (int d = nd - 2; d >= 0; --d) joint_emit_[d] = std::min(joint_emit_[d], joint_emit_[d + 1]);
  }

  // Names for reports and exports.
  col_names_.resize(L.n);
  const char* lvl = kind == TaskKind::position ? "d" : (kind == TaskKind::velocity ? "" : "dd");
  for (int p = 0; L.u >= 0 && p < static_cast<int>(m.actuators.size()); ++p) col_names_[L.col_u(p)] = "u:" + m.actuators[p].name;
  for (int b = 1; b <= m.num_bodies(); ++b) {
    for (int k = 0; k < L.nr; ++k)
      col_names_[L.col_rot(b, k)] = std::string(lvl) + "rot:" + m.bodies[b].name + "." + axis_name(L.rot_comp[k]);
    for (int k = 0; k < L.nt; ++k)
      col_names_[L.col_trans(b, k)] = std::string(lvl) + "X:" + m.bodies[b].name + "." + axis_name(L.trans_comp[k]);
  }
  for (int a = 0; L.torque >= 0 && a < m.num_hinges(); ++a) {
    for (int k = 0; k < L.nr; ++k) col_names_[L.col_torque(a, k)] = "tau:" + m.hinges[a].name + "." + axis_name(L.rot_comp[k]);
    for (int k = 0; k < L.nt; ++k) col_names_[L.col_force(a, k)] = "f:" + m.hinges[a].name + "." + axis_name(L.trans_comp[k]);
  }
  for (size_t d = 0; d < m.dofs.size(); ++d) col_names_[L.col_dof(m, static_cast<int>(d))] = std::string(lvl) + "q:" + m.dofs[d].name;
  row_names_.reserve(rows);
  auto hinge_rows = [&](const std::string& what, int per, const int* comp, bool spinor) {
    for (int a = 0; a < m.num_hinges(); ++a)
      for (int c = 0; c < per; ++c)
        row_names_.push_back(what + ":" + m.hinges[a].name + "." + (spinor ? std::string(comp[c] == 0 ? "a" : std::string("b") + axis_name(comp[c] - 1)) : std::string(axis_name(comp[c]))));
  };
  if (kind == TaskKind::position) hinge_rows("spinor", L.ns, L.spin_comp, true);
  if (kind == TaskKind::dynamics) {
    for (int b = 1; b <= m.num_bodies(); ++b)
      for (int k = 0; k < L.nr; ++k) row_names_.push_back("euler:" + m.bodies[b].name + "." + axis_name(L.rot_comp[k]));
    for (int b = 1; b <= m.num_bodies(); ++b)
      for (int k = 0; k < L.nt; ++k) row_names_.push_back("newton:" + m.bodies[b].name + "." + axis_name(L.trans_comp[k]));
  }
  if (kind != TaskKind::position) hinge_rows("rotation", L.nr, L.rot_comp, false);
  hinge_rows("translation", L.nt, L.trans_comp, false);
  if (kind == TaskKind::dynamics)
    for (const model::Dof& d : m.dofs) row_names_.push_back((d.kind == model::DofKind::rotation ? "torque:" : "force:") + d.name);
  for (std::size_t d = 0; d < contact_tangent_.size(); ++d)
    if (contact_tangent_[d] >= 0) row_names_.push_back("contact:" + m.dofs[d].name);
  if (static_cast<int>(row_names_.size()) != rows) throw std::logic_error("task: row names");
}

void rates_to_z(const model::Model& m, const Layout& L, const model::State& s, std::span<double> z) {
  for (int b = 1; b <= m.num_bodies(); ++b) {
    for (int k = 0; k < L.nr; ++k) z[L.col_rot(b, k)] = s.omega[b][L.rot_comp[k]];
    for (int k = 0; k < L.nt; ++k) z[L.col_trans(b, k)] = s.Xdot[b][L.trans_comp[k]];
  }
  for (size_t d = 0; d < m.dofs.size(); ++d) {
    const model::Dof& dof = m.dofs[d];
    z[L.col_dof(m, static_cast<int>(d))] = (dof.kind == model::DofKind::rotation ? s.theta : s.sdot)[dof.index_in_kind];
  }
}

void z_to_rates(const model::Model& m, const Layout& L, std::span<const double> z, model::State& s) {
  for (int b = 1; b <= m.num_bodies(); ++b) {
    for (int k = 0; k < L.nr; ++k) s.omega[b][L.rot_comp[k]] = z[L.col_rot(b, k)];
    for (int k = 0; k < L.nt; ++k) s.Xdot[b][L.trans_comp[k]] = z[L.col_trans(b, k)];
  }
  for (size_t d = 0; d < m.dofs.size(); ++d) {
    const model::Dof& dof = m.dofs[d];
    (dof.kind == model::DofKind::rotation ? s.theta : s.sdot)[dof.index_in_kind] = z[L.col_dof(m, static_cast<int>(d))];
  }
}

void Task::fill_joint_row(int dof, const model::State& state, const Kinematics& kin, std::span<double> a, std::span<double> b,
                          std::span<const double> sliding) const {
  if (kind_ != TaskKind::dynamics) throw std::logic_error("task: joint rows are rows of the dynamical task");
  detail::RowSink sink(slot_, a, b, joint_emit_[dof]);
  detail::joint_force_row(*model_, layout_, state, kin, rest_a_, rest_b_, sliding, {}, dof, sink, joint_row(dof));
}

void Task::fill(const model::State& state, const Kinematics& kin, std::span<double> a, std::span<double> b,
                std::span<const double> sliding, std::span<const ga::Vec3> body_force, std::span<const double> slope) const {
  if (!body_force.empty() && !body_forces_) throw std::logic_error("task: body forces need a task built with body_forces");
  detail::RowSink sink(slot_, a, b);
  emit(*model_, layout_, kind_, state, kin, rest_a_, rest_b_, sliding, body_forces_, body_force, slope, contact_tangent_, sink);
}

}  // namespace dyadic::mechanics
