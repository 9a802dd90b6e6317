// A controller graph as the controller of the sampled-data loop (sim/controller.hpp): each
// sampling instant writes the measurement into the graph's inputs, runs one cycle and reads u.
// The graph's inputs: "meas.q", "meas.qdot" (required), and, if the graph declares them,
// "meas.contact" (the contact switches (6.19), 1 or 0 per contact normal dof) and "time" [s].
#pragma once

#include <memory>
#include <string>

#include "dyadic/control/graph.hpp"
#include "dyadic/sim/controller.hpp"

namespace dyadic::control {

class GraphController final : public sim::Controller {
 public:
  /// `graph` must have the inputs `q`, `qdot` (width = measured dofs) and produce `u` (actuators).
  /// Finalizes it if needed. Throws std::invalid_argument if those signals are missing.
  explicit GraphController(std::unique_ptr<Graph> graph, std::string q = "meas.q", std::string qdot = "meas.qdot",
                           std::string u = "u");
  /// write_inputs, one cycle, u from the graph's output.
  void step(double t, const sim::Measurement& y, std::span<double> u) override;
  /// The measurement and t into the graph's inputs, without running a cycle (e.g. to read a
  /// node's inputs before it is evaluated). Throws std::invalid_argument on sizes.
  void write_inputs(double t, const sim::Measurement& y);
  void reset();
  Graph& graph() { return *graph_; }
  const Graph& graph() const { return *graph_; }

 private:
  std::unique_ptr<Graph> graph_;
  SignalId q_, qdot_, u_, contact_, time_;
};

}  // namespace dyadic::control
