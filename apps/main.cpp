// dyadic: command-line front end of the toolkit. One subcommand per file (cmd_*.cpp: solve, analyze,
// model check, export-task, export-mjcf and simulate); problem loading shared in lsq_input.cpp.
//
// Exit codes: 0 success, 1 input or run-time error (one line on stderr starting with "error: "),
// 2 command-line usage error.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "build_info.hpp"
#include "command.hpp"

int main(int argc, char** argv) {
  using namespace dyadic::app;
  CLI::App app{"dyadic: weighted least squares by dyadic reduction; models and their constraint tasks", "dyadic"};
  app.set_version_flag("--version", version_line());
  app.require_subcommand(1);
  const std::vector<Command> commands = {add_solve_command(app), add_analyze_command(app), add_model_command(app),
                                         add_export_task_command(app), add_export_mjcf_command(app),
                                         add_simulate_command(app), add_controller_command(app), add_report_command(app),
                                         add_robustness_command(app), add_fusion_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "error: {} (see 'dyadic --help')\n", e.what());
    return 2;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& ch : msg)
      if (ch == '\n') ch = ' ';  // exactly one line
    fmt::print(stderr, "error: {}\n", msg);
    return 1;
  } catch (...) {
    fmt::print(stderr, "error: unknown failure\n");
    return 1;
  }
  return 1;
}
