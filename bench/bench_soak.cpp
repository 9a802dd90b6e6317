// Soak and timing bound (thesis chapter 7: a planned solve has an upper bound on its time). Runs
// each benchmark controller for many control cycles on the measurements of a recorded closed-loop
// run with random sensor noise added, and the solver on the n = 107 fixture, and reports per cycle
// (steady clock, wall time: what a real-time loop sees):
//
//   median, p99, p99.9, max of the cycle time and max / median, p99.9 / median
//   operator new calls after the first cycle (must be 0)
//   resident memory (RSS) after the first cycle, after every tenth of the cycles and at the end
//   (must not grow)
//   non-finite u (must be 0)
//
// Controllers (bench/control_replay.hpp records the run; the window is then cycled without a reset,
// so the controller's own state runs on and the time keeps increasing):
//   cartpole   examples/cartpole/cases/nominal.yaml, samples 500..999 (balancing after the swing-up)
//   biped      examples/biped/cases/stand.yaml, samples 100..599 (standing)
//   biped_walk examples/biped/cases/walk_0.5.yaml, samples 250..549 (walking: contacts switch;
//              at the window's end the measurements jump back to its start, which the estimate
//              follows as it would a disturbance)
// Noise: every measured angle + N(0, sigma_q), every rate + N(0, sigma_qdot), one seeded generator.
// Solver: the task_107x97 fixture (the biped's dynamical task size, Table 6.18) with random values
// (a new set from a pool of 64 each solve): lsq::solve (the interpreter of the best plan) and, if the
// build has them, the generated straight-line code.
//
//   taskset -c 0 ./build/bench/bench_soak --cycles 1000000 --json out/soak.json
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "control_replay.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "fixtures.hpp"
#include "problems.hpp"
#ifdef DYADIC_HAVE_GENERATED
#include "dyadic_generated/fixtures.hpp"
#endif

