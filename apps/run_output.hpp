// Output helpers shared by the commands that write run results (simulate, report): files opened
// and checked, and the Python plot scripts run with Debian's /usr/bin/python3.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::app {

std::ofstream open_for_writing(const std::filesystem::path& p);
void close_written(std::ofstream& out, const std::filesystem::path& p);
/// Runs python/<script> DIR with /usr/bin/python3 (no shell). `what` names the caller in errors
/// ("--plot"). Throws std::runtime_error if python3 or the script is missing or the script fails.
void run_python(const std::string& script, const std::string& dir, const std::string& what);

struct ScenarioRun {
  sim::RunSummary summary;
  std::optional<sim::WalkMetrics> walk;  ///< a model with contact normal dofs: its walking scores
};

/// Runs a scenario on the plant `backend` with the controller sim::make_controller builds. A legged
/// model (contact normal dofs) is scored by a sim::WalkRecorder. With `dir`, writes
/// dir/timeseries.csv, events.csv and summary.json (dir is created; the walk scores under "walk");
/// `extra` (may be null) also observes the run; `progress` as RunSetup::progress. A plant failure
/// ends the run (summary.completed false) and is no error: the files are written all the same.
ScenarioRun run_scenario(const sim::Scenario& scenario, const std::string& backend, const std::filesystem::path* dir,
                         sim::RunObserver* extra = nullptr, std::function<void(long long, long long)> progress = {},
                         const std::vector<std::string>& trace = {});

}  // namespace dyadic::app
