// Feet Coordination (coordination level of the biped, section 6.2.2, (6.23), Table 6.11): the
// implicit subtask that decides where the feet should be. Unknowns
//   z = [X_d4_1, X_d4_2, X_d7_1, X_d7_2, Xdot_d4_1, Xdot_d7_1]                               (6.23)
// and the ten rules of Table 6.11 with their weights d_step_i:
//   1  X_d4_1 - X4_1 = 0                        0.01 (1 - BP SR_d)     right foot stays
//   2  X_d4_2 + 0.02 = 0                        15 (1 - SR_d + ST)     ... pressed on the ground
//   3, 4  the same for the left foot (SL_d)
//   5  Xdot_d4_1 = 0                            0.01 (1 - BP SR_d)
//   6  Xdot_d7_1 = 0                            0.01 (1 - BP SL_d)
//   7  2 (X1_1 + 0.8 Xdot1_1) - X_d4_1 - X_d7_1 = 0   BP (SR_d + SL_d)  step: the torso between the feet
//   8  2 Xdot1_1 - Xdot_d4_1 - Xdot_d7_1 = 0          BP (SR_d + SL_d)
//   9  X_d4_2 - 0.14 = 0                        SR_d (1 - ST)          lift the stepping foot
//   10 X_d7_2 - 0.14 = 0                        SL_d (1 - ST)
// Rules 1-6, 9, 10 are explicit rows on one unknown each; two on the same unknown (2 and 9, 4 and
// 10) are one row with the summed weight and the weighted mean of their demands, which has the
// same minimiser. Rules 7, 8 are the implicit rows A z + b = 0 with D1 = their weights.
// Remark 6.1: for uneven terrain the step height would become X^_0_2 + 0.14.
// Ours (`backward_lead`, only while walking backwards: the `backwards` signal of the demanded
// velocity node): rule 7 with its own lead, so a backward step lands farther behind the torso
// (1.0 s against 0.8: docs/biped.md, "Stopping and walking backwards").
//
// Inputs: `fuzzy` (state detection), `backwards` [1]; the estimate through a shared
// EstimateKinematics.
// Output: `feet demand` [6] = z.
#pragma once

#include <memory>
#include <string>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"

namespace dyadic::control {

struct FeetCoordinationOptions {
  double lead = 0.8;            ///< [s] rule 7: the feet's midpoint leads the torso by lead Xdot1_1
  double step_height = 0.14;    ///< [m] rules 9, 10
  double press = -0.02;         ///< [m] rules 2, 4: a standing foot's demanded height
  double backward_lead = -1.0;  ///< [s] rule 7's lead while walking backwards (< 0: `lead`)
  std::string fuzzy = "fuzzy", output = "feet demand";
  std::string backwards = "backwards";  ///< [1] > 0.5: walking backwards (VelocityDemandOptions::backwards); read for backward_lead
};

class FeetCoordination final : public Node {
 public:
  FeetCoordination(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate, FeetCoordinationOptions options,
                   std::string name = "feet coordination");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  std::optional<ImplicitInfo> implicit() const override { return lsq_.info(); }

  /// Fills the task for the torso's x1, v1, the feet's x4, x7 and the fuzzy variables, solves it
  /// and writes z (6); `backward`: walking backwards (backward_lead). Tested on Example 6.8.
  void solve(double x1, double v1, double x4, double x7, std::span<const double> fuzzy, std::span<double> z,
             bool backward = false);

 private:
  BipedParts p_;  ///< indices only: copied, so the node needs nothing outside the graph
  std::shared_ptr<const EstimateKinematics> est_;
  FeetCoordinationOptions o_;
  LsqTask lsq_;
  SignalId fuzzy_, out_, backwards_;
};

}  // namespace dyadic::control
