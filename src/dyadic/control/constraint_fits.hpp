// Positional Constraints (5.13) and Velocity Constraints (5.18): the information processing
// level's least-squares fits that make the independently extrapolated estimate consistent with
// the kinematic constraints. Both minimise
//   1/2 (z - z_d)^T D0 (z - z_d) + 1/2 (A z + b)^T D1 (A z + b)
// with the model's task: positions z = increments (z_d = 0, B_pos = [E 0; A_pos b_pos]), applied by
// (3.47), one Gauss-Newton step per cycle; velocities z = the rates (z_d = the estimated rates,
// B_vel = [E -z_d; A_vel 0]). D1 = 1 (section 6.1.2). D0 says how good each estimate is: large for
// measured or known variables, tiny (1e-8) for the ones the constraints should adjust (6.7).
//
// Inputs: <input> [state]; outputs: <output> [state] (positions fitted, or rates fitted).
#pragma once

#include <map>
#include <string>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

struct ConstraintFitOptions {
  /// D0 by column: `dof_d0` for every dof, `body_d0` for every body component, then `d0` by
  /// column name (Task::column_name, e.g. "dq:phi", "drot:cart.z" for positions, "X:pole.x" for
  /// velocities). Default (6.7): 1 for the dofs, 1e-8 for the bodies.
  double dof_d0 = 1.0, body_d0 = 1e-8;
  std::map<std::string, double> d0;
  double d1 = 1.0;
  /// Weights that hold only while a contact is off: by column name of a dof of a contact hinge
  /// (one with a contact normal dof), the D0 used while that hinge's contact switch is off (e.g.
  /// the slides of a foot in the air, which its chain determines, not their extrapolation). Needs
  /// `contact`, the signal of the switches (one per contact normal dof of the model).
  std::map<std::string, double> d0_without_contact;
  std::string contact;
  /// Positions: a contact whose switch is off but whose extrapolated slide lies on the surface (the
  /// extrapolation had it below and clamped it, update_extrapolation.cpp) keeps its normal slide's
  /// on-weight: the switch says the point is not below the ground, so the chain must move instead.
  bool hold_off_contacts_at_surface = false;
  /// Signals; empty: positions "extrapolated" -> "positions fitted", velocities
  /// "positions fitted" -> "estimate".
  std::string input, output;
};

class ConstraintFit final : public Node {
 public:
  /// kind: TaskKind::position or TaskKind::velocity. Throws std::invalid_argument naming an
  /// unknown column or a negative weight.
  ConstraintFit(const model::Model& model, mechanics::TaskKind kind, ConstraintFitOptions options);
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  std::optional<ImplicitInfo> implicit() const override { return lsq_.info(); }
  const mechanics::Task& task() const { return task_; }

 private:
  const model::Model& m_;
  ConstraintFitOptions o_;
  mechanics::Task task_;
  LsqTask lsq_;
  mechanics::StateVector sv_;
  mechanics::Kinematics kin_;
  model::State s_;
  std::vector<double> d0_;  ///< D0 with every contact on
  struct Switched {
    int column, contact;
    double off;
    int normal = -1;  ///< the contact normal dof if the column is its slide (positions), else -1
  };
  std::vector<Switched> switched_;
  SignalId in_, out_, contact_;
};

}  // namespace dyadic::control
