#include "dyadic/control/graph.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace dyadic::control {

namespace {
const std::string kInput = "input";

template <class V>
const typename V::value_type::second_type* find_in(const V& v, const std::string& key) {
  for (const auto& [k, val] : v)
    if (k == key) return &val;
  return nullptr;
}
}  // namespace

void Graph::input(std::string name, int width, std::string description) {
  if (finalized_) throw std::logic_error("graph: input() after finalize()");
  inputs_.push_back({std::move(name), std::move(description), width});
}

void Graph::initial(std::string name, std::vector<double> value) {
  if (finalized_) throw std::logic_error("graph: initial() after finalize()");
  initial_.emplace_back(std::move(name), std::move(value));
}

void Graph::finalize() {
  if (finalized_) return;
  order_.clear();
  for (auto& n : nodes_) order_.push_back(n.get());
  std::stable_sort(order_.begin(), order_.end(), [](const Node* a, const Node* b) { return a->level() < b->level(); });

  // Producers: the external inputs, then every node's outputs; each signal once.
  auto initial_of = [&](const std::string& name) {
    const auto* v = find_in(initial_, name);
    return v ? *v : std::vector<double>{};
  };
  for (const External& e : inputs_) {
    if (find_in(producer_pos_, e.name)) throw std::invalid_argument("graph: input '" + e.name + "' declared twice");
    producer_pos_.emplace_back(e.name, -1);
    signals_.declare(e.name, e.width, e.description, initial_of(e.name));
  }
  for (size_t i = 0; i < order_.size(); ++i) {
    const Node& n = *order_[i];
    for (const Port& p : n.outputs()) {
      if (find_in(producer_pos_, p.name))
        throw std::invalid_argument("graph: signal '" + p.name + "' is produced by both '" + producer(p.name) + "' and '" + n.name() + "'");
      producer_pos_.emplace_back(p.name, static_cast<int>(i));
      signals_.declare(p.name, p.width, p.description, initial_of(p.name));
    }
  }
  for (const auto& [name, v] : initial_)
    if (!find_in(producer_pos_, name)) throw std::invalid_argument("graph: initial value for unknown signal '" + name + "'");
  for (const Node* n : order_)
    for (const Port& p : n->inputs()) {
      if (!signals_.has(p.name))
        throw std::invalid_argument("graph: node '" + n->name() + "' reads '" + p.name + "', which nothing produces");
      const int w = signals_.id(p.name).width;
      if (w != p.width)
        throw std::invalid_argument("graph: node '" + n->name() + "' reads '" + p.name + "' with width " + std::to_string(p.width) +
                                    ", its producer '" + producer(p.name) + "' writes width " + std::to_string(w));
    }
  for (Node* n : order_) n->bind(signals_);
  finalized_ = true;
}

void Graph::reset() {
  signals_.reset();
  for (Node* n : order_) n->reset();
}

void Graph::cycle() {
  for (Node* n : order_) n->evaluate(signals_);
}

const std::string& Graph::producer(const std::string& signal) const {
  const int* pos = find_in(producer_pos_, signal);
  if (!pos) throw std::invalid_argument("graph: unknown signal '" + signal + "'");
  return *pos < 0 ? kInput : order_[*pos]->name();
}

bool Graph::is_feedback(const Node& node, const std::string& signal) const {
  const int* pos = find_in(producer_pos_, signal);
  if (!pos || *pos < 0) return false;
  const auto it = std::find(order_.begin(), order_.end(), &node);
  return *pos >= static_cast<int>(it - order_.begin());
}

std::string Graph::describe() const {
  std::ostringstream o;
  if (!inputs_.empty()) {
    o << "inputs:\n";
    for (const External& e : inputs_) o << "  " << e.name << " [" << e.width << "]" << (e.description.empty() ? "" : "  " + e.description) << "\n";
  }
  long long flops = 0;
  for (int lv = 0; lv < 3; ++lv) {
    const Level level = static_cast<Level>(lv);
    o << "level " << lv + 1 << ": " << to_string(level) << "\n";
    for (const Node* n : order_) {
      if (n->level() != level) continue;
      const auto imp = n->implicit();
      o << "  " << n->name() << (imp ? "  (implicit" : "  (explicit");
      if (imp) {
        o << ": n = " << imp->n << ", m = " << imp->m << ", nnz = " << imp->nnz << ", flops = " << imp->flops;
        flops += imp->flops;
      }
      o << ")\n";
      for (const Port& p : n->inputs())
        o << "    in  " << p.name << " [" << p.width << "] from " << producer(p.name) << (is_feedback(*n, p.name) ? " (previous cycle)" : "") << "\n";
      for (const Port& p : n->outputs()) o << "    out " << p.name << " [" << p.width << "]" << (p.description.empty() ? "" : "  " + p.description) << "\n";
    }
  }
  o << "flops per cycle in implicit nodes: " << flops << "\n";
  return o.str();
}

std::string Graph::dot(const std::string& title) const {
  std::ostringstream o;
  auto id = [](const std::string& s) { return "\"" + s + "\""; };
  o << "digraph " << id(title) << " {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  o << "  " << id("input") << " [shape=ellipse, label=\"sensors\"];\n";
  for (int lv = 0; lv < 3; ++lv) {
    o << "  subgraph cluster_" << lv << " {\n    label=" << id(to_string(static_cast<Level>(lv))) << ";\n";
    for (const Node* n : order_) {
      if (static_cast<int>(n->level()) != lv) continue;
      std::string label = n->name();
      if (const auto imp = n->implicit())
        label += "\\nimplicit n=" + std::to_string(imp->n) + " m=" + std::to_string(imp->m) + " flops=" + std::to_string(imp->flops);
      o << "    " << id(n->name()) << " [label=" << id(label) << (n->implicit() ? ", style=rounded" : "") << "];\n";
    }
    o << "  }\n";
  }
  // One edge per producer, consumer and kind (feedback or not), labelled with all its signals.
  struct Edge {
    std::string from, to, label;
    bool feedback;
  };
  std::vector<Edge> edges;
  for (const Node* n : order_)
    for (const Port& p : n->inputs()) {
      const std::string& from = producer(p.name);
      const bool fb = is_feedback(*n, p.name);
      auto it = std::find_if(edges.begin(), edges.end(),
                             [&](const Edge& e) { return e.from == from && e.to == n->name() && e.feedback == fb; });
      if (it == edges.end()) edges.push_back({from, n->name(), p.name, fb});
      else it->label += "\\n" + p.name;
    }
  for (const Edge& e : edges)
    o << "  " << id(e.from) << " -> " << id(e.to) << " [label=" << id(e.label)
      << (e.feedback ? ", style=dashed, constraint=false" : "") << "];\n";
  o << "}\n";
  return o.str();
}

}  // namespace dyadic::control
