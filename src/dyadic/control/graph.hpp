// A controller: a fixed graph of nodes in three levels, evaluated top-down once per sampling
// period (Fig. 4.1). Nodes are evaluated by level (information processing, coordination,
// execution) and within a level in the order they were added. Every signal has exactly one
// producer: a node output or an external input (the sensors). A node that reads a signal whose
// producer comes at or after it in that order reads the previous cycle's value (feedback).
//
// Building: add inputs and nodes, then finalize() declares the signals, checks the wiring and binds
// the nodes. After that the graph is frozen; cycle() allocates nothing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/control/signals.hpp"

namespace dyadic::control {

class Graph {
 public:
  /// An external input (written by the caller before each cycle, e.g. the measurement).
  void input(std::string name, int width, std::string description = {});
  /// The initial value of a signal (feedback before the first cycle); default zero.
  void initial(std::string name, std::vector<double> value);
  /// Adds a node; returns it for the caller's convenience.
  template <class N>
  N& add(std::unique_ptr<N> node) {
    N& ref = *node;
    nodes_.push_back(std::move(node));
    return ref;
  }

  /// Declares every signal and binds the nodes. Throws std::invalid_argument naming the node and
  /// signal if a signal has two producers, is read but never produced, or widths disagree.
  void finalize();
  bool finalized() const { return finalized_; }

  /// Signals to initial values and every node reset.
  void reset();
  /// One control cycle: every node once, in evaluation order.
  void cycle();

  Signals& signals() { return signals_; }
  const Signals& signals() const { return signals_; }
  /// Nodes in evaluation order (after finalize).
  const std::vector<Node*>& order() const { return order_; }
  /// Whether input `port` of `node` is feedback (its producer is evaluated at or after the node).
  bool is_feedback(const Node& node, const std::string& signal) const;
  /// The producer of a signal: a node name, or "input".
  const std::string& producer(const std::string& signal) const;

  /// Human-readable description: levels, nodes, their inputs (feedback marked) and outputs, and
  /// each implicit node's n, m, nnz and flops.
  std::string describe() const;
  /// The graph in Graphviz dot: one cluster per level, one edge per producer and reader labelled
  /// with their signals (feedback dashed).
  std::string dot(const std::string& title = "controller") const;

 private:
  struct External {
    std::string name, description;
    int width;
  };
  std::vector<External> inputs_;
  std::vector<std::pair<std::string, std::vector<double>>> initial_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<Node*> order_;
  std::vector<std::pair<std::string, int>> producer_pos_;  ///< signal -> its producer's position in order (-1: input)
  Signals signals_;
  bool finalized_ = false;
};

}  // namespace dyadic::control
