#include "dyadic/control/graph_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace dyadic::control {

GraphController::GraphController(std::unique_ptr<Graph> graph, std::string q, std::string qdot, std::string u)
    : graph_(std::move(graph)) {
  graph_->finalize();
  q_ = graph_->signals().id(q), qdot_ = graph_->signals().id(qdot), u_ = graph_->signals().id(u);
  graph_->reset();
}

void GraphController::reset() { graph_->reset(); }

void GraphController::step(double, const sim::Measurement& y, std::span<double> u) {
  Signals& s = graph_->signals();
  if (y.q.size() != static_cast<size_t>(q_.width) || y.qdot.size() != static_cast<size_t>(qdot_.width) ||
      u.size() != static_cast<size_t>(u_.width))
    throw std::invalid_argument("GraphController: measurement or input size does not match the graph");
  std::copy(y.q.begin(), y.q.end(), s[q_].begin());
  std::copy(y.qdot.begin(), y.qdot.end(), s[qdot_].begin());
  graph_->cycle();
  const auto out = s[u_];
  std::copy(out.begin(), out.end(), u.begin());
}

}  // namespace dyadic::control
