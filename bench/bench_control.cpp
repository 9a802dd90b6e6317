// One control cycle of the cart-pole hierarchical controller (examples/cartpole/cases/nominal.yaml,
// src/dyadic/control/cartpole_controller.hpp) and of each of its nodes, against the Åström–Furuta
// baseline's step and a dense LDLT solve of the dynamical task's normal equations, in one run.
//
// Inputs: the measurements of an actual closed-loop swing-up. At setup the nominal scenario is run
// once (native plant, the scenario's controller) and kWindow consecutive samples are kept. The
// graph is deterministic and the measurements exact, so replaying them from a reset graph gives
// the closed loop's u again (checked at setup). The replay cycles through the window (at the wrap
// the internal feedback jumps once per kWindow cycles).
//
//   BM_ControlCycle                  measurement -> signals, Graph::cycle()
//   BM_Node/<name>                   Node::evaluate alone, fed with the node's inputs recorded just
//                                    before its evaluation in the replay (copying them in is timed
//                                    too: a few dozen doubles). share = the node's time / the
//                                    cycle's, both pre-measured at startup (std::chrono clock on thread CPU time).
//   BM_Baseline_AstromFurutaStep     AstromFurutaController::step (robust(), T = 0.01)
//   BM_Baseline_DenseLdlt            Eigen LDLT factor + solve of N = A^T D1 A + D0 (n x n), A the
//                                    dynamical task at a state of the swing-up, D1 = 1, D0 = 1e-6
//   BM_Baseline_DenseLdltFixed       the same with a fixed-size (compile-time n) matrix
//   BM_Baseline_DenseNormalLdlt      forming N and the right-hand side from dense A, b, then LDLT
//
// Counter allocs = operator new calls per iteration inside the timed loop (must be 0). Each timed
// loop starts after a reset and one untimed cycle (evaluation): the first cycle after
// Graph::reset() allocates (Update & Extrapolation builds its model::State there); setup prints it.
// Times: the CPU column is the one to read when other processes share the core.
//
//   taskset -c 0 ./build/bench/bench_control --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/graph.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

