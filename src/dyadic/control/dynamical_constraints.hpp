// Dynamical Constraints (execution level, (5.29)-(5.31)): the control vector u from the estimated
// state and the coordination level's demanded accelerations, by the model's dynamical task —
// Newton-Euler (5.23)-(5.24), acceleration (5.25)-(5.26) and joint-force (5.27)-(5.28) rows with
// D1 = d1 — and explicit rows z = z_d whose weights D0 rank the demands (section 6.1.2: keep the
// constraints first, then the demanded accelerations, then small u, then small hinge forces).
//
//  * constant rows: D0 and z_d = 0 per column name (`d0`), e.g. "ddrot:cart.3" = 1;
//  * signal rows (`demands`): z_d and D0 from signals the coordination level writes each cycle,
//    a scalar signal or one element of a vector signal (many demands from one node);
//  * bounded dofs (`bounded`, Boundary Test, Tables 6.2 and 6.16): from the boundary test of the
//    previous cycle, per bounded dof a flag `active` a in [0, 1], the D0 `weight` w and the
//    `demand` of its acceleration row, and `sliding` (sgn of a sliding contact's velocity, else 0):
//    D0 = w with that demand, the dof's joint-force row weighted (1 - a) d1 — a = 1 is the
//    "active" constraint of Example 5.6 — and a sliding contact's joint row is Coulomb's (Task::fill).
//
// Outputs: u (Model::actuators), the predicted accelerations (model_signals.hpp), the hinge torques
// and forces tau_a, f_a (per hinge: n_rot then n_trans world components, Layout order) and, per
// dof, the constraint force its joint row leaves unexplained (non-zero where a bound holds the dof).
// With `predict_with_limits`, a u beyond the model's actuator limits is clipped and the
// accelerations are predicted for the clipped u (a forward solve with the same plan), since that is
// what the plant will get.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

struct DemandRow {
  std::string column;  ///< Task::column_name of the dynamical task, e.g. "ddX:pole.2"
  std::string value;   ///< signal [width]: z_d is its element `index`
  std::string weight;  ///< signal [width]: D0 (>= 0) is its element `index`
  int index = 0, width = 1;
};

/// A unilateral contact the coordination level wants kept (our addition to section 6.2.2): while
/// its bound is active and `hold` (signal element) is >= 0.5, its force column (e.g. the normal
/// component of the contact hinge's force) is not allowed below the floor. A solve that plans a
/// pulling contact is repeated with that force held at the floor (an active set of at most
/// `floor_passes` passes): the demanded motion yields instead of the plant's foot lifting.
///
/// With `cap_friction` it also keeps the contact's friction inside its cone: while the contact's
/// tangential dof (Model::friction_dof, one of `bounded`) is held static, a solve that plans
/// |f_t| > friction_margin mu f_n is repeated with that dof's joint row set to the cone's edge,
/// f_t = friction_margin mu sgn(f_t) f_n (the Coulomb row of Task::fill with the sign of the
/// planned force). Without it a static plan that needs more friction than the cone holds is
/// flagged sliding by the boundary test, whose Coulomb plan is then inside the cone and flagged
/// static again: the flags and u alternate from cycle to cycle.
struct ForceFloor {
  int dof = -1;        ///< the contact's normal dof (one of `bounded`)
  std::string column;  ///< its force column, e.g. "f:heel_r.y"
  std::string hold;    ///< signal [width]: element `index` >= 0.5 = keep this contact
  int index = 0, width = 1;
  bool cap_friction = false;
};

struct DynamicalConstraintsOptions {
  double d1 = 1.0;
  std::map<std::string, double> d0;  ///< constant explicit rows (z_d = 0) by column name
  std::vector<DemandRow> demands;
  std::vector<int> bounded;          ///< Model::dofs with a boundary test (bounded_dofs(), its signals below)
  bool predict_with_limits = true;
  std::vector<ForceFloor> floors;
  double floor_force = 2.0;   ///< [N] (the floor of (6.33))
  double floor_weight = 1.0;  ///< D0 of a held force's row (as the rows' d1: a hard constraint)
  int floor_passes = 3;
  double friction_margin = 0.8;  ///< the fraction of the friction cone a capped contact may use
  /// Optional: the kinematics of `state`, updated earlier in the cycle (saves this node's own).
  std::shared_ptr<const EstimateKinematics> kinematics;
  std::string state = "estimate", u = "u", accelerations = "accelerations", constraint_forces = "constraint forces";
  std::string hinge_forces = "hinge forces";
  std::string bound_active = "boundary active", bound_weight = "boundary weight", bound_demand = "boundary demand",
              bound_sliding = "boundary sliding";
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
  std::vector<char> demanded_;     ///< per bounded dof: its column also has a demand row
  std::vector<double> fwd_d0_, fwd_zd_;  ///< explicit rows of the forward solve with clipped u (same A, b, D1)
  std::vector<double> z_fwd_;
  std::vector<double> sliding_;          ///< per dof: Task::fill's Coulomb signs
  SignalId state_, u_, acc_, cf_, hf_, ba_, bw_, bd_, bs_;
  std::vector<SignalId> demand_value_, demand_weight_, floor_hold_;
  std::vector<int> floor_col_, floor_bound_;  ///< per floor: its column, its index in `bounded`
  std::vector<int> cap_dof_, cap_bound_;      ///< per floor: its capped tangential dof and its index in `bounded`, or -1
  std::vector<char> floor_held_, cap_held_;   ///< per floor: held at the floor / the cone's edge in this cycle's re-solves
};

}  // namespace dyadic::control
