// A baseline walking controller for the planar biped (examples/biped/biped.yaml): SIMBICON after
// Yin, Loken & van de Panne, "SIMBICON: Simple Biped Locomotion Control" (SIGGRAPH 2007).
// docs/biped.md, "The SIMBICON baseline".
//
// A finite-state machine of four states per gait cycle:
//   state 0  right stance, left swing, for state_duration seconds;
//   state 1  right stance, left swing, until a contact switch of the left foot turns on;
//   states 2, 3  the same mirrored (left stance, right swing).
// Each state has PD targets for the swing hip, swing knee, swing ankle, stance knee and stance
// ankle (Phase; states 0 and 2 share one, 1 and 3 the other). The knees and ankles are servoed in
// their joint coordinates; the torso's pitch and the swing thigh's angle in the world, the swing
// thigh towards
//     theta_d = swing_hip + c_d d + c_v v
// with d = x_com - x_stance_ankle and v = xdot_com (the balance feedback). The stance hip takes
//     tau_stance = -tau_torso - tau_swing
// (world torques on the thighs; tau_torso the PD torque that holds the torso at its pitch). The
// arms are held by joint PD at a fixed posture.
//
// Conventions (the model's): world angles are the bodies' pitch 2 atan2(b3, a), counter-clockwise
// about e3 with e1 the walking direction, so a thigh's angle is positive when its foot is ahead of
// its hip. The options give the swing thigh's target in that sense (forward positive) and the
// torso's as a forward lean (lean = -pitch). Knee and ankle targets are the dofs' own coordinates:
// knee > 0 flexes; ankle < 0 turns the shank forward over the foot (the paper's knee and ankle
// angles are the negatives of these).
//
// A full-state baseline: it needs every dof of the model measured (the scenario's default), and
// computes the torso's pitch, the centre of mass and its velocity and the stance ankle's position
// with the library's forward kinematics (mechanics::complete_state) from the measured coordinates
// and rates, unlike the hierarchical controller, which sees only the ten joints and the contact
// switches. step() allocates nothing.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/controller.hpp"

namespace dyadic::control {

struct SimbiconGain {
  double kp = 0.0;  ///< [N m/rad]
  double kd = 0.0;  ///< [N m s/rad]
};

/// The targets of one state (0/2 or 1/3; the mirrored state swaps the legs).
struct SimbiconPhase {
  double swing_hip = 0.0;     ///< theta_d0 [rad]: the swing thigh's world angle, forward positive
  double swing_knee = 0.0;    ///< [rad] knee dof, > 0 flexed
  double swing_ankle = 0.0;   ///< [rad] ankle dof
  double stance_knee = 0.0;   ///< [rad]
  double stance_ankle = 0.0;  ///< [rad]
  double c_d = 0.0;           ///< [rad/m] on d = x_com - x_stance_ankle
  double c_v = 0.0;           ///< [rad s/m] on v = xdot_com
};

struct SimbiconOptions {
  double state_duration = 0.3;  ///< [s] of states 0 and 2
  /// Targets of states 0/2 (lift the swing leg) and 1/3 (reach for the ground).
  std::array<SimbiconPhase, 2> phases{};
  double torso_lean = 0.0;      ///< [rad] the torso's world target, forward positive (= -pitch)
  /// [s] the lean's target rises linearly from 0 to torso_lean over this time from the first step()
  /// (a start from standing with a forward lean); 0: torso_lean from the start.
  double lean_ramp = 0.0;
  SimbiconGain torso, swing_hip, swing_knee, swing_ankle, stance_knee, stance_ankle, shoulder, elbow;
  double shoulder_target = 0.0;  ///< [rad] both shoulders
  double elbow_target = -0.2;    ///< [rad] both elbows (limits [-pi, 0])
  int start_state = 0;           ///< 0 (right stance first) or 2 (left stance first)

  /// The defaults: a forward walk tuned on the native plant at 1 kHz (docs/biped.md).
  static SimbiconOptions walk();
};

class SimbiconController final : public sim::Controller {
 public:
  /// `measured` = SensorOptions::dofs: must list every dof of `model`. The model must be the
  /// biped's shape: dofs hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1,
  /// shoulder_2, elbow_2 (each driven by an actuator), the hips between the torso and the thighs,
  /// contact normal dofs on both feet. Throws std::invalid_argument otherwise.
  SimbiconController(const model::Model& model, const std::vector<int>& measured, const SimbiconOptions& options);
  void step(double t, const sim::Measurement& y, std::span<double> u) override;

  /// The balance law: theta_d of the swing thigh in state `state` (0..3) for d and v.
  double swing_target(int state, double d, double v) const;

  // What the last step() computed.
  int state() const { return state_; }
  double d() const { return d_; }                ///< x_com - x_stance_ankle [m]
  double v() const { return v_; }                ///< xdot_com [m/s]
  double com_x() const { return com_x_; }        ///< [m]
  double torso_pitch() const { return torso_pitch_; }  ///< world pitch [rad] (CCW)
  double theta_d() const { return theta_d_; }    ///< the swing thigh's target [rad]
  double stance_ankle_x() const { return ankle_x_; }
  /// Back to start_state at the next step.
  void reset();

 private:
  struct Leg {
    int hip = -1, knee = -1, ankle = -1;        ///< dofs
    int hip_u = -1, knee_u = -1, ankle_u = -1;  ///< actuators
    double hip_drive = 1, knee_drive = 1, ankle_drive = 1;
    int thigh = -1;          ///< body
    int ankle_hinge = -1;    ///< its joint: frame (ankle_hinge, ankle_link) of the Kinematics
    int ankle_frame = 1;
    std::vector<int> switches;  ///< indices into Measurement::contact
    double hip_sign = 1.0;      ///< u = hip_sign * (world torque on the thigh)
  };
  struct Arm {
    int dof = -1, u = -1;
    double drive = 1.0, target = 0.0;
    SimbiconGain gain;
  };

  const model::Model& model_;
  SimbiconOptions opt_;
  std::array<Leg, 2> legs_;  ///< [0] right, [1] left
  std::vector<Arm> arms_;
  int torso_ = -1;
  double mass_ = 0.0;
  std::vector<int> meas_of_dof_;  ///< per dof: its index in Measurement::q
  std::vector<double> q_, qdot_;  ///< per dof: the measurement in Model::dofs order
  std::vector<mechanics::TreeHinge> tree_;
  model::State st_;
  mechanics::Kinematics kin_;

  bool started_ = false;
  int state_ = 0;
  double t_state_ = 0.0;  ///< when the current state began
  double t_start_ = 0.0;  ///< the first step()'s time
  double d_ = 0.0, v_ = 0.0, com_x_ = 0.0, torso_pitch_ = 0.0, theta_d_ = 0.0, ankle_x_ = 0.0;
};

}  // namespace dyadic::control
