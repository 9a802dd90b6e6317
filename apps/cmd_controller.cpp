// dyadic controller show: the controller graph a scenario file builds (levels, nodes, their input
// and output signals, feedback, and every implicit node's task size and flop count), as text or
// Graphviz dot.
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "command.hpp"
#include "dyadic/control/scenario_controllers.hpp"

namespace dyadic::app {

namespace {

struct ControllerShowOptions {
  std::string file, dot;
};

int run_controller_show(const ControllerShowOptions& o) {
  const sim::Scenario sc = control::load_scenario_file(o.file);
  const std::unique_ptr<control::Graph> g = control::make_graph(sc);
  if (!g)
    throw std::invalid_argument(fmt::format("{}: the scenario's controller ({}) is not a controller graph; graphs: "
                                            "cartpole_hierarchical", o.file, sim::controller_name(sc.controller)));
  fmt::print("controller of {} ({}): {}\n{}", sc.name, o.file, sc.controller.external_type, g->describe());
  if (!o.dot.empty()) {
    const std::filesystem::path parent = std::filesystem::path(o.dot).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    std::ofstream out(o.dot);
    out << g->dot(sc.name);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + o.dot);
    fmt::print("wrote {} (render: dot -Tpng {} -o graph.png)\n", o.dot, o.dot);
  }
  return 0;
}

}  // namespace

Command add_controller_command(CLI::App& app) {
  auto o = std::make_shared<ControllerShowOptions>();
  CLI::App* ctl = app.add_subcommand("controller", "controller graphs: show");
  ctl->require_subcommand(1);
  ctl->footer("Controllers are named in scenario files (docs/scenario-format.md, docs/controller.md). Subcommands: show.");
  CLI::App* cmd = ctl->add_subcommand("show", "print the controller graph of a scenario file");
  cmd->footer(
      "Builds the controller the scenario names (for its controller model) and prints its three levels\n"
      "(information processing, coordination, execution) in evaluation order: per node whether it is\n"
      "explicit or implicit, for implicit nodes the task's n, m, non-zeros and flops per solve, its input\n"
      "signals with their producers ('previous cycle' marks feedback) and its output signals.");
  cmd->add_option("SCENARIO", o->file, "scenario file")->required()->type_name("YAML");
  cmd->add_option("--dot", o->dot, "also write the graph in Graphviz dot to this file")->type_name("FILE");
  return {cmd, [o] { return run_controller_show(*o); }};
}

}  // namespace dyadic::app
