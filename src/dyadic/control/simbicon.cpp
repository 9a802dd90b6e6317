// SIMBICON for the planar biped (simbicon.hpp, docs/biped.md "The SIMBICON baseline").
#include "dyadic/control/simbicon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("SimbiconController: " + what); }

/// A planar body's world pitch 2 atan2(b3, a), in [-pi, pi].
double pitch(const ga::Spinor& r) { return std::remainder(2.0 * std::atan2(r.b.z, r.a), 2.0 * std::numbers::pi); }

int dof_named(const model::Model& m, const char* name) {
  const int d = m.dof_index(name);
  if (d < 0) bad(std::string("the model has no dof '") + name + "'");
  if (m.dofs[d].kind != model::DofKind::rotation) bad(std::string("dof '") + name + "' is not a pin");
  return d;
}

/// The actuator that drives dof `d` alone, and its coefficient.
std::pair<int, double> actuator_of(const model::Model& m, int d) {
  const auto drive = m.drive_of(d);
  if (drive.first < 0) bad("no actuator drives dof " + m.dofs[d].name);
  if (m.actuators[drive.first].drives.size() != 1)
    bad("actuator " + m.actuators[drive.first].name + " drives more than dof " + m.dofs[d].name);
  return drive;
}

}  // namespace

// The defaults (docs/biped.md): the targets, c_d and c_v of the paper's Table 1 walk, its knee and
// ankle signs flipped to the model's dofs; the gains ours, set once from the bodies' inertias. They
// walked at the first run on the tuning condition (native plant, 1 kHz, simbicon.yaml's start) and
// were not changed after.
SimbiconOptions SimbiconOptions::walk() {
  SimbiconOptions o;
  o.state_duration = 0.3;
  o.phases[0] = {.swing_hip = 0.4, .swing_knee = 1.1, .swing_ankle = -0.2, .stance_knee = 0.05, .stance_ankle = -0.2, .c_d = 0.0, .c_v = 0.2};
  o.phases[1] = {.swing_hip = -0.7, .swing_knee = 0.05, .swing_ankle = -0.2, .stance_knee = 0.1, .stance_ankle = -0.2, .c_d = 2.2, .c_v = 0.0};
  o.torso_lean = 0.0;
  o.torso = {1000.0, 100.0};
  o.swing_hip = {300.0, 30.0};
  o.swing_knee = {300.0, 30.0};
  o.swing_ankle = {30.0, 3.0};
  o.stance_knee = {300.0, 30.0};
  o.stance_ankle = {300.0, 30.0};
  o.shoulder = {100.0, 10.0};
  o.elbow = {50.0, 5.0};
  return o;
}

SimbiconController::SimbiconController(const model::Model& model, const std::vector<int>& measured,
                                       const SimbiconOptions& options)
    : model_(model), opt_(options), st_(model), kin_(model) {
  if (model.space != model::Space::planar) bad("the model is not planar");
  if (!(opt_.state_duration > 0.0)) bad("the state duration must be > 0");
  if (!(opt_.lean_ramp >= 0.0)) bad("the lean's ramp must be >= 0");
  if (opt_.start_state != 0 && opt_.start_state != 2) bad("the start state must be 0 or 2");

  const int nd = static_cast<int>(model.dofs.size());
  meas_of_dof_.assign(nd, -1);
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (measured[i] < 0 || measured[i] >= nd) bad("a measured dof index is out of range");
    meas_of_dof_[measured[i]] = static_cast<int>(i);
  }
  for (int d = 0; d < nd; ++d)
    if (meas_of_dof_[d] < 0) bad("dof " + model.dofs[d].name + " is not measured (a full-state baseline: measure every dof)");
  q_.assign(nd, 0.0), qdot_.assign(nd, 0.0);

  const char* names[2][3] = {{"hip_r", "knee_r", "ankle_r"}, {"hip_l", "knee_l", "ankle_l"}};
  const std::vector<int> contacts = model.contact_dofs();
  for (int side = 0; side < 2; ++side) {
    Leg& leg = legs_[side];
    leg.hip = dof_named(model, names[side][0]);
    leg.knee = dof_named(model, names[side][1]);
    leg.ankle = dof_named(model, names[side][2]);
    std::tie(leg.hip_u, leg.hip_drive) = actuator_of(model, leg.hip);
    std::tie(leg.knee_u, leg.knee_drive) = actuator_of(model, leg.knee);
    std::tie(leg.ankle_u, leg.ankle_drive) = actuator_of(model, leg.ankle);
    const model::Hinge& hip = model.hinges[model.dofs[leg.hip].hinge];
    leg.thigh = hip.alpha;
    if (torso_ < 0) torso_ = hip.beta;
    if (hip.beta != torso_ || hip.alpha == 0 || hip.beta == 0) bad("the hips must join the thighs to one torso");
    leg.ankle_hinge = model.dofs[leg.ankle].hinge;
    leg.ankle_frame = model.dofs[leg.ankle].link;  // the frame at the pin's pivot
    const int foot = model.hinges[leg.ankle_hinge].alpha;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const model::Hinge& h = model.hinges[model.dofs[contacts[i]].hinge];
      if ((h.alpha == 0 ? h.beta : h.alpha) == foot) leg.switches.push_back(static_cast<int>(i));
    }
    if (leg.switches.empty()) bad("the foot of " + model.dofs[leg.ankle].name + " has no contact");

    // u = hip_sign * (world torque on the thigh): from u dq = tau_thigh d(pitch_thigh - pitch_torso)
    // (the hinge's reaction on the torso is -tau_thigh), with the pitch change of the hip's chain
    // per unit q measured on the hinge's own frames.
    model::State s(model);
    const model::Dof& hd = model.dofs[leg.hip];
    s.link_spinor[hip.links[hd.link].spinor] = ga::from_axis_angle(hd.axis, 0.1);
    kin_.update(model, s);
    const double beta_minus_alpha = pitch(kin_.end(model.dofs[leg.hip].hinge).S) - pitch(s.R[hip.alpha]);
    leg.hip_sign = beta_minus_alpha < 0.0 ? 1.0 : -1.0;
  }
  const char* arm_names[4] = {"shoulder_1", "elbow_1", "shoulder_2", "elbow_2"};
  for (int i = 0; i < 4; ++i) {
    Arm arm;
    arm.dof = dof_named(model, arm_names[i]);
    std::tie(arm.u, arm.drive) = actuator_of(model, arm.dof);
    const bool shoulder = i % 2 == 0;
    arm.target = shoulder ? opt_.shoulder_target : opt_.elbow_target;
    arm.gain = shoulder ? opt_.shoulder : opt_.elbow;
    arms_.push_back(arm);
  }
  for (int b = 1; b <= model.num_bodies(); ++b) mass_ += model.bodies[b].mass;
  tree_ = mechanics::spanning_tree(model);
}

