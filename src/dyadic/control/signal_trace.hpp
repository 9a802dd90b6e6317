// A per-cycle trace of a controller graph's signals (Fig. 4.1's internal variables: estimates,
// fuzzy states, boundary flags, demands, weights), written as CSV beside a run's time series so a
// user can see why the controller did what it did. A run observer: after every sample (which
// follows the controller's cycle) one row with t and the chosen signals' values.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "dyadic/control/graph.hpp"
#include "dyadic/sim/run.hpp"

namespace dyadic::control {

class SignalTrace final : public sim::RunObserver {
 public:
  /// `names`: signals of the finalized `graph`, or {"all"} for every one. Throws
  /// std::invalid_argument naming an unknown signal (and listing the known ones) before anything
  /// is written, so a bad name leaves no file behind.
  SignalTrace(const Graph& graph, const std::vector<std::string>& names);
  /// Writes the header to `out` (t, then per signal one column per element, "<name>" or
  /// "<name>[i]"); the rows follow there. Before the first sample.
  void start(std::ostream& out);
  void on_sample(const sim::Sample& s) override;

 private:
  const Graph& graph_;
  std::vector<std::string> names_;
  std::vector<SignalId> ids_;
  std::ostream* out_ = nullptr;
};

/// "a,b,c" -> {"a", "b", "c"} (spaces around a name dropped; a signal name may contain spaces).
std::vector<std::string> split_signal_list(const std::string& list);

}  // namespace dyadic::control
