// The measurements of docs/baseline.md: the Åström–Furuta baseline's swing-ups on the native plant
// (control::run_astrom_furuta: hanging at rest at x = 1 m (start A) or 0 (start B), ±20 N, 10 s).
//
//   baseline_measurements table     nominal swing-ups of both tunings from A and B; their LQR gains
//   baseline_measurements sweeps    largest uniform model error and longest sampling period
//   baseline_measurements tune      one parameter set from A and B, nominal and with ±20 % errors
//   baseline_measurements search    the random search the two tunings came from
//
// Each subcommand has --help.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "dyadic/control/astrom_furuta_run.hpp"
#include "dyadic/model/load_model.hpp"

namespace {

using namespace dyadic;
using control::AstromFurutaParams;
using control::AstromFurutaRun;

constexpr double kMinimumTime = 1.12;  // bang-bang swing-up to upright at rest under ±20 N [s]

struct Start {
  const char* name;
  double x;
};
constexpr Start kA{"A", 1.0}, kB{"B", 0.0};

model::Model cartpole() { return model::load_model_file(DYADIC_EXAMPLES_DIR "/cartpole/cartpole.yaml"); }
model::Model uniform_error(double e) { return sim::cartpole_with_error(cartpole(), e); }

AstromFurutaRun swing_up(const AstromFurutaParams& p, const Start& s, const model::Model& controller_model, double T = 0.01) {
  return control::run_astrom_furuta(p, cartpole(), controller_model, s.x, T);
}
std::string outcome(const AstromFurutaRun& o) {
  return o.metrics.success() ? fmt::format("{:.2f}", o.metrics.time_to_upright) : "fail";
}
void report(const std::string& what, const AstromFurutaRun& o) {
  fmt::print("  {:<34} {}\n", what, control::describe(o));
}
const std::vector<std::pair<std::string, AstromFurutaParams>>& tunings() {
  static const std::vector<std::pair<std::string, AstromFurutaParams>> t{{"fragile", AstromFurutaParams::fragile()},
                                                                       {"robust", AstromFurutaParams::robust()}};
  return t;
}

void table() {
  fmt::print("| tuning | start | t to ±10° [s] | / 1.12 s | peak |u| demanded [N] | peak |u| applied [N] | max |x| [m] |\n");
  fmt::print("|---|---|---|---|---|---|---|\n");
  for (const auto& [name, prm] : tunings())
    for (const Start& s : {kA, kB}) {
      const AstromFurutaRun o = swing_up(prm, s, cartpole());
      fmt::print("| {} | {} | {:.2f} | {:.2f} | {:.1f} | {:.1f} | {:.2f} |{}\n", name, s.name, o.metrics.time_to_upright,
                 o.metrics.time_to_upright / kMinimumTime, o.metrics.max_abs_u_demanded, o.metrics.max_abs_u_applied,
                 o.metrics.max_abs_x, o.metrics.success() ? "" : " FAILED");
    }
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  for (const auto& [name, prm] : tunings()) {
    const control::AstromFurutaController c(m, {d.x, d.phi}, 0.01, prm);
    const control::LinearModel& dm = c.discrete_model();
    const double rho = Eigen::EigenSolver<Eigen::Matrix4d>(dm.A - dm.B * c.lqr().K).eigenvalues().cwiseAbs().maxCoeff();
    fmt::print("{}, T = 0.01: K = [{:.4g} {:.4g} {:.4g} {:.4g}], {} Riccati iterations, residual {:.2g}, spectral radius {:.5f}\n",
               name, c.lqr().K(0), c.lqr().K(1), c.lqr().K(2), c.lqr().K(3), c.lqr().iterations, c.lqr().residual, rho);
  }
}

void sweeps() {
  for (const auto& [name, prm] : tunings()) {
    for (double sign : {1.0, -1.0}) {
      fmt::print("{}, start A, uniform error e = {}5 % steps:", name, sign > 0 ? "+" : "-");
      double largest = -1;
      for (int k = 0; k <= 19; ++k) {
        const double e = sign * 0.05 * k;
        const AstromFurutaRun o = swing_up(prm, kA, uniform_error(e));
        fmt::print(" {:+.2f}:{}", e, outcome(o));
        if (!o.metrics.success()) break;
        largest = std::abs(e);
      }
      fmt::print("  -> largest |e| = {:.2f}\n", largest);
    }
    fmt::print("{}, start A, sampling period:", name);
    double longest = 0;
    for (int k = 1; k <= 10; ++k) {
      const double T = 0.01 * k;
      const AstromFurutaRun o = swing_up(prm, kA, cartpole(), T);
      fmt::print(" {:.2f}:{}", T, outcome(o));
      if (o.metrics.success() && std::abs(longest - (T - 0.01)) < 1e-9) longest = T;
    }
    fmt::print("  -> longest T with every shorter one succeeding = {:.2f} s\n", longest);
  }
}

// The fields of AstromFurutaParams by name, for `tune --set NAME=VALUE`.
std::map<std::string, double*> fields(AstromFurutaParams& p) {
  return {{"k_energy", &p.k_energy},       {"e_target", &p.e_target},         {"a_max", &p.a_max},
          {"k_x", &p.k_x},                 {"k_v", &p.k_v},                   {"catch_angle", &p.catch_angle},
          {"catch_energy", &p.catch_energy}, {"release_angle", &p.release_angle}, {"x_error_limit", &p.x_error_limit},
          {"q0", &p.q_weights(0)},         {"q1", &p.q_weights(1)},           {"q2", &p.q_weights(2)},
          {"q3", &p.q_weights(3)},         {"r", &p.r_weight}};
}

int tune(bool robust, const std::vector<std::string>& sets, double T, bool corners) {
  AstromFurutaParams prm = robust ? AstromFurutaParams::robust() : AstromFurutaParams::fragile();
  auto f = fields(prm);
  for (const std::string& kv : sets) {
    const auto eq = kv.find('=');
    const auto it = eq == std::string::npos ? f.end() : f.find(kv.substr(0, eq));
    if (it == f.end()) {
      fmt::print(stderr, "baseline_measurements tune: --set '{}': expected NAME=VALUE with NAME one of", kv);
      for (const auto& [n, _] : f) fmt::print(stderr, " {}", n);
      fmt::print(stderr, "\n");
      return 2;
    }
    try {
      *it->second = std::stod(kv.substr(eq + 1));
    } catch (const std::exception&) {
      fmt::print(stderr, "baseline_measurements tune: --set '{}': the value is not a number\n", kv);
      return 2;
    }
  }
  for (const Start& s : {kA, kB}) {
    report(std::string("nominal ") + s.name, swing_up(prm, s, cartpole(), T));
    for (double e : {0.2, -0.2}) report(fmt::format("e {:+.1f} {}", e, s.name), swing_up(prm, s, uniform_error(e), T));
  }
  if (corners) {
    int ok = 0;
    double worst = 0;
    for (double f1 : {0.8, 1.2})
      for (double f2 : {0.8, 1.2})
        for (double fl : {0.8, 1.2})
          for (const Start& s : {kA, kB}) {
            const AstromFurutaRun o = swing_up(prm, s, sim::scale_cartpole(cartpole(), f1, f2, fl), T);
            ok += o.metrics.success();
            worst = std::max(worst, o.metrics.success() ? o.metrics.time_to_upright : INFINITY);
          }
    fmt::print("  corners (m1, m2, l each x0.8 or x1.2, from A and B): {} of 16 succeed, worst {:.2f} s\n", ok, worst);
  }
  return 0;
}

void search(bool robust, int n, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto logu = [&](double a, double b) { return std::exp(uni(std::log(a), std::log(b))); };
  std::vector<model::Model> models{cartpole()};
  if (robust)
    for (double e : {0.2, -0.2}) models.push_back(uniform_error(e));
  double best = INFINITY;
  for (int i = 0; i < n; ++i) {
    AstromFurutaParams p;
    p.k_energy = logu(5, 300);
    p.e_target = uni(-0.3, 1.5);
    p.a_max = uni(4, 25);
    p.k_x = uni(0, 10);
    p.k_v = uni(0, 8);
    p.catch_angle = uni(0.2, 0.9);
    p.release_angle = p.catch_angle + uni(0.2, 0.8);
    p.catch_energy = uni(0.1, 2.5);
    p.x_error_limit = uni(0.3, 2.0);
    p.q_weights = {logu(0.3, 100), logu(3, 1000), logu(0.1, 30), logu(0.3, 100)};
    p.r_weight = logu(0.003, 1);
    double worst = 0;
    for (const model::Model& cm : models) {
      for (const Start& s : {kA, kB}) {
        const AstromFurutaRun o = swing_up(p, s, cm);
        worst = std::max(worst, o.metrics.success() ? o.metrics.time_to_upright : INFINITY);
        if (worst >= best * 1.15) break;
      }
      if (worst >= best * 1.15) break;
    }
    if (worst < best * 1.15) {
      best = std::min(best, worst);
      fmt::print("{:.3f} k_E {:.2f} e0 {:.3f} a {:.2f} kx {:.3f} kv {:.3f} ca {:.3f} ra {:.3f} ce {:.3f} xl {:.2f} Q {:.3g} {:.3g} {:.3g} {:.3g} R {:.3g}\n",
                 worst, p.k_energy, p.e_target, p.a_max, p.k_x, p.k_v, p.catch_angle, p.release_angle, p.catch_energy,
                 p.x_error_limit, p.q_weights(0), p.q_weights(1), p.q_weights(2), p.q_weights(3), p.r_weight);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"baseline_measurements: the measurements of docs/baseline.md (Åström–Furuta swing-ups on the native plant)"};
  app.require_subcommand(1);
  app.add_subcommand("table", "nominal swing-ups of both tunings from starts A and B, and their LQR gains");
  app.add_subcommand("sweeps", "largest uniform model error (both signs) and longest sampling period from A");
  auto* t = app.add_subcommand("tune", "one parameter set from A and B, nominal and with +-20 % errors");
  bool robust = false, corners = false;
  std::vector<std::string> sets;
  double T = 0.01;
  t->add_flag("--robust", robust, "start from robust() instead of fragile()");
  t->add_option("--set", sets, "override a field: NAME=VALUE (k_energy, e_target, a_max, k_x, k_v, catch_angle, "
                               "catch_energy, release_angle, x_error_limit, q0..q3, r)");
  t->add_option("--period", T, "sampling period [s]")->check(CLI::PositiveNumber);
  t->add_flag("--corners", corners, "also the 8 corners of +-20 % in m1, m2, l from A and B");
  auto* s = app.add_subcommand("search", "random search over the parameters (how the tunings were found)");
  int n = 2000;
  unsigned long long seed = 1;
  bool search_robust = false;
  s->add_option("-n", n, "candidates")->check(CLI::PositiveNumber);
  s->add_option("--seed", seed, "random seed");
  s->add_flag("--robust", search_robust, "score also e = +-0.2 from A and B");
  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand("table")) table();
  if (app.got_subcommand("sweeps")) sweeps();
  if (t->parsed()) return tune(robust, sets, T, corners);
  if (s->parsed()) search(search_robust, n, seed);
  return 0;
}
