#include "dyadic/control/biped_state_detection.hpp"

#include <cmath>

namespace dyadic::control {

namespace fuzzy {
const char* name(int i) {
  static const char* n[] = {"IS", "RL", "ER", "EL", "CR", "CL", "ST", "BP", "SR_d", "SL_d", "SR", "SL",
                            "TB_d4_2", "TB_d5_2", "TB_d9_2", "TB_d10_2"};
  return i >= 0 && i < count ? n[i] : "?";
}
}  // namespace fuzzy

namespace {
double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }
double lim01(double x) { return limit(0.0, 1.0, x); }
}  // namespace

StateDetection::StateDetection(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                               StateDetectionOptions o, std::string name)
    : Node(std::move(name), Level::coordination), p_(parts), est_(std::move(estimate)), o_(std::move(o)) {
  inputs_ = {{o_.contact, p_.num_switches, "contact switches (6.19)"},
             {o_.boundary_active, o_.boundary_width, "boundary flags TB_a2 (previous cycle)"},
             {o_.output, fuzzy::count, "TB_d of the previous cycle (Table 6.10)"},
             {o_.velocity, 1, "Xdot_d1_1 (its sign: the walking direction, toe_off)"},
             {o_.backwards, 1, "1: walking backwards"}};
  outputs_ = {{o_.output, fuzzy::count, "IS RL ER EL CR CL ST BP SR_d SL_d SR SL TB_d4_2 TB_d5_2 TB_d9_2 TB_d10_2"},
              {o_.kept, 4, "TB_d4_2 TB_d5_2 TB_d9_2 TB_d10_2: the contacts to keep"}};
}

void StateDetection::bind(const Signals& s) {
  contact_ = s.id(o_.contact), tb_ = s.id(o_.boundary_active), out_ = s.id(o_.output), kept_ = s.id(o_.kept);
  vel_ = s.id(o_.velocity), backwards_ = s.id(o_.backwards);
}

void StateDetection::compute(double x1, double v1, double v1y, double x4, double v4, double x7, double v7,
                             const std::array<double, 4>& c, const std::array<double, 4>& tb,
                             const std::array<double, 4>& tbd, std::span<double> out, const Ours& ours) {
  using namespace fuzzy;
  // Table 6.8. IS steps from 0 to 1 at x = 0.02 (the text's 0.02 + 1e-20 is 0.02 in doubles).
  static const Interp is_f{{0.0, 0.0}, {0.02, 0.0}, {std::nextafter(0.02, 1.0), 1.0}, {0.03, 1.0}};
  static const Interp rl_f{{-0.1, 0.0}, {-0.05, 0.0}, {0.05, 1.0}, {0.1, 1.0}};
  static const Interp end_f{{0.0, 0.0}, {0.4, 0.0}, {0.6, 1.0}, {1.0, 1.0}};
  static const Interp st_f{{-1.5, 1.0}, {-1.0, 1.0}, {-0.7, 0.0}, {0.0, 0.0}};
  const double cp = 2.0 * (x1 + 0.18 * v1) - (x4 + x7);
  const bool back = v1 < 0;
  const double is_x = ours.is_mirrored && back ? -cp - std::abs(x4 - x7) + 2.0 * ours.backward_start : cp - sgn(v1) * std::abs(x4 - x7);
  const double end_shift = back ? ours.backward_end : 0.0;
  out[IS] = ours.is_prev && ours.is_band > 0 && is_x > 0.02 - ours.is_band ? 1.0 : is_f(is_x);
  const double rl_x = std::abs(x1 - x4) - std::abs(x1 - x7);
  out[RL] = ours.rl >= 0 ? ours.rl : rl_f(rl_x);
  out[ER] = end_f(sgn(v1) * (x4 + 0.05 * v4 - (x7 + 0.05 * v7)) + end_shift);
  out[EL] = end_f(sgn(v1) * (x7 + 0.05 * v7 - (x4 + 0.05 * v4)) + end_shift);
  out[CR] = lim01(c[0] + c[1]);
  out[CL] = lim01(c[2] + c[3]);
  out[ST] = st_f(v1y);
  // Table 6.9.
  out[BP] = lim01(2.0 - out[CR] - out[CL]);
  out[SR_d] = lim01((out[IS] * out[RL] + 1.0 - out[CR]) * (1.0 - out[ER]) * out[CL]);
  out[SL_d] = lim01((out[IS] * (1.0 - out[RL]) + 1.0 - out[CL]) * (1.0 - out[EL]) * out[CR]);
  out[SR] = lim01(out[SR_d] + 1.0 - out[CR]);
  out[SL] = lim01(out[SL_d] + 1.0 - out[CL]);
  // Table 6.10 (the balls add c_4 c_5, c_9 c_10: a flat foot keeps its ball's contact demanded).
  out[TB_d4] = lim01((1.0 - out[SR]) * tb[0] + 10.0 * tbd[0] * out[ER] * (1.0 - tb[0]) + ours.flat[0] * c[0] * c[1]);
  out[TB_d5] = lim01((1.0 - out[SR]) * (1.0 - (1.0 - out[BP]) * ours.toe[0]) * tb[1] + 10.0 * tbd[1] * out[ER] * (1.0 - tb[1]));
  out[TB_d9] = lim01((1.0 - out[SL]) * tb[2] + 10.0 * tbd[2] * out[EL] * (1.0 - tb[2]) + ours.flat[1] * c[2] * c[3]);
  out[TB_d10] = lim01((1.0 - out[SL]) * (1.0 - (1.0 - out[BP]) * ours.toe[1]) * tb[3] + 10.0 * tbd[3] * out[EL] * (1.0 - tb[3]));
}