// ---- allocation counter (every operator new of the process) ------------------------------------
// GCC warns (-Wmismatched-new-delete) where it inlines these malloc/free replacements; they match.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<long long> g_allocs{0};
}
void* operator new(std::size_t n) {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace dyadic;
// Thread CPU time as a std::chrono clock: the pre-measured shares are not skewed by other processes
// sharing the core (Google Benchmark's CPU column is the same measure).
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
using Clock = ThreadCpuClock;

constexpr int kWindow = 200;  // consecutive samples replayed

struct Recorded {
  std::vector<sim::Measurement> y;       // kWindow measurements (Measurement::q, qdot in sc.measurement.dofs order)
  std::vector<std::vector<double>> u;    // the closed loop's u_demanded at those samples
  std::optional<model::State> state;     // the plant's true state at the middle of the window
  long long k0 = 0;                      // first sample of the window
};

class Recorder final : public sim::RunObserver {
 public:
  void on_sample(const sim::Sample& s) override {
    ys.push_back(*s.y);
    us.emplace_back(s.u_demanded.begin(), s.u_demanded.end());
    states.push_back(*s.state);
  }
  std::vector<sim::Measurement> ys;
  std::vector<std::vector<double>> us;
  std::vector<model::State> states;
};

struct Fixture {
  sim::Scenario sc;
  std::unique_ptr<control::Graph> g;
  control::SignalId q, qdot, u;
  Recorded rec;
  // Per node (evaluation order): its input handles and, per sample, their values just before it runs.
  std::vector<std::vector<control::SignalId>> node_in;
  std::vector<std::vector<std::vector<double>>> node_in_values;  // [node][sample] concatenated
  std::vector<double> share;  // per node: pre-measured time / cycle time
  double cycle_ns_pre = 0.0;
};
Fixture* F = nullptr;

void write_measurement(Fixture& f, int i) {
  auto& s = f.g->signals();
  const sim::Measurement& y = f.rec.y[i];
  std::copy(y.q.begin(), y.q.end(), s[f.q].begin());
  std::copy(y.qdot.begin(), y.qdot.end(), s[f.qdot].begin());
}

void load_node_inputs(Fixture& f, size_t j, int i) {
  auto& s = f.g->signals();
  const std::vector<double>& v = f.node_in_values[j][i];
  const double* p = v.data();
  for (const control::SignalId id : f.node_in[j]) {
    std::copy(p, p + id.width, s[id].begin());
    p += id.width;
  }
}

void setup(Fixture& f) {
  f.sc = control::load_scenario_file(DYADIC_EXAMPLES_DIR "/cartpole/cases/nominal.yaml");
  // The closed loop once: native plant, the scenario's controller.
  Recorder r;
  {
    sim::NativePlant plant(f.sc.model, f.sc.plant);
    auto ctl = sim::make_controller(f.sc);
    sim::Sensors sensors(f.sc.model, f.sc.measurement);
    sim::run(plant, *ctl, sensors, sim::initial_state(f.sc), sim::run_setup(f.sc), &r);
  }
  if (static_cast<int>(r.ys.size()) < kWindow) throw std::runtime_error("run shorter than the window");
  // The swing-up: the window starts at k = 0 (pole hanging) — 2 s of the nominal case.
  f.rec.k0 = 0;
  for (int i = 0; i < kWindow; ++i) f.rec.y.push_back(r.ys[f.rec.k0 + i]), f.rec.u.push_back(r.us[f.rec.k0 + i]);
  f.rec.state = r.states[f.rec.k0 + kWindow / 2];

  f.g = control::make_graph(f.sc);
  if (!f.g->finalized()) f.g->finalize();
  auto& s = f.g->signals();
  f.q = s.id("meas.q"), f.qdot = s.id("meas.qdot"), f.u = s.id("u");

  std::printf("measured dofs (meas.q order):");
  for (size_t k = 0; k < f.sc.measurement.dofs.size(); ++k)
    std::printf(" [%zu] %s", k, f.sc.model.dofs[f.sc.measurement.dofs[k]].name.c_str());
  std::printf("\nwindow: samples %lld..%lld (t = %.2f..%.2f s)\n", f.rec.k0, f.rec.k0 + kWindow - 1,
              f.rec.y.front().t, f.rec.y.back().t);

  // Replay from reset, node by node: check u against the closed loop, record each node's inputs.
  const auto& order = f.g->order();
  f.node_in.resize(order.size());
  f.node_in_values.assign(order.size(), std::vector<std::vector<double>>(kWindow));
  for (size_t j = 0; j < order.size(); ++j)
    for (const control::Port& p : order[j]->inputs()) f.node_in[j].push_back(s.id(p.name));
  f.g->reset();
  double du = 0.0;
  for (int i = 0; i < kWindow; ++i) {
    write_measurement(f, i);
    for (size_t j = 0; j < order.size(); ++j) {
      auto& v = f.node_in_values[j][i];
      for (const control::SignalId id : f.node_in[j]) v.insert(v.end(), s[id].begin(), s[id].end());
      order[j]->evaluate(s);
    }
    const auto u = s[f.u];
    for (size_t a = 0; a < u.size(); ++a) du = std::max(du, std::abs(u[a] - f.rec.u[i][a]));
  }
  std::printf("replay vs closed loop: max |u - u_closed_loop| = %.3g N over %d samples\n", du, kWindow);

  // Allocation check of the cycle (outside the benchmark loop too). The first cycle after
  // Graph::reset() is counted apart: Update & Extrapolation builds its state there.
  f.g->reset();
  long long a0 = g_allocs.load();
  write_measurement(f, 0), f.g->cycle();
  std::printf("operator new calls in the first cycle after reset: %lld\n", g_allocs.load() - a0);
  a0 = g_allocs.load();
  for (int pass = 0; pass < 3; ++pass)
    for (int i = pass == 0 ? 1 : 0; i < kWindow; ++i) write_measurement(f, i), f.g->cycle();
  std::printf("operator new calls in the next %d cycles: %lld\n", 3 * kWindow - 1, g_allocs.load() - a0);
}

// Pre-measurement of the shares with std::chrono: median of 5 rounds of `passes` passes over the window.
template <class Fn>
double time_per_item_ns(Fn&& fn, int passes) {
  std::vector<double> r;
  for (int round = 0; round < 5; ++round) {
    const auto t0 = Clock::now();
    for (int p = 0; p < passes; ++p)
      for (int i = 0; i < kWindow; ++i) fn(i);
    const auto t1 = Clock::now();
    r.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(passes) * kWindow));
  }
  std::sort(r.begin(), r.end());
  return r[2];
}

