// The list of a benchmark report's runs (examples/<benchmark>/report.yaml, docs/scenario-format.md
// "Report lists"): per run its name, the case file it runs, the plant, the controller's label and
// optionally its own `report:` block (for runs that are no case of their own: a baseline from a
// case file, a case on the MuJoCo plant). Errors are model::ModelError "FILE:LINE: FIELD: what".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dyadic/sim/scenario.hpp"

namespace dyadic::report {

struct ReportRun {
  std::string name;        ///< the run's name (its directory cases/<name>/)
  std::string scenario;    ///< the case file, without ".yaml", in the cases directory (default: name)
  std::string plant;       ///< "native", "mujoco" or empty (the case file's: Scenario::plant_backend)
  std::string controller;  ///< the controller's label in the report (may be empty)
  std::optional<sim::ReportInfo> report;  ///< the run's own `report:` block; absent: the case file's
  int line = 1;            ///< where the run is written in the list
};

struct ReportList {
  std::string file;
  std::string benchmark;  ///< `benchmark:` (cartpole, biped)
  std::vector<ReportRun> runs;
};

/// Reads a report list: `benchmark:` and `runs:` (a list of maps with keys name, scenario, plant,
/// controller, report). Run names must be unique.
ReportList load_report_list(const std::string& path);
ReportList load_report_list_string(const std::string& yaml, const std::string& filename = "<string>");

/// The metadata of a run: its own block or, else, the case file's `report:` block (neither: an
/// error at the run's line of the list).
const sim::ReportInfo& report_info(const ReportList& list, const ReportRun& run, const sim::Scenario& scenario);

}  // namespace dyadic::report
