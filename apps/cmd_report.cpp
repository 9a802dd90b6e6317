// dyadic report BENCHMARK and dyadic robustness: the command lines. `dyadic report` runs a benchmark
// of the thesis end to end into DIR/cases/<name>/ (CSV, JSON), writes DIR/report.json and, through
// python/report_<benchmark>.py, DIR/figures/*.png, DIR/report.md and DIR/report.html. The reports
// are the library dyadic::report (src/dyadic/report/): the cart-pole's (section 6.1.3,
// cartpole_report.hpp), the biped's (section 6.2.3, biped_report.hpp, with --compare
// biped_compare.hpp); the runs are examples/<benchmark>/report.yaml, the titles, the thesis'
// statements, numbers and tolerances the case files' `report:` blocks. `dyadic robustness` runs a
// cart-pole scenario's controller on the tuning or report set (cartpole_robustness.hpp).
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "build_info.hpp"
#include "command.hpp"
#include "run_output.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/biped_report.hpp"
#include "dyadic/report/cartpole_report.hpp"
#include "dyadic/report/cartpole_robustness.hpp"

#ifndef DYADIC_EXAMPLES_DIR
#define DYADIC_EXAMPLES_DIR "examples"
#endif

namespace dyadic::app {

namespace {

namespace fs = std::filesystem;
namespace rb = dyadic::report::cartpole;
using json = nlohmann::ordered_json;

struct ReportOptions {
  std::string what, out;
  std::string cases_dir;  ///< empty: examples/<what>/cases
  bool no_plots = false, quick = false, full = false, compare = false;
  int jobs = 2;           ///< cartpole: threads of the robustness table
};

/// Writes DIR/report.json, runs python/<script> DIR unless --no-plots, prints "report: FILE" on stdout.
int finish_report(const ReportOptions& o, const json& rep, const std::string& script) {
  const fs::path out(o.out);
  std::ofstream js = open_for_writing(out / "report.json");
  js << rep.dump(2) << "\n";
  close_written(js, out / "report.json");
  if (!o.no_plots) run_python(script, o.out, "report");
  fmt::print("report: {}\n", (out / (o.no_plots ? "report.json" : "report.md")).string());
  return 0;
}

int run_report(const ReportOptions& o) {
  const std::string examples = std::string(DYADIC_EXAMPLES_DIR) + "/" + o.what;
  const std::string cases = o.cases_dir.empty() ? examples + "/cases" : o.cases_dir;
  const std::string list = examples + "/report.yaml";
  if (o.what == "cartpole")
    return finish_report(o,
                         rb::run_report({.out = o.out, .cases_dir = cases, .list_file = list, .build = build_info(),
                                         .quick = o.quick, .full = o.full, .jobs = o.jobs}),
                         "report_cartpole.py");
  if (o.what == "biped")
    return finish_report(o,
                         dyadic::report::biped::run_report({.out = o.out, .cases_dir = cases, .list_file = list,
                                                            .build = build_info(), .quick = o.quick, .full = o.full,
                                                            .compare = o.compare}),
                         "report_biped.py");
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
            const rb::Setup setup = rb::robustness_setup(cases, o->jobs);
            json j = o->set == "tuning" ? rb::tuning_set(base, setup)
                                        : rb::report_set(base, setup, [](const std::string& m) { fmt::print(stderr, "{}\n", m); });
            j["set"] = o->set, j["scenario"] = o->scenario;
            print_or_write_json(j, o->out);
            return 0;
          }};
}

}  // namespace dyadic::app
