#include "dyadic/report/cartpole_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/cartpole_min_time.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/agreement.hpp"
#include "dyadic/report/cartpole_fusion.hpp"
#include "dyadic/report/cases.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/run_list.hpp"
#include "dyadic/report/scenario_run.hpp"

namespace dyadic::report::cartpole {

namespace fs = std::filesystem;

Score score(const sim::SwingUpRecorder& rec) {
  Score s;
  s.m = rec.metrics(sim::kUprightTolerance, kHold);
  s.success = std::isfinite(s.m.time_to_upright) && s.m.time_to_upright + kHold <= s.m.t_end;
  return s;
}

std::string statement(const Score& s, const sim::RunSummary& r) {
  if (!s.success) return fmt::format("not up within the run (peak demand {:.0f} N)", r.max_abs_u_demanded);
  static const char* nth[] = {"1st", "2nd", "3rd"};
  const std::string tries = s.m.swings >= 1 && s.m.swings <= 3 ? nth[s.m.swings - 1] : fmt::format("{}th", s.m.swings);
  return fmt::format("up in the {} try after {:.2f} s{}, peak demand {:.0f} N", tries, s.m.time_to_upright,
                     s.m.falls ? fmt::format(" ({} fall{})", s.m.falls, s.m.falls > 1 ? "s" : "") : "", r.max_abs_u_demanded);
}

Setup robustness_setup(const std::string& cases_dir, int jobs) {
  const sim::Scenario c7 = load_case(cases_dir, "case7");
  return {.noise_sigma_q = c7.measurement.sigma_q, .noise_sigma_qdot = c7.measurement.sigma_qdot, .duration = 20.0, .jobs = jobs};
}

json cycle_timing(const std::string& cases_dir) {
  const sim::Scenario sc = load_case(cases_dir, "nominal");
  struct Tap final : sim::RunObserver {
    std::vector<sim::Measurement> y;
    void on_sample(const sim::Sample& s) override {
      if (y.size() < 200) y.push_back(*s.y);
    }
  } tap;
  run_scenario(sc, "native", nullptr, &tap);
  const auto g = control::make_graph(sc);
  g->reset();
  control::Signals& sig = g->signals();
  const control::SignalId q = sig.id("meas.q"), qd = sig.id("meas.qdot");
  // The fastest of several rounds over the recorded samples: other processes only slow rounds down.
  std::vector<double> best, ns(g->order().size());
  double best_total = 1e300;
  using Clock = std::chrono::steady_clock;
  for (int r = 0; r < 50; ++r) {
    g->reset();
    std::fill(ns.begin(), ns.end(), 0.0);
    for (const sim::Measurement& y : tap.y) {
      std::copy(y.q.begin(), y.q.end(), sig[q].begin());
      std::copy(y.qdot.begin(), y.qdot.end(), sig[qd].begin());
      for (size_t i = 0; i < g->order().size(); ++i) {
        const auto t0 = Clock::now();
        g->order()[i]->evaluate(sig);
        ns[i] += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
      }
    }
    double t = 0.0;
    for (double v : ns) t += v;
    if (t < best_total) best_total = t, best = ns;
  }
  const double cycles = static_cast<double>(tap.y.size());
  json nodes = json::object();
  for (size_t i = 0; i < best.size(); ++i) nodes[g->order()[i]->name()] = best[i] / cycles / 1000.0;
  const double total = best_total / cycles;
  return {{"total_us", total / 1000.0}, {"nodes", nodes},
          {"note", "steady_clock around each node (includes the clock's cost), fastest of 50 rounds over 200 samples; bench_control is the benchmark"}};
}

namespace {

struct RunResult {
  Score score;
  sim::RunSummary summary;
};

RunResult run_case(const sim::Scenario& sc, const std::string& plant_name, const RunFiles* files) {
  sim::SwingUpRecorder rec(sc.model);
  RunResult r;
  r.summary = run_scenario(sc, plant_name, files, &rec).summary;
  r.score = score(rec);
  return r;
}

// Case 8's sensor fusion (issue 11 item 4; cartpole_fusion.hpp, fusion_report).
json fusion_section(const std::string& cases_dir, int jobs, bool full) {
  const auto t0 = std::chrono::steady_clock::now();
  json j = fusion_report(load_case(cases_dir, "case8"), load_case(cases_dir, "nominal"), robustness_setup(cases_dir, jobs), full);
  fmt::print(stderr, "fusion experiment done in {:.0f} s\n",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return j;
}

// The out-of-sample robustness table (not with quick) (issue 11 item 3) of ours and both baseline tunings
// on the report set of cartpole_robustness.hpp, disjoint from the weight search's tuning set.
json robustness_table(const std::string& cases_dir, int jobs) {
  const Setup setup = robustness_setup(cases_dir, jobs);
  json by = json::object();
  for (const auto& [name, file] : std::vector<std::pair<std::string, std::string>>{
           {"hierarchical", "nominal"}, {"af_fragile", "af_fragile_A"}, {"af_robust", "af_robust_A"}}) {
    const auto t0 = std::chrono::steady_clock::now();
    by[name] = report_set(load_case(cases_dir, file), setup,
                          [&](const std::string& m) { fmt::print(stderr, "robustness {:<13} {}\n", name, m); });
    fmt::print(stderr, "robustness {:<13} done in {:.0f} s\n", name,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {{"set", "report"},
          {"description",
           "starts A (x = 1 m) and B (x = 0) hanging at rest: model-error thresholds for the 8 sign combinations of (m1, "
           "m2, l) each (1 +- e) (0.05 grid to the first failure, then 3 bisections), sampling-period threshold (0.01 s "
           "grid, 3 bisections), the case-7 noise with seeds 1-20; 100 random starts (seed 1: x in [-3, 3] m, angle "
           "from upright in [-pi, pi), xdot in [-1, 1] m/s, phidot in [-3, 3] rad/s); every run 20 s on the native "
           "plant, success = up and held the last 5 s"},
          {"duration", setup.duration},
          {"controllers", by}};
}

}  // namespace

json run_report(const ReportOptions& o) {
  const std::string& cases_dir = o.cases_dir;
  const fs::path out(o.out);
  fs::create_directories(out);
  json rep;
  rep["title"] = "Cart-pole benchmark (thesis section 6.1)";
  rep["command"] = "dyadic report cartpole --out " + o.out;
  rep["build"] = o.build;
  // The yardstick of ratio_to_min_time: the minimum-time bang-bang swing-up of the cases' model
  // (control/cartpole_min_time.hpp), solved on a second thread while the cases run (about 11 s).
  std::future<std::pair<control::CartPoleMinTime, control::CartPoleMinTime>> min_time = std::async(
      std::launch::async, [m = load_case(cases_dir, "nominal").model] {
        using T = control::CartPoleMinTimeOptions::Target;
        return std::pair{control::cartpole_min_time(m, {.target = T::upright_at_rest}), control::cartpole_min_time(m, {.target = T::band})};
      });
  rep["upright_band_deg"] = 10;
  json jc = json::array();
  const ReportList list = load_benchmark_list(o.list_file, "cartpole");
  const int n = static_cast<int>(list.runs.size());
  int i = 0;
  for (const ReportRun& c : list.runs) {
    ++i;
    const std::string file = (fs::path(cases_dir) / (c.scenario + ".yaml")).string();
    const sim::Scenario sc = load_case(cases_dir, c.scenario);
    const std::string plant = sc.plant_backend(c.plant);
    if (plant == "mujoco" && !sim::plant_available("mujoco")) continue;
    const sim::ReportInfo& info = report_info(list, c, sc);
    const RunFiles files{out / "cases" / c.name, o.build};
    const RunResult r = run_case(sc, plant, &files);
    const Score& s = r.score;
    progress(i, n, c.name, plant, statement(s, r.summary));
    json j;
    j["name"] = c.name, j["title"] = info.title, j["controller"] = c.controller, j["plant"] = plant, j["start"] = info.start;
    j["figure_group"] = info.group;
    if (const json g = groups(info); !g.is_null()) j["groups"] = g;
    j["dir"] = "cases/" + c.name, j["scenario"] = file, j["thesis"] = info.thesis, j["success"] = s.success;
    j.update(run_fields(r.summary));
    j["time_to_upright"] = s.success ? json(s.m.time_to_upright) : json(nullptr);
    j["ratio_to_min_time"] = nullptr;  // below, once the minimum time is solved
    j["swings"] = s.m.swings, j["falls"] = s.m.falls;
    j["max_abs_u_demanded"] = r.summary.max_abs_u_demanded, j["max_abs_u_applied"] = r.summary.max_abs_u_applied;
    j["track_usage"] = s.m.max_abs_x, j["hit_stop"] = s.m.hit_stop;
    j["ours"] = statement(s, r.summary);
    // The thesis' numbers of the case file (report.thesis_numbers, tolerance): the try in which the
    // pole comes up (ours counts upward passes through the horizontal; no try if it never does),
    // the peak demanded force.
    const Agreement a = agreement(info, {.succeeded = s.success, .failed = !s.success},
                                  {{"tries", "tries", static_cast<double>(s.m.swings), s.success},
                                   {"peak_force", "peak demanded force [N]", r.summary.max_abs_u_demanded, true}});
    j["comparison"] = a.comparison;
    j["agrees"] = a.agrees;
    j["in_band_last_5s"] = s.m.in_band_last, j["rms_angle_last_5s_deg"] = s.m.rms_deg_last;
    std::string note = agreement_note(info, a);
    if (!s.success)
      note += fmt::format("{}over the last {:.0f} s: within +-10 deg {:.0f} % of the time, rms angle from upright {:.1f} deg",
                          note.empty() ? "" : "; ", kHold, 100.0 * s.m.in_band_last, s.m.rms_deg_last);
    j["note"] = note;
    jc.push_back(j);
  }
  const auto [rest, band] = min_time.get();
  if (!rest.found) throw std::runtime_error("report cartpole: the minimum-time swing-up was not found");
  const double t_min = rest.best.final_time;
  for (json& j : jc)
    if (j["time_to_upright"].is_number()) j["ratio_to_min_time"] = j["time_to_upright"].get<double>() / t_min;
  const auto sequence = [](const control::CartPoleMinTime& r) {
    json by = json::array();  // from 1 switch; null: none found
    for (double t : r.time_by_switches) by.push_back(std::isfinite(t) ? json(t) : json(nullptr));
    return json{{"time", r.found ? json(r.best.final_time) : json(nullptr)}, {"first_arc_force", r.best.first_sign * r.best.u_max},
                {"switch_times", r.best.switch_times}, {"residuals", r.residuals}, {"max_abs_x", r.max_abs_x},
                {"hits_stop", r.hits_stop}, {"description", control::describe(r.best)}, {"time_by_switches", by}};
  };
  rep["min_time"] = t_min;
  rep["min_time_method"] = {
      {"description", fmt::format("bang-bang u = +-{:g} N from hanging at rest to upright at rest (pole rate and cart "
                                  "velocity 0, cart position free), switching-time optimisation (SQP, finite-difference "
                                  "sensitivities, 1-5 switches, several initial guesses) on the native plant: {}",
                                  rest.best.u_max, control::describe(rest.best))},
      {"upright_at_rest", sequence(rest)},
      {"band", sequence(band)}};
  rep["min_time_band"] = band.found ? json(band.best.final_time) : json(nullptr);
  fmt::print(stderr, "minimum time: upright at rest {}; into the +-10 deg band {}\n", control::describe(rest.best),
             control::describe(band.best));
  rep["cases"] = jc;

  // Robustness sweeps from start A: the largest error / longest period up to which every run succeeds.
  json par = json::array(), samp = json::array(), thr = json::object();
  const std::vector<std::pair<std::string, std::string>> ctrls = {
      {"hierarchical", "nominal"}, {"af_fragile", "af_fragile_A"}, {"af_robust", "af_robust_A"}};
  for (const auto& [name, file] : ctrls) {
    const sim::Scenario base = load_case(cases_dir, file);
    double max_e = -1, max_T = -1;
    bool ok_e = true, ok_T = true;
    const int ne = o.quick ? 10 : 19;
    for (int k = 0; k < ne; ++k) {
      const double e = 0.05 * k;
      sim::Scenario sc = base;
      sc.controller_model_override = sim::cartpole_with_error(base.model, e);
      const RunResult r = run_case(sc, "native", nullptr);
      ok_e = ok_e && r.score.success;
      if (ok_e) max_e = e;
      par.push_back({{"controller", name}, {"error", e}, {"success", r.score.success},
                     {"time_to_upright", r.score.success ? json(r.score.m.time_to_upright) : json(nullptr)}});
    }
    for (int k = 1; k <= 15; ++k) {
      const double T = 0.01 * k;
      sim::Scenario sc = base;
      set_period(sc, T);
      const RunResult r = run_case(sc, "native", nullptr);
      ok_T = ok_T && r.score.success;
      if (ok_T) max_T = T;
      samp.push_back({{"controller", name}, {"period", T}, {"success", r.score.success},
                      {"time_to_upright", r.score.success ? json(r.score.m.time_to_upright) : json(nullptr)}});
    }
    thr[name] = {{"max_parameter_error", max_e}, {"max_period", max_T}};
    fmt::print(stderr, "sweeps {:<13} every run up to parameter error {:.2f} and sampling period {:.2f} s succeeds\n", name,
               max_e, max_T);
  }
  rep["sweeps"] = {{"parameter_error", par}, {"sampling", samp}};
  rep["thresholds"] = thr;
  rep["thesis_thresholds"] = {{"max_parameter_error", "< 0.5"}, {"max_period", "< 0.07"}};
  if (!o.quick) rep["robustness"] = robustness_table(cases_dir, o.jobs);
  if (!o.quick) rep["fusion"] = fusion_section(cases_dir, o.jobs, o.full);

  // Our weights of the demanded accelerations (the thesis' Fig. 6.5 is missing).
  const control::CartpoleLaws laws = control::CartpoleControllerOptions::default_laws();
  json x = json::array(), series = json::object();
  const std::pair<const char*, const control::CartpoleLaws::Weight*> ws[] = {
      {"cart Xddot1", &laws.w_cart}, {"pole omegadot", &laws.w_rotation}, {"tip Xddot1", &laws.w_tip_x}, {"tip Xddot2", &laws.w_tip_y}};
  for (int k = 0; k <= 100; ++k) x.push_back(-1.0 + 0.02 * k);
  for (const auto& [name, w] : ws) {
    const control::Interp f(w->points);
    json v = json::array();
    for (const auto& xi : x) v.push_back(w->scale * f(xi.get<double>()));
    series[name] = v;
  }
  rep["weights_design"] = {{"x", x}, {"series", series}};
  rep["cycle_benchmark"] = cycle_timing(cases_dir);
  return rep;
}

}  // namespace dyadic::report::cartpole
