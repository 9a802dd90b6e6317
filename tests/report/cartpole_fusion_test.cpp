// The fusion experiment of case 8 (report/cartpole_fusion.hpp) and the steady-state gain
// (control/steady_state_fusion.hpp): on one noise seed of case8.yaml, what the experiment measured
// for docs/cartpole.md — the thesis' p = 0.4 halves the rate error, the prediction's share of it is
// small, extrapolating with the true acceleration changes little, the steady-state gain cuts the
// angle error — and the gain against the Riccati equation it solves.
#include <gtest/gtest.h>

#include <any>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/report/cartpole_fusion.hpp"

namespace {

using namespace dyadic;
namespace rb = report::cartpole;

const std::string kCases = std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cases/";

TEST(SteadyStateFusion, TheGainSolvesTheRiccatiEquation) {
  const double dt = 0.01, sq = 0.1 * M_PI, sv = 0.1 * M_PI, sa = 3.0;
  const control::FusionGain k = control::steady_state_gain(dt, sq, sv, sa);
  // The prior covariance P from K = P (P + R)^-1, i.e. P = K R (I - K)^-1, must reproduce itself
  // through the update and the extrapolation (steady_state_fusion.hpp).
  const double R0 = sq * sq, R1 = sv * sv;
  const double a = 1 - k.qq, b = -k.qv, c = -k.vq, d = 1 - k.vv, det = a * d - b * c;
  const double KR[4] = {k.qq * R0, k.qv * R1, k.vq * R0, k.vv * R1};
  const double inv[4] = {d / det, -b / det, -c / det, a / det};
  const double P[4] = {KR[0] * inv[0] + KR[1] * inv[2], KR[0] * inv[1] + KR[1] * inv[3], KR[2] * inv[0] + KR[3] * inv[2],
                       KR[2] * inv[1] + KR[3] * inv[3]};
  const double post[4] = {a * P[0] + b * P[2], a * P[1] + b * P[3], c * P[0] + d * P[2], c * P[1] + d * P[3]};
  // F post F^T + G G^T sa^2 with F = [1 dt; 0 1], G = [dt^2/2; dt].
  const double g0 = 0.5 * dt * dt, g1 = dt;
  const double n00 = post[0] + dt * (post[1] + post[2]) + dt * dt * post[3] + g0 * g0 * sa * sa;
  const double n01 = post[1] + dt * post[3] + g0 * g1 * sa * sa, n11 = post[3] + g1 * g1 * sa * sa;
  EXPECT_NEAR(n00 / P[0], 1.0, 1e-8);
  EXPECT_NEAR(n01 / P[1], 1.0, 1e-8);
  EXPECT_NEAR(n11 / P[3], 1.0, 1e-8);
  // The angle leans on the integrated rate: its own gain is ~ 1 %, far below the thesis' 0.4.
  EXPECT_NEAR(k.qq, 0.0099, 2e-4);
  EXPECT_NEAR(k.vv, 0.0906, 2e-3);
  EXPECT_GT(k.qv, 0.0);
  EXPECT_NEAR(k.qv, k.vq, 1e-12);  // symmetric for sigma_q = sigma_v
  // A larger prediction error trusts the rate measurement more.
  EXPECT_GT(control::steady_state_gain(dt, sq, sv, 30.0).vv, k.vv);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(control::steady_state_gain(bad, sq, sv, sa), std::invalid_argument);
    EXPECT_THROW(control::steady_state_gain(dt, bad, sv, sa), std::invalid_argument);
    EXPECT_THROW(control::steady_state_gain(dt, sq, bad, sa), std::invalid_argument);
    EXPECT_THROW(control::steady_state_gain(dt, sq, sv, bad), std::invalid_argument);
  }
  // Per measured dof: each dof's own gain, in FusionGains' four vectors; sizes must agree.
  const std::vector<double> q2{sq, 2 * sq}, v2{sv, sv}, a2{sa, 30.0};
  const control::FusionGains g = control::steady_state_gains(dt, q2, v2, a2);
  ASSERT_EQ(g.p_q.size(), 2u);
  const control::FusionGain k1 = control::steady_state_gain(dt, 2 * sq, sv, 30.0);
  EXPECT_EQ(g.p_q[0], k.qq);
  EXPECT_EQ(g.p_q[1], k1.qq);
  EXPECT_EQ(g.k_q_qdot[1], k1.qv);
  EXPECT_EQ(g.k_qdot_q[1], k1.vq);
  EXPECT_EQ(g.p_qdot[1], k1.vv);
  EXPECT_THROW(control::steady_state_gains(dt, q2, v2, std::vector<double>{sa}), std::invalid_argument);
}

