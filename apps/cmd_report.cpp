// dyadic report BENCHMARK: a benchmark of the thesis end to end, into DIR/cases/<name>/ (CSV, JSON),
// DIR/report.json and, through python/report_<benchmark>.py, DIR/figures/*.png, DIR/report.md and
// DIR/report.html. This file: the command, the helpers the reports share (report.hpp) and the
// cart-pole report (section 6.1.3): the runs of examples/cartpole/report.yaml — the scenario files
// of cases nominal and 1-10 (examples/cartpole/cases), the baseline (Åström–Furuta, two tunings)
// from starts A and B, cases nominal and 4 on the MuJoCo plant — and the robustness sweeps
// (parameter error, sampling period) of every controller, and the out-of-sample robustness table
// (dyadic::report::cartpole, report set; `dyadic robustness` runs either set). The titles, the thesis' statements,
// numbers and tolerances are the case files' `report:` blocks; the agreement rule and the per-case
// rows the library dyadic::report (src/dyadic/report/). The biped report (section 6.2.3) is
// report_biped.cpp.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "build_info.hpp"
#include "command.hpp"
#include "report.hpp"
#include "run_output.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"
#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/cartpole_min_time.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/agreement.hpp"
#include "dyadic/report/cartpole_fusion.hpp"
#include "dyadic/report/cartpole_robustness.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/run_list.hpp"
#include "dyadic/sim/run.hpp"

#ifndef DYADIC_EXAMPLES_DIR
#define DYADIC_EXAMPLES_DIR "examples"
#endif

