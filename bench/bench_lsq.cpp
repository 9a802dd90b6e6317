// bench_lsq: one weighted least-squares solve per fixture pattern (tests/support/fixtures.hpp:
// task_fixtures() and chain_fixtures()) by every method, values already in memory, all pattern
// work (analysis, ordering, symbolic factorization, scatter maps) outside the timed loop.
//
//   BM_generated_<fixture>              straight-line code of analyze(pattern, {best}) (codegen)
//   BM_interp_<strategy>_<fixture>      lsq::solve on analyze(pattern, {strategy})
//   BM_dense_<fixture>                  lsq::solve_dense (n <= 400)
//   BM_eigen_dense_ldlt_<fixture>       normal equations, Eigen::LDLT (n <= 400)
//   BM_eigen_simplicial_ldlt_<fixture>  normal equations, Eigen::SimplicialLDLT
//   BM_cholmod_<fixture>                normal equations, CHOLMOD simplicial LDL'
//   BM_spqr_<fixture>                   stacked weighted system, SuiteSparseQR
//
// Every benchmark first checks that its z agrees with interp_best's to 1e-8 (normwise relative).
// After the run a summary (time per solve and ratio to the generated code, or to interp_best if
// there is none) goes to stdout, and as JSON to --summary_json=FILE or $DYADIC_BENCH_SUMMARY_JSON.
//
// Own flags (removed before Google Benchmark parses the rest):
//   --summary_json=FILE   also write the summary as JSON (or set DYADIC_BENCH_SUMMARY_JSON)
//   --thesis_max_n=N      analyse Strategy::thesis only for n <= N (default 1000; it is slow)
//
// Run pinned:  taskset -c 0 ./build-bench/bench/bench_lsq --benchmark_min_time=0.2
#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <vector>

#include "baselines.hpp"
#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "fixtures.hpp"
#include "problems.hpp"
#ifdef DYADIC_HAVE_GENERATED
#include "dyadic_generated/fixtures.hpp"
#endif