TEST(SteadyStateFusion, TheScenarioBlockSetsTheGainAndRejectsBadInput) {
  const std::string head = "name: t\nversion: 1\nmodel: " + std::string(DYADIC_EXAMPLES_DIR) +
                           "/cartpole/cartpole.yaml\nduration: 1\nsampling_period: 0.01\nmeasurement:\n  dofs: [x, phi]\ncontroller:\n"
                           "  type: cartpole_hierarchical\n";
  const sim::Scenario sc = control::load_scenario_string(
      head + "  fusion: {steady_state: {sigma_q: [0.1, 0.1*pi], sigma_qdot: [0.1, 0.1*pi], sigma_a: [0.5, 4]}}\n");
  const auto& o = std::any_cast<const control::CartpoleControllerOptions&>(sc.controller.external);
  const control::FusionGain k = control::steady_state_gain(0.01, 0.1 * M_PI, 0.1 * M_PI, 4.0);
  ASSERT_EQ(o.fusion.p_q.size(), 2u);
  EXPECT_DOUBLE_EQ(o.fusion.p_q[1], k.qq);
  EXPECT_DOUBLE_EQ(o.fusion.p_qdot[1], k.vv);
  EXPECT_DOUBLE_EQ(o.fusion.k_q_qdot[1], k.qv);
  EXPECT_DOUBLE_EQ(o.fusion.k_qdot_q[1], k.vq);
  const auto error_of = [&](const std::string& fusion) {
    try {
      control::load_scenario_string(head + fusion, "t.yaml");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("  fusion: {steady_state: {sigma_q: 0.1, sigma_qdot: 0.1}}\n").find("steady_state needs sigma_a"), std::string::npos);
  EXPECT_NE(error_of("  fusion: {q: 0.4, steady_state: {sigma_q: 0.1, sigma_qdot: 0.1, sigma_a: 1}}\n").find("replaces q and qdot"),
            std::string::npos);
  EXPECT_NE(error_of("  fusion: {steady_state: {sigma_q: 0.1, sigma_qdot: 0.1, sigma_a: 0}}\n").find("sigma_a must be > 0"), std::string::npos);
  EXPECT_NE(error_of("  fusion: {steady_state: {sigma_q: [0.1], sigma_qdot: 0.1, sigma_a: 1}}\n").find("expected 2 values"), std::string::npos);
}

TEST(CartpoleFusion, TheThesisFusionHalvesTheRateErrorAndThePredictionIsNotWhatHurts) {
  const sim::Scenario c8 = control::load_scenario_file(kCases + "case8.yaml");
  const auto v = rb::fusion_variants();
  ASSERT_EQ(v.size(), 5u);
  // Seed 2 keeps the pole up with every variant.
  const rb::FusionRun p1 = rb::run_fusion(c8, v[0], 2), p04 = rb::run_fusion(c8, v[1], 2), oracle = rb::run_fusion(c8, v[4], 2);
  // The recursion of cartpole_fusion.hpp closes (the fits do not change the hinge rates).
  EXPECT_LT(p1.fit_term, 1e-6);
  EXPECT_LT(p04.fit_term, 1e-6);
  // p = 0.4 estimates the rate better (about half the rms error), and the prediction's share of
  // the error per cycle is small beside the noise's.
  EXPECT_LT(p04.rate_error, 0.7 * p1.rate_error);
  EXPECT_LT(p04.prediction_term, 0.3 * p04.noise_term);
  // With the true acceleration the prediction's error is gone, the rate error hardly changes.
  EXPECT_LT(oracle.prediction_term, 1e-6);
  EXPECT_NEAR(oracle.rate_error / p04.rate_error, 1.0, 0.15);
  // In seed 1 (the case file's) the thesis' fusion loses the pole with the cart at the end stop,
  // and the stop's impacts, which the controller's model does not predict, make the prediction's
  // error large; p = 1 keeps the pole up.
  const rb::FusionRun f1 = rb::run_fusion(c8, v[0], 1), f04 = rb::run_fusion(c8, v[1], 1);
  EXPECT_LT(f04.in_band_last, 0.7);
  EXPECT_GT(f04.max_angle_last_deg, 90.0);
  EXPECT_TRUE(f04.stop_last);
  EXPECT_GT(f04.prediction_term, 0.5 * f04.rate_error);
  EXPECT_GT(f1.in_band_last, 0.9);
  EXPECT_LT(f1.max_angle_last_deg, 30.0);
}

TEST(CartpoleFusion, TheSteadyStateGainCutsTheAngleError) {
  const sim::Scenario c8 = control::load_scenario_file(kCases + "case8.yaml");
  const rb::FusionRun p04 = rb::run_fusion(c8, rb::fusion_variants()[1], 2);
  const rb::FusionRun ss = rb::run_fusion(c8, {"steady state", 1.0, 1.0, false, {0.44, 4.3}}, 2);
  EXPECT_LT(ss.angle_error, 0.4 * p04.angle_error);
  EXPECT_LT(ss.rate_error, p04.rate_error);
  EXPECT_THROW(rb::run_fusion(c8, {"bad", 1.0, 1.0, false, {1.0}}, 1), std::invalid_argument);
  const sim::Scenario nominal = control::load_scenario_file(kCases + "nominal.yaml");
  EXPECT_THROW(rb::with_steady_state(nominal, {0.1}, {0.1}, {1.0}), std::invalid_argument);
}

}  // namespace
