// Out-of-sample robustness of a cart-pole controller (cartpole_robustness.hpp).
#include "dyadic/report/cartpole_robustness.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>

#include <fmt/core.h>

#include "dyadic/report/cartpole_report.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::report::cartpole {

namespace {

constexpr double kPi = std::numbers::pi;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Quantiles (linear between order statistics) of the finite values; null fields when none.
json spread(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return {{"n", 0}, {"median", nullptr}, {"q1", nullptr}, {"q3", nullptr}, {"min", nullptr}, {"max", nullptr}};
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) {
    const double i = p * static_cast<double>(v.size() - 1);
    const size_t k = static_cast<size_t>(std::floor(i));
    return k + 1 < v.size() ? v[k] + (i - static_cast<double>(k)) * (v[k + 1] - v[k]) : v[k];
  };
  return {{"n", v.size()}, {"median", q(0.5)}, {"q1", q(0.25)}, {"q3", q(0.75)}, {"min", v.front()}, {"max", v.back()}};
}

json outcome_json(const Outcome& o) {
  return {{"success", o.success}, {"time_to_upright", number_or_null(o.time_to_upright)}, {"in_band_last_5s", o.in_band_last},
          {"rms_angle_last_5s_deg", o.rms_deg_last}, {"hit_stop", o.hit_stop}};
}

json start_json(const Start& s) { return {{"x", s.x}, {"phi", s.phi}, {"xdot", s.xdot}, {"phidot", s.phidot}}; }

// Uniform in [lo, hi) from 53 bits of a 64-bit Mersenne twister (the same on every standard library).
double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53;
}

const Start kStartA{.x = 1.0}, kStartB{.x = 0.0};

json threshold_json(const Threshold& t) {
  json tried = json::array();
  for (const auto& [v, ok] : t.tried) tried.push_back({v, ok});
  return {{"threshold", t.value}, {"failed_at", t.failed_at ? json(*t.failed_at) : json(nullptr)}, {"tried", tried}};
}

}  // namespace

sim::Scenario apply(const sim::Scenario& base, const Condition& c, const Setup& setup) {
  if (!(c.error >= 0.0 && c.error < 1.0)) throw std::invalid_argument(fmt::format("robustness: model error {} outside [0, 1)", c.error));
  sim::Scenario sc = base;
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(sc.model);
  sc.initial_q.assign(sc.model.dofs.size(), 0.0);
  sc.initial_qdot.assign(sc.model.dofs.size(), 0.0);
  sc.initial_q[d.x] = c.start.x, sc.initial_q[d.phi] = c.start.phi;
  sc.initial_qdot[d.x] = c.start.xdot, sc.initial_qdot[d.phi] = c.start.phidot;
  if (c.error > 0.0) {
    const auto f = [&](int k) { return 1.0 + c.signs[k] * c.error; };
    sc.controller_model_override = sim::scale_cartpole(base.model, f(0), f(1), f(2));
  }
  if (c.period < 0.0) throw std::invalid_argument("robustness: a sampling period must be > 0");
  if (c.period > 0.0) sc.sampling_period = c.period;
  sc.duration = setup.duration;
  sc.periods = sim::sampling_periods(sc.duration, sc.sampling_period);
  sc.measurement.sigma_q.clear(), sc.measurement.sigma_qdot.clear();
  if (c.noise_seed) {
    sc.measurement.sigma_q = setup.noise_sigma_q, sc.measurement.sigma_qdot = setup.noise_sigma_qdot;
    sc.measurement.seed = *c.noise_seed;
  }
  return sc;
}

Outcome run(const sim::Scenario& sc) {
  Outcome o;
  o.time_to_upright = std::numeric_limits<double>::infinity();
  try {
    const std::unique_ptr<sim::Plant> plant = sim::make_plant("native", sc);
    const std::unique_ptr<sim::Controller> controller = sim::make_controller(sc);
    sim::Sensors sensors(sc.model, sc.measurement);
    sim::SwingUpRecorder rec(sc.model);
    sim::run(*plant, *controller, sensors, sim::initial_state(sc), sim::run_setup(sc), &rec);
    const Score s = score(rec);  // the report's criterion (cartpole_report.hpp)
    const sim::SwingUpRecorder::Metrics& m = s.m;
    o.time_to_upright = m.time_to_upright, o.in_band_last = m.in_band_last, o.rms_deg_last = m.rms_deg_last;
    o.hit_stop = m.hit_stop;
    o.success = s.success;
  } catch (const std::runtime_error&) {
    // A controller's non-finite input or a failed plant: the run failed.
  }
  return o;
}

