#include "dyadic/control/biped_demanded_accelerations.hpp"

#include <algorithm>
#include <cmath>

#include "dyadic/control/biped_state_detection.hpp"
#include "dyadic/control/weights.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {

namespace {
// Entries of the demand signal.
enum : int {
  W_BODY = 0,       // omegadot of the ten bodies other than the torso (Model::bodies order)
  X_THIGH_R = 10, X_THIGH_L, X_FOOT_R, Y_FOOT_R, X_FOOT_L, Y_FOOT_L,
  KNEE_R, ANKLE_R, KNEE_L, ANKLE_L, HIP_R, HIP_L, SHOULDER_1, ELBOW_1, SHOULDER_2, ELBOW_2, COUNT
};
double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }
}  // namespace

DemandedAccelerations::DemandedAccelerations(const model::Model& model, const BipedParts& parts,
                                             std::shared_ptr<const EstimateKinematics> estimate, DemandedAccelerationsOptions o,
                                             std::string name)
    : Node(std::move(name), Level::coordination), m_(model), p_(parts), est_(std::move(estimate)), o_(std::move(o)) {
  if (model.num_bodies() != 11) throw std::invalid_argument(this->name() + ": the biped has 11 bodies");
  columns_.resize(COUNT);
  for (int b = 1; b <= 11; ++b)
    if (b != p_.torso) limbs_.push_back(b);
  for (int i = 0; i < 10; ++i) columns_[W_BODY + i] = "ddrot:" + model.bodies[limbs_[i]].name + ".z";
  columns_[X_THIGH_R] = "ddX:" + model.bodies[p_.thigh_r].name + ".x";
  columns_[X_THIGH_L] = "ddX:" + model.bodies[p_.thigh_l].name + ".x";
  columns_[X_FOOT_R] = "ddX:" + model.bodies[p_.foot_r].name + ".x";
  columns_[Y_FOOT_R] = "ddX:" + model.bodies[p_.foot_r].name + ".y";
  columns_[X_FOOT_L] = "ddX:" + model.bodies[p_.foot_l].name + ".x";
  columns_[Y_FOOT_L] = "ddX:" + model.bodies[p_.foot_l].name + ".y";
  const int joints[] = {p_.knee_r, p_.ankle_r, p_.knee_l, p_.ankle_l, p_.hip_r, p_.hip_l,
                        p_.arm_dofs[0], p_.arm_dofs[1], p_.arm_dofs[2], p_.arm_dofs[3]};
  for (int i = 0; i < 10; ++i) columns_[KNEE_R + i] = "ddq:" + model.dofs[joints[i]].name;
  inputs_ = {{o_.fuzzy, fuzzy::count, "state detection"},
             {o_.feet, 6, "feet coordination (6.23)"},
             {o_.forces, 8, "demanded contact forces (6.32), (6.33)"},
             {o_.contact, p_.num_switches, "contact switches (6.19)"},
             {o_.velocity, 1, "Xdot_d1_1 (its sign: knee_bend)"},
             {o_.backwards, 1, "1: walking backwards"}};
  outputs_ = {{o_.demand, COUNT, "Table 6.14"}, {o_.weights, COUNT, "Table 6.15, G.3"},
              {o_.contact_weights, 4, "Table 6.15: d_sddot' of the contacts"}};
}

void DemandedAccelerations::bind(const Signals& s) {
  fuzzy_ = s.id(o_.fuzzy), feet_ = s.id(o_.feet), forces_ = s.id(o_.forces), contact_ = s.id(o_.contact), vel_ = s.id(o_.velocity);
  backwards_ = s.id(o_.backwards);
  demand_ = s.id(o_.demand), weights_ = s.id(o_.weights), cw_ = s.id(o_.contact_weights);
}

