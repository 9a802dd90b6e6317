// The hierarchical controller of the biped (section 6.2.2, Fig. 6.27) as a controller graph:
//   information processing: Update & Extrapolation (6.6) with the contact switches (6.19),
//                           Positional and Velocity Constraints with D0 of Tables G.1, G.2;
//   coordination:           the estimate's kinematics (shared), the demanded velocity Xdot_d1_1
//                           (the only feed-forward signal), State Detection (Tables 6.8-6.10),
//                           Feet Coordination (6.23), Demanded Contact Forces (6.25)-(6.33),
//                           Demanded Accelerations (Tables 6.14, 6.15);
//   execution:              Dynamical Constraints (5.29) with D0 of Table G.3 -> u, Boundary Test
//                           (Table 6.16) of the knees, ankles, elbows and the four foot contacts.
// The controller sees only the measured angles and rates of the actuated joints and the contact
// switches of the heels and balls; the torso's pose, the feet and every absolute velocity are
// estimated. Our choices where the text cannot be read are in docs/biped.md.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/graph.hpp"
#include "dyadic/control/update_extrapolation.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct BipedControllerOptions {
  double period = 0.01;  ///< [s] sampling period = extrapolation horizon of (6.6)
  /// The sensor fusion of (6.6) per measured dof; empty: the thesis' p = 1 (the measurement as read).
  FusionGains fusion;
  /// The demanded horizontal torso velocity Xdot_d1_1 [m/s]: (t, v) points, piecewise linear in t,
  /// constant before the first and after the last.
  std::vector<std::pair<double, double>> velocity{{0.0, 0.5}};
  /// Ours [1/s, s]: the demand corrected by the mean velocity's error (VelocityDemandOptions).
  double mean_gain = 0.3, mean_tau = 1.0;
  double height = 1.19;        ///< [m] X_d1_2 of (6.30)
  double lead = 0.8;           ///< [s] Table 6.11 rule 7
  double step_height = 0.14;   ///< [m] Table 6.11 rules 9, 10
  double contact_eps = 0.01;   ///< [m/s^2] Table 6.16's epsilon for contacts (ours: above the solve's residual)
  /// Ours (docs/biped.md): the dynamical constraints never plan a pull on a contact state detection
  /// keeps (TB_d >= 0.5), and a stepping foot is lifted once its contacts are given up.
  bool force_floors = true, swing_lift = true;
  /// Ours: a contact state detection keeps is not released by a predicted lift (Table 6.16's
  /// delta sddot rule), only by its switch or a pulling force.
  bool keep_contacts = true;
  /// D1 of the dynamical task's rows (Table G.3: 1). Above the contact weights of Table 6.15 (up to
  /// 100) the predicted motion obeys the model's dynamics rather than trading them for the demands.
  double dynamics_d1 = 1.0;
  double foot_level_k = 1.0;   ///< [1/s^2] a foot's levelling in the air (Table 6.14: 1)
  /// Ours: a kept contact's planned friction stays within this fraction of its cone (0: off;
  /// DynamicalConstraintsOptions::friction_margin).
  double friction_margin = 0.8;
  double static_speed = 1e-3;  ///< [m/s] Table 6.16: |sdot'_t| below which a contact may be static
  /// Ours: the stepping foot's knee flexed before its lift (DemandedAccelerationsOptions::knee_flex).
  double knee_flex = 0.8;
  /// Ours [1/s, -]: a standing foot on its ball alone has its roll damped
  /// (DemandedAccelerationsOptions::ball_damping; 0 = Table 6.14's levelling).
  double ball_damping = 10.0, ball_weight = 3e-7;
  /// Ours [rad/s]: a standing foot on its heel alone is rolled toes-down onto its ball
  /// (DemandedAccelerationsOptions::heel_roll; 0 = Table 6.14's levelling).
  double heel_roll = 1.0;
  /// Ours [N]: a contact state detection gives up is released below this planned force
  /// (BoundaryTestOptions::release_force).
  double release_force = 5.0;
  /// Ours [m]: IS's hysteresis band (StateDetectionOptions::is_hysteresis).
  double is_hysteresis = 0.0;
  /// Ours: a stepping heel that left once does not re-keep its ball (StateDetectionOptions::heel_off_latch).
  bool heel_off_latch = true;
  /// Ours [m]: the rear heel given up in double support this far behind the torso (StateDetectionOptions::toe_off); 0: off.
  double toe_off = 0.25;
  /// Ours: moving backwards with no forward walk demanded, IS mirrors the forward case
  /// (StateDetectionOptions::is_mirrored).
  bool is_mirrored = true;
  /// Ours, only while walking backwards (backward_below; docs/biped.md "Stopping and walking backwards"):
  /// the kept heel's share of its foot's load and that force's least weight
  /// (ContactForcesOptions::backward_heel_share, backward_heel_weight), the heel
  /// of a foot on its ball alone rolled down [rad/s] (DemandedAccelerationsOptions::heel_down), a
  /// step called and ended earlier [m] (StateDetectionOptions::backward_start, backward_end).
  double backward_heel_share = 0.2, backward_heel_weight = 1e-7, backward_heel_down = 1.5, backward_start = 0.03,
         backward_end = 0.05;
  /// Ours [s], only while walking backwards: rule 7's lead (FeetCoordinationOptions::backward_lead).
  double backward_lead = 1.0;
  /// Ours: the robot walks backwards (the backward_* above, the mirrored IS) while the demand is < 0
  /// and also while its torso's velocity, low-passed with backward_tau [s], is below backward_below
  /// [m/s] (-inf: the demand alone; VelocityDemandOptions::backwards).
  double backward_below = -0.05, backward_tau = 0.3;
  /// Ours, only while the demanded velocity is < 0: the rear stance knee bent in a wide stance the
  /// torso is held in [rad per m of width beyond backward_knee_width m]
  /// (DemandedAccelerationsOptions::knee_bend, knee_width); 0 = off.
  double backward_knee_bend = 4.0, backward_knee_width = 0.2;
  /// Ours: walking forwards, a stance foot's heel lifted under the torso is rolled back down at
  /// backward_heel_down's rate (DemandedAccelerationsOptions::heel_down_forward).
  bool heel_down_forward = true;
  /// Ours [1/s^2]: the balance term of (6.29) while no step is wanted (ContactForcesOptions::
  /// balance_gain; 0 = the thesis), and whether it is one-sided (never against the demanded velocity).
  double balance_gain = 5.0;
  bool balance_one_sided = true;
  /// Ours, off by default: a contact whose switch is off is not estimated below the ground (the
  /// positional fit holds its point on the surface; ConstraintFitOptions::hold_off_contacts_at_surface).
  /// On the MuJoCo plant it keeps the estimate right in single support on a ball (docs/biped.md).
  bool hold_off_contacts = false;
  BipedNames names;
};

/// The graph for `model` (the controller's model) with inputs "meas.q", "meas.qdot" of the dofs
/// `measured` (which must be the ten actuated joints), "meas.contact" (one switch per contact
/// normal dof), "time", and output "u". Throws std::invalid_argument on a model of another shape.
std::unique_ptr<Graph> build_biped_controller(const model::Model& model, const std::vector<int>& measured,
                                              const BipedControllerOptions& options);

}  // namespace dyadic::control
