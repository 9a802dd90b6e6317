// The replay of a recorded closed-loop run through a controller graph (control_replay.hpp).
#include "control_replay.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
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

namespace dyadic::bench {

long long allocs() { return g_allocs.load(); }

void set_allocs(benchmark::State& st, long long before) {
  st.counters["allocs"] = double(allocs() - before) / double(std::max<benchmark::IterationCount>(1, st.iterations()));
}

namespace {

using Clock = ThreadCpuClock;

// Median of 5 rounds of `passes` passes over the window of fn(i), per item [ns] of `C`'s time.
template <class C = Clock, class Fn>
double time_per_item_ns(Fn&& fn, int passes, int window) {
  std::vector<double> r;
  for (int round = 0; round < 5; ++round) {
    const auto t0 = C::now();
    for (int p = 0; p < passes; ++p)
      for (int i = 0; i < window; ++i) fn(i);
    const auto t1 = C::now();
    r.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(passes) * window));
  }
  std::sort(r.begin(), r.end());
  return r[2];
}

}  // namespace

ClosedLoop record_closed_loop(const sim::Scenario& sc, long long periods) {
  struct Recorder final : sim::RunObserver {
    ClosedLoop r;
    void on_sample(const sim::Sample& s) override {
      r.ys.push_back(*s.y);
      r.us.emplace_back(s.u_demanded.begin(), s.u_demanded.end());
      r.applied.emplace_back(s.u_applied.begin(), s.u_applied.end());
      r.states.push_back(*s.state);
    }
  } rec;
  sim::NativePlant plant(sc.model, sc.plant);
  auto ctl = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::RunSetup setup = sim::run_setup(sc);
  setup.periods = std::min(setup.periods, periods);
  sim::run(plant, *ctl, sensors, sim::initial_state(sc), setup, &rec);
  return std::move(rec.r);
}

ControlReplay::ControlReplay(ReplayOptions options) : o_(std::move(options)) {
  sc_ = control::load_scenario_file(o_.scenario);
  const long long end = o_.k0 + o_.window;  // the last sample recorded (the window's right neighbour)
  // The closed loop once: native plant, the scenario's controller, up to the window's end.
  const ClosedLoop r = record_closed_loop(sc_, end);
  if (static_cast<long long>(r.ys.size()) <= end) throw std::runtime_error("run shorter than the window");
  prefix_.assign(r.ys.begin(), r.ys.begin() + o_.k0);
  for (int i = 0; i < o_.window; ++i)
    y_.push_back(r.ys[o_.k0 + i]), u_closed_.push_back(r.us[o_.k0 + i]), u_applied_.push_back(r.applied[o_.k0 + i]);
  for (int i = -1; i <= o_.window; ++i) {
    const long long k = std::max(0LL, o_.k0 + i);
    k_around_.push_back(k), states_.push_back(r.states[k]);
  }

  auto g = control::make_graph(sc_);
  if (!g) throw std::runtime_error(o_.scenario + ": the scenario's controller is not a graph");
  gc_ = std::make_unique<control::GraphController>(std::move(g));
  control::Graph& G = graph();
  auto& s = G.signals();
  u_ = s.id("u");
  u_out_.assign(u_.width, 0.0);

  std::printf("== %s: %s\nmeasured dofs (meas.q order):", o_.suffix.c_str(), o_.scenario.c_str());
  for (size_t k = 0; k < sc_.measurement.dofs.size(); ++k)
    std::printf(" [%zu] %s", k, sc_.model.dofs[sc_.measurement.dofs[k]].name.c_str());
  std::printf("\nwindow: samples %lld..%lld (t = %.2f..%.2f s), after %lld samples replayed first\n", o_.k0,
              end - 1, y_.front().t, y_.back().t, o_.k0);

  // Replay from reset, node by node: check u against the closed loop, record each node's inputs.
  const auto& order = G.order();
  node_in_.resize(order.size());
  node_in_values_.assign(order.size(), std::vector<std::vector<double>>(o_.window));
  for (size_t j = 0; j < order.size(); ++j)
    for (const control::Port& p : order[j]->inputs()) node_in_[j].push_back(s.id(p.name));
  G.reset();
  for (const sim::Measurement& y : prefix_) gc_->step(y.t, y, u_out_);
  double du = 0.0, umax = 0.0;
  for (int i = 0; i < o_.window; ++i) {
    gc_->write_inputs(y_[i].t, y_[i]);
    for (size_t j = 0; j < order.size(); ++j) {
      auto& v = node_in_values_[j][i];
      for (const control::SignalId id : node_in_[j]) v.insert(v.end(), s[id].begin(), s[id].end());
      order[j]->evaluate(s);
    }
    const auto u = s[u_];
    for (size_t a = 0; a < u.size(); ++a)
      du = std::max(du, std::abs(u[a] - u_closed_[i][a])), umax = std::max(umax, std::abs(u_closed_[i][a]));
  }
  std::printf("replay vs closed loop: max |u - u_closed_loop| = %.3g (max |u| = %.3g) over %d samples\n", du, umax,
              o_.window);

  // Allocation check of the cycle (outside the benchmark loop too). The first cycle after
  // Graph::reset() is counted apart: Update & Extrapolation builds its state there.
  G.reset();
  for (const sim::Measurement& y : prefix_) gc_->step(y.t, y, u_out_);
  long long a0 = allocs();
  cycle(0);
  std::printf("operator new calls in the first cycle%s: %lld\n", o_.k0 ? " of the window" : " after reset", allocs() - a0);
  a0 = allocs();
  for (int i = 1; i < o_.window; ++i) cycle(i);
  std::printf("operator new calls in the next %d cycles: %lld\n", o_.window - 1, allocs() - a0);
}

