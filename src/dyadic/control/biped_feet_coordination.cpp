#include "dyadic/control/biped_feet_coordination.hpp"

#include <algorithm>

#include "dyadic/control/biped_state_detection.hpp"

namespace dyadic::control {

namespace {
enum : int { X4, Y4, X7, Y7, V4, V7 };
lsq::Pattern feet_pattern() {
  // Row 0: rule 7 on X_d4_1, X_d7_1; row 1: rule 8 on Xdot_d4_1, Xdot_d7_1; both with b.
  const int rows[] = {0, 0, 1, 1}, cols[] = {X4, X7, V4, V7};
  return lsq::Pattern::from_coordinates(2, 6, rows, cols, {1, 1}, {1, 1, 1, 1, 0, 0});
}
}  // namespace

FeetCoordination::FeetCoordination(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                                   FeetCoordinationOptions o, std::string name)
    : Node(std::move(name), Level::coordination), p_(parts), est_(std::move(estimate)), o_(std::move(o)), lsq_(feet_pattern()) {
  inputs_ = {{o_.fuzzy, fuzzy::count, "state detection"}, {o_.backwards, 1, "1: walking backwards"}};
  outputs_ = {{o_.output, 6, "X_d4_1 X_d4_2 X_d7_1 X_d7_2 Xdot_d4_1 Xdot_d7_1 (6.23)"}};
  std::fill(lsq_.values().a.begin(), lsq_.values().a.end(), -1.0);
}

void FeetCoordination::bind(const Signals& s) {
  fuzzy_ = s.id(o_.fuzzy), out_ = s.id(o_.output), backwards_ = s.id(o_.backwards);
}

void FeetCoordination::solve(double x1, double v1, double x4, double x7, std::span<const double> f, std::span<double> z,
                             bool backward) {
  using namespace fuzzy;
  lsq::ProblemData& v = lsq_.values();
  const double rest_r = 0.01 * (1.0 - f[BP] * f[SR_d]), rest_l = 0.01 * (1.0 - f[BP] * f[SL_d]);
  const double press_r = 15.0 * (1.0 - f[SR_d] + f[ST]), lift_r = f[SR_d] * (1.0 - f[ST]);
  const double press_l = 15.0 * (1.0 - f[SL_d] + f[ST]), lift_l = f[SL_d] * (1.0 - f[ST]);
  auto merged = [&](double w1, double z1, double w2, double z2, int col) {  // two explicit rows on one unknown
    v.d0[col] = w1 + w2;
    v.zd[col] = w1 + w2 > 0 ? (w1 * z1 + w2 * z2) / (w1 + w2) : 0.0;
  };
  v.d0[X4] = rest_r, v.zd[X4] = x4;                                   // rule 1
  merged(press_r, o_.press, lift_r, o_.step_height, Y4);               // rules 2, 9
  v.d0[X7] = rest_l, v.zd[X7] = x7;                                   // rule 3
  merged(press_l, o_.press, lift_l, o_.step_height, Y7);               // rules 4, 10
  v.d0[V4] = rest_r, v.d0[V7] = rest_l;                               // rules 5, 6 (z_d = 0)
  const double step = f[BP] * (f[SR_d] + f[SL_d]);
  v.d1[0] = v.d1[1] = step;                                           // rules 7, 8
  const double lead = backward && o_.backward_lead >= 0 ? o_.backward_lead : o_.lead;  // ours: backward_lead
  v.b[0] = 2.0 * (x1 + lead * v1), v.b[1] = 2.0 * v1;
  lsq_.solve();
  std::copy(lsq_.z().begin(), lsq_.z().end(), z.begin());
}

void FeetCoordination::evaluate(Signals& sig) {
  const model::State& s = est_->state();
  const bool backward = sig[backwards_][0] > 0.5;
  solve(s.X[p_.torso].x, s.Xdot[p_.torso].x, s.X[p_.foot_r].x, s.X[p_.foot_l].x, sig[fuzzy_], sig[out_], backward);
}

}  // namespace dyadic::control
