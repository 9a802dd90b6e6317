#include "dyadic/report/threshold.hpp"

#include <cmath>
#include <stdexcept>

namespace dyadic::report {

Threshold find_threshold(const ThresholdSearch& s, const std::function<bool(double)>& passes) {
  if (s.step == 0.0 || !std::isfinite(s.step)) throw std::invalid_argument("threshold search: the step must be finite and non-zero");
  if (!(s.tol > 0.0)) throw std::invalid_argument("threshold search: the tolerance must be positive");
  if ((s.limit - s.nominal) * s.step <= 0.0) throw std::invalid_argument("threshold search: the limit must lie in the step's direction");
  Threshold t;
  const auto trial = [&](double x) {
    const bool ok = passes(x);
    t.tried.emplace_back(x, ok);
    return ok;
  };
  t.passed = s.nominal;
  t.nominal_passes = trial(s.nominal);
  if (!t.nominal_passes) {
    t.failed = s.nominal;
    return t;
  }
  const double dir = s.step > 0 ? 1.0 : -1.0, span = std::abs(s.limit - s.nominal);
  double offset = std::abs(s.step), ok = 0.0;
  std::optional<double> bad;
  // Doubling: step, 2 step, ... and the limit itself as the last trial.
  for (;;) {
    const double o = std::min(offset, span);
    if (!trial(s.nominal + dir * o)) {
      bad = o;
      break;
    }
    ok = o;
    if (o >= span) break;
    offset *= 2.0;
  }
  if (bad) {
    while (*bad - ok > s.tol) {
      const double mid = 0.5 * (ok + *bad);
      if (trial(s.nominal + dir * mid)) ok = mid;
      else bad = mid;
    }
    t.failed = s.nominal + dir * *bad;
  }
  t.passed = s.nominal + dir * ok;
  return t;
}

nlohmann::ordered_json to_json(const Threshold& t) {
  nlohmann::ordered_json tried = nlohmann::ordered_json::array();
  for (const auto& [x, ok] : t.tried) tried.push_back({x, ok});
  return {{"nominal_passes", t.nominal_passes},
          {"passed", t.passed},
          {"failed", t.failed ? nlohmann::ordered_json(*t.failed) : nlohmann::ordered_json(nullptr)},
          {"tried", tried}};
}

}  // namespace dyadic::report
