// The constraint tasks of chapter 5 as weighted least-squares problems: positional (5.11)-(5.15),
// velocity (5.16)-(5.19) and dynamical (5.23)-(5.31). A Task holds the fixed pattern (computed
// once from the model) and fills the values of A and b for a state with no allocation; weights
// and demanded values (D0, z_d, D1) are the caller's (the controller's or dynamics.hpp's).
//
// Unknowns (all world components; planar models: rotations about e3, translations in e1-e2):
//   position  z = [dtheta_alpha, dX_alpha, dphi'_ajk, ds'_ajk]                        (5.13)
//   velocity  z = [omega_alpha, Xdot_alpha, theta'_ajk, sdot'_ajk]                    (5.18)
//   dynamics  z = [u_p, omegadot_alpha, Xddot_alpha, tau_a, f_a, thetadot'_ajk, sddot'_ajk] (5.29)
// Rows:
//   position  [spinor rows (3.43) of every hinge; translation rows (3.44) of every hinge]
//   velocity  [rotation rows (3.55); translation rows (3.56)]
//   dynamics  [(3.92) per body; (3.93) per body; (3.63) per hinge; (3.64) per hinge;
//              (3.73) per rotational dof; (3.74) per translational dof]                (5.30)
// Signs follow the recursions and are checked numerically (tests/mechanics): the acceleration
// rows carry +g_a and +h_a (the OCR of (3.64) shows -h_a; docs/mechanics.md).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "dyadic/lsq/problem.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::mechanics {

enum class TaskKind { position, velocity, dynamics };
const char* to_string(TaskKind k);

/// Column blocks of a task and the world components its rows and unknowns use.
struct Layout {
  int nr = 0, nt = 0, ns = 0;       ///< rotational, translational, spinor components per item
  int rot_comp[3] = {}, trans_comp[3] = {}, spin_comp[4] = {};  ///< which world / spinor components
  int u = -1, rot = 0, trans = 0, torque = -1, force = -1, dof_rot = 0, dof_trans = 0, n = 0;
  /// Per dof: its world axis is a constant (constant_orientation of its link's frame j + 1), so
  /// the exact zeros of its components are structural.
  std::vector<char> constant_axis;
  /// Per hinge: every frame its links hang from is fixed to the ground (constant_orientation of
  /// frame 1), so its h_a (5.8) is zero for every state.
  std::vector<char> h_zero;
  /// Per dof: the actuators driving it, as (actuator, coefficient) in the order of
  /// Model::actuators and their drives, from drive_start[dof] to drive_start[dof + 1].
  std::vector<int> drive_start, drive_actuator;
  std::vector<double> drive_coefficient;
  /// Per body: the hinges it is alpha (a) or beta (-1 - a) of, ascending in a, from
  /// body_hinge_start[body] to body_hinge_start[body + 1] (Model::bodies indices).
  std::vector<int> body_hinge_start, body_hinge;

  int col_u(int p) const { return u + p; }
  int col_rot(int body, int k) const { return rot + (body - 1) * nr + k; }
  int col_trans(int body, int k) const { return trans + (body - 1) * nt + k; }
  int col_torque(int hinge, int k) const { return torque + hinge * nr + k; }
  int col_force(int hinge, int k) const { return force + hinge * nt + k; }
  /// Column of a dof (Model::dofs index): its rotation or translation block.
  int col_dof(const model::Model& m, int dof) const {
    return dof < m.num_rotation_dofs ? dof_rot + dof : dof_trans + (dof - m.num_rotation_dofs);
  }
};

/// The rates of a state (omega, Xdot per body; theta', sdot' per dof) as the unknowns of a
/// velocity task (5.18), and back: the column mapping of `layout` in both directions.
void rates_to_z(const model::Model& model, const Layout& layout, const model::State& state, std::span<double> z);
void z_to_rates(const model::Model& model, const Layout& layout, std::span<const double> z, model::State& state);