namespace {

using namespace dyadic;

constexpr std::uint64_t kValueSeed = 20240611;
constexpr int kDenseMaxN = 400;
constexpr double kAgreement = 1e-8;

/// Summary columns, in order.
const std::vector<std::string> kMethods = {"generated",      "interp_best", "interp_thesis",
                                           "interp_natural", "dense",       "eigen_dense_ldlt",
                                           "eigen_simplicial_ldlt", "cholmod", "spqr"};

/// A fixture with its values, plans and the reference solution (interp_best).
struct Case {
  std::string name;
  lsq::Pattern pattern;
  lsq::ProblemData data;
  lsq::Plan plans[3];  // natural, thesis, best
  bool has_thesis = false;  // the thesis' cost-index greedy is analysed only up to --thesis_max_n
  std::vector<double> z_ref;
  const void* generated = nullptr;  // const generated::GeneratedSolver*
  int n() const { return pattern.cols(); }
  int m() const { return pattern.rows(); }
  const lsq::Plan& plan(lsq::Strategy s) const { return plans[static_cast<int>(s)]; }
};

double relative_difference(std::span<const double> z, std::span<const double> ref) {
  double e = 0.0, r = 0.0;
  for (size_t k = 0; k < ref.size(); ++k) e += (z[k] - ref[k]) * (z[k] - ref[k]), r += ref[k] * ref[k];
  return r > 0.0 ? std::sqrt(e / r) : std::sqrt(e);
}

/// Checks one solve against the reference, then times `solve`.
template <class Solve>
void time_solve(benchmark::State& state, const Case& c, Solve&& solve) {
  std::vector<double> z(c.n(), 0.0);
  solve(z);
  const double diff = relative_difference(z, c.z_ref);
  if (!(diff <= kAgreement)) {
    state.SkipWithError(fmt::format("z differs from interp_best by {:.3g} (relative)", diff).c_str());
    return;
  }
  for (auto _ : state) {
    solve(z);
    benchmark::DoNotOptimize(z.data());
    benchmark::ClobberMemory();
  }
  state.counters["n"] = c.n();
  state.counters["m"] = c.m();
  state.counters["nnz"] = c.pattern.nnz();
}

// ---------------------------------------------------------------------------------------------
// Registration

struct Entry {
  std::string fixture, method;
};
std::map<std::string, Entry> g_entries;  // benchmark name -> what it measures

template <class Fn>
void add(const Case& c, const std::string& method, Fn fn) {
  const std::string name = "BM_" + method + "_" + c.name;
  g_entries[name] = {c.name, method};
  benchmark::RegisterBenchmark(name.c_str(), fn);
}

void register_case(const Case& c) {
  const lsq::ProblemValues v = c.data.view();
#ifdef DYADIC_HAVE_GENERATED
  if (c.generated) {
    add(c, "generated", [&c, v](benchmark::State& st) {
      const auto* g = static_cast<const generated::GeneratedSolver*>(c.generated);
      time_solve(st, c, [&](std::span<double> z) {
        benchmark::DoNotOptimize(g->solve(v.a.data(), v.b.data(), v.d1.data(), v.zd.data(), v.d0.data(), z.data()));
      });
      st.counters["flops"] = static_cast<double>(c.plan(lsq::Strategy::best).total().total());
    });
  }
#endif
  for (lsq::Strategy s : {lsq::Strategy::best, lsq::Strategy::thesis, lsq::Strategy::natural}) {
    if (s == lsq::Strategy::thesis && !c.has_thesis) continue;
    add(c, std::string("interp_") + lsq::to_string(s), [&c, v, s](benchmark::State& st) {
      const lsq::Plan& plan = c.plan(s);
      lsq::Workspace ws(plan);
      time_solve(st, c, [&](std::span<double> z) { benchmark::DoNotOptimize(lsq::solve(plan, v, ws, z)); });
      st.counters["flops"] = static_cast<double>(plan.total().total());
      st.counters["nnz_U"] = plan.u_nnz;
    });
  }
  if (c.n() <= kDenseMaxN) {
    add(c, "dense", [&c, v](benchmark::State& st) {
      time_solve(st, c, [&](std::span<double> z) {
        const lsq::DenseSolution s = lsq::solve_dense(c.pattern, v);
        std::copy(s.z.begin(), s.z.end(), z.begin());
      });
      st.counters["flops_max"] = static_cast<double>(c.plan(lsq::Strategy::best).dense.total());
    });
    add(c, "eigen_dense_ldlt", [&c, v](benchmark::State& st) {
      bench::EigenDenseLdlt solver(c.pattern);
      time_solve(st, c, [&](std::span<double> z) { solver.solve(v, z); });
    });
  }
  add(c, "eigen_simplicial_ldlt", [&c, v](benchmark::State& st) {
    bench::EigenSimplicialLdlt solver(c.pattern);
    time_solve(st, c, [&](std::span<double> z) { solver.solve(v, z); });
    st.counters["nnz_L"] = static_cast<double>(solver.factor_nnz());
  });
  add(c, "cholmod", [&c, v](benchmark::State& st) {
    bench::Cholmod solver(c.pattern);
    time_solve(st, c, [&](std::span<double> z) { solver.solve(v, z); });
    st.counters["nnz_L"] = solver.factor_nnz();
  });
  add(c, "spqr", [&c, v](benchmark::State& st) {
    bench::Spqr solver(c.pattern);
    time_solve(st, c, [&](std::span<double> z) { solver.solve(v, z); });
  });
}

// ---------------------------------------------------------------------------------------------
// Summary: a console reporter that also keeps every run's time per iteration.

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  struct Result {
    double ns = 0.0;  // real time per solve
    bool ok = false;
    std::string error;
  };

