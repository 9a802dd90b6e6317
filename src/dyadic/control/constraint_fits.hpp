// Positional Constraints (5.13) and Velocity Constraints (5.18): the information processing
// level's least-squares fits that make the independently extrapolated estimate consistent with
// the kinematic constraints. Both minimise
//   1/2 (z - z_d)^T D0 (z - z_d) + 1/2 (A z + b)^T D1 (A z + b)
// with the model's task: positions z = increments (z_d = 0, B_pos = [E 0; A_pos b_pos]), applied by
// (3.47); velocities z = the rates (z_d = the estimated rates, B_vel = [E -z_d; A_vel 0]).
// D1 = 1 (section 6.1.2). D0 says how good each estimate is: large for measured or known
// variables, tiny (1e-8) for the ones the constraints should adjust (6.7).
//
// Inputs: <state> [state]; outputs: <output> [state] (positions fitted, or rates fitted).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

struct ConstraintFitOptions {
  /// D0 by column: `default_d0` for every column, then `d0` by column name (Task::column_name,
  /// e.g. "dq:phi", "drot:cart.3" for positions, "q:phi", "X:pole.1" for velocities).
  /// Default: 1 for every dof, 1e-8 for every body component.
  double dof_d0 = 1.0, body_d0 = 1e-8;
  std::map<std::string, double> d0;
  double d1 = 1.0;
  std::string input, output;
};

/// D0 of a fit's columns from the options. Throws std::invalid_argument naming an unknown column.
std::vector<double> fit_weights(const model::Model& model, const mechanics::Task& task, const ConstraintFitOptions& o,
                                const std::string& node);

class PositionFit final : public Node {
 public:
  PositionFit(const model::Model& model, ConstraintFitOptions options, std::string name = "positional constraints");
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
  SignalId in_, out_;
};

class VelocityFit final : public Node {
 public:
  VelocityFit(const model::Model& model, ConstraintFitOptions options, std::string name = "velocity constraints");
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
  SignalId in_, out_;
};

}  // namespace dyadic::control