std::array<double, 2> StateDetection::toe_off(double x1, double x4, double x7, double v_d, double d) {
  const double dir = sgn(v_d);
  const double rear_r = dir * (x7 - x4) > 0 ? 1.0 : 0.0, rear_l = dir * (x4 - x7) > 0 ? 1.0 : 0.0;
  return {rear_r * lim01((dir * (x1 - x4) - d) / 0.05), rear_l * lim01((dir * (x1 - x7) - d) / 0.05)};
}

void StateDetection::evaluate(Signals& sig) {
  const model::State& s = est_->state();
  const auto sw = sig[contact_], tbs = sig[tb_];
  auto out = sig[out_];
  std::array<double, 4> c{}, tb{}, tbd{};
  for (int i = 0; i < 4; ++i) {
    c[i] = sw[p_.contacts[i].switch_index];
    tb[i] = tbs[o_.tb_index[i]];
    tbd[i] = out[fuzzy::TB_d4 + i];
  }
  const bool is_prev = out[fuzzy::IS] > 0.5;  // the previous cycle's IS (feedback, as TB_d)
  const double x1 = s.X[p_.torso].x, x4 = s.X[p_.foot_r].x, x7 = s.X[p_.foot_l].x;
  // Ours: RL decided with hysteresis (see the header).
  const double rl_x = std::abs(x1 - x4) - std::abs(x1 - x7);
  if (rl_x > o_.rl_hysteresis) right_ = true;
  else if (rl_x < -o_.rl_hysteresis) right_ = false;
  // The latch of the flat-foot term (see the header), on the previous cycle's SR.
  for (int f = 0; f < 2; ++f) {
    const double ball = c[2 * f], heel = c[2 * f + 1];
    if (!o_.heel_off_latch || out[fuzzy::SR + f] <= 0.5 || ball < 0.5) heel_left_[f] = false;
    else if (heel < 0.5) heel_left_[f] = true;
  }
  Ours ours;
  ours.rl = o_.rl_hysteresis > 0 ? (right_ ? 1.0 : 0.0) : -1.0, ours.is_band = o_.is_hysteresis, ours.is_prev = is_prev;
  const bool backwards = sig[backwards_][0] > 0.5;
  ours.is_mirrored = o_.is_mirrored && (sig[vel_][0] <= 0.0 || backwards);  // only where no forward walk is demanded or made
  ours.flat = {heel_left_[0] ? 0.0 : 1.0, heel_left_[1] ? 0.0 : 1.0};
  if (backwards) ours.backward_start = o_.backward_start, ours.backward_end = o_.backward_end;
  if (o_.toe_off > 0) ours.toe = toe_off(x1, x4, x7, sig[vel_][0], o_.toe_off);
  compute(x1, s.Xdot[p_.torso].x, s.Xdot[p_.torso].y, x4, s.Xdot[p_.foot_r].x, x7, s.Xdot[p_.foot_l].x, c, tb, tbd, out, ours);
  auto kept = sig[kept_];
  for (int i = 0; i < 4; ++i) kept[i] = out[fuzzy::TB_d4 + i];
}

}  // namespace dyadic::control
