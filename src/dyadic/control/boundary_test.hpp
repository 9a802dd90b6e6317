// Boundary Test (execution level, Tables 6.2 and 6.16): decides per bounded dof whether the next
// cycle's dynamical constraints treat its bound as active — the explicit row "acceleration =
// demand" weighted and the dof's joint-force row released (Example 5.6) — or not.
//
// End stops (`dofs`: pins and slides with a finite bound, the flags RB_a of Table 6.16). With q the
// dof's coordinate (s' of a slide, b' = sin(phi/2) of a pin, Table 6.6) and
//   delta_min = q_min - q,  delta_max = q_max - q,  delta_acc = qddot_d - qddot,  qddot_d = -k qdot   (6.16), (6.35), (6.36)
// (qddot the acceleration the dynamical constraints predicted, f the constraint force of its joint):
//   0 -> 1   if delta_min > 0 and delta_acc > 0            (beyond the lower bound, moving out)
//   0 -> 1   if delta_max < 0 and delta_acc < 0            (beyond the upper bound, moving out)
//   1 -> 0   at the lower bound if delta_min <= 0 or delta_acc <= -eps or f < 0   (f would pull)
//   1 -> 0   at the upper bound if delta_max >= 0 or delta_acc >= eps or f > 0
// The bound is "ideal" with purely plastic characteristics (the demand kills the rate in 1/k s).
//
// Contacts (`contacts`: contact normal dofs, each with the tangential dof whose friction refers to
// it) have three states, free / static / sliding (Table 6.16's TB_a2 and TB_a1):
//   TB_a2: 0 -> 1 if the contact switch (6.19) is on and (delta_acc > 0 or f_n > 0)
//          1 -> 0 if the switch is off, or delta_acc <= -contact_eps (the demanded motion lifts
//                 the point: Remark 6.2), or f_n < 0 (the ground would have to pull)
//   TB_a1 = 1 (static) if TB_a2 and |f_t| - mu0 f_n <= 0 and |sdot'_t| < static_speed, else 0.
// "Beyond the bound" of a contact is its switch, not the estimated s': the switch is the
// measurement of s' <= 0 (6.19), and the estimate is held at s' = 0 while it is on.
// While static, the tangential acceleration is demanded too (-k sdot'_t); while sliding, its
// joint row becomes Coulomb's f_t = -mu0 sgn(sdot'_t) f_n (Table 6.7; output `sliding`).
//
// Outputs, per bounded dof in the order of bounded_dofs() (end stops, then per contact its normal
// and its tangential dof): `active` in {0, 1} (the joint row is released), `weight` (D0 of the
// acceleration row: bound_d0 for stops, the contact weight of Table 6.15 for contacts), `demand`
// (6.16), `sliding` (sgn for Coulomb rows, else 0). They are read by the dynamical constraints in
// the next cycle (feedback); `active` is also this node's own memory.
#pragma once

#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct BoundaryTestOptions {
  std::vector<int> dofs;      ///< bounded Model::dofs (pins or slides with a finite bound)
  std::vector<int> contacts;  ///< contact normal Model::dofs (Dof::contact_normal)
  double k = 100.0;           ///< [1/s] qddot_d = -k qdot (6.16)
  double eps = 1e-6;          ///< epsilon of Table 6.2 for end stops [acceleration units]
  double contact_eps = 1e-6;  ///< epsilon of Table 6.16 for contacts [m/s^2]
  double static_speed = 1e-3; ///< [m/s] Table 6.16: |sdot'_a2_1| below which a contact may be static
  double bound_d0 = 1.0;      ///< D0 of an active end stop's acceleration row
  std::string state = "estimate", accelerations = "accelerations", constraint_forces = "constraint forces";
  std::string contact_switches = "meas.contact";  ///< [contact normal dofs of the model] (contacts only)
  std::string contact_weight;  ///< optional [contacts]: D0 of an active contact's rows; empty: bound_d0
  /// Optional [contacts]: the coordination level keeps this contact (>= 0.5, e.g. the biped's TB_d).
  /// A kept contact is released only by its switch or a pulling force, not by a predicted lift:
  /// Remark 6.2's lift rule is for the contacts the coordination level gives up (Example 6.2).
  std::string contact_keep;
  /// [N] With contact_keep: a contact the coordination level gives up (< 0.5) is also released once
  /// its planned normal force falls below this (the plan has unloaded it); 0: off. Remark 6.2's lift
  /// rule alone never released a given-up heel that nothing lifted.
  double release_force = 0.0;
  std::string active = "boundary active", weight = "boundary weight", demand = "boundary demand", sliding = "boundary sliding";
};

/// The bounded dofs in the order of the boundary test's outputs: options.dofs, then per contact its
/// normal dof and its tangential (friction) dof if it has one.
std::vector<int> bounded_dofs(const model::Model& model, const BoundaryTestOptions& options);

class BoundaryTest final : public Node {
 public:
  /// Throws std::invalid_argument for a dof without finite bounds, of a ball joint, or a contact
  /// that is not a contact normal dof.
  BoundaryTest(const model::Model& model, BoundaryTestOptions options, std::string name = "boundary test");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override;

 private:
  const model::Model& m_;
  BoundaryTestOptions o_;
  mechanics::StateVector sv_;
  model::State s_;
  std::vector<int> side_;      ///< per end stop: 0 free, -1 held at the lower, +1 at the upper bound
  std::vector<int> tangent_;   ///< per contact: its tangential dof or -1
  std::vector<int> switch_;    ///< per contact: its index among the model's contact normal dofs
  std::vector<char> touching_; ///< per contact: TB_a2
  SignalId state_, acc_, cf_, sw_, cw_, keep_, active_, w_, dem_, sl_;
};

}  // namespace dyadic::control
