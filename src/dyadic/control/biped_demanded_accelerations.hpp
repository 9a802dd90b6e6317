// Demanded Accelerations (coordination level of the biped, section 6.2.2, Tables 6.14, 6.15): the
// demanded accelerations of the limbs and joints and their weights for the dynamical constraints,
// chosen for critical damping:
//   omegadot_d_alpha = -omega_alpha3                               alpha in {2, 3, 5, 6, 8, 9, 10, 11}
//   omegadot_d_alpha3 = (0 - phi_alpha3) - omega_alpha3            alpha in {4, 7} (feet level)
//   Xddot_d_alpha_1 = 0.3 Xddot_d(alpha+2)_1                       alpha in {2, 5} (thigh follows its foot)
//   Xddot_d_alpha_1 = limit_[-50,50](20 (X_d_alpha_1 - X_alpha_1) + 2 sqrt(20) (Xdot_d_alpha_1 - Xdot_alpha_1))   feet
//   Xddot_d_alpha_2 = 200 (X_d_alpha_2 - X_alpha_2) + 2 sqrt(200) (0 - Xdot_alpha_2)                              feet
//   thetadot'_d_a = (0 - phi'_a) + 2 (0 - theta'_a)                a in {1, 6, 11, 13} (hips, shoulders)
//   thetadot'_d_2 = SR (200 (pi/18 - phi'_2) - 2 sqrt(200) theta'_2) + (1 - SR)(50 (pi/18 - phi'_2) - 2 sqrt(50) theta'_2)
//   thetadot'_d_7 = the same with SL                               (knees)
//   thetadot'_d_a = 50 (-pi/36 - phi'_a) - 2 sqrt(50) theta'_a    a in {3, 8} (ankles)
//   thetadot'_d_a = (pi/18 - phi'_a) - 2 theta'_a                  a in {12, 14} (elbows)
// Weights (Table 6.15; G.3 for the constant ones):
//   d_xddot4_1 = 1e-5 (1 - limit_[0,1](c4 + c5)), d_xddot4_2 = 1e-4 (1 - ...): only a foot in the air
//   d_xddot2_1 = d_xddot4_1 X, X = interp{(-0.2,1e-10),(0,1e-10),(0.02,1),(0.07,2),(0.1,2)}(sgn(Xdot1_1)(X1_1 - X2_1))
//   d_thetadot'_knee = SR X_a + 1e-6 (1 - SR), X_a = interp{(0,1e-10),(5,1e-10),(10,1e-6),(15,1e-5),(20,1e-4),(50,1e-4)}(thetadot'_d)
//   (the OCR has (15, 1e-8), which dips between 1e-6 and 1e-4; we read the 8 as a misread 5)
//   d_thetadot'_ankle = 1e-5 SR + 1e-10 (1 - SR);  left leg with SL
//   d_sddot'_a = interp{(0,0.1),(2,0.1),(3,1),(400,1),(600,100),(1000,100)}(f_da2)   (contacts: `contact weights`)
//   omegadot: 1e-8 legs, 1e-6 arms; thetadot' hips 1e-19, arms 1e-9 (Table G.3).
// Ours (ball_damping): a standing foot on its ball alone: omegadot_d = -c omega, weight ball_weight.
// Ours (heel_roll r): a standing foot on its heel alone: omegadot_d = 20 (-r - omega) (toes down at
// the rate r), weight ball_weight.
// Readings of the OCR: Table 6.14's "Xddot_d_alpha_2 = 0.3 Xddot_d_alpha+2" is the thigh's
// horizontal demand (its weight in Table 6.15 is horizontal) coupled to its own foot (alpha + 2),
// and Table 6.15's d_xddot2_1 = d_xddot5_1 X is the same leg's foot weight d_xddot4_1 X; the feet's
// horizontal law damps towards Xdot_d_alpha_1 of the feet coordination (6.23) — which it computes
// for this use — where the OCR shows 0; the left leg's weights use SL where the text repeats SR.
//
// Inputs: `fuzzy`, `feet demand` [6], `contact force demand` [8], the contact switches; the
// estimate through a shared EstimateKinematics. Outputs: `acceleration demand` [count],
// `acceleration weights` [count] (entries: demand_column()), `contact weights` [4].
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"

