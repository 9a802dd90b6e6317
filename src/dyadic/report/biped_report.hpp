// `dyadic report biped`: the biped benchmark of the thesis (section 6.2.3) end to end — the runs of
// examples/biped/report.yaml (the case files examples/biped/cases/{stand,walk_0.1,walk_0.5,walk_1.0,
// walk_1.2,schedule,passive}.yaml on the native plant, walk_0.5 on the MuJoCo plant), their titles
// and the thesis' statements in the case files' `report:` blocks, with `full` sweeps of walk_0.5,
// with `compare` the comparison with the SIMBICON baseline (biped_compare.hpp). python/report_biped.py
// draws the figures from what this writes (docs/biped-report.md).
//
// A run that falls is a result: the walk scores say when (t_fall) and how; a plant that fails after
// the fall ends the run there (sim::RunSummary::completed, "ended"). Only a bad case file stops the
// report.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dyadic/report/agreement.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::report::biped {

using json = nlohmann::ordered_json;

/// quick: every run at most this long [s].
inline constexpr double kQuickDuration = 1.5;

/// A biped_hierarchical scenario's demanded velocity: v from t = 0 on.
void set_velocity(sim::Scenario& sc, double v);
/// Noise on every measured joint: sigma on q [rad], 10 sigma on qdot [rad/s].
void set_joint_noise(sim::Scenario& sc, double sigma);

/// Our result in words (the walk metrics end at the fall: its steps are the strikes up to it);
/// `scheduled` the run's scheduled length [s].
std::string statement(const sim::WalkMetrics& w, const sim::RunSummary& r, double scheduled);
/// Our ending as the agreement rule (agreement.hpp) sees it: failed, a fall or a failed run;
/// succeeded, a completed run without a fall whose mean velocity after the start-up is at least half
/// the demanded one (`demanded`, the last of the schedule). A case whose thesis statement is
/// "fails" (thesis_outcome: failure) agrees if it failed.
Ending ending(const sim::WalkMetrics& w, const sim::RunSummary& r, double demanded);

struct ReportOptions {
  std::string out;        ///< the report directory: the runs' files go to out/cases/<name>/
  std::string cases_dir;  ///< the case files (examples/biped/cases)
  std::string list_file;  ///< the report list (examples/biped/report.yaml)
  json build;             ///< what built the program: report.json's and every summary.json's "build"
  bool quick = false;     ///< every run at most kQuickDuration
  bool full = false;      ///< also the sweeps of walk_0.5 (velocity, mass error, sampling period, noise)
  bool compare = false;   ///< also the comparison with SIMBICON (biped_compare.hpp)
};

/// Runs the report into o.out/cases/ and returns report.json's content (the caller writes it).
/// Progress on stderr.
json run_report(const ReportOptions& o);

}  // namespace dyadic::report::biped
