#include "dyadic/control/biped_contact_forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "dyadic/control/biped_state_detection.hpp"
#include "dyadic/control/weights.hpp"

namespace dyadic::control {

namespace {
enum : int { W1, A1, A2, F0 };  // omegadot_d1_3, Xddot_d1_1, Xddot_d1_2, then f^_a1, f^_a2 per contact
int fx(int c) { return F0 + 2 * c; }
int fy(int c) { return F0 + 2 * c + 1; }

lsq::Pattern forces_pattern() {
  std::vector<int> rows, cols;
  auto add = [&](int r, int c) { rows.push_back(r), cols.push_back(c); };
  add(0, W1);
  for (int c = 0; c < 4; ++c) add(0, fx(c)), add(0, fy(c)), add(1, fx(c)), add(2, fy(c));
  add(1, A1), add(2, A2);
  // z_d: the three demands, and the vertical forces' floors of the realisable re-solve.
  return lsq::Pattern::from_coordinates(3, 11, rows, cols, {1, 0, 1}, {1, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1});
}
}  // namespace

DemandedContactForces::DemandedContactForces(const model::Model& model, const BipedParts& parts,
                                             std::shared_ptr<const EstimateKinematics> estimate, ContactForcesOptions o,
                                             std::string name)
    : Node(std::move(name), Level::coordination), m_(model), p_(parts), est_(std::move(estimate)), o_(std::move(o)), lsq_(forces_pattern()) {
  inputs_ = {{o_.fuzzy, fuzzy::count, "state detection"}, {o_.velocity, 1, "Xdot_d1_1 (feed-forward)"},
             {o_.backwards, 1, "1: walking backwards"}};
  outputs_ = {{o_.torso_demand, 3, "realisable omegadot_d1_3, Xddot_d1_1, Xddot_d1_2"},
              {o_.torso_weights, 3, "Table 6.13: d_omegadot3, d_xddot1, d_xddot2"},
              {o_.force_demand, 8, "(6.32), (6.33): f_da1, f_da2 of ball_r, heel_r, ball_l, heel_l"},
              {o_.force_weights, 8, "Table 6.13: d_fa1, d_fa2"}};
  const lsq::Pattern& pt = lsq_.pattern();
  moment_w_ = pt.find(0, W1), slot_x_ = pt.find(1, A1), slot_y_ = pt.find(2, A2);
  for (int c = 0; c < 4; ++c)
    moment_fy_[c] = pt.find(0, fy(c)), moment_fx_[c] = pt.find(0, fx(c)), sum_fx_[c] = pt.find(1, fx(c)), sum_fy_[c] = pt.find(2, fy(c));
}

void DemandedContactForces::bind(const Signals& s) {
  fuzzy_ = s.id(o_.fuzzy), vel_ = s.id(o_.velocity), backwards_ = s.id(o_.backwards);
  td_ = s.id(o_.torso_demand), tw_ = s.id(o_.torso_weights), fd_ = s.id(o_.force_demand), fw_ = s.id(o_.force_weights);
}

void DemandedContactForces::compute(const model::State& s, std::span<const double> f, double velocity, std::span<double> torso,
                                    std::span<double> torso_w, std::span<double> force, std::span<double> force_w,
                                    bool backwards) {
  using namespace fuzzy;
  const int t = p_.torso;
  const double g = -m_.gravity.y, m1 = m_.bodies[t].mass, I1 = m_.bodies[t].inertia.z;
  const ga::Vec3 X1 = s.X[t];
  const double pitch = 2.0 * std::atan2(s.R[t].b.z, s.R[t].a);
  lsq::ProblemData& v = lsq_.values();
  // Explicit rows (Table 6.12): the demands (6.28)-(6.30), and zero forces where contact should end.
  v.zd[W1] = 20.0 * (0.0 - pitch) + 2.0 * std::sqrt(20.0) * (0.0 - s.omega[t].z);        // (6.28)
  // (6.29), plus ours while no step is wanted (IS = 0): the centre of mass is drawn over the
  // middle of the contact points that are on, else nothing holds a standing robot over its feet.
  double balance = 0.0;
  if (o_.balance_gain > 0 && f[IS] < 1.0) {
    double mx = 0.0, support = 0.0;
    int on = 0;
    for (int b = 1; b <= m_.num_bodies(); ++b) mx += m_.bodies[b].mass * s.X[b].x;
    for (int c = 0; c < 4; ++c)
      if (f[TB_d4 + c] >= 0.5) support += p_.contacts[c].point(s).x, ++on;
    if (on > 0) balance = (1.0 - f[IS]) * o_.balance_gain * (support / on - mx / p_.total_mass);
    // While a velocity is demanded the term never holds the robot back against it: walking
    // slowly, the centre of mass must pass the front foot for IS to call a step.
    if (o_.balance_one_sided && velocity > 0) balance = std::max(balance, 0.0);
    if (o_.balance_one_sided && velocity < 0) balance = std::min(balance, 0.0);
  }
  v.zd[A1] = limit(-2.0, 2.0, 2.0 * std::sqrt(5.0) * (velocity - s.Xdot[t].x) + balance);  // (6.29)
  v.zd[A2] = 10.0 * (o_.height - X1.y) + 2.0 * std::sqrt(10.0) * (0.0 - s.Xdot[t].y);      // (6.30)
  v.d0[W1] = v.d0[A1] = v.d0[A2] = 1e-4;
  for (int c = 0; c < 4; ++c) v.d0[fx(c)] = v.d0[fy(c)] = 1e-4 * (1.0 - f[TB_d4 + c]) + 1e-10, v.zd[fy(c)] = 0.0;
  // Balances (6.25)-(6.27).
  double gravity_moment = 0.0;
  for (int b = 1; b <= m_.num_bodies(); ++b)
    if (b != t) gravity_moment += m_.bodies[b].mass * g * (X1.x - s.X[b].x);
  v.a[moment_w_] = -I1;
  for (int c = 0; c < 4; ++c) {
    const ga::Vec3 pc = p_.contacts[c].point(s);
    v.a[moment_fy_[c]] = pc.x - X1.x;
    v.a[moment_fx_[c]] = X1.y - pc.y;
    v.a[sum_fx_[c]] = 1.0, v.a[sum_fy_[c]] = 1.0;
  }
  v.a[slot_x_] = -m1, v.a[slot_y_] = -m1;
  v.b[0] = gravity_moment, v.b[2] = -p_.total_mass * g;
  lsq_.solve();
  // Our change: the balances with free forces can ask a foot to pull (Example 6.3's situation).
  // Hold every vertical force that falls below its floor at the floor and solve again, so the
  // accelerations handed on are ones the support can carry (an active set on f^_a2 >= floor).
  std::array<bool, 4> shared{};  // ours: the heels held at a share of their foot's load
  if (o_.realisable) {
    std::array<bool, 4> held{};
    std::array<double, 4> floors{};
    for (int c = 0; c < 4; ++c) floors[c] = o_.min_normal * f[TB_d4 + c];
    if (o_.backward_heel_share > 0 && backwards)  // ours: backward_heel_share
      for (int foot = 0; foot < 2; ++foot) {
        const int ball = 2 * foot, heel = 2 * foot + 1;
        if (f[TB_d4 + ball] < 0.5 || f[TB_d4 + heel] < 0.5) continue;
        floors[heel] = std::max(floors[heel], o_.backward_heel_share * (lsq_.z()[fy(ball)] + lsq_.z()[fy(heel)]));
        shared[heel] = true;
      }
    for (int pass = 0; pass < 4; ++pass) {
      bool changed = false;
      for (int c = 0; c < 4; ++c) {
        if (!held[c] && lsq_.z()[fy(c)] < floors[c] - 1e-9) v.zd[fy(c)] = floors[c], v.d0[fy(c)] = 1.0, held[c] = changed = true;
      }
      if (!changed) break;
      lsq_.solve();
    }
  }
  const auto z = lsq_.z();
  torso[0] = z[W1], torso[1] = z[A1], torso[2] = z[A2];
  // Post-processing (6.33): heel and ball of one foot share a deficit below 2 N; then (6.32).
  for (int foot = 0; foot < 2; ++foot) {
    const int ball = 2 * foot, heel = 2 * foot + 1;
    const double fb = z[fy(ball)], fh = z[fy(heel)];
    force[2 * ball + 1] = limit(2.0, 1600.0, limit(2.0, 1600.0, fb) + limit(-1600.0, 2.0, fh));
    force[2 * heel + 1] = limit(2.0, 1600.0, limit(2.0, 1600.0, fh) + limit(-1600.0, 2.0, fb));
  }
  static const Interp d_f1{{-100.0, 1e-10}, {-50.0, 1e-10}, {0.0, 1e-4}, {50.0, 1e-4}};
  static const Interp d_f2{{0.0, 1e-4}, {1.0, 1e-4}, {100.0, 1e-8}, {200.0, 1e-10}, {300.0, 1e-10}};
  for (int c = 0; c < 4; ++c) {
    const double fn = force[2 * c + 1];
    force[2 * c] = limit(-o_.mu0 * fn, o_.mu0 * fn, z[fx(c)]);                                 // (6.32)
    force_w[2 * c] = d_f1(std::abs(z[fx(c)]) - o_.mu0 * z[fy(c)]);
    force_w[2 * c + 1] = d_f2(fn);
    if (shared[c]) force_w[2 * c + 1] = std::max(force_w[2 * c + 1], o_.backward_heel_weight);  // ours
  }
  // Table 6.13: the torso's demands count more while both feet stand and neither steps.
  const double both = f[CR] * f[CL] * (1.0 - f[SR]) * (1.0 - f[SL]);
  torso_w[0] = 1e-4 * (both + 1.0), torso_w[1] = 2e-5 * (both + 1.0), torso_w[2] = 1e-5 * (f[CR] + f[CL] + 1.0);
}

void DemandedContactForces::evaluate(Signals& sig) {
  compute(est_->state(), sig[fuzzy_], sig.scalar(vel_), sig[td_], sig[tw_], sig[fd_], sig[fw_], sig.scalar(backwards_) > 0.5);
}

}  // namespace dyadic::control