namespace {

using namespace dyadic;
using Steady = std::chrono::steady_clock;

// Linux updates a process's RSS counters from per-thread caches in batches, so two readings with
// nothing allocated in between can differ by a few pages; growth up to this much is not counted.
constexpr long kRssSlackKib = 128;

// Resident memory [KiB] from /proc/self/statm, read with open/read into a stack buffer: no
// allocation, so it can be read between timed cycles without counting as one.
long rss_kib() {
  char buf[128] = {};
  const int fd = ::open("/proc/self/statm", O_RDONLY);
  if (fd < 0) return -1;
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return -1;
  char* end = nullptr;
  std::strtol(buf, &end, 10);                    // total pages
  const long resident = std::strtol(end, nullptr, 10);
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

struct Result {
  std::string name;
  long long cycles = 0, allocs = 0, nonfinite = 0;
  long rss_first = 0, rss_end = 0;
  std::vector<long> rss_series;  ///< [KiB] after the first cycle and after every tenth of the cycles
  double median = 0, p99 = 0, p999 = 0, max = 0;  // [us]
  nlohmann::json json() const {
    return {{"name", name},         {"cycles", cycles},   {"allocs_after_first", allocs}, {"nonfinite_u", nonfinite},
            {"rss_kib_first", rss_first}, {"rss_kib_end", rss_end}, {"rss_kib_over_time", rss_series}, {"median_us", median}, {"p99_us", p99},
            {"p999_us", p999},     {"max_us", max},       {"max_over_median", max / median},
            {"p999_over_median", p999 / median}};
  }
};

// Times `cycles` calls of step(k) after a warm-up of untimed calls (k = 0, 1, ...: the first one,
// then 1 % of the cycles, at most 10^4, so that every code path has been paged in before the first
// RSS reading). Allocations are counted from the second call on.
Result soak(const std::string& name, long long cycles, const std::function<long long(long long)>& step) {
  Result r;
  r.name = name, r.cycles = cycles;
  std::vector<float> us(static_cast<size_t>(cycles));
  r.nonfinite += step(0);
  const long long w0 = bench::allocs();
  const long long warm = std::min(10000LL, cycles / 100);
  for (long long k = 1; k <= warm; ++k) {  // timed as below (the clock's pages too), not kept
    const auto t0 = Steady::now();
    r.nonfinite += step(k);
    benchmark::DoNotOptimize(Steady::now() - t0);
  }
  fmt::print(stderr, "\r{}: {}%", name, 0);  // the first print pages in what printing needs
  std::fill(us.begin(), us.end(), 0.0f);
  const long long a_warm = bench::allocs() - w0;
  r.rss_first = rss_kib();
  r.rss_series.reserve(12);
  r.rss_series.push_back(r.rss_first);
  const long long a0 = bench::allocs();
  const long long progress = std::max(1LL, cycles / 10);
  for (long long k = 1; k <= cycles; ++k) {
    const auto t0 = Steady::now();
    r.nonfinite += step(warm + k);
    const auto t1 = Steady::now();
    us[k - 1] = std::chrono::duration<float, std::micro>(t1 - t0).count();
    if (k % progress == 0) {
      fmt::print(stderr, "\r{}: {}%", name, 100 * k / cycles);
      if (r.rss_series.size() < r.rss_series.capacity()) r.rss_series.push_back(rss_kib());
    }
  }
  r.allocs = a_warm + bench::allocs() - a0;  // progress printing does not allocate (fmt::print to a FILE*)
  r.rss_end = rss_kib();
  fmt::print(stderr, "\n");
  const auto pct = [&](double p) {
    const size_t i = std::min(us.size() - 1, static_cast<size_t>(p * double(us.size())));
    std::nth_element(us.begin(), us.begin() + static_cast<long>(i), us.end());
    return double(us[i]);
  };
  r.median = pct(0.5), r.p99 = pct(0.99), r.p999 = pct(0.999);
  r.max = *std::max_element(us.begin(), us.end());
  return r;
}

Result soak_controller(const std::string& name, const std::string& scenario, long long k0, int window, long long cycles,
                       double sigma_q, double sigma_qdot, unsigned seed) {
  bench::ControlReplay replay({.scenario = scenario, .k0 = k0, .window = window, .suffix = "/" + name});
  replay.restart();
  const double T = replay.scenario().sampling_period;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nq(0.0, sigma_q), nqd(0.0, sigma_qdot);
  sim::Measurement y = replay.measurement(0);  // the working copy: sizes fixed here, no allocation later
  const double t0 = y.t;
  return soak(name, cycles, [&](long long k) {
    const sim::Measurement& rec = replay.measurement(static_cast<int>((k + 1) % window));
    y.t = t0 + double(k + 1) * T;
    for (size_t i = 0; i < y.q.size(); ++i) y.q[i] = rec.q[i] + nq(rng), y.qdot[i] = rec.qdot[i] + nqd(rng);
    std::copy(rec.contact.begin(), rec.contact.end(), y.contact.begin());
    replay.step(y);
    long long bad = 0;
    for (double u : replay.u()) bad += !std::isfinite(u);
    return bad;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_soak: control cycles and solves under sensor noise: cycle-time distribution, allocations, RSS"};
  long long cycles = 1000000;
  double sigma_q = 1e-3, sigma_qdot = 1e-2;
  unsigned seed = 1;
  std::string json_path, only;
  app.add_option("--cycles", cycles, "cycles (solves) per case")->check(CLI::PositiveNumber);
  app.add_option("--sigma-q", sigma_q, "noise on the measured angles [rad]")->check(CLI::NonNegativeNumber);
  app.add_option("--sigma-qdot", sigma_qdot, "noise on the measured rates [rad/s]")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "seed of the noise and of the solver's values");
  app.add_option("--only", only, "run only the case of this name (spin_2us, spin_15us, cartpole, biped, biped_walk, solve_interp, solve_generated)");
  app.add_option("--json", json_path, "write the results as JSON to this file");
  CLI11_PARSE(app, argc, argv);

  std::vector<Result> results;
  const auto want = [&](const std::string& n) { return only.empty() || only == n; };
  // The machine's own tail: a fixed dependent chain of multiply-adds of about the controllers'
  // medians (no memory traffic, no branches that depend on data). Whatever its p99.9 / median is,
  // is what the machine (interrupts, frequency, the other core) adds to any code of that length.
  for (const auto& [spin, iters] : {std::pair<std::string, int>{"spin_2us", 1400}, {"spin_15us", 10500}})
    if (want(spin)) {
      volatile double seed_value = 1.0;
      double x = seed_value;
      results.push_back(soak(spin, cycles, [&, iters = iters](long long) {
        for (int i = 0; i < iters; ++i) x = x * 0.9999999 + 1e-9;
        return static_cast<long long>(!std::isfinite(x));
      }));
    }
  if (want("cartpole"))
    results.push_back(soak_controller("cartpole", DYADIC_EXAMPLES_DIR "/cartpole/cases/nominal.yaml", 500, 500, cycles,
                                      sigma_q, sigma_qdot, seed));
  if (want("biped"))
    results.push_back(soak_controller("biped", DYADIC_EXAMPLES_DIR "/biped/cases/stand.yaml", 100, 500, cycles, sigma_q,
                                      sigma_qdot, seed));
  if (want("biped_walk"))
    results.push_back(soak_controller("biped_walk", DYADIC_EXAMPLES_DIR "/biped/cases/walk_0.5.yaml", 250, 300, cycles,
                                      sigma_q, sigma_qdot, seed));

  // The solver at n = 107: random value sets in the fixture's pattern.
  lsq::Pattern pattern;
  for (auto& f : testing::task_fixtures())
    if (f.name == "task_107x97") pattern = std::move(f.pattern);
  const lsq::Plan plan = lsq::analyze(pattern, {lsq::Strategy::best});
  std::vector<lsq::ProblemData> pool;
  for (unsigned i = 0; i < 64; ++i) pool.push_back(testing::random_values(pattern, seed * 1000 + i));
  std::vector<double> z(pattern.cols());
  const auto finite_z = [&] {
    long long bad = 0;
    for (double x : z) bad += !std::isfinite(x);
    return bad;
  };
  if (want("solve_interp")) {
    lsq::Workspace ws(plan);
    results.push_back(soak("solve_interp", cycles, [&](long long k) {
      lsq::solve(plan, pool[k % 64].view(), ws, z);
      return finite_z();
    }));
  }
#ifdef DYADIC_HAVE_GENERATED
  if (want("solve_generated")) {
    const auto* g = generated::find("task_107x97");
    if (!g) {
      fmt::print(stderr, "bench_soak: no generated solver for task_107x97\n");
      return 1;
    }
    results.push_back(soak("solve_generated", cycles, [&](long long k) {
      const lsq::ProblemValues v = pool[k % 64].view();
      g->solve(v.a.data(), v.b.data(), v.d1.data(), v.zd.data(), v.d0.data(), z.data());
      return finite_z();
    }));
  }
#endif

  fmt::print("\n{:<16} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>7} {:>14} {:>6}\n", "case", "cycles", "median us",
             "p99 us", "p99.9 us", "max us", "p99.9/md", "max/md", "allocs", "RSS KiB 1st/end", "nonfin");
  nlohmann::json out = nlohmann::json::array();
  int status = 0;
  for (const Result& r : results) {
    fmt::print("{:<16} {:>9} {:>9.2f} {:>9.2f} {:>9.2f} {:>9.1f} {:>8.2f} {:>8.1f} {:>7} {:>7}/{:<7} {:>6}\n", r.name, r.cycles,
               r.median, r.p99, r.p999, r.max, r.p999 / r.median, r.max / r.median, r.allocs, r.rss_first, r.rss_end,
               r.nonfinite);
    out.push_back(r.json());
    if (r.allocs != 0 || r.nonfinite != 0 || r.rss_end > r.rss_first + kRssSlackKib) status = 1;
  }
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    f << out.dump(2) << "\n";
    if (!f) {
      fmt::print(stderr, "bench_soak: cannot write {}\n", json_path);
      return 1;
    }
  }
  if (status) fmt::print(stderr, "bench_soak: allocations, non-finite u or RSS growth found (see the table)\n");
  return status;
}