  // Colour only on a terminal, like Google Benchmark's own default reporter; no tabular counters
  // (they differ between methods).
  SummaryReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_Color : OO_None) {}

  bool ReportContext(const Context& context) override {
    cpu_mhz_ = context.cpu_info.cycles_per_second / 1e6;
    return ConsoleReporter::ReportContext(context);
  }

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string& name = r.run_name.function_name;
      if (r.error_occurred) {
        results_[name] = {0.0, false, r.error_message};
        continue;
      }
      const double ns = r.GetAdjustedRealTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") medians_[name] = ns;  // preferred with --benchmark_repetitions
      } else {
        auto& acc = iterations_[name];
        acc.first += ns, acc.second += 1;
      }
    }
  }

  /// Median over repetitions if there were several, else the mean of the iteration runs.
  std::map<std::string, Result> results() const {
    std::map<std::string, Result> out = results_;
    for (const auto& [name, acc] : iterations_) out[name] = {acc.first / acc.second, true, {}};
    for (const auto& [name, ns] : medians_) out[name] = {ns, true, {}};
    return out;
  }
  double cpu_mhz() const { return cpu_mhz_; }

 private:
  std::map<std::string, Result> results_;
  std::map<std::string, std::pair<double, int>> iterations_;
  std::map<std::string, double> medians_;
  double cpu_mhz_ = 0.0;
};

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

std::string format_us(double ns) {
  const double us = ns / 1e3;
  if (us < 10) return fmt::format("{:.3f}", us);
  if (us < 100) return fmt::format("{:.2f}", us);
  if (us < 1000) return fmt::format("{:.1f}", us);
  return fmt::format("{:.0f}", us);
}

/// One markdown table row; the first column left-aligned, the others right-aligned.
void print_row(const std::vector<std::string>& cells, const std::vector<size_t>& width) {
  std::string line = "|";
  for (size_t k = 0; k < cells.size(); ++k)
    line += k == 0 ? fmt::format(" {:<{}} |", cells[k], width[k]) : fmt::format(" {:>{}} |", cells[k], width[k]);
  fmt::print("{}\n", line);
}