void premeasure(Fixture& f) {
  auto& s = f.g->signals();
  const auto& order = f.g->order();
  constexpr int passes = 50;  // 10000 cycles per round
  f.g->reset();
  f.cycle_ns_pre = time_per_item_ns([&](int i) { write_measurement(f, i), f.g->cycle(); }, passes);
  std::printf("pre-measured (thread CPU time, median of 5 x %d cycles): cycle %.1f ns\n", passes * kWindow, f.cycle_ns_pre);
  double sum = 0.0;
  for (size_t j = 0; j < order.size(); ++j) {
    f.g->reset();
    const double t = time_per_item_ns([&](int i) { load_node_inputs(f, j, i), order[j]->evaluate(s); }, passes);
    f.share.push_back(t / f.cycle_ns_pre);
    sum += t;
    std::printf("  %-28s %8.1f ns  %5.1f%%\n", order[j]->name().c_str(), t, 100.0 * t / f.cycle_ns_pre);
  }
  std::printf("  %-28s %8.1f ns  %5.1f%% of the cycle\n", "sum of nodes", sum, 100.0 * sum / f.cycle_ns_pre);
  f.g->reset();
}

void set_allocs(benchmark::State& st, long long before) {
  st.counters["allocs"] = double(g_allocs.load() - before) / double(std::max<benchmark::IterationCount>(1, st.iterations()));
}