std::vector<std::array<int, 3>> all_signs() {
  std::vector<std::array<int, 3>> s;
  for (int a : {1, -1})
    for (int b : {1, -1})
      for (int c : {1, -1}) s.push_back({a, b, c});
  return s;
}

std::string signs_name(const std::array<int, 3>& s) {
  const auto c = [](int v) { return v > 0 ? '+' : '-'; };
  return fmt::format("m1{}m2{}l{}", c(s[0]), c(s[1]), c(s[2]));
}

std::vector<Start> random_starts(int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<Start> s(static_cast<size_t>(std::max(n, 0)));
  for (Start& st : s) {
    st.x = uniform(g, -3.0, 3.0);
    st.phi = 0.5 * kPi + uniform(g, -kPi, kPi);
    st.xdot = uniform(g, -1.0, 1.0);
    st.phidot = uniform(g, -3.0, 3.0);
  }
  return s;
}

Threshold threshold(const std::function<bool(double)>& ok, double step, double max, int bisections) {
  Threshold t;
  double lo = 0.0;
  for (int k = 1; k * step <= max + 1e-12; ++k) {
    const double v = k * step;
    const bool s = ok(v);
    t.tried.emplace_back(v, s);
    if (!s) {
      t.failed_at = v;
      break;
    }
    lo = v;
  }
  if (t.failed_at) {
    double hi = *t.failed_at;
    for (int i = 0; i < bisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      const bool s = ok(mid);
      t.tried.emplace_back(mid, s);
      (s ? lo : hi) = mid;
    }
    t.failed_at = hi;
  }
  t.value = lo;
  return t;
}