void ControlReplay::restart() {
  graph().reset();
  for (const sim::Measurement& y : prefix_) gc_->step(y.t, y, u_out_);
  cycle(0);
}

void ControlReplay::cycle(int i) { gc_->step(y_[i].t, y_[i], u_out_); }

void ControlReplay::load_node_inputs(size_t j, int i) {
  auto& s = graph().signals();
  const std::vector<double>& v = node_in_values_[j][i];
  const double* p = v.data();
  for (const control::SignalId id : node_in_[j]) {
    std::copy(p, p + id.width, s[id].begin());
    p += id.width;
  }
}

void ControlReplay::premeasure() {
  control::Graph& G = graph();
  auto& s = G.signals();
  const auto& order = G.order();
  const int W = o_.window;
  const int passes = std::max(1, o_.premeasure_cycles / W);
  // The cycle as BM_ControlCycle runs it: each pass restarted (untimed), so every cycle is one of
  // the closed loop; median of 5 rounds.
  {
    std::vector<double> r;
    for (int round = 0; round < 5; ++round) {
      Clock::duration t{0};
      for (int p = 0; p < passes; ++p) {
        restart();
        const auto t0 = Clock::now();
        for (int i = 1; i < W; ++i) cycle(i);
        t += Clock::now() - t0;
      }
      r.push_back(std::chrono::duration<double, std::nano>(t).count() / (double(passes) * (W - 1)));
    }
    std::sort(r.begin(), r.end());
    cycle_ns_pre_ = r[2];
  }
  // In the cycle: the steady clock read between the nodes of replayed cycles (restarted at each
  // pass, so every cycle is one of the closed loop), minus the cost of a clock read.
  using Steady = std::chrono::steady_clock;
  const double read_ns = time_per_item_ns<Steady>([](int) { benchmark::DoNotOptimize(Steady::now()); }, passes, W);
  std::vector<double> ns(order.size(), 0.0);
  long long cycles = 0;
  for (int p = 0; p < passes; ++p) {
    restart();
    for (int i = 1; i < W; ++i, ++cycles) {
      gc_->write_inputs(y_[i].t, y_[i]);
      auto t0 = Steady::now();
      for (size_t j = 0; j < order.size(); ++j) {
        order[j]->evaluate(s);
        const auto t1 = Steady::now();
        ns[j] += std::chrono::duration<double, std::nano>(t1 - t0).count() - read_ns;
        t0 = t1;
      }
    }
  }
  std::printf("pre-measured (thread CPU time, median of 5 x %d cycles): cycle %.1f ns\n", passes * (W - 1), cycle_ns_pre_);
  std::printf("  %-28s %10s %7s %12s %7s\n", "node", "alone ns", "share", "in cycle ns", "share");
  double sum = 0.0, sum_in = 0.0;
  for (size_t j = 0; j < order.size(); ++j) {
    restart();
    const double t = time_per_item_ns([&](int i) { load_node_inputs(j, i), order[j]->evaluate(s); }, passes, W);
    const double tin = ns[j] / double(std::max(1LL, cycles));
    share_.push_back(t / cycle_ns_pre_), in_cycle_.push_back(tin / cycle_ns_pre_);
    sum += t, sum_in += tin;
    std::printf("  %-28s %10.1f %6.1f%% %12.1f %6.1f%%\n", order[j]->name().c_str(), t, 100.0 * t / cycle_ns_pre_, tin,
                100.0 * tin / cycle_ns_pre_);
  }
  std::printf("  %-28s %10.1f %6.1f%% %12.1f %6.1f%% of the cycle (steady clock read: %.1f ns)\n", "sum of nodes", sum,
              100.0 * sum / cycle_ns_pre_, sum_in, 100.0 * sum_in / cycle_ns_pre_, read_ns);
  restart();
}

