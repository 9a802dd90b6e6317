// A robustness threshold by bisection: how far a scenario's parameter can move from its nominal
// value in one direction before the run fails. From the nominal value x0 (which must pass), the
// offsets step, 2 step, 4 step, ... are tried until the first failure (or the limit), then the
// bracket [last passed, first failed] is halved until narrower than tol. A walk is chaotic, so a
// run's success need not be monotone in the parameter: the threshold is where the first failure
// lies on this sequence of trials, and every trial is kept.
#pragma once

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace dyadic::report {

struct ThresholdSearch {
  double nominal = 0.0;  ///< x0, where the search starts (must pass)
  double step = 0.1;     ///< the first offset; its sign is the direction
  double limit = 1.0;    ///< the farthest value tried
  double tol = 0.01;     ///< the bracket's width to stop at (> 0)
};

struct Threshold {
  bool nominal_passes = false;
  double passed = 0.0;                           ///< the farthest value that passed before the first failure
  std::optional<double> failed;                  ///< the first failure (none up to the limit)
  std::vector<std::pair<double, bool>> tried;    ///< every value tried and whether it passed, in order
};

/// Throws std::invalid_argument on step = 0, tol <= 0 or a limit on the wrong side of the nominal.
Threshold find_threshold(const ThresholdSearch& search, const std::function<bool(double)>& passes);

/// {"nominal_passes", "passed", "failed" (null: none up to the limit), "tried": [[x, passed], ...]}.
nlohmann::ordered_json to_json(const Threshold& t);

}  // namespace dyadic::report