void SimbiconController::reset() { started_ = false; }

double SimbiconController::swing_target(int state, double d, double v) const {
  const SimbiconPhase& p = opt_.phases[state % 2];
  return p.swing_hip + p.c_d * d + p.c_v * v;
}

void SimbiconController::step(double t, const sim::Measurement& y, std::span<double> u) {
  if (!started_) started_ = true, state_ = opt_.start_state, t_state_ = t_start_ = t;

  // The state from the measured dof coordinates and rates (as sim::initial_state builds one).
  const model::Model& m = model_;
  for (std::size_t d = 0; d < m.dofs.size(); ++d) q_[d] = y.q[meas_of_dof_[d]], qdot_[d] = y.qdot[meas_of_dof_[d]];
  sim::set_dof_values(m, q_, qdot_, st_);
  mechanics::complete_state(m, tree_, st_, kin_);
  kin_.update(m, st_);

  ga::Vec3 com, com_v;
  for (int b = 1; b <= m.num_bodies(); ++b) {
    com += m.bodies[b].mass * st_.X[b];
    com_v += m.bodies[b].mass * st_.Xdot[b];
  }
  com = (1.0 / mass_) * com, com_v = (1.0 / mass_) * com_v;

  // The state machine: 0 -> 1 after state_duration, 1 -> 2 at the swing foot's first switch on.
  const auto touches = [&](const Leg& leg) {
    return std::any_of(leg.switches.begin(), leg.switches.end(), [&](int i) { return y.contact[i] != 0; });
  };
  if (state_ % 2 == 0) {
    if (t - t_state_ >= opt_.state_duration) state_ += 1, t_state_ = t;
  } else if (touches(legs_[state_ < 2 ? 1 : 0])) {
    state_ = (state_ + 1) % 4, t_state_ = t;
  }
  const Leg& stance = legs_[state_ < 2 ? 0 : 1];
  const Leg& swing = legs_[state_ < 2 ? 1 : 0];
  const SimbiconPhase& p = opt_.phases[state_ % 2];

  ankle_x_ = kin_.frame(stance.ankle_hinge, stance.ankle_frame).s.x;
  com_x_ = com.x;
  d_ = com.x - ankle_x_;
  v_ = com_v.x;
  theta_d_ = swing_target(state_, d_, v_);
  torso_pitch_ = pitch(st_.R[torso_]);

  const auto pd = [&](const SimbiconGain& g, double target, int dof) {
    const int i = meas_of_dof_[dof];
    return g.kp * (target - y.q[i]) - g.kd * y.qdot[i];
  };
  // World torques: on the torso to hold its pitch, on the swing thigh to hold theta_d; the stance
  // thigh takes what makes the hips' reactions on the torso sum to tau_torso.
  const double lean = opt_.lean_ramp > 0.0 ? opt_.torso_lean * std::min(1.0, (t - t_start_) / opt_.lean_ramp) : opt_.torso_lean;
  const double tau_torso = opt_.torso.kp * (-lean - torso_pitch_) - opt_.torso.kd * st_.omega[torso_].z;
  const double tau_swing =
      opt_.swing_hip.kp * (theta_d_ - pitch(st_.R[swing.thigh])) - opt_.swing_hip.kd * st_.omega[swing.thigh].z;
  const double tau_stance = -tau_torso - tau_swing;

  std::fill(u.begin(), u.end(), 0.0);
  u[swing.hip_u] = swing.hip_sign * tau_swing / swing.hip_drive;
  u[stance.hip_u] = stance.hip_sign * tau_stance / stance.hip_drive;
  u[swing.knee_u] = pd(opt_.swing_knee, p.swing_knee, swing.knee) / swing.knee_drive;
  u[swing.ankle_u] = pd(opt_.swing_ankle, p.swing_ankle, swing.ankle) / swing.ankle_drive;
  u[stance.knee_u] = pd(opt_.stance_knee, p.stance_knee, stance.knee) / stance.knee_drive;
  u[stance.ankle_u] = pd(opt_.stance_ankle, p.stance_ankle, stance.ankle) / stance.ankle_drive;
  for (const Arm& a : arms_) u[a.u] = pd(a.gain, a.target, a.dof) / a.drive;
  for (std::size_t k = 0; k < u.size() && k < m.actuators.size(); ++k)
    u[k] = std::clamp(u[k], m.actuators[k].lower, m.actuators[k].upper);
}

}  // namespace dyadic::control
