// A subcommand of `dyadic`: registered on the app, run after a successful parse.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dyadic/mechanics/task.hpp"

namespace dyadic::app {

struct Command {
  CLI::App* app;             ///< the subcommand (parsed() tells whether it was given)
  std::function<int()> run;  ///< does the work; returns the exit code, throws on input errors
};

Command add_solve_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_model_command(CLI::App& app);        ///< `dyadic model check` (cmd_model.cpp)
Command add_export_task_command(CLI::App& app);  ///< `dyadic export-task` (cmd_export.cpp)
Command add_export_mjcf_command(CLI::App& app);  ///< `dyadic export-mjcf` (cmd_export.cpp)
Command add_simulate_command(CLI::App& app);     ///< `dyadic simulate` (cmd_simulate.cpp)
Command add_controller_command(CLI::App& app);   ///< `dyadic controller show` (cmd_controller.cpp)
Command add_report_command(CLI::App& app);       ///< `dyadic report cartpole` (cmd_report.cpp)
Command add_robustness_command(CLI::App& app);   ///< `dyadic robustness` (cmd_report.cpp)
Command add_fusion_command(CLI::App& app);       ///< `dyadic fusion` (cmd_fusion.cpp)

// The three constraint tasks of a model as the command line names them (cmd_model.cpp).
/// "pos", "vel", "dyn" (mechanics::to_string).
const char* task_key(mechanics::TaskKind kind);
/// The thesis' performance index of a task: "J_pos", "J_vel", "J_dyn".
std::string task_index_name(mechanics::TaskKind kind);
/// "pos" | "position", "vel" | "velocity", "dyn" | "dynamics" -> one task; "all" -> the three.
/// Throws std::invalid_argument otherwise (the CLI validators let only these through).
std::vector<mechanics::TaskKind> parse_tasks(const std::string& name);
/// The names parse_tasks accepts, without "all".
const std::vector<std::string>& task_names();

}  // namespace dyadic::app
