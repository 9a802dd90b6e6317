// Boundary Test (execution level, Table 6.2, generalised to any bounded dof as Table 6.16): decides
// per bounded dof whether the next cycle's dynamical constraints treat its bound as active — the
// explicit row "acceleration = demand" with weight 1 and the joint-force row released (Example
// 5.6) — or not (weight 0). With q the dof's coordinate (s' of a slide, b' = sin(phi/2) of a pin,
// Table 6.6) and
//   delta_min = q_min - q,  delta_max = q_max - q,  delta_acc = qddot_d - qddot,  qddot_d = -k qdot   (6.16)
// (qddot the acceleration the dynamical constraints predicted, f the constraint force of its joint):
//   0 -> 1   if delta_min > 0 and delta_acc > 0            (beyond the lower bound, moving out)
//   0 -> 1   if delta_max < 0 and delta_acc < 0            (beyond the upper bound, moving out)
//   1 -> 0   at the lower bound if delta_min <= 0 or delta_acc <= -eps or f < 0   (f would pull)
//   1 -> 0   at the upper bound if delta_max >= 0 or delta_acc >= eps or f > 0
// The bound is "ideal" with purely plastic characteristics (the demand kills the rate in 1/k s).
//
// Inputs: <state>, <accelerations>, <constraint forces>; outputs: <weight> [nb], <demand> [nb]
// (read by the dynamical constraints in the next cycle: feedback).
#pragma once

#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct BoundaryTestOptions {
  std::vector<int> dofs;  ///< bounded Model::dofs (pins or slides with a finite bound)
  double k = 100.0;       ///< [1/s] qddot_d = -k qdot (6.16)
  double eps = 1e-6;      ///< epsilon of Table 6.2 [acceleration units]
  std::string state = "estimate", accelerations = "accelerations", constraint_forces = "constraint forces";
  std::string weight = "boundary weight", demand = "boundary demand";
};

class BoundaryTest final : public Node {
 public:
  /// Throws std::invalid_argument for a dof without finite bounds or of a ball joint.
  BoundaryTest(const model::Model& model, BoundaryTestOptions options, std::string name = "boundary test");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override;

 private:
  const model::Model& m_;
  BoundaryTestOptions o_;
  mechanics::StateVector sv_;
  model::State s_;
  std::vector<int> side_;  ///< per bounded dof: 0 free, -1 held at the lower, +1 at the upper bound
  SignalId state_, acc_, cf_, w_, dem_;
};

}  // namespace dyadic::control