class Task {
 public:
  /// `body_forces` (dynamics): every Newton row (3.93) gets a b entry, not only the components
  /// gravity acts in, so that fill's `body_force` (external forces at the centres of mass) can
  /// enter; off by default, since it adds work to every solve.
  /// `contact_rows` (dynamics): one more row per contact normal dof d with a tangential dof t of the
  /// same link, appended after the joint-force rows: n_t sddot'_t + n_n sddot'_d + b = 0, n the
  /// ground's unit normal in the (t, d) axes from fill's `slope` (a held contact on a sloped ground
  /// profile, docs/plant.md); its weight is the caller's (Dynamics: 0 unless such a contact slides).
  Task(const model::Model& model, TaskKind kind, bool body_forces = false, bool contact_rows = false);

  TaskKind kind() const { return kind_; }
  const lsq::Pattern& pattern() const { return pattern_; }
  const Layout& layout() const { return layout_; }
  int n() const { return pattern_.cols(); }
  int m() const { return pattern_.rows(); }
  /// Dynamics: the joint-force row (3.73)/(3.74) of dof d (Model::dofs); these rows come last.
  int joint_row(int dof) const { return joint_row0_ + dof; }
  /// Dynamics with contact_rows: the contact row of contact normal dof d, or -1.
  int contact_row(int dof) const { return contact_row_.empty() ? -1 : contact_row_[dof]; }
  /// Dynamics: the Newton row (3.93) of body b (Model::bodies, >= 1), component k of Layout::trans_comp.
  int newton_row(int body, int k) const { return model_->num_bodies() * layout_.nr + (body - 1) * layout_.nt + k; }
  bool body_forces() const { return body_forces_; }

  /// Values of A (pattern order, nnz) and b (m) for a state whose kinematics `kin` has been
  /// updated. b entries outside the pattern are left untouched. Allocates nothing.
  /// `sliding` (dynamics, optional, one value per dof): for a tangential contact dof that slides,
  /// sgn of its velocity; its joint row (3.74) then reads f_t + mu sgn(v) f_n = 0 (Coulomb, Table
  /// 6.7), f_n the force along its normal dof. 0 (or empty): the row of (3.74) as it is.
  /// `body_force` (dynamics of a Task built with body_forces; optional, Model::bodies order, [0]
  /// unused): an external force on each body at its centre of mass, world frame, in b of its
  /// Newton rows next to gravity.
  /// `slope` (dynamics, optional, per dof): for a contact's normal and tangential dof, the slope
  /// h' of the ground under it (planar, normal along e2, tangent along e1): a sliding tangential
  /// row reads f_a . (t + mu sgn(v) n) with t = (1, h'), n = (-h', 1) normalised, and the contact
  /// row is n . (sddot'_t, sddot'_d). 0 (or empty): as without a ground profile.
  void fill(const model::State& state, const Kinematics& kin, std::span<double> a, std::span<double> b,
            std::span<const double> sliding = {}, std::span<const ga::Vec3> body_force = {},
            std::span<const double> slope = {}) const;

  /// Dynamics: A's entries and b of the joint-force row of dof d alone, as fill writes them (the
  /// rows of a change of `sliding` at d: no other row reads sliding[d]). Allocates nothing.
  void fill_joint_row(int dof, const model::State& state, const Kinematics& kin, std::span<double> a, std::span<double> b,
                      std::span<const double> sliding = {}) const;

  const std::string& column_name(int col) const { return col_names_[col]; }
  const std::string& row_name(int row) const { return row_names_[row]; }

 private:
  const model::Model* model_;
  TaskKind kind_;
  bool body_forces_ = false;
  Layout layout_;
  int joint_row0_ = 0;
  std::vector<int> contact_row_, contact_tangent_;  ///< per dof: its contact row / tangential dof, -1
  lsq::Pattern pattern_;
  std::vector<int> slot_;  ///< CSR position of every emitted entry, in emission order
  std::vector<int> joint_emit_;  ///< dynamics: per dof, the emission index of its joint row's first entry
  std::vector<double> rest_a_, rest_b_;  ///< cos/sin(rest/2) of each rotation dof's spring
  std::vector<std::string> col_names_, row_names_;
};

}  // namespace dyadic::mechanics
