// Output helpers of the commands that write run results (simulate, report, fusion): the Python plot
// and report scripts run with Debian's /usr/bin/python3. The run of a scenario and its files, and
// the checked output files, are the library's (dyadic/report/scenario_run.hpp).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dyadic/report/scenario_run.hpp"

namespace dyadic::app {

using dyadic::report::close_written;
using dyadic::report::open_for_writing;
using dyadic::report::run_scenario;
using dyadic::report::RunFiles;
using dyadic::report::ScenarioRun;

/// Runs python/<script> DIR with /usr/bin/python3 (no shell). `what` names the caller in errors
/// ("--plot"). Throws std::runtime_error if python3 or the script is missing or the script fails.
void run_python(const std::string& script, const std::string& dir, const std::string& what);

/// `j` on stdout if `out` is empty, else into the file `out` (checked like every output file).
void print_or_write_json(const nlohmann::json& j, const std::string& out);

}  // namespace dyadic::app