void parallel_for(int n, int jobs, const std::function<void(int)>& f) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex m;
  const auto work = [&] {
    for (int i; (i = next++) < n;) {
      try {
        f(i);
      } catch (...) {
        const std::lock_guard lock(m);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min(jobs, n); ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

json report_set(const sim::Scenario& base, const Setup& setup, const std::function<void(const std::string&)>& progress) {
  const std::vector<std::pair<std::string, Start>> starts = {{"A", kStartA}, {"B", kStartB}};
  const auto signs = all_signs();
  constexpr int kSeeds = 20, kRandom = 100;
  constexpr std::uint64_t kRandomSeed = 1;
  const std::vector<Start> random = random_starts(kRandom, kRandomSeed);
  // The parts, longest first: per start the 8 error thresholds and the period's, then single runs.
  struct Part {
    std::function<json()> f;
    std::string name;
  };
  std::vector<Part> parts;
  for (const auto& [sn, st] : starts) {
    for (const auto& s : signs)
      parts.push_back({[&, st, s] {
                         const Threshold t = threshold(
                             [&](double e) { return run(apply(base, {.start = st, .signs = s, .error = e}, setup)).success; },
                             0.05, 0.95, 3);
                         json j = threshold_json(t);
                         j["signs"] = signs_name(s);
                         return j;
                       },
                       fmt::format("{} error {}", sn, signs_name(s))});
    parts.push_back({[&, st] {
                       return threshold_json(threshold(
                           [&](double T) { return run(apply(base, {.start = st, .period = T}, setup)).success; }, 0.01, 0.25, 3));
                     },
                     sn + " period"});
  }
  const size_t first_single = parts.size();
  for (const auto& [sn, st] : starts) {
    parts.push_back({[&, st] { return outcome_json(run(apply(base, {.start = st}, setup))); }, sn + " nominal"});
    for (int k = 1; k <= kSeeds; ++k)
      parts.push_back({[&, st, k] {
                         json j = outcome_json(run(apply(base, {.start = st, .noise_seed = static_cast<std::uint64_t>(k)}, setup)));
                         j["seed"] = k;
                         return j;
                       },
                       fmt::format("{} noise seed {}", sn, k)});
  }
  for (int k = 0; k < kRandom; ++k)
    parts.push_back({[&, k] {
                       json j = outcome_json(run(apply(base, {.start = random[k]}, setup)));
                       j["start"] = start_json(random[k]);
                       return j;
                     },
                     fmt::format("random start {}", k)});
  std::vector<json> res(parts.size());
  std::mutex m;
  parallel_for(static_cast<int>(parts.size()), setup.jobs, [&](int i) {
    res[i] = parts[i].f();
    if (progress && static_cast<size_t>(i) < first_single) {
      const std::lock_guard lock(m);
      progress(fmt::format("{}: {}", parts[i].name, res[i]["threshold"].get<double>()));
    }
  });

  json out = json::object();
  size_t i = 0;
  json by_start = json::object();
  for (const auto& [sn, st] : starts) {
    json errors = json::array();
    double worst = 1.0;
    std::string worst_signs;
    for (size_t k = 0; k < signs.size(); ++k, ++i) {
      errors.push_back(res[i]);
      if (const double v = res[i]["threshold"].get<double>(); v < worst) worst = v, worst_signs = res[i]["signs"];
    }
    by_start[sn] = {{"start", start_json(st)}, {"errors", errors}, {"min_error", worst}, {"min_error_signs", worst_signs},
                    {"period", res[i++]}};
  }
  for (const auto& [sn, st] : starts) {
    by_start[sn]["nominal"] = res[i++];
    json runs = json::array();
    std::vector<double> band;
    int ok = 0;
    for (int k = 0; k < kSeeds; ++k, ++i) {
      runs.push_back(res[i]);
      band.push_back(res[i]["in_band_last_5s"].get<double>());
      ok += res[i]["success"].get<bool>();
    }
    by_start[sn]["noise"] = {{"seeds", json{1, kSeeds}}, {"success_rate", static_cast<double>(ok) / kSeeds},
                             {"in_band_last_5s", spread(band)}, {"runs", runs}};
  }
  out["starts"] = by_start;
  json runs = json::array();
  std::vector<double> times;
  int ok = 0, stops = 0;
  for (int k = 0; k < kRandom; ++k, ++i) {
    runs.push_back(res[i]);
    if (res[i]["success"].get<bool>()) ++ok, times.push_back(res[i]["time_to_upright"].get<double>());
    stops += res[i]["hit_stop"].get<bool>();
  }
  out["random"] = {{"seed", kRandomSeed}, {"n", kRandom}, {"success_rate", static_cast<double>(ok) / kRandom},
                   {"time_to_upright", spread(times)}, {"hit_stop", stops}, {"runs", runs}};
  return out;
}

json tuning_set(const sim::Scenario& base, const Setup& setup) {
  struct R {
    std::string kind;
    Condition c;
  };
  std::vector<R> rs;
  const Start from{.x = 0.5};
  for (double x : {-1.5, 0.5, 2.0}) rs.push_back({"hanging", {.start = {.x = x}}});
  for (const Start& s : random_starts(12, 1001)) rs.push_back({"random", {.start = s}});
  for (const std::array<int, 3>& s : {std::array{-1, 1, 1}, std::array{1, -1, -1}, std::array{-1, -1, -1}, std::array{1, 1, 1}})
    for (double e : {0.27, 0.47, 0.67, 0.87}) rs.push_back({"error", {.start = from, .signs = s, .error = e}});
  for (double T : {0.133, 0.147}) rs.push_back({"period", {.start = from, .period = T}});
  for (std::uint64_t seed = 1001; seed <= 1004; ++seed) rs.push_back({"noise", {.start = from, .noise_seed = seed}});
  std::vector<Outcome> o(rs.size());
  parallel_for(static_cast<int>(rs.size()), setup.jobs, [&](int i) { o[i] = run(apply(base, rs[i].c, setup)); });
  json runs = json::array();
  double score = 0.0;
  for (size_t i = 0; i < rs.size(); ++i) {
    double v = 0.0;
    if (rs[i].kind == "noise") v = o[i].in_band_last;
    else if (o[i].success) v = rs[i].kind == "hanging" ? 1.0 + 0.5 * std::min(1.0, 1.35 / o[i].time_to_upright) : 1.0;
    score += v;
    json j = outcome_json(o[i]);
    j["kind"] = rs[i].kind, j["start"] = start_json(rs[i].c.start), j["value"] = v;
    if (rs[i].kind == "error") j["signs"] = signs_name(rs[i].c.signs), j["error"] = rs[i].c.error;
    if (rs[i].kind == "period") j["period"] = rs[i].c.period;
    if (rs[i].c.noise_seed) j["seed"] = *rs[i].c.noise_seed;
    runs.push_back(j);
  }
  return {{"score", score}, {"max_score", 3 * 1.5 + static_cast<double>(rs.size() - 3)}, {"runs", runs}};
}

}  // namespace dyadic::report::cartpole
