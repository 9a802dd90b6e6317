// Real-time factor (simulated seconds per wall second) of whole closed-loop runs: the cart-pole
// under a PD on the cart (bench/scenarios/cartpole_pd.yaml) and the biped standing on both feet
// under joint PDs (examples/scenarios/biped_standing.yaml), on the native plant and on MuJoCo,
// in one run. Accuracy is matched by measuring it: before timing, every configuration's final
// dof coordinates are compared with a reference run (native plant, rtol = atol = 1e-12); the error
// is reported next to the speed (counter err, max over the dofs, rad or m). MuJoCo at the coarsest
// step goes unstable on the biped: its plants tolerate MuJoCo's warnings (on_warning = count, so
// MuJoCo resets and goes on), and their number is reported (counter warnings).
//
//   taskset -c 0 ./build/bench/bench_plant
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "dyadic/sim/mujoco_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace {

using namespace dyadic;

struct Config {
  std::string name;     // e.g. native_rtol1e-8
  std::string backend;  // native | mujoco
  double tol = 0.0;     // native: rtol = atol; mujoco: timestep
};

sim::Scenario scenario_with(const std::string& file, const Config& c) {
  sim::Scenario sc = sim::load_scenario_file(file);
  if (c.backend == "native") sc.plant.rtol = sc.plant.atol = c.tol;
  else sc.mujoco.timestep = c.tol;
  // An unstable MuJoCo setting is a result here (its error column shows it), not a failure of the
  // benchmark: MuJoCo's warnings are counted instead of stopping the run.
  sc.mujoco.on_warning = "count";
  return sc;
}

sim::RunSummary run_once(const sim::Scenario& sc, const std::string& backend, long* warnings = nullptr) {
  auto plant = sim::make_plant(backend, sc);
  auto controller = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::RunSetup setup = sim::run_setup(sc);
  sim::RunSummary r = sim::run(*plant, *controller, sensors, sim::initial_state(sc), setup);
  if (warnings) *warnings = backend == "mujoco" ? static_cast<const sim::MujocoPlant&>(*plant).warning_count() : 0;
  return r;
}

std::map<std::string, double> rtf, err, warns;

void BM_closed_loop(benchmark::State& st, std::string file, std::string label, Config c, std::vector<double> ref_q) {
  const sim::Scenario sc = scenario_with(file, c);
  long warnings = 0;
  const sim::RunSummary check = run_once(sc, c.backend, &warnings);
  double e = 0;
  for (size_t d = 0; d < ref_q.size(); ++d) e = std::max(e, std::abs(check.final_q[d] - ref_q[d]));
  double simulated = 0, wall = 0;
  for (auto _ : st) {
    const sim::RunSummary s = run_once(sc, c.backend);
    simulated += s.t_end, wall += s.wall_seconds;
  }
  st.counters["rtf"] = simulated / wall;
  st.counters["err"] = e;
  st.counters["warnings"] = static_cast<double>(warnings);
  rtf[label + "/" + c.name] = simulated / wall, err[label + "/" + c.name] = e, warns[label + "/" + c.name] = warnings;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::pair<std::string, std::string>> scenarios = {
      {"cartpole", std::string(DYADIC_SOURCE_DIR) + "/bench/scenarios/cartpole_pd.yaml"},
      {"biped", std::string(DYADIC_SOURCE_DIR) + "/examples/scenarios/biped_standing.yaml"}};
  const std::vector<Config> configs = {{"native_tol1e-6", "native", 1e-6}, {"native_tol1e-8", "native", 1e-8},
                                       {"mujoco_dt1e-2", "mujoco", 1e-2}, {"mujoco_dt2e-3", "mujoco", 2e-3},
                                       {"mujoco_dt1e-3", "mujoco", 1e-3}, {"mujoco_dt1e-4", "mujoco", 1e-4}};
  for (const auto& [label, file] : scenarios) {
    const sim::RunSummary ref = run_once(scenario_with(file, {"ref", "native", 1e-12}), "native");
    for (const Config& c : configs)
      benchmark::RegisterBenchmark(("BM_closed_loop_" + label + "/" + c.name).c_str(), BM_closed_loop, file, label, c, ref.final_q)
          ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  fmt::print("\n## Real-time factor (simulated s / wall s) and final-state error against the reference\n\n");
  fmt::print("| scenario | plant | setting | real-time factor | error vs reference | MuJoCo warnings |\n| :-- | :-- | :-- | --: | --: | --: |\n");
  for (const auto& [label, file] : scenarios)
    for (const Config& c : configs) {
      const std::string k = label + "/" + c.name;
      if (rtf.count(k))
        fmt::print("| {} | {} | {} | {:.0f} | {:.1e} | {} |\n", label, c.backend, c.backend == "native" ? fmt::format("rtol = atol = {:g}", c.tol) : fmt::format("RK4, dt = {:g} s", c.tol), rtf[k], err[k], c.backend == "mujoco" ? fmt::format("{:.0f}", warns[k]) : "");
    }
  benchmark::Shutdown();
  return 0;
}
