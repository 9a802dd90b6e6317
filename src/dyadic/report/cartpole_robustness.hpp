// Out-of-sample robustness of a cart-pole controller (thesis section 6.1.3, issue 11 item 3): a
// controller's scenario run under changed conditions — start state, the controller's model error
// in a sign combination of (m1, m2, l), sampling period, measurement noise (6.17) with a seed — and
// two disjoint sets of them: the TUNING set the weight search (python/cartpole_search.py) scores on
// and the REPORT set `dyadic report cartpole` measures (docs/cartpole.md, "Robustness").
//   report: starts A (x = 1) and B (x = 0) hanging at rest; all 8 sign combinations, thresholds by
//           a 0.05 grid refined by bisection (dyadic fractions of 0.05); periods on a 0.01 s grid
//           refined the same way; noise seeds 1-20; 100 random starts from seed 1.
//   tuning: hanging at rest at x = -1.5, 0.5, 2.0; 4 sign combinations at e = 0.27, 0.47, 0.67,
//           0.87 (no grid or bisection point); periods 0.133, 0.147 s; noise seeds 1001-1004; 12 random
//           starts from seed 1001.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dyadic/sim/scenario.hpp"

namespace dyadic::report::cartpole {

using json = nlohmann::ordered_json;

/// A start state: cart position [m], pole angle phi [rad] (hanging -pi/2), their rates.
struct Start {
  double x = 0.0, phi = -1.5707963267948966, xdot = 0.0, phidot = 0.0;
};

/// One condition of a run of the base scenario.
struct Condition {
  Start start;
  std::array<int, 3> signs{1, 1, 1};  ///< of (m1, m2, l): the controller's model has m1 (1 + s1 e), ...
  double error = 0.0;                 ///< e >= 0 (0: the plant's model)
  double period = 0.0;                ///< [s]; 0: the base scenario's
  std::optional<std::uint64_t> noise_seed = std::nullopt;  ///< the case-7 noise with this seed; none: no noise
};

/// What a run of a condition scored (the report's criterion: up, and held the last 5 s).
struct Outcome {
  bool success = false;
  double time_to_upright = 0.0;  ///< [s], +inf if never up to the end
  double in_band_last = 0.0;     ///< fraction of the last 5 s within +-10 deg
  double rms_deg_last = 0.0;
  bool hit_stop = false;
};

/// The base scenarios' common frame: the noise of case 7 (sigma per measured dof) and the run length.
struct Setup {
  std::vector<double> noise_sigma_q, noise_sigma_qdot;  ///< case 7's (6.17)
  double duration = 20.0;                                ///< [s] every run (the baseline files say 10)
  int jobs = 1;                                          ///< threads for the independent runs
};

/// The base scenario under condition c. Throws std::invalid_argument on e outside [0, 1) or a period <= 0.
sim::Scenario apply(const sim::Scenario& base, const Condition& c, const Setup& setup);
/// Runs a scenario on the native plant and scores it.
Outcome run(const sim::Scenario& sc);

/// The 8 sign combinations of (m1, m2, l), (+,+,+) first, m1 varying slowest.
std::vector<std::array<int, 3>> all_signs();
/// "m1-m2+l+" for (-1, 1, 1).
std::string signs_name(const std::array<int, 3>& s);

/// n random starts, deterministic in `seed`: x uniform in [-3, 3] m (the track is +-5 m), the
/// pole's angle from upright uniform in [-pi, pi), xdot in [-1, 1] m/s, phidot in [-3, 3] rad/s.
std::vector<Start> random_starts(int n, std::uint64_t seed);

/// The largest value up to which every tried value succeeds: ok(step), ok(2 step), ... to the
/// first failure (or `max`), then `bisections` halvings of the bracket [last success, first failure].
/// `tried` gets every (value, success) in the order run.
struct Threshold {
  double value = 0.0;                ///< last success (0 if even `step` fails)
  std::optional<double> failed_at;   ///< the bracket's upper end; none: every grid point to max succeeded
  std::vector<std::pair<double, bool>> tried;
};
Threshold threshold(const std::function<bool(double)>& ok, double step, double max, int bisections);

/// f(0) .. f(n-1) on `jobs` threads (each index once; results in index order).
void parallel_for(int n, int jobs, const std::function<void(int)>& f);

/// The report set for one controller's scenario: per start A and B the thresholds of the 8 sign
/// combinations and of the period, 20 noise seeds; 100 random starts. `progress` (may be empty)
/// is told each finished part.
json report_set(const sim::Scenario& base, const Setup& setup, const std::function<void(const std::string&)>& progress = {});

/// The tuning set's runs and score (the search maximises it): per run 1 for a success (hanging
/// starts: 1 + 0.5 min(1, 1.35 s / time to upright)), 0 for a failure; the noise runs count
/// their fraction of the last 5 s within the band.
json tuning_set(const sim::Scenario& base, const Setup& setup);

}  // namespace dyadic::report::cartpole