void DemandedAccelerations::evaluate(Signals& sig) {
  using namespace fuzzy;
  const model::State& s = est_->state();
  const auto f = sig[fuzzy_], feet = sig[feet_], forces = sig[forces_], sw = sig[contact_];
  auto dem = sig[demand_], w = sig[weights_], cw = sig[cw_];
  const double c4 = sw[p_.contacts[0].switch_index], c5 = sw[p_.contacts[1].switch_index];
  const double c9 = sw[p_.contacts[2].switch_index], c10 = sw[p_.contacts[3].switch_index];
  const bool backward = sig[backwards_][0] > 0.5 && s.Xdot[p_.torso].x < 0.0;  // walking and moving backwards
  const double air_r = 1.0 - limit(0.0, 1.0, c4 + c5), air_l = 1.0 - limit(0.0, 1.0, c9 + c10);
  // A standing foot (not stepping) on its ball alone, on its heel alone: right, left.
  const double ball_only[2] = {c4 * (1.0 - c5) * (1.0 - f[SR]), c9 * (1.0 - c10) * (1.0 - f[SL])};
  const double heel_only[2] = {c5 * (1.0 - c4) * (1.0 - f[SR]), c10 * (1.0 - c9) * (1.0 - f[SL])};
  // Whether each foot's heel has touched since the foot was last in the air (a ball-first landing has not).
  for (int side = 0; side < 2; ++side) {
    if (sw[p_.contacts[2 * side + 1].switch_index] > 0.5) heel_was_down_[side] = true;
    else if ((side == 0 ? air_r : air_l) > 0.5) heel_was_down_[side] = false;
  }
  // Ours (heel_down_forward): foot `side` stands on its ball alone in single support, its heel was
  // down since it landed, the torso is over the foot (at least 0.05 m ahead of its heel: not a foot
  // just set down ahead of the torso) and Table 6.8's capture point x1 + 0.18 v1 lies behind the
  // ball. The ball cannot hold the torso there, so the heel is rolled back down.
  const auto heel_down_forward = [&](int side) {
    if (!o_.heel_down_forward || !heel_was_down_[side] || (side == 0 ? air_l : air_r) < 0.5) return false;
    const double x1 = s.X[p_.torso].x, ball = p_.contacts[2 * side].point(s).x, heel = p_.contacts[2 * side + 1].point(s).x;
    return x1 > heel + 0.05 && x1 + 0.18 * s.Xdot[p_.torso].x < ball;
  };
  // Bodies' rotations: damped to rest, the feet levelled (Table 6.14: stiffness 1, damping 1). A
  // foot in the air is levelled with the option's stiffness k and critical damping 2 sqrt(k).
  for (int i = 0; i < 10; ++i) {
    const int b = limbs_[i];
    const double om = s.omega[b].z;
    const int side = b == p_.foot_r ? 0 : b == p_.foot_l ? 1 : -1;  // the foot's, or -1
    const bool foot = side >= 0;
    const bool arm = std::find(p_.arms.begin(), p_.arms.end(), b) != p_.arms.end();
    const double air = side == 0 ? air_r : side == 1 ? air_l : 0.0;
    const double phi_b = 2.0 * std::atan2(s.R[b].b.z, s.R[b].a);
    const double k = 1.0 + (o_.foot_level_k - 1.0) * air;
    dem[W_BODY + i] = foot ? k * (0.0 - phi_b) - (k > 1.0 ? 2.0 * std::sqrt(k) : 1.0) * om : -om;
    w[W_BODY + i] = arm ? 1e-6 : 1e-8;  // Table G.3: legs 1e-8, arms 1e-6
    // Ours: a standing foot on its ball alone rolls over it only slowly (ball_damping).
    if (o_.ball_damping > 0 && foot && ball_only[side] > 0.5) dem[W_BODY + i] = -o_.ball_damping * om, w[W_BODY + i] = o_.ball_weight;
    // Ours: a standing foot on its heel alone is rolled toes-down onto its ball (heel_roll):
    // where the ground falls away ahead, Table 6.14's levelling held the ball off it.
    // Ours: walking backwards, a foot that landed on its ball alone is rolled heel-down (heel_down);
    // forwards only a stance foot whose heel lifted under the torso (heel_down_forward).
    if (o_.heel_down > 0 && foot && ball_only[side] > 0.5 && (backward || heel_down_forward(side)))
      dem[W_BODY + i] = 20.0 * (o_.heel_down - om), w[W_BODY + i] = o_.ball_weight;
    else if (o_.heel_roll > 0 && foot && heel_only[side] > 0.5) dem[W_BODY + i] = 20.0 * (-o_.heel_roll - om), w[W_BODY + i] = o_.ball_weight;
  }
  // Feet to the feet coordination's demands while in the air.
  const auto foot_x = [&](int b, double xd, double vd) {
    return limit(-50.0, 50.0, 20.0 * (xd - s.X[b].x) + 2.0 * std::sqrt(20.0) * (vd - s.Xdot[b].x));
  };
  const auto foot_y = [&](int b, double yd) { return 200.0 * (yd - s.X[b].y) + 2.0 * std::sqrt(200.0) * (0.0 - s.Xdot[b].y); };
  dem[X_FOOT_R] = foot_x(p_.foot_r, feet[0], feet[4]), dem[Y_FOOT_R] = foot_y(p_.foot_r, feet[1]);
  dem[X_FOOT_L] = foot_x(p_.foot_l, feet[2], feet[5]), dem[Y_FOOT_L] = foot_y(p_.foot_l, feet[3]);
  // Ours: a stepping foot whose contacts state detection has given up (TB_d -> 0) is lifted
  // while it still touches, so its last contact can be released (Example 6.2, Remark 6.2).
  const double lift_r = o_.swing_lift ? f[SR] * (1.0 - f[TB_d4]) * (1.0 - f[TB_d5]) : 0.0;
  const double lift_l = o_.swing_lift ? f[SL] * (1.0 - f[TB_d9]) * (1.0 - f[TB_d10]) : 0.0;
  // Joints (Table 6.14): phi' the pin angle, theta' its rate.
  const auto phi = [&](int d) { return sim::dof_coordinate(m_, s, d); };
  const auto rate = [&](int d) { return s.theta[m_.dofs[d].index_in_kind]; };
  const double k10 = M_PI / 18.0, k5 = -M_PI / 36.0;
  // Ours: the lift while touching waits for the knee's bend (knee_flex).
  const auto bend = [&](int knee) { return o_.knee_flex > k10 ? limit(0.0, 1.0, (phi(knee) - k10) / (o_.knee_flex - k10)) : 1.0; };
  w[X_FOOT_R] = 1e-5 * air_r, w[Y_FOOT_R] = 1e-4 * std::max(air_r, lift_r * bend(p_.knee_r));
  w[X_FOOT_L] = 1e-5 * air_l, w[Y_FOOT_L] = 1e-4 * std::max(air_l, lift_l * bend(p_.knee_l));
  // Thighs follow their feet while behind the torso (Table 6.15).
  static const Interp behind{{-0.2, 1e-10}, {0.0, 1e-10}, {0.02, 1.0}, {0.07, 2.0}, {0.1, 2.0}};
  const double dir = sgn(s.Xdot[p_.torso].x), x1 = s.X[p_.torso].x;
  dem[X_THIGH_R] = 0.3 * dem[X_FOOT_R], w[X_THIGH_R] = w[X_FOOT_R] * behind(dir * (x1 - s.X[p_.thigh_r].x));
  dem[X_THIGH_L] = 0.3 * dem[X_FOOT_L], w[X_THIGH_L] = w[X_FOOT_L] * behind(dir * (x1 - s.X[p_.thigh_l].x));
  // Table 6.14's knee law: stiff towards pi/18 while stepping, softer towards `stance` while standing.
  const auto knee = [&](int d, double step, double stance) {
    const double q = phi(d), v = rate(d);
    return step * (200.0 * (k10 - q) - 2.0 * std::sqrt(200.0) * v) + (1.0 - step) * (50.0 * (stance - q) - 2.0 * std::sqrt(50.0) * v);
  };
  // Ours (knee_bend): held back in a wide stance, the rear stance knee bends towards
  // pi/18 + knee_bend (w - knee_width), w the feet's distance, so that the torso can move back over
  // that foot; the front knee and every stepping part keep Table 6.14's pi/18.
  double stance_r = k10, stance_l = k10;
  if (o_.knee_bend > 0 && sig[vel_][0] < 0 && s.Xdot[p_.torso].x > 0.5 * sig[vel_][0] && air_r < 0.5 && air_l < 0.5) {
    const double width = std::abs(s.X[p_.foot_r].x - s.X[p_.foot_l].x);
    const double bent = k10 + o_.knee_bend * std::max(0.0, width - o_.knee_width);
    (s.X[p_.foot_r].x < s.X[p_.foot_l].x ? stance_r : stance_l) = bent;
  }
  static const Interp knee_w{{0.0, 1e-10}, {5.0, 1e-10}, {10.0, 1e-6}, {15.0, 1e-5}, {20.0, 1e-4}, {50.0, 1e-4}};
  dem[KNEE_R] = knee(p_.knee_r, f[SR], stance_r), w[KNEE_R] = f[SR] * knee_w(dem[KNEE_R]) + 1e-6 * (1.0 - f[SR]);
  dem[KNEE_L] = knee(p_.knee_l, f[SL], stance_l), w[KNEE_L] = f[SL] * knee_w(dem[KNEE_L]) + 1e-6 * (1.0 - f[SL]);
  if (o_.knee_flex > k10) {  // ours: a stepping foot that still touches flexes its knee first
    const auto flex = [&](int d) { return 200.0 * (o_.knee_flex - phi(d)) - 2.0 * std::sqrt(200.0) * rate(d); };
    const double touch_r = lift_r * (1.0 - air_r), touch_l = lift_l * (1.0 - air_l);
    if (touch_r > 0) dem[KNEE_R] = flex(p_.knee_r), w[KNEE_R] = std::max(w[KNEE_R], 1e-5 * touch_r);
    if (touch_l > 0) dem[KNEE_L] = flex(p_.knee_l), w[KNEE_L] = std::max(w[KNEE_L], 1e-5 * touch_l);
  }
  const auto ankle = [&](int d) { return 50.0 * (k5 - phi(d)) - 2.0 * std::sqrt(50.0) * rate(d); };
  dem[ANKLE_R] = ankle(p_.ankle_r), w[ANKLE_R] = 1e-5 * f[SR] + 1e-10 * (1.0 - f[SR]);
  dem[ANKLE_L] = ankle(p_.ankle_l), w[ANKLE_L] = 1e-5 * f[SL] + 1e-10 * (1.0 - f[SL]);
  const auto level = [&](int d, double target) { return (target - phi(d)) - 2.0 * rate(d); };
  dem[HIP_R] = level(p_.hip_r, 0.0), dem[HIP_L] = level(p_.hip_l, 0.0), w[HIP_R] = w[HIP_L] = 1e-19;
  dem[SHOULDER_1] = level(p_.arm_dofs[0], 0.0), dem[SHOULDER_2] = level(p_.arm_dofs[2], 0.0);
  dem[ELBOW_1] = level(p_.arm_dofs[1], k10), dem[ELBOW_2] = level(p_.arm_dofs[3], k10);
  w[SHOULDER_1] = w[SHOULDER_2] = w[ELBOW_1] = w[ELBOW_2] = 1e-9;
  // Contacts: how firmly an active contact is held, by its demanded normal force.
  static const Interp contact_w{{0.0, 0.1}, {2.0, 0.1}, {3.0, 1.0}, {400.0, 1.0}, {600.0, 100.0}, {1000.0, 100.0}};
  for (int c = 0; c < 4; ++c) cw[c] = contact_w(forces[2 * c + 1]);
}

}  // namespace dyadic::control
