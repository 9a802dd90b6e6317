#include "dyadic/report/scenario_run.hpp"

#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/signal_trace.hpp"

namespace dyadic::report {

namespace fs = std::filesystem;

std::ofstream open_for_writing(const fs::path& p) {
  std::ofstream out(p, std::ios::binary);
  if (!out) throw std::runtime_error(p.string() + ": cannot open for writing");
  return out;
}

void close_written(std::ofstream& out, const fs::path& p) {
  out.flush();
  if (!out) throw std::runtime_error(p.string() + ": write failed");
}

ScenarioRun run_scenario(const sim::Scenario& sc, const std::string& backend, const RunFiles* files,
                         sim::RunObserver* extra, std::function<void(long long, long long)> progress,
                         const std::vector<std::string>& trace) {
  const fs::path* dir = files ? &files->dir : nullptr;
  const std::unique_ptr<sim::Plant> plant = sim::make_plant(backend, sc);
  const std::unique_ptr<sim::Controller> controller = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  struct Fanout final : sim::RunObserver {
    std::vector<sim::RunObserver*> to;
    void on_sample(const sim::Sample& s) override {
      for (auto* o : to) o->on_sample(s);
    }
    void on_event(const sim::PlantEvent& e) override {
      for (auto* o : to) o->on_event(e);
    }
  } observers;
  if (extra) observers.to.push_back(extra);
  // Every legged run is scored as a walk (summary.json "walk"), whatever its controller.
  std::optional<sim::WalkRecorder> walk;
  sim::WalkOptions walk_options;
  walk_options.ground = sc.ground;  // heights from the ground under the robot
  if (sim::WalkRecorder::applies(sc.model)) observers.to.push_back(&walk.emplace(sc.model, walk_options));
  // The trace's names are checked before any output file is opened.
  std::unique_ptr<control::SignalTrace> tracer;
  if (!trace.empty()) {
    const auto* graph = dynamic_cast<const control::GraphController*>(controller.get());
    if (!graph) throw std::invalid_argument("--trace: the scenario's controller is not a controller graph");
    if (!dir) throw std::invalid_argument("--trace needs an output directory");
    tracer = std::make_unique<control::SignalTrace>(graph->graph(), trace);
  }
  std::ofstream ts, ev;
  std::unique_ptr<sim::CsvRecorder> csv;
  if (dir) {
    std::error_code ec;
    fs::create_directories(*dir, ec);
    if (ec || !fs::is_directory(*dir)) throw std::runtime_error(dir->string() + ": cannot create the output directory");
    ts = open_for_writing(*dir / "timeseries.csv"), ev = open_for_writing(*dir / "events.csv");
    csv = std::make_unique<sim::CsvRecorder>(sc.model, sensors, &ts, &ev, sc.csv_every, sc.periods);
    observers.to.push_back(csv.get());
  }
  std::ofstream tr;
  if (tracer) {
    tr = open_for_writing(*dir / "controller.csv");
    tracer->start(tr);
    observers.to.push_back(tracer.get());
  }
  sim::RunSetup setup = sim::run_setup(sc);
  setup.progress = std::move(progress);
  if (walk && sc.stop_after_fall)
    setup.stop = [&walk, after = *sc.stop_after_fall, T = sc.sampling_period](double t) -> std::string {
      const std::optional<double> tf = walk->t_fall();
      if (!tf || t < *tf + after - 1e-9 * T) return {};
      return fmt::format("stop_after_fall: {} s after the fall at t = {:.6g} s", after, *tf);
    };
  ScenarioRun out;
  out.summary = sim::run(*plant, *controller, sensors, sim::initial_state(sc), setup, &observers);
  const sim::RunSummary& r = out.summary;
  if (walk && r.plant_failed()) walk->plant_failed(r.ended_t);
  if (walk) out.walk = walk->metrics();
  if (dir) {
    close_written(ts, *dir / "timeseries.csv"), close_written(ev, *dir / "events.csv");
    if (tracer) close_written(tr, *dir / "controller.csv");
    nlohmann::ordered_json scores = nlohmann::ordered_json::object();
    if (walk) scores["walk"] = walk->to_json();
    scores["build"] = files->build;
    nlohmann::ordered_json warnings = nlohmann::ordered_json::object();  // the plant's (MuJoCo's), by kind
    for (const auto& [kind, n] : plant->warning_counts()) warnings[kind] = n;
    scores["plant_warnings"] = warnings;
    std::ofstream js = open_for_writing(*dir / "summary.json");
    js << sim::summary_json(sc, r, &scores);
    close_written(js, *dir / "summary.json");
  }
  return out;
}

}  // namespace dyadic::report
