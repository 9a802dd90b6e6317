// A steady-state Kalman gain for the sensor fusion of Update & Extrapolation (an option beside the
// thesis' (6.6), whose p_x it generalises; docs/cartpole.md, "Case 8 over 20 seeds").
//
// (6.6) corrects each measured variable by its own measurement with a fixed p. For a measured dof
// whose coordinate q and rate v are both measured, with independent Gaussian noise sigma_q and
// sigma_v per sample, and extrapolated as in (6.6) — q += dt v, v += dt a^ — the estimate's error
// obeys e_k+1 = F e_k + G w_k with F = [1 dt; 0 1], G = [dt^2/2; dt] and w the prediction's
// acceleration error (white, sigma_a). The gain minimising the error variance in steady state is
//
//   K = P H^T (H P H^T + R)^-1,  P = F (I - K H) P F^T + G G^T sigma_a^2,  H = I,
//   R = diag(sigma_q^2, sigma_v^2)
//
// (the discrete algebraic Riccati equation, solved by iterating it from P = R). The update is then
//   q^ += K_qq (q_s - q^) + K_qv (v_s - v^),   v^ += K_vq (q_s - q^) + K_vv (v_s - v^);
// (6.6) is K_qq = p_q, K_vv = p_qdot and K_qv = K_vq = 0.
#pragma once

#include <span>
#include <vector>

namespace dyadic::control {

struct FusionGain {
  double qq = 1.0, qv = 0.0, vq = 0.0, vv = 1.0;  ///< K (rows: q, v; columns: the q and v innovations)
};

/// The steady-state gain for the sampling period dt > 0, the measurement noise sigma_q, sigma_v > 0
/// and the prediction's acceleration error sigma_a > 0 (with none the gain decays to 0). Throws
/// std::invalid_argument otherwise, std::runtime_error if the iteration does not converge.
FusionGain steady_state_gain(double dt, double sigma_q, double sigma_v, double sigma_a);

/// The sensor fusion of Update & Extrapolation per measured dof: p of the coordinate and of the
/// rate ((6.6)) and the cross gains of a steady-state gain; empty: p = 1, no cross gain.
struct FusionGains {
  std::vector<double> p_q, p_qdot, k_q_qdot, k_qdot_q;
};

/// steady_state_gain of every measured dof i (the three spans of equal size).
FusionGains steady_state_gains(double dt, std::span<const double> sigma_q, std::span<const double> sigma_v,
                               std::span<const double> sigma_a);

}  // namespace dyadic::control