/// Prints the tables and returns the same data as JSON.
nlohmann::json summarize(const std::vector<std::unique_ptr<Case>>& cases, const SummaryReporter& reporter) {
  const auto results = reporter.results();
  auto lookup = [&](const std::string& fixture, const std::string& method) -> const SummaryReporter::Result* {
    const auto it = results.find("BM_" + method + "_" + fixture);
    return it == results.end() ? nullptr : &it->second;
  };
  // Only columns that ran for some fixture.
  std::vector<std::string> methods;
  for (const auto& method : kMethods)
    for (const auto& c : cases)
      if (lookup(c->name, method)) {
        methods.push_back(method);
        break;
      }
  nlohmann::json json;
  json["cpu"] = cpu_model();
  json["cpu_mhz"] = reporter.cpu_mhz();
  json["time_unit"] = "ns";
  json["agreement_tolerance"] = kAgreement;
  json["value_seed"] = kValueSeed;
  json["fixtures"] = nlohmann::json::array();

  struct Row {
    std::vector<std::string> time, ratio;
  };
  std::vector<Row> rows;
  bool any_generated_reference = false, any_interp_reference = false;
  for (const auto& c : cases) {
    if (std::none_of(methods.begin(), methods.end(), [&](const std::string& m) { return lookup(c->name, m); }))
      continue;  // filtered out
    const auto* gen = lookup(c->name, "generated");
    const bool use_gen = gen && gen->ok;
    const std::string ref_method = use_gen ? "generated" : "interp_best";
    const auto* ref = lookup(c->name, ref_method);
    (use_gen ? any_generated_reference : any_interp_reference) = true;
    nlohmann::json fj;
    fj["name"] = c->name;
    fj["n"] = c->n();
    fj["m"] = c->m();
    fj["nnz"] = c->pattern.nnz();
    fj["flops_best"] = c->plan(lsq::Strategy::best).total().total();
    fj["reference"] = ref_method;
    Row row;
    row.time = {c->name, std::to_string(c->n()), std::to_string(c->m())};
    row.ratio = row.time;
    for (const auto& method : methods) {
      const auto* r = lookup(c->name, method);
      if (!r) {
        row.time.push_back("-"), row.ratio.push_back("-");
        continue;
      }
      if (!r->ok) {
        row.time.push_back("error"), row.ratio.push_back("error");
        fj["methods"][method] = {{"error", r->error}};
        continue;
      }
      const bool have_ref = ref && ref->ok && ref->ns > 0.0;
      const double ratio = have_ref ? r->ns / ref->ns : NAN;
      row.time.push_back(format_us(r->ns));
      row.ratio.push_back(have_ref ? fmt::format("{:.2f}", ratio) : "?");
      fj["methods"][method] = {{"ns", r->ns}};
      if (have_ref) fj["methods"][method]["ratio"] = ratio;
    }
    rows.push_back(std::move(row));
    json["fixtures"].push_back(std::move(fj));
  }

  std::vector<std::string> header = {"fixture", "n", "m"};
  header.insert(header.end(), methods.begin(), methods.end());
  std::vector<size_t> width(header.size(), 4);
  for (size_t k = 0; k < header.size(); ++k) {
    width[k] = std::max(width[k], header[k].size());
    for (const auto& r : rows) width[k] = std::max({width[k], r.time[k].size(), r.ratio[k].size()});
  }
  auto rule = [&] {
    std::vector<std::string> r;
    for (size_t k = 0; k < header.size(); ++k) {
      std::string dashes(width[k], '-');
      (k == 0 ? dashes.front() : dashes.back()) = ':';
      r.push_back(std::move(dashes));
    }
    print_row(r, width);
  };
  fmt::print("\n## Time per solve [us] (real time, {})\n\n", json["cpu"].get<std::string>());
  print_row(header, width);
  rule();
  for (const auto& r : rows) print_row(r.time, width);
  const std::string ref_text = any_generated_reference && !any_interp_reference ? "generated"
                               : any_generated_reference ? "generated where available, else interp_best"
                                                         : "interp_best (no generated code in this build)";
  fmt::print("\n## Ratio to {} (time / reference time)\n\n", ref_text);
  print_row(header, width);
  rule();
  for (const auto& r : rows) print_row(r.ratio, width);
  fmt::print("\n");
  json["reference"] = ref_text;
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  // Our own flag, removed before Google Benchmark sees the arguments.
  std::string summary_json;
  // The cost-index greedy of Strategy::thesis takes ~9 s to analyse chain_100 (n = 700) and grows
  // steeply beyond; larger fixtures get no BM_interp_thesis_* unless asked for.
  int thesis_max_n = 1000;
  if (const char* env = std::getenv("DYADIC_BENCH_SUMMARY_JSON")) summary_json = env;
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg.rfind("--summary_json=", 0) == 0)
      summary_json = arg.substr(15);
    else if (arg.rfind("--thesis_max_n=", 0) == 0)
      thesis_max_n = std::stoi(arg.substr(15));
    else
      argv[kept++] = argv[k];
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::vector<std::unique_ptr<Case>> cases;
  auto fixtures = testing::task_fixtures();
  for (auto& f : testing::chain_fixtures()) fixtures.push_back(std::move(f));
  for (auto& f : fixtures) {
    auto c = std::make_unique<Case>();
    c->name = f.name;
    c->pattern = std::move(f.pattern);
    c->data = testing::random_values(c->pattern, kValueSeed);
    c->has_thesis = c->n() <= thesis_max_n;
    for (lsq::Strategy s : {lsq::Strategy::natural, lsq::Strategy::thesis, lsq::Strategy::best})
      if (s != lsq::Strategy::thesis || c->has_thesis) c->plans[static_cast<int>(s)] = lsq::analyze(c->pattern, {s});
    const lsq::Plan& best = c->plan(lsq::Strategy::best);
    lsq::Workspace ws(best);
    c->z_ref.assign(c->n(), 0.0);
    lsq::solve(best, c->data.view(), ws, c->z_ref);
#ifdef DYADIC_HAVE_GENERATED
    const auto* g = generated::find(c->name);
    if (g && g->n == c->n() && g->m == c->m() && g->nnz == c->pattern.nnz()) c->generated = g;
    else fmt::print(stderr, "bench_lsq: no matching generated solver for {}\n", c->name);
#endif
    cases.push_back(std::move(c));
  }
  for (const auto& c : cases) register_case(*c);

  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const nlohmann::json json = summarize(cases, reporter);
  if (!summary_json.empty()) {
    std::ofstream out(summary_json);
    out << json.dump(2) << "\n";
    if (!out) {
      fmt::print(stderr, "bench_lsq: cannot write {}\n", summary_json);
      return 1;
    }
    fmt::print("summary written to {}\n", summary_json);
  }
  benchmark::Shutdown();
  return 0;
}