void BM_ControlCycle(benchmark::State& st) {
  Fixture& f = *F;
  f.g->reset();
  write_measurement(f, 0), f.g->cycle();  // the first cycle after reset initialises (and allocates)
  int i = 1;
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    write_measurement(f, i);
    f.g->cycle();
    benchmark::DoNotOptimize(f.g->signals()[f.u].data());
    if (++i == kWindow) i = 0;
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  // Mean CPU time per cycle as a counter too (the CPU column), printed with its unit.
  st.counters["per_cycle"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Node(benchmark::State& st, size_t j) {
  Fixture& f = *F;
  control::Node* node = f.g->order()[j];
  auto& s = f.g->signals();
  f.g->reset();
  load_node_inputs(f, j, 0), node->evaluate(s);  // the first evaluation after reset initialises
  int i = 1;
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    load_node_inputs(f, j, i);
    node->evaluate(s);
    benchmark::ClobberMemory();
    if (++i == kWindow) i = 0;
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["share_pct"] = 100.0 * f.share[j];
  char label[64];
  std::snprintf(label, sizeof label, "share %.0f%%%s", 100.0 * f.share[j],
                node->implicit() ? " (implicit)" : "");
  st.SetLabel(label);
}

void BM_Baseline_AstromFurutaStep(benchmark::State& st) {
  Fixture& f = *F;
  control::AstromFurutaController af(f.sc.controller_model(), f.sc.measurement.dofs, 0.01,
                                     control::AstromFurutaParams::robust());
  std::vector<double> u(f.sc.model.actuators.size(), 0.0);
  int i = 0;
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    af.step(f.rec.y[i].t, f.rec.y[i], u);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
    if (++i == kWindow) i = 0;
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
}

// The dynamical task of the controller graph's Dynamical Constraints node, dense, at a state of the
// swing-up: A (m x n), b (m), D1 = 1, D0 = 1e-6 (regularised so N is SPD whatever the rank of A).
struct DenseTask {
  Eigen::MatrixXd A, N;
  Eigen::VectorXd b, rhs;
  Eigen::VectorXd d0, d1;
};
DenseTask dense_task(const Fixture& f) {
  const control::DynamicalConstraints* dc = nullptr;
  for (control::Node* n : f.g->order())
    if (auto* p = dynamic_cast<const control::DynamicalConstraints*>(n)) dc = p;
  if (!dc) throw std::runtime_error("no Dynamical Constraints node in the graph");
  const mechanics::Task& task = dc->task();
  const model::Model& m = f.sc.controller_model();
  mechanics::Kinematics kin(m);
  kin.update(m, *f.rec.state);
  const lsq::Pattern& P = task.pattern();
  std::vector<double> a(P.nnz()), b(P.rows(), 0.0);
  task.fill(*f.rec.state, kin, a, b);
  DenseTask d;
  d.A = Eigen::MatrixXd::Zero(P.rows(), P.cols());
  for (int r = 0; r < P.rows(); ++r)
    for (int e = P.row_start()[r]; e < P.row_start()[r + 1]; ++e) d.A(r, P.col_index()[e]) = a[e];
  d.b = Eigen::Map<Eigen::VectorXd>(b.data(), P.rows());
  d.d1 = Eigen::VectorXd::Ones(P.rows());
  d.d0 = Eigen::VectorXd::Constant(P.cols(), 1e-6);
  d.N = d.A.transpose() * d.d1.asDiagonal() * d.A;
  d.N.diagonal() += d.d0;
  d.rhs = -(d.A.transpose() * d.d1.asDiagonal() * d.b);
  return d;
}

void BM_Baseline_DenseLdlt(benchmark::State& st) {
  const DenseTask d = dense_task(*F);
  const Eigen::Index n = d.N.rows();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  Eigen::VectorXd x(n);
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    ldlt.compute(d.N);
    x = ldlt.solve(d.rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(n);
  st.counters["residual"] = (d.N * x - d.rhs).norm() / d.rhs.norm();
}

template <int Nn>
void BM_Baseline_DenseLdltFixed(benchmark::State& st) {
  const DenseTask d = dense_task(*F);
  if (d.N.rows() != Nn) {
    st.SkipWithError("n differs from the compiled size");
    return;
  }
  const Eigen::Matrix<double, Nn, Nn> N = d.N;
  const Eigen::Matrix<double, Nn, 1> rhs = d.rhs;
  Eigen::LDLT<Eigen::Matrix<double, Nn, Nn>> ldlt;
  Eigen::Matrix<double, Nn, 1> x;
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    ldlt.compute(N);
    x = ldlt.solve(rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(Nn);
}

void BM_Baseline_DenseNormalLdlt(benchmark::State& st) {
  const DenseTask d = dense_task(*F);
  const Eigen::Index n = d.N.rows();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  Eigen::MatrixXd N(n, n), DA(d.A.rows(), n);
  Eigen::VectorXd rhs(n), x(n);
  const long long a0 = g_allocs.load();
  for (auto _ : st) {
    DA.noalias() = d.d1.asDiagonal() * d.A;
    N.noalias() = d.A.transpose() * DA;
    N.diagonal() += d.d0;
    rhs.noalias() = -(DA.transpose() * d.b);
    ldlt.compute(N);
    x = ldlt.solve(rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(n);
  st.counters["m"] = double(d.A.rows());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Fixture f;
  F = &f;
  setup(f);
  premeasure(f);
  {
    const DenseTask d = dense_task(f);
    std::printf("dynamical task: m = %ld, n = %ld\n\n", long(d.A.rows()), long(d.A.cols()));
  }

  benchmark::RegisterBenchmark("BM_ControlCycle", BM_ControlCycle);
  for (size_t j = 0; j < f.g->order().size(); ++j)
    benchmark::RegisterBenchmark(("BM_Node/" + f.g->order()[j]->name()).c_str(), BM_Node, j);
  benchmark::RegisterBenchmark("BM_Baseline_AstromFurutaStep", BM_Baseline_AstromFurutaStep);
  benchmark::RegisterBenchmark("BM_Baseline_DenseLdlt", BM_Baseline_DenseLdlt);
  benchmark::RegisterBenchmark("BM_Baseline_DenseLdltFixed15", BM_Baseline_DenseLdltFixed<15>);
  benchmark::RegisterBenchmark("BM_Baseline_DenseNormalLdlt", BM_Baseline_DenseNormalLdlt);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  F = nullptr;
  return 0;
}
