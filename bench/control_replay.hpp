// The replay of a recorded closed-loop run through a controller graph, shared by the control-cycle
// benchmarks (bench_control: the cart-pole, bench_biped: the biped).
//
// Inputs: the measurements of an actual closed-loop run. At setup the scenario is run once (native
// plant, the scenario's controller) up to the end of the window, and the measurements of `window`
// consecutive samples from k0 on are kept with the true states and inputs around them. The graph is
// deterministic and the measurements exact, so replaying samples 0..k0-1 and then the window from a
// reset graph gives the closed loop's u again (checked at setup).
//
//   BM_ControlCycle<suffix>          GraphController::step of a sample (measurement -> the graph's
//                                    inputs, Graph::cycle(), u), through the window; at its end the
//                                    graph is reset and samples 0..k0 replayed again with the timer
//                                    paused, so every timed cycle is a cycle of the closed loop.
//   BM_Node<suffix>/<name>           Node::evaluate alone, fed with the node's inputs recorded just
//                                    before its evaluation in the replay (copying them in is timed
//                                    too). The node's own state runs on through the window and jumps
//                                    at the wrap; state a node shares with others outside the
//                                    signals (the biped's estimate kinematics) is what the last
//                                    evaluation left. share = the node's time alone / the cycle's,
//                                    both pre-measured at startup (thread CPU time); in_cycle = the
//                                    node's time inside the cycle (steady clock read around each node
//                                    of replayed cycles, the clock's own cost subtracted) / the cycle's.
//
// Counter allocs = operator new calls per iteration inside the timed loop (must be 0; operator new
// of the whole process is replaced in control_replay.cpp and counted). The first cycle after
// Graph::reset() allocates (Update & Extrapolation builds its model::State there); setup prints it.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dyadic/control/graph.hpp"
#include "dyadic/control/graph_controller.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/controller.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::bench {

/// operator new calls of the process so far.
long long allocs();
/// Counter "allocs": operator new calls since `before`, per iteration of `st`.
void set_allocs(benchmark::State& st, long long before);

/// Thread CPU time as a std::chrono clock: pre-measurements are not skewed by other processes
/// sharing the core (Google Benchmark's CPU column is the same measure).
struct ThreadCpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<ThreadCpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() noexcept {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec)));
  }
};

/// One closed-loop run of a scenario (native plant, the scenario's controller) over its first
/// `periods` samples: per sample what the controller got, its u, the input the plant held and the
/// plant's true state.
struct ClosedLoop {
  std::vector<sim::Measurement> ys;
  std::vector<std::vector<double>> us, applied;
  std::vector<model::State> states;
};
ClosedLoop record_closed_loop(const sim::Scenario& scenario, long long periods);

struct ReplayOptions {
  std::string scenario;  ///< scenario file (control::load_scenario_file)
  long long k0 = 0;      ///< first sample of the window
  int window = 200;      ///< samples replayed
  std::string suffix;    ///< appended to the benchmark names ("/stand": BM_ControlCycle/stand)
  int premeasure_cycles = 10000;  ///< cycles per round of the pre-measurement (5 rounds)
};

class ControlReplay {
 public:
  /// Runs the closed loop, records the window, replays it (checks u, records every node's inputs,
  /// counts allocations) and prints what it found. Throws std::runtime_error if the run is shorter.
  explicit ControlReplay(ReplayOptions options);
  // The graph refers to the scenario's model inside this object.
  ControlReplay(const ControlReplay&) = delete;
  ControlReplay& operator=(const ControlReplay&) = delete;

  const ReplayOptions& options() const { return o_; }
  const sim::Scenario& scenario() const { return sc_; }
  control::Graph& graph() { return gc_->graph(); }
  int window() const { return o_.window; }
  /// Window sample i (0..window-1): what the controller got and the input the plant held after it.
  const sim::Measurement& measurement(int i) const { return y_[i]; }
  const std::vector<double>& u_applied(int i) const { return u_applied_[i]; }
  /// The plant's true state at sample k0 + i for i = -1..window (the window and its neighbours,
  /// for differences in time; for k0 = 0, i = -1 is sample 0 again: sample(-1) says which).
  const model::State& state(int i) const { return states_[i + 1]; }
  long long sample(int i) const { return k_around_[i + 1]; }

  /// Reset, samples 0..k0 (the first cycle of the window included); the next sample is 1.
  void restart();
  /// One cycle on window sample i.
  void cycle(int i);
  /// One cycle on any measurement (sized as the window's).
  void step(const sim::Measurement& y) { gc_->step(y.t, y, u_out_); }
  /// u of the last cycle.
  const std::vector<double>& u() const { return u_out_; }
  /// Node j's recorded inputs of window sample i into the signals.
  void load_node_inputs(size_t j, int i);

  /// Shares of the nodes (alone and in the cycle) and the cycle time, printed.
  void premeasure();
  double cycle_ns() const { return cycle_ns_pre_; }
  double share(size_t j) const { return share_[j]; }
  double in_cycle(size_t j) const { return in_cycle_[j]; }

  /// Registers BM_ControlCycle<suffix> and BM_Node<suffix>/<name> of every node (this object must
  /// outlive the run of the benchmarks).
  void register_benchmarks();
  /// Prints every implicit node's n, m, nnz and flops (ImplicitInfo) and their sum.
  void print_implicit() const;

 private:
  ReplayOptions o_;
  sim::Scenario sc_;
  std::unique_ptr<control::GraphController> gc_;
  control::SignalId u_;
  std::vector<double> u_out_;
  std::vector<sim::Measurement> prefix_, y_;  // samples 0..k0-1, the window
  std::vector<std::vector<double>> u_closed_, u_applied_;  // the closed loop's u_demanded, u_applied
  std::vector<model::State> states_;
  std::vector<long long> k_around_;
  // Per node (evaluation order): its input handles and, per sample, their values just before it runs.
  std::vector<std::vector<control::SignalId>> node_in_;
  std::vector<std::vector<std::vector<double>>> node_in_values_;  // [node][sample] concatenated
  std::vector<double> share_, in_cycle_;
  double cycle_ns_pre_ = 0.0;
};

}  // namespace dyadic::bench
