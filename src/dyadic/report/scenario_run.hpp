// One run of a scenario file as the commands and the reports run it (`dyadic simulate`, `dyadic
// report`): the plant backend by name, the controller sim::make_controller builds, a legged model
// scored as a walk, and optionally the run's files DIR/timeseries.csv, events.csv, summary.json
// (and controller.csv with a signal trace). Also the checked opening and closing of an output file.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::report {

/// Opens p for writing (binary); throws std::runtime_error if it cannot.
std::ofstream open_for_writing(const std::filesystem::path& p);
/// Flushes; throws std::runtime_error if a write to p failed.
void close_written(std::ofstream& out, const std::filesystem::path& p);

/// Where a run writes its files and what built the program (summary.json's "build").
struct RunFiles {
  std::filesystem::path dir;
  nlohmann::ordered_json build;
};

struct ScenarioRun {
  sim::RunSummary summary;
  std::optional<sim::WalkMetrics> walk;  ///< a model with contact normal dofs: its walking scores
};

/// Runs a scenario on the plant `backend` with the controller sim::make_controller builds. A legged
/// model (contact normal dofs) is scored by a sim::WalkRecorder. With `files`, writes
/// dir/timeseries.csv, events.csv and summary.json (dir is created; the walk scores under "walk",
/// files->build under "build"); `extra` (may be null) also observes the run; `progress` as
/// RunSetup::progress; `trace` the controller graph's signals to write to dir/controller.csv. A
/// plant failure ends the run (summary.ending plant_failed) and is no error: the files are written all
/// the same.
ScenarioRun run_scenario(const sim::Scenario& scenario, const std::string& backend, const RunFiles* files,
                         sim::RunObserver* extra = nullptr, std::function<void(long long, long long)> progress = {},
                         const std::vector<std::string>& trace = {});

}  // namespace dyadic::report
