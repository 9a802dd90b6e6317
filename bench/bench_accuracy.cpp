// bench_accuracy: correct digits of every method under stiff weights (Table G.3 style: D0
// log-uniform in 1e-19..1e2, a third of D1 = 1e6) for the task_107x97 and task_55x56 patterns.
// Reference: the normal equations formed and solved exactly in rational arithmetic (GMP) from the
// double inputs. digits = -log10(||z - z_exact||_2 / ||z_exact||_2), capped at 17.
//
//   ./build-bench/bench/bench_accuracy [--seeds=N]   (default 5 value seeds per pattern)
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "baselines.hpp"
#include "dyadic/lsq/dense_reduction.hpp"
#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "exact_solve.hpp"
#include "fixtures.hpp"
#include "problems.hpp"
#ifdef DYADIC_HAVE_GENERATED
#include "dyadic_generated/fixtures.hpp"
#endif

namespace {

using namespace dyadic;
using SolveFn = std::function<void(const lsq::ProblemValues&, std::span<double>)>;

double digits(double relative_error) {
  if (!std::isfinite(relative_error)) return 0.0;
  if (relative_error <= 1e-17) return 17.0;
  return std::clamp(-std::log10(relative_error), 0.0, 17.0);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg.rfind("--seeds=", 0) == 0) seeds = std::max(1, std::stoi(arg.substr(8)));
    else {
      fmt::print(stderr, "usage: bench_accuracy [--seeds=N]\n");
      return 2;
    }
  }
  testing::ValueOptions stiff;
  stiff.d0_min = 1e-19, stiff.d0_max = 1e2;
  stiff.stiff_d1_fraction = 1.0 / 3.0, stiff.stiff_d1 = 1e6;

  const std::vector<std::string> wanted = {"task_107x97", "task_55x56"};
  std::vector<std::string> methods;
  // digits[fixture][method] over seeds
  std::map<std::string, std::map<std::string, std::vector<double>>> table;
  std::map<std::string, double> exact_seconds;

  for (const auto& f : testing::task_fixtures()) {
    if (std::find(wanted.begin(), wanted.end(), f.name) == wanted.end()) continue;
    const lsq::Pattern& pattern = f.pattern;
    std::vector<std::pair<std::string, SolveFn>> solvers;
    std::vector<lsq::Plan> plans;
    plans.reserve(3);
    std::vector<std::unique_ptr<lsq::Workspace>> workspaces;
    for (lsq::Strategy s : {lsq::Strategy::best, lsq::Strategy::thesis, lsq::Strategy::natural}) {
      plans.push_back(lsq::analyze(pattern, {s}));
      workspaces.push_back(std::make_unique<lsq::Workspace>(plans.back()));
      const lsq::Plan* plan = &plans.back();
      lsq::Workspace* ws = workspaces.back().get();
      solvers.emplace_back(std::string("interp_") + lsq::to_string(s),
                           [plan, ws](const lsq::ProblemValues& v, std::span<double> z) { lsq::solve(*plan, v, *ws, z); });
    }
#ifdef DYADIC_HAVE_GENERATED
    if (const auto* g = generated::find(f.name))
      solvers.emplace_back("generated", [g](const lsq::ProblemValues& v, std::span<double> z) {
        g->solve(v.a.data(), v.b.data(), v.d1.data(), v.zd.data(), v.d0.data(), z.data());
      });
#endif
    solvers.emplace_back("dense", [&pattern](const lsq::ProblemValues& v, std::span<double> z) {
      const auto s = lsq::solve_dense(pattern, v);
      std::copy(s.z.begin(), s.z.end(), z.begin());
    });
    auto dense_ldlt = std::make_shared<bench::EigenDenseLdlt>(pattern);
    auto simplicial = std::make_shared<bench::EigenSimplicialLdlt>(pattern);
    auto cholmod = std::make_shared<bench::Cholmod>(pattern);
    auto spqr = std::make_shared<bench::Spqr>(pattern);
    solvers.emplace_back("eigen_dense_ldlt", [dense_ldlt](const lsq::ProblemValues& v, std::span<double> z) { dense_ldlt->solve(v, z); });
    solvers.emplace_back("eigen_simplicial_ldlt", [simplicial](const lsq::ProblemValues& v, std::span<double> z) { simplicial->solve(v, z); });
    solvers.emplace_back("cholmod", [cholmod](const lsq::ProblemValues& v, std::span<double> z) { cholmod->solve(v, z); });
    solvers.emplace_back("spqr", [spqr](const lsq::ProblemValues& v, std::span<double> z) { spqr->solve(v, z); });
    for (const auto& [name, fn] : solvers)
      if (std::find(methods.begin(), methods.end(), name) == methods.end()) methods.push_back(name);

    for (int seed = 1; seed <= seeds; ++seed) {
      const lsq::ProblemData data = testing::random_values(pattern, 7000 + seed, stiff);
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<mpq_class> z_exact = testing::exact_solve(pattern, data.view());
      exact_seconds[f.name] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::vector<double> z(pattern.cols());
      for (const auto& [name, fn] : solvers) {
        std::fill(z.begin(), z.end(), 0.0);
        fn(data.view(), z);
        table[f.name][name].push_back(digits(testing::relative_error(z, z_exact)));
      }
    }
  }

  fmt::print("## Correct digits under stiff weights\n\n");
  fmt::print("D0 log-uniform in [1e-19, 1e2], D1 log-uniform in [0.1, 10] with a third set to 1e6;\n");
  fmt::print("{} value seeds (7001..{}) per pattern; cells: median (min) over the seeds of\n", seeds, 7000 + seeds);
  fmt::print("-log10(||z - z_exact|| / ||z_exact||), z_exact from exact rational normal equations, cap 17.\n\n");
  std::string header = "| method                |", rule = "| :-------------------- |";
  for (const auto& w : wanted) header += fmt::format(" {:>15} |", w), rule += " --------------: |";
  fmt::print("{}\n{}\n", header, rule);
  for (const auto& method : methods) {
    std::string line = fmt::format("| {:<21} |", method);
    for (const auto& w : wanted) {
      auto v = table[w][method];
      if (v.empty()) {
        line += fmt::format(" {:>15} |", "-");
        continue;
      }
      std::sort(v.begin(), v.end());
      const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      line += fmt::format(" {:>15} |", fmt::format("{:.1f} ({:.1f})", median, v.front()));
    }
    fmt::print("{}\n", line);
  }
  for (const auto& w : wanted) {
    fmt::print("\nPer seed, {}:\n\n", w);
    std::string h = "| method                |", r = "| :-------------------- |";
    for (int seed = 1; seed <= seeds; ++seed) h += fmt::format(" {:>5} |", 7000 + seed), r += " ----: |";
    fmt::print("{}\n{}\n", h, r);
    for (const auto& method : methods) {
      const auto& v = table[w][method];
      if (v.empty()) continue;
      std::string line = fmt::format("| {:<21} |", method);
      for (double d : v) line += fmt::format(" {:>5.1f} |", d);
      fmt::print("{}\n", line);
    }
  }
  fmt::print("\nexact rational solve time:");
  for (const auto& w : wanted) fmt::print(" {} {:.2f} s/seed;", w, exact_seconds[w] / seeds);
  fmt::print("\n");
  return 0;
}