namespace dyadic::app {

namespace report {

namespace fs = std::filesystem;

std::string cases_dir(const ReportOptions& o) {
  return o.cases_dir.empty() ? std::string(DYADIC_EXAMPLES_DIR) + "/" + o.what + "/cases" : o.cases_dir;
}

sim::Scenario load_case(const std::string& dir, const std::string& file) {
  return control::load_scenario_file((fs::path(dir) / (file + ".yaml")).string());
}

void set_period(sim::Scenario& sc, double T) {
  sc.sampling_period = T;
  sc.periods = sim::sampling_periods(sc.duration, T);
}

void set_duration(sim::Scenario& sc, double duration) {
  sc.duration = duration;
  sc.periods = sim::sampling_periods(duration, sc.sampling_period);
}

void progress(int i, int n, const std::string& name, const std::string& plant, const std::string& text) {
  fmt::print(stderr, "[{:2}/{}] {:<18} {:<7} {}\n", i, n, name, plant, text);
}

std::string list_file(const ReportOptions& o) {
  return std::string(DYADIC_EXAMPLES_DIR) + "/" + o.what + "/report.yaml";
}

dyadic::report::ReportList load_list(const ReportOptions& o) {
  dyadic::report::ReportList list = dyadic::report::load_report_list(list_file(o));
  if (list.benchmark != o.what)
    throw std::invalid_argument(fmt::format("report {}: {} is the list of benchmark '{}'", o.what, list.file, list.benchmark));
  return list;
}

int finish_report(const ReportOptions& o, const json& rep, const std::string& script) {
  const fs::path out(o.out);
  std::ofstream js = open_for_writing(out / "report.json");
  js << rep.dump(2) << "\n";
  close_written(js, out / "report.json");
  if (!o.no_plots) run_python(script, o.out, "report");
  fmt::print("report: {}\n", (out / (o.no_plots ? "report.json" : "report.md")).string());
  return 0;
}

}  // namespace report

namespace {

namespace fs = std::filesystem;
using report::json;
using report::ReportOptions;

constexpr double kHold = 5.0;      // s: the pole must stay within the band for the run's last 5 s

struct Score {
  sim::SwingUpRecorder::Metrics m;
  bool success = false;  ///< up, and held for the run's last kHold seconds
};

Score score(const sim::SwingUpRecorder& rec) {
  Score s;
  s.m = rec.metrics(sim::kUprightTolerance, kHold);
  s.success = std::isfinite(s.m.time_to_upright) && s.m.time_to_upright + kHold <= s.m.t_end;
  return s;
}

struct RunResult {
  Score score;
  sim::RunSummary summary;
};

RunResult run_case(const sim::Scenario& sc, const std::string& plant_name, const fs::path* dir) {
  sim::SwingUpRecorder rec(sc.model);
  RunResult r;
  r.summary = run_scenario(sc, plant_name, dir, &rec).summary;
  r.score = score(rec);
  return r;
}

std::string statement(const Score& s, const sim::RunSummary& r) {
  if (!s.success) return fmt::format("not up within the run (peak demand {:.0f} N)", r.max_abs_u_demanded);
  static const char* nth[] = {"1st", "2nd", "3rd"};
  const std::string tries = s.m.swings >= 1 && s.m.swings <= 3 ? nth[s.m.swings - 1] : fmt::format("{}th", s.m.swings);
  return fmt::format("up in the {} try after {:.2f} s{}, peak demand {:.0f} N", tries, s.m.time_to_upright,
                     s.m.falls ? fmt::format(" ({} fall{})", s.m.falls, s.m.falls > 1 ? "s" : "") : "", r.max_abs_u_demanded);
}

// Indicative timing of the hierarchical controller's cycle for the report (bench_control is the
// Google Benchmark of it, docs/benchmarks.md): the measurements of the first 2 s of the nominal
// swing-up replayed, each node's evaluate timed with steady_clock.
json cycle_timing(const std::string& cases_dir) {
  const sim::Scenario sc = control::load_scenario_file((fs::path(cases_dir) / "nominal.yaml").string());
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

namespace rb = dyadic::report::cartpole;

// The case-7 noise (6.17) and the run length of every robustness run.
rb::Setup robustness_setup(const std::string& cases_dir, int jobs) {
  const sim::Scenario c7 = report::load_case(cases_dir, "case7");
  return {.noise_sigma_q = c7.measurement.sigma_q, .noise_sigma_qdot = c7.measurement.sigma_qdot, .duration = 20.0, .jobs = jobs};
}

// Case 8's sensor fusion (issue 11 item 4; report/cartpole_fusion.hpp, fusion_report).
json fusion_section(const std::string& cases_dir, int jobs, bool full) {
  const auto t0 = std::chrono::steady_clock::now();
  json j = rb::fusion_report(report::load_case(cases_dir, "case8"), report::load_case(cases_dir, "nominal"),
                             robustness_setup(cases_dir, jobs), full);
  fmt::print(stderr, "fusion experiment done in {:.0f} s\n",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return j;
}

// The out-of-sample robustness table (not with --quick) (issue 11 item 3) of ours and both baseline tunings
// on the report set of cartpole_robustness.hpp, disjoint from the weight search's tuning set.
json robustness_table(const std::string& cases_dir, int jobs) {
  const rb::Setup setup = robustness_setup(cases_dir, jobs);
  json by = json::object();
  for (const auto& [name, file] : std::vector<std::pair<std::string, std::string>>{
           {"hierarchical", "nominal"}, {"af_fragile", "af_fragile_A"}, {"af_robust", "af_robust_A"}}) {
    const auto t0 = std::chrono::steady_clock::now();
    by[name] = rb::report_set(report::load_case(cases_dir, file), setup,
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

int run_cartpole_report(const ReportOptions& o) {
  const std::string cases_dir = report::cases_dir(o);
  const fs::path out(o.out);
  fs::create_directories(out);
  json rep;
  rep["title"] = "Cart-pole benchmark (thesis section 6.1)";
  rep["command"] = "dyadic report cartpole --out " + o.out;
  rep["build"] = build_info();
  // The yardstick of ratio_to_min_time: the minimum-time bang-bang swing-up of the cases' model
  // (control/cartpole_min_time.hpp), solved on a second thread while the cases run (about 11 s).
  std::future<std::pair<control::CartPoleMinTime, control::CartPoleMinTime>> min_time = std::async(
      std::launch::async, [m = report::load_case(cases_dir, "nominal").model] {
        using T = control::CartPoleMinTimeOptions::Target;
        return std::pair{control::cartpole_min_time(m, {.target = T::upright_at_rest}), control::cartpole_min_time(m, {.target = T::band})};
      });
  rep["upright_band_deg"] = 10;
  json jc = json::array();
  const dyadic::report::ReportList list = report::load_list(o);
  const int n = static_cast<int>(list.runs.size());
  int i = 0;
  for (const dyadic::report::ReportRun& c : list.runs) {
    ++i;
    if (c.plant == "mujoco" && !sim::plant_available("mujoco")) continue;
    const std::string file = (fs::path(cases_dir) / (c.scenario + ".yaml")).string();
    const sim::Scenario sc = report::load_case(cases_dir, c.scenario);
    const sim::ReportInfo& info = dyadic::report::report_info(list, c, sc);
    const fs::path dir = out / "cases" / c.name;
    const RunResult r = run_case(sc, c.plant, &dir);
    const Score& s = r.score;
    report::progress(i, n, c.name, c.plant, statement(s, r.summary));
    json j;
    j["name"] = c.name, j["title"] = info.title, j["controller"] = c.controller, j["plant"] = c.plant, j["start"] = info.start;
    j["figure_group"] = info.group;
    if (const json g = dyadic::report::groups(info); !g.is_null()) j["groups"] = g;
    j["dir"] = "cases/" + c.name, j["scenario"] = file, j["thesis"] = info.thesis, j["success"] = s.success;
    j.update(report::run_fields(r.summary));
    j["time_to_upright"] = s.success ? json(s.m.time_to_upright) : json(nullptr);
    j["ratio_to_min_time"] = nullptr;  // below, once the minimum time is solved
    j["swings"] = s.m.swings, j["falls"] = s.m.falls;
    j["max_abs_u_demanded"] = r.summary.max_abs_u_demanded, j["max_abs_u_applied"] = r.summary.max_abs_u_applied;
    j["track_usage"] = s.m.max_abs_x, j["hit_stop"] = s.m.hit_stop;
    j["ours"] = statement(s, r.summary);
    // The thesis' numbers of the case file (report.thesis_numbers, tolerance): the try in which the
    // pole comes up (ours counts upward passes through the horizontal; no try if it never does),
    // the peak demanded force.
    const dyadic::report::Agreement a = dyadic::report::agreement(
        info, {.succeeded = s.success, .failed = !s.success},
        {{"tries", "tries", static_cast<double>(s.m.swings), s.success},
         {"peak_force", "peak demanded force [N]", r.summary.max_abs_u_demanded, true}});
    j["comparison"] = a.comparison;
    j["agrees"] = a.agrees;
    j["in_band_last_5s"] = s.m.in_band_last, j["rms_angle_last_5s_deg"] = s.m.rms_deg_last;
    std::string note = dyadic::report::agreement_note(info, a);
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
    const sim::Scenario base = report::load_case(cases_dir, file);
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
      report::set_period(sc, T);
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
  return report::finish_report(o, rep, "report_cartpole.py");
}

int run_report(const ReportOptions& o) {
  if (o.what == "cartpole") return run_cartpole_report(o);
  if (o.what == "biped") return report::run_biped_report(o);
  throw std::invalid_argument("report: unknown benchmark '" + o.what + "' (cartpole or biped)");
}

}  // namespace

Command add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "run a benchmark's scenarios and write its report");
  cmd->footer(
      "dyadic report cartpole --out DIR runs the thesis' cart-pole cases nominal and 1-10 (examples/cartpole/cases),\n"
      "the Åström–Furuta baseline (fragile and robust tunings) from starts A and B, cases nominal and 4 on the\n"
      "MuJoCo plant, the robustness sweeps (parameter error 0..0.9, sampling period 0.01..0.15 s) of every\n"
      "controller and, except with --quick, the out-of-sample robustness table (starts A and B, the 8 sign\n"
      "combinations of the model error, sampling period, 20 noise seeds, 100 random starts; --jobs threads) and\n"
      "case 8's fusion experiment (dyadic fusion; --full adds two of its variants).\n"
      "dyadic report biped --out DIR runs the biped cases stand, walk_0.1, walk_0.5, walk_1.0, walk_1.2 and\n"
      "schedule (examples/biped/cases) and passive (no controller: the fall detection's reference) on the native\n"
      "plant and walk_0.5 on the MuJoCo plant; --full adds sweeps of walk_0.5 (demanded velocity, the controller's\n"
      "mass error, sampling period, joint sensor noise); --compare the hierarchical controller beside the SIMBICON\n"
      "baseline, every threshold by bisection (velocity or lean, pushes, sampling period, model error, noise) and\n"
      "a run to 1000 strikes each (about 10 minutes on two cores). A run that falls, or whose plant fails after a fall,\n"
      "is a result (fell at t, ended at t), not an error.\n"
      "Both write DIR/cases/<case>/{timeseries.csv,events.csv,summary.json}, DIR/report.json and, through\n"
      "python/report_<benchmark>.py, DIR/figures/*, DIR/report.md and DIR/report.html. Progress on stderr.");
  cmd->add_option("BENCHMARK", o->what, "the benchmark: cartpole | biped")
      ->required()
      ->check(CLI::IsMember({"cartpole", "biped"}));
  cmd->add_option("--out", o->out, "output directory")->required()->type_name("DIR");
  cmd->add_option("--cases", o->cases_dir, "directory of the case scenario files (default examples/<benchmark>/cases)")
      ->type_name("DIR");
  cmd->add_flag("--no-plots", o->no_plots, "write report.json and the CSV files only (no Python)");
  cmd->add_flag("--full", o->full,
                "biped: also the sweeps (velocity, mass error, sampling period, noise); cartpole: also the fusion variants "
                "0.4 on the positions or the rates only");
  cmd->add_flag("--compare", o->compare,
                "biped: also the comparison with the SIMBICON baseline (thresholds by bisection, 1000-strike runs)");
  cmd->add_option("--jobs", o->jobs, "cartpole: threads of the robustness table (default 2)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--quick", o->quick,
                "for tests: cartpole a shorter parameter-error sweep (0..0.45); biped every run at most 1.5 s");
  return {cmd, [o] {
            if (o->full && o->quick && o->what == "cartpole")
              throw std::invalid_argument("report cartpole: --full adds fusion variants to a part --quick leaves out");
            if (o->compare && o->what == "cartpole") throw std::invalid_argument("report cartpole: --compare is for the biped");
            return run_report(*o);
          }};
}

Command add_robustness_command(CLI::App& app) {
  struct Opts {
    std::string scenario, set = "tuning", out;
    int jobs = 1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("robustness", "run a cart-pole scenario's controller on the tuning or report set of conditions");
  cmd->footer(
      "dyadic robustness SCENARIO --set tuning runs the scenario's controller (its weights, its laws) on the weight\n"
      "search's tuning set (python/cartpole_search.py) and prints its score and runs as JSON; --set report on the\n"
      "report's set (dyadic report cartpole --full). The two sets are disjoint (docs/cartpole.md, \"Robustness\";\n"
      "src/dyadic/report/cartpole_robustness.hpp). The noise is case 7's (examples/cartpole/cases/case7.yaml).");
  cmd->add_option("SCENARIO", o->scenario, "a cart-pole scenario file (its start, period and noise are replaced)")->required();
  cmd->add_option("--set", o->set, "tuning | report")->check(CLI::IsMember({"tuning", "report"}));
  cmd->add_option("--out", o->out, "write the JSON here instead of stdout")->type_name("FILE");
  cmd->add_option("--jobs", o->jobs, "threads (default 1)")->check(CLI::Range(1, 64));
  return {cmd, [o] {
            const sim::Scenario base = control::load_scenario_file(o->scenario);
            const std::string cases = std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cases";
            const rb::Setup setup = robustness_setup(cases, o->jobs);
            json j = o->set == "tuning" ? rb::tuning_set(base, setup)
                                        : rb::report_set(base, setup, [](const std::string& m) { fmt::print(stderr, "{}\n", m); });
            j["set"] = o->set, j["scenario"] = o->scenario;
            if (o->out.empty()) {
              fmt::print("{}\n", j.dump(1));
            } else {
              std::ofstream f = open_for_writing(o->out);
              f << j.dump(1) << "\n";
              close_written(f, o->out);
            }
            return 0;
          }};
}

}  // namespace dyadic::app
