// What the benchmark reports of `dyadic report BENCHMARK` share (cmd_report.cpp: the command, these
// helpers and the cart-pole report; report_biped.cpp: the biped report): the options, the report
// list and loading and shortening the case files, one progress line per run, and writing
// report.json and the Python report. The runs, their titles and the thesis' statements are data
// (examples/<benchmark>/report.yaml and the case files' `report:` blocks); the agreement rule and
// the per-run JSON are the library dyadic::report (src/dyadic/report/).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "run_output.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/run_list.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::app::report {

using json = nlohmann::ordered_json;

struct ReportOptions {
  std::string what, out;
  std::string cases_dir;  ///< empty: examples/<what>/cases
  bool no_plots = false, quick = false, full = false, compare = false;
  int jobs = 2;           ///< cartpole: threads of the robustness table
};

/// report biped --compare: the hierarchical controller and the SIMBICON baseline side by side,
/// every threshold by bisection (report_biped_compare.cpp); report.json's "comparison".
json compare_biped_controllers(const std::string& cases_dir, bool quick);
/// o.cases_dir or the benchmark's examples directory.
std::string cases_dir(const ReportOptions& o);
/// The case file DIR/FILE.yaml (dyadic::control's controller types).
sim::Scenario load_case(const std::string& dir, const std::string& file);
/// The sampling period T (and K for the same duration).
void set_period(sim::Scenario& sc, double T);
/// The duration (and K for the same period).
void set_duration(sim::Scenario& sc, double duration);
/// A biped_hierarchical scenario's demanded velocity: v from t = 0 on (report_biped.cpp).
void set_velocity(sim::Scenario& sc, double v);
/// Noise on every measured joint: sigma on q [rad], 10 sigma on qdot [rad/s] (report_biped.cpp).
void set_joint_noise(sim::Scenario& sc, double sigma);

/// One progress line on stderr: "[ i/n] name plant text".
void progress(int i, int n, const std::string& name, const std::string& plant, const std::string& text);

/// The per-run JSON both reports write (dyadic/report/rows.hpp).
using dyadic::report::optional_number;
using dyadic::report::run_fields;

/// The benchmark's report list: examples/<what>/report.yaml (dyadic/report/run_list.hpp), checked
/// to be the list of benchmark <what>.
std::string list_file(const ReportOptions& o);
dyadic::report::ReportList load_list(const ReportOptions& o);

/// Writes DIR/report.json, runs python/<script> DIR unless --no-plots, prints "report: FILE" on
/// stdout. Returns the exit status (0).
int finish_report(const ReportOptions& o, const json& report, const std::string& script);

/// `dyadic report biped` (report_biped.cpp).
int run_biped_report(const ReportOptions& o);

}  // namespace dyadic::app::report
