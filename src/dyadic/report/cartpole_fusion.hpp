// Why the sensor fusion (6.6) of case 8 (thesis section 6.1.3) does or does not help (issue 11
// item 4): the cart-pole's hierarchical controller run under the case-7/8 noise (6.17) with a
// fusion variant, and per cycle the estimate's error against the plant's true state.
//
// The estimate of a measured rate v at t_k (the prior, computed in the previous cycle) obeys
//
//   e_k+1 = (1 - p) e_k + p n_k + dt (a^_k - a_k) + f_k                                   (6.6)
//
// with e = v^ - v, n = y - v the noise, a^_k the acceleration the dynamical constraints predicted
// for [t_k, t_k+1), a_k = (v_k+1 - v_k) / dt the plant's, and f_k what the positional and velocity
// fits (5.13), (5.18) change. The prediction's error a^ - a is split by a twin plant (the
// controller's model on the native plant) run over [t_k, t_k+1) with the input the plant holds:
//   inconsistency  a^_k - a_twin(x^_k):  the prediction against the model's own forward dynamics at
//                  the estimate (the least-squares solution of (5.29) also pulls the accelerations
//                  towards the demands, and is a forward solve only when u is clipped);
//   state error    a_twin(x^_k) - a_twin(x_k):  the model's dynamics at the estimate, not the state;
//   model error    a_twin(x_k) - a_k:  the controller's model against the plant (0 in case 8).
// The oracle variant extrapolates with a_twin(x_k) (the true state's acceleration) instead of a^.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dyadic/report/cartpole_robustness.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::report::cartpole {

/// A fusion variant: p of (6.6) on the positions and on the rates (every measured dof), and where
/// the extrapolation's accelerations come from.
struct FusionVariant {
  std::string name;
  double p_q = 1.0, p_qdot = 1.0;
  bool oracle = false;  ///< extrapolate with the twin plant's acceleration at the true state
  /// Not empty: instead of p, the steady-state gain (control/steady_state_fusion.hpp) for the
  /// scenario's measurement noise and this acceleration error per measured dof.
  std::vector<double> sigma_a;
};

/// The four variants of docs/cartpole.md's case-8 table and the oracle (p = 0.4, true acceleration).
std::vector<FusionVariant> fusion_variants();

/// The per-cycle decomposition of one run, root mean squares over the cycles with t >= `from` of
/// the pole's rate [rad/s] (and angle [rad]), and the run's score.
struct FusionRun {
  std::uint64_t seed = 0;
  double rate_error = 0.0, angle_error = 0.0;  ///< rms e (the prior at t_k)
  double noise_term = 0.0;                     ///< rms p n_k (steady-state gain: NaN, not split)
  double prediction_term = 0.0;                ///< rms dt (a^_k - a_k)
  double inconsistency = 0.0, state_error = 0.0, model_error = 0.0;  ///< rms dt x each part (oracle: NaN, none)
  double fit_term = 0.0;                       ///< rms f_k (the residual of the recursion; steady state: NaN)
  double clipped = 0.0;                        ///< fraction of the cycles with u clipped
  std::vector<double> acc_error;               ///< per measured dof: rms a^_k - a_k [/s^2]
  double in_band_last = 0.0, rms_deg_last = 0.0;  ///< the last 5 s (SwingUpRecorder)
  bool success = false;
  bool hit_stop = false;                       ///< the cart reached an end stop (SwingUpRecorder)
  double max_angle_last_deg = 0.0;             ///< the largest angle from upright in the last 5 s
  bool stop_last = false;                      ///< the cart held at an end stop in the last 5 s
};

/// Runs `base` (a cartpole_hierarchical scenario, e.g. case8.yaml) with the variant's fusion and the
/// noise seed. Throws std::invalid_argument if the scenario's controller is of another type.
FusionRun run_fusion(const sim::Scenario& base, const FusionVariant& v, std::uint64_t seed, double from = 5.0);

/// Every variant over seeds first..first+n-1, on `jobs` threads: per variant the runs and the
/// medians over the seeds, the seeds with >= 99 % of the last 5 s in +-10 deg.
nlohmann::ordered_json fusion_experiment(const sim::Scenario& base, const std::vector<FusionVariant>& variants,
                                         std::uint64_t first, int n, int jobs);

/// `base` (a cartpole_hierarchical scenario) with the steady-state fusion for the noise sigma_q,
/// sigma_qdot and the acceleration error sigma_a (per measured dof) instead of its p. Throws
/// std::invalid_argument on another controller type or sizes.
sim::Scenario with_steady_state(const sim::Scenario& base, const std::vector<double>& sigma_q,
                                const std::vector<double>& sigma_qdot, const std::vector<double>& sigma_a);

/// The noise band of a controller: `base` from starts A (x = 1) and B (x = 0) under the case-7
/// noise of `setup` with seeds 1..n (the report set's noise runs), and without noise; per start the
/// runs, how many keep >= 99 % of the last 5 s within +-10 deg, and how many of the others hit an
/// end stop.
nlohmann::ordered_json noise_band(const sim::Scenario& base, const Setup& setup, int n);

/// The steady-state variant's sigma_a, tuned on seeds first..first+n-1 (the report measures seeds
/// 1-20: tune on others, e.g. 1001): starting from the p = 1 runs, sigma_a per measured dof is the
/// median over the seeds of the rms prediction error a^ - a, and the steady-state variant with it
/// is run again to measure its own, `iterations` times (the gain is consistent with the error it
/// leaves). Returns every iteration's sigma_a (the last is the tuned one).
std::vector<std::vector<double>> tune_steady_state(const sim::Scenario& base, std::uint64_t first, int n, int iterations, int jobs);

/// The cart-pole report's fusion part (report.json "fusion"): the experiment on `case8` over noise
/// seeds 1-20 — p = 1, the thesis' p = 0.4, p = 0.4 with the true acceleration (with `full` also 0.4
/// on the positions or the rates only) — and the steady-state gain whose sigma_a is tuned on seeds
/// 1001-1020 (tune_steady_state, no iteration: the p = 1 runs' prediction error); then `ours` (the
/// nominal scenario) with that gain on the noise band of `setup` (noise_band, 20 seeds).
nlohmann::ordered_json fusion_report(const sim::Scenario& case8, const sim::Scenario& ours, const Setup& setup, bool full);

}  // namespace dyadic::report::cartpole