void ControlReplay::print_implicit() const {
  long long flops = 0;
  std::printf("implicit nodes (ImplicitInfo: n unknowns, m rows, nnz of A, flops = Plan::total() per solve):\n");
  for (const control::Node* n : gc_->graph().order())
    if (const auto info = n->implicit()) {
      std::printf("  %-28s n = %3d  m = %3d  nnz = %4d  flops = %lld\n", n->name().c_str(), info->n, info->m, info->nnz,
                  info->flops);
      flops += info->flops;
    }
  std::printf("  %-28s flops = %lld\n", "sum", flops);
}

namespace {

void bm_cycle(benchmark::State& st, ControlReplay* r) {
  r->restart();
  int i = 1;
  long long a0 = allocs(), untimed = 0;
  for (auto _ : st) {
    r->cycle(i);
    benchmark::DoNotOptimize(r->u().data());
    if (++i == r->window()) {
      st.PauseTiming();
      const long long b = allocs();
      r->restart();
      untimed += allocs() - b;
      i = 1;
      st.ResumeTiming();
    }
  }
  set_allocs(st, a0 + untimed);
  st.SetItemsProcessed(st.iterations());
  // Mean CPU time per cycle as a counter too (the CPU column), printed with its unit.
  st.counters["per_cycle"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  long long flops = 0;
  for (const control::Node* n : r->graph().order())
    if (const auto info = n->implicit()) flops += info->flops;
  st.counters["flops"] = double(flops);
}

void bm_node(benchmark::State& st, ControlReplay* r, size_t j) {
  control::Node* node = r->graph().order()[j];
  auto& s = r->graph().signals();
  r->restart();
  r->load_node_inputs(j, 0), node->evaluate(s);
  int i = 1;
  const long long a0 = allocs();
  for (auto _ : st) {
    r->load_node_inputs(j, i);
    node->evaluate(s);
    benchmark::ClobberMemory();
    if (++i == r->window()) i = 0;
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["share_pct"] = 100.0 * r->share(j);
  st.counters["in_cycle_pct"] = 100.0 * r->in_cycle(j);
  if (const auto info = node->implicit()) st.counters["flops"] = double(info->flops);
  char label[96];
  std::snprintf(label, sizeof label, "share %.0f%%, in cycle %.0f%%%s", 100.0 * r->share(j), 100.0 * r->in_cycle(j),
                node->implicit() ? " (implicit)" : "");
  st.SetLabel(label);
}

}  // namespace

void ControlReplay::register_benchmarks() {
  benchmark::RegisterBenchmark(("BM_ControlCycle" + o_.suffix).c_str(), bm_cycle, this);
  for (size_t j = 0; j < graph().order().size(); ++j)
    benchmark::RegisterBenchmark(("BM_Node" + o_.suffix + "/" + graph().order()[j]->name()).c_str(), bm_node, this, j);
}

}  // namespace dyadic::bench
