// A node of a controller graph (Fig. 4.1): one subtask, at one level, reading and writing named
// signals. Explicit nodes are functions of their inputs; implicit nodes fill the rows
// A z + b = 0 and the explicit rows z = z_d of a weighted least-squares task (4.18) and solve it
// with a plan made once from its pattern (lsq::analyze), so a cycle allocates nothing.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dyadic/control/signals.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/problem.hpp"
#include "dyadic/lsq/sparse_solve.hpp"

namespace dyadic::control {

/// The three levels, evaluated top-down once per sampling period (Fig. 4.1).
enum class Level { information, coordination, execution };
const char* to_string(Level level);

/// A signal a node reads or writes, by name and width.
struct Port {
  Port(std::string name, int width = 1, std::string description = {})
      : name(std::move(name)), width(width), description(std::move(description)) {}
  std::string name;
  int width = 1;
  std::string description;
};

/// Size and cost of an implicit node's task (for `dyadic controller show`).
struct ImplicitInfo {
  int n = 0, m = 0, nnz = 0;
  long long flops = 0;  ///< Plan::total() (Table 4.1 count)
};

class Node {
 public:
  Node(std::string name, Level level) : name_(std::move(name)), level_(level) {}
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  Level level() const { return level_; }
  const std::vector<Port>& inputs() const { return inputs_; }
  const std::vector<Port>& outputs() const { return outputs_; }

  /// Resolves the node's signal handles once the graph has declared every signal.
  virtual void bind(const Signals& signals) = 0;
  /// One evaluation in a control cycle: reads inputs, writes outputs. Must not allocate.
  virtual void evaluate(Signals& signals) = 0;
  /// Back to the state before the first cycle (signals are reset by the graph).
  virtual void reset() {}
  /// Implicit nodes: their task's size and cost.
  virtual std::optional<ImplicitInfo> implicit() const { return std::nullopt; }

 protected:
  std::vector<Port> inputs_, outputs_;

 private:
  std::string name_;
  Level level_;
};

/// An explicit node given as a function: ports by name, the function gets the signals and the
/// handles of its inputs and outputs (in declaration order).
class FunctionNode final : public Node {
 public:
  using Fn = std::function<void(Signals&, const std::vector<SignalId>& in, const std::vector<SignalId>& out)>;
  FunctionNode(std::string name, Level level, std::vector<Port> inputs, std::vector<Port> outputs, Fn fn);
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override { fn_(signals, in_, out_); }

 private:
  Fn fn_;
  std::vector<SignalId> in_, out_;
};

/// Storage and solve of an implicit node's task: pattern, plan (made once), values, workspace.
class LsqTask {
 public:
  explicit LsqTask(lsq::Pattern pattern, lsq::Strategy strategy = lsq::Strategy::best);
  /// With the analysis options, e.g. what the re-solves change (AnalyzeOptions::tail_unknowns,
  /// tail_rows: resolve() then restarts from the first solve's checkpoint).
  LsqTask(lsq::Pattern pattern, lsq::AnalyzeOptions options);
  const lsq::Pattern& pattern() const { return pattern_; }
  const lsq::Plan& plan() const { return plan_; }
  lsq::ProblemData& values() { return values_; }
  std::span<const double> z() const { return z_; }
  /// Solves with the current values; returns J at the minimum. No allocation.
  double solve();
  /// The same (same z, same J), for the re-solves of a cycle. With a tail in the plan (values
  /// changed since solve() only where the analysis was told they may) lsq::resolve_tail from the
  /// first solve's checkpoint. Otherwise in a second workspace, for re-solves whose weights are
  /// zero elsewhere than the first solve's: a workspace replays only the steps that did work in
  /// its last full run while the zeros stay where they were (lsq::solve), so keeping the re-solves
  /// out of the first workspace lets the first solve replay from cycle to cycle.
  double resolve();
  /// Solves another set of values of the same pattern into z (n), in the second workspace. No
  /// allocation.
  double solve(const lsq::ProblemValues& values, std::span<double> z);
  ImplicitInfo info() const;

 private:
  lsq::Pattern pattern_;
  lsq::Plan plan_;
  lsq::Workspace ws_, ws_resolve_;
  bool resolved_ = false;  ///< resolve() was called since the last solve()
  lsq::ProblemData values_;
  std::vector<double> z_;
};

}  // namespace dyadic::control
