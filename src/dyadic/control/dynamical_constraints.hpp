// Dynamical Constraints (execution level, (5.29)-(5.31)): the control vector u from the estimated
// state and the coordination level's demanded accelerations, by the model's dynamical task —
// Newton-Euler (5.23)-(5.24), acceleration (5.25)-(5.26) and joint-force (5.27)-(5.28) rows with
// D1 = d1 — and explicit rows z = z_d whose weights D0 rank the demands (section 6.1.2: keep the
// constraints first, then the demanded accelerations, then small u, then small hinge forces).
//
//  * constant rows: D0 and z_d = 0 per column name (`d0`), e.g. "ddrot:cart.3" = 1;
//  * signal rows (`demands`): z_d and D0 from signals the coordination level writes each cycle;
//  * bounded dofs (`bounded`, Boundary Test): weight w in [0, 1] and demand from the boundary test
//    of the previous cycle: D0 = w bound_d0 on the dof's acceleration with that demand, and the
//    dof's joint-force row weighted (1 - w) d1 — w = 1 is the "active" constraint of Example 5.6.
//
// Outputs: u (Model::actuators), the predicted accelerations (model_signals.hpp), the hinge torques
// and forces tau_a, f_a (per hinge: n_rot then n_trans world components, Layout order) and, per
// dof, the constraint force its joint row leaves unexplained (non-zero where a bound holds the dof).
// With `predict_with_limits`, a u beyond the model's actuator limits is clipped and the
// accelerations are predicted for the clipped u (a forward solve with the same plan), since that is
// what the plant will get.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

struct DemandRow {
  std::string column;  ///< Task::column_name of the dynamical task, e.g. "ddX:pole.2"
  std::string value;   ///< signal [1]: z_d
  std::string weight;  ///< signal [1]: D0 (>= 0)
};

struct DynamicalConstraintsOptions {
  double d1 = 1.0;
  std::map<std::string, double> d0;  ///< constant explicit rows (z_d = 0) by column name
  std::vector<DemandRow> demands;
  std::vector<int> bounded;          ///< Model::dofs with a boundary test (its signals, below)
  double bound_d0 = 1.0;
  bool predict_with_limits = true;
  std::string state = "estimate", u = "u", accelerations = "accelerations", constraint_forces = "constraint forces";
  std::string hinge_forces = "hinge forces";
  std::string bound_weight = "boundary weight", bound_demand = "boundary demand";
};

class DynamicalConstraints final : public Node {
 public:
  /// Throws std::invalid_argument naming unknown columns, a demand on a column twice, bad weights.
  DynamicalConstraints(const model::Model& model, DynamicalConstraintsOptions options, std::string name = "dynamical constraints");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  std::optional<ImplicitInfo> implicit() const override { return lsq_.info(); }
  const mechanics::Task& task() const { return task_; }

 private:
  void outputs_from(std::span<const double> z, Signals& sig);

  const model::Model& m_;
  DynamicalConstraintsOptions o_;
  mechanics::Task task_;
  LsqTask lsq_;
  mechanics::StateVector sv_;
  mechanics::Kinematics kin_;
  model::State s_;
  std::vector<double> d0_const_;   ///< D0 of the constant rows
  std::vector<int> demand_col_, bound_col_;
  std::vector<double> fwd_d0_, fwd_zd_;  ///< explicit rows of the forward solve with clipped u (same A, b, D1)
  std::vector<double> z_fwd_;
  SignalId state_, u_, acc_, cf_, hf_, bw_, bd_;
  std::vector<SignalId> demand_value_, demand_weight_;
};

}  // namespace dyadic::control
