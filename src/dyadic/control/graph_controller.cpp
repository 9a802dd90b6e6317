#include "dyadic/control/graph_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace dyadic::control {

GraphController::GraphController(std::unique_ptr<Graph> graph, std::string q, std::string qdot, std::string u)
    : graph_(std::move(graph)) {
  graph_->finalize();
  const Signals& sig = graph_->signals();
  q_ = sig.id(q), qdot_ = sig.id(qdot), u_ = sig.id(u);
  if (sig.has("meas.contact")) contact_ = sig.id("meas.contact");
  if (sig.has("time")) time_ = sig.id("time");
  graph_->reset();
}

void GraphController::reset() { graph_->reset(); }

void GraphController::write_inputs(double t, const sim::Measurement& y) {
  Signals& s = graph_->signals();
  if (y.q.size() != static_cast<size_t>(q_.width) || y.qdot.size() != static_cast<size_t>(qdot_.width))
    throw std::invalid_argument("GraphController: measurement size does not match the graph");
  std::copy(y.q.begin(), y.q.end(), s[q_].begin());
  std::copy(y.qdot.begin(), y.qdot.end(), s[qdot_].begin());
  if (contact_.valid()) {
    if (y.contact.size() != static_cast<size_t>(contact_.width))
      throw std::invalid_argument("GraphController: the graph reads " + std::to_string(contact_.width) +
                                  " contact switches, the measurement has " + std::to_string(y.contact.size()));
    auto c = s[contact_];
    for (size_t i = 0; i < y.contact.size(); ++i) c[i] = y.contact[i] ? 1.0 : 0.0;
  }
  if (time_.valid()) s.scalar(time_) = t;
}

void GraphController::step(double t, const sim::Measurement& y, std::span<double> u) {
  if (u.size() != static_cast<size_t>(u_.width))
    throw std::invalid_argument("GraphController: input size does not match the graph");
  write_inputs(t, y);
  graph_->cycle();
  const auto out = graph_->signals()[u_];
  std::copy(out.begin(), out.end(), u.begin());
}

}  // namespace dyadic::control
