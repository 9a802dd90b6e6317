// A subcommand of `dyadic`: registered on the app, run after a successful parse.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace dyadic::app {

struct Command {
  CLI::App* app;             ///< the subcommand (parsed() tells whether it was given)
  std::function<int()> run;  ///< does the work; returns the exit code, throws on input errors
};

Command add_solve_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);

}  // namespace dyadic::app