namespace dyadic::control {

struct DemandedAccelerationsOptions {
  std::string fuzzy = "fuzzy", feet = "feet demand", forces = "contact force demand", contact = "meas.contact";
  std::string velocity = "velocity demand";  ///< [1] the demand: knee_bend acts while it is < 0
  std::string backwards = "backwards";  ///< [1] > 0.5: walking backwards (VelocityDemandOptions::backwards)
  std::string demand = "acceleration demand", weights = "acceleration weights", contact_weights = "contact weights";
  /// Ours: the stepping foot's vertical demand (Table 6.14) is weighted 1e-4 SR (1 - TB_d_ball)(1 - TB_d_heel)
  /// also while it still touches (Table 6.15 weights it only in the air), so its last contact lifts.
  bool swing_lift = true;
  /// Stiffness [1/s^2] of a foot's levelling while it is in the air (Table 6.14: 1, with damping 1);
  /// above 1 the damping is critical, 2 sqrt(k).
  double foot_level_k = 1.0;
  /// Ours [rad] (0: off): while the stepping foot still touches (the swing lift above), its knee is
  /// flexed towards this angle (stiffness 200, critical damping, weight 1e-5) and the foot's
  /// vertical demand is weighted only in proportion to the knee's bend beyond Table 6.14's pi/18,
  /// reaching full weight at this angle: lifting a foot on a nearly straight knee is singular, and
  /// the optimum whipped the leg (docs/biped.md).
  double knee_flex = 0.0;
  /// Ours [1/s] (0: off): a standing foot on its ball alone (ball switch on, heel switch off, the
  /// foot not stepping: 1 - SR) has its roll damped, omegadot_d = -ball_damping omega, weighted
  /// `ball_weight`, instead of Table 6.14's levelling weighted Table G.3's 1e-8. With 1e-8 the
  /// optimum rolled a stance foot over its ball at up to 20 rad/s (a push-off that throws the
  /// robot into the air, and a torso pitch the joint angles and one contact cannot observe).
  double ball_damping = 0.0;
  double ball_weight = 3e-7;
  /// Ours [rad/s] (0: off): a standing foot on its heel alone (heel switch on, ball switch off,
  /// not stepping) is rolled toes-down at this rate, omegadot_d = 20 (-heel_roll - omega), weighted
  /// `ball_weight`, instead of Table 6.14's levelling, which holds the foot level in the world:
  /// where the ground falls away under the ball (a slope down, the start of one up) that held the
  /// ball off the ground and the robot stood on its heel alone until it fell.
  double heel_roll = 0.0;
  /// Ours [rad/s] (0: off), only while walking backwards (`backwards`) and the torso moves backwards
  /// (estimated): a standing foot on its ball alone is rolled heel-down at this rate, omegadot_d =
  /// 20 (heel_down - omega), weighted `ball_weight`, instead of the ball damping. Walking backwards
  /// a foot lands on its ball; with the damping its heel stayed up and the torso ran backwards over
  /// the ball (docs/biped.md).
  double heel_down = 0.0;
  /// Ours, walking forwards: the same heel-down roll (at the rate heel_down) for a stance foot on
  /// its ball alone in single support whose heel was down since it landed, with the torso over the
  /// foot (at least 0.05 m ahead of the heel) and Table 6.8's capture point x1 + 0.18 v1 behind the
  /// ball. There the ball cannot hold the torso: a robot lighter than its model, or noisy joint
  /// rates, lifted the stance heel at the first step and it fell backwards (docs/biped.md).
  bool heel_down_forward = false;
  /// Ours [rad per m] (0: off), only while the demanded velocity is < 0, both feet touch and the
  /// torso moves backwards at less than half the demand: the rear foot's knee (the leading one
  /// walking backwards) is bent towards pi/18 + knee_bend (w - knee_width), w the feet's distance,
  /// instead of Table 6.14's pi/18. In the wide stance a forward walk stops in, the two stance knees
  /// held at pi/18 kept the torso from moving back (docs/biped.md).
  double knee_bend = 0.0;
  double knee_width = 0.2;  ///< [m] the stance width from which knee_bend bends the knee
};

class DemandedAccelerations final : public Node {
 public:
  DemandedAccelerations(const model::Model& model, const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                        DemandedAccelerationsOptions options, std::string name = "demanded accelerations");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override { heel_was_down_ = {true, true}; }

  /// The dynamical task's column (Task::column_name) of each entry of the demand signal.
  const std::vector<std::string>& demand_columns() const { return columns_; }
  int count() const { return static_cast<int>(columns_.size()); }

 private:
  const model::Model& m_;
  BipedParts p_;  ///< indices only: copied, so the node needs nothing outside the graph
  std::shared_ptr<const EstimateKinematics> est_;
  DemandedAccelerationsOptions o_;
  std::vector<std::string> columns_;
  std::vector<int> limbs_;  ///< the bodies other than the torso, in Model::bodies order
  SignalId fuzzy_, feet_, forces_, contact_, vel_, backwards_, demand_, weights_, cw_;
  std::array<bool, 2> heel_was_down_{true, true};  ///< per foot: its heel touched since it was last in the air
};

}  // namespace dyadic::control
