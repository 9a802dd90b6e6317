// The steady-state Kalman gain of one measured dof (steady_state_fusion.hpp).
#include "dyadic/control/steady_state_fusion.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace dyadic::control {

namespace {
using M2 = std::array<double, 4>;  // row-major [a b; c d]
M2 mul(const M2& x, const M2& y) {
  return {x[0] * y[0] + x[1] * y[2], x[0] * y[1] + x[1] * y[3], x[2] * y[0] + x[3] * y[2], x[2] * y[1] + x[3] * y[3]};
}
M2 transpose(const M2& x) { return {x[0], x[2], x[1], x[3]}; }
M2 inverse(const M2& x) {
  const double det = x[0] * x[3] - x[1] * x[2];
  return {x[3] / det, -x[1] / det, -x[2] / det, x[0] / det};
}
}  // namespace

FusionGain steady_state_gain(double dt, double sigma_q, double sigma_v, double sigma_a) {
  if (!(dt > 0) || !(sigma_q > 0) || !(sigma_v > 0) || !(sigma_a > 0) || !std::isfinite(sigma_a))
    throw std::invalid_argument("steady-state fusion: needs dt > 0, sigma_q > 0, sigma_qdot > 0 and sigma_a > 0");
  const M2 F{1.0, dt, 0.0, 1.0}, R{sigma_q * sigma_q, 0.0, 0.0, sigma_v * sigma_v};
  const double g0 = 0.5 * dt * dt, g1 = dt, s2 = sigma_a * sigma_a;
  const M2 Q{g0 * g0 * s2, g0 * g1 * s2, g0 * g1 * s2, g1 * g1 * s2};
  M2 P = R, K{};
  for (int it = 0; it < 1000000; ++it) {
    // The prior P (before the update), its gain K, the posterior (I - K) P and the next prior.
    K = mul(P, inverse(M2{P[0] + R[0], P[1], P[2], P[3] + R[3]}));
    const M2 post = mul(M2{1.0 - K[0], -K[1], -K[2], 1.0 - K[3]}, P);
    M2 next = mul(mul(F, post), transpose(F));
    for (int i = 0; i < 4; ++i) next[i] += Q[i];
    double change = 0.0;
    for (int i = 0; i < 4; ++i) change = std::max(change, std::abs(next[i] - P[i]) / (std::abs(P[i]) + 1e-300));
    P = next;
    if (change < 1e-13) {
      K = mul(P, inverse(M2{P[0] + R[0], P[1], P[2], P[3] + R[3]}));
      return {K[0], K[1], K[2], K[3]};
    }
  }
  throw std::runtime_error("steady-state fusion: the Riccati iteration did not converge");
}

FusionGains steady_state_gains(double dt, std::span<const double> sigma_q, std::span<const double> sigma_v,
                               std::span<const double> sigma_a) {
  const size_t n = sigma_q.size();
  if (sigma_v.size() != n || sigma_a.size() != n)
    throw std::invalid_argument("steady-state fusion: needs sigma_q, sigma_qdot and sigma_a for every measured dof");
  FusionGains g;
  g.p_q.resize(n), g.p_qdot.resize(n), g.k_q_qdot.resize(n), g.k_qdot_q.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const FusionGain k = steady_state_gain(dt, sigma_q[i], sigma_v[i], sigma_a[i]);
    g.p_q[i] = k.qq, g.k_q_qdot[i] = k.qv, g.k_qdot_q[i] = k.vq, g.p_qdot[i] = k.vv;
  }
  return g;
}

}  // namespace dyadic::control
