// dyadic simulate: one run of the sampled-data loop from a scenario file (docs/scenario-format.md):
// the plant (native or MuJoCo) and the scenario's controller at its sampling period, written to
// DIR/timeseries.csv, DIR/events.csv, DIR/summary.json and, with --plot, DIR/*.png
// (python/plot_run.py). A progress bar on stderr once a run takes longer than a second.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/core.h>

#include "build_info.hpp"
#include "command.hpp"
#include "run_output.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/signal_trace.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFooter =
    "Reads the scenario (docs/scenario-format.md: model, initial state, duration, sampling period, plant\n"
    "options, actuator limits, measurement noise and seed, controller) and runs the sampled-data loop: at\n"
    "every t_k = k T the sensors measure, the controller computes u, u is clipped to the actuator limits\n"
    "and held while the plant is integrated to t_k+1. Writes DIR/timeseries.csv (a row per sample: every\n"
    "dof's q and qdot, every body's X, R and velocities, u demanded and applied, dof forces, held flags,\n"
    "measurements, contact switches, energy), DIR/events.csv (t, dof, what, value) and DIR/summary.json\n"
    "(with the walking scores - fell, steps, distance, cost of transport, ... - for a model with contacts);\n"
    "--trace SIGNALS also DIR/controller.csv, a row per cycle with the controller graph's signals.\n"
    "--plot also DIR/*.png through python/plot_run.py (needs /usr/bin/python3 with numpy, matplotlib).\n"
    "A plant that fails during the run (e.g. the native plant's integration after a fall) ends it at the\n"
    "last sample: the files are written up to there, summary.json says \"completed\": false and \"ended\"\n"
    "(t, reason), one line on stderr says so, and the exit status is 0 (a bad input file is exit 1).\n"
    "A scenario's stop_after_fall: S ends a legged run S s after the robot fell (\"stopped\": true).\n"
    "A progress bar appears on stderr (if it is a terminal) once the run takes more than a second.";

struct SimulateOptions {
  std::string file, out, plant, trace;  // plant empty: the scenario's plant.backend, else native
  bool plot = false, quiet = false;
};

/// A one-line progress bar on stderr, drawn (at most 10 times a second) once the run has taken
/// more than a second, and only if stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO)) {}
  ~ProgressBar() { finish(); }

  void update(long long k, long long periods, double period) {
    if (!enabled_) return;
    const double wall = seconds_since(start_);
    if (wall < 1.0 || (drawn_ && seconds_since(last_) < 0.1 && k != periods)) return;
    last_ = Clock::now();
    drawn_ = true;
    const double fraction = periods > 0 ? static_cast<double>(k) / static_cast<double>(periods) : 1.0;
    constexpr int width = 30;
    const int full = static_cast<int>(fraction * width);
    fmt::print(stderr, "\rsimulate [{}{}] {:3.0f}%  t {:.2f}/{:.2f} s  wall {:.1f} s", std::string(full, '#'),
               std::string(width - full, '-'), 100.0 * fraction, static_cast<double>(k) * period,
               static_cast<double>(periods) * period, wall);
    std::fflush(stderr);
  }
  void finish() {
    if (drawn_) fmt::print(stderr, "\n");
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now(), last_ = start_;
};

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

int run_simulate(const SimulateOptions& o) {
  const sim::Scenario sc = control::load_scenario_file(o.file);
  // A controller that believes other limits than the plant has is the scenario's choice
  // (controller_model); say so, also with --quiet.
  for (const std::string& d : sim::limit_differences(sc)) fmt::print(stderr, "simulate: actuator limits differ: {}\n", d);
  // --plant over a plant the scenario names is the user's choice; say so, also with --quiet.
  const std::string plant = sc.plant_backend(o.plant);
  if (sc.backend && *sc.backend != plant)
    fmt::print(stderr, "simulate: --plant {} instead of the scenario's plant.backend {}\n", plant, *sc.backend);
  ProgressBar bar(!o.quiet);
  const RunFiles files{fs::path(o.out), build_info()};
  const sim::RunSummary r =
      run_scenario(sc, plant, &files, nullptr,
                   [&](long long k, long long periods) { bar.update(k, periods, sc.sampling_period); },
                   control::split_signal_list(o.trace))
          .summary;
  bar.finish();
  // A plant that fails (e.g. the native plant's integration after the robot fell) ends the run:
  // an outcome, not an error. One line on stderr (also with --quiet), exit status 0.
  if (r.stopped())
    fmt::print(stderr, "simulate: the run stopped at t = {:.6g} s of {:.6g} s: {}\n", r.t_end,
               static_cast<double>(sc.periods) * sc.sampling_period, r.ended_reason);
  else if (r.plant_failed())
    fmt::print(stderr, "simulate: the run ended at t = {:.6g} s of {:.6g} s (last sample {:.6g} s): {}; {}/summary.json has "
                       "\"completed\": false\n",
               r.ended_t, static_cast<double>(sc.periods) * sc.sampling_period, r.t_end, one_line(r.ended_reason), o.out);

  if (!o.quiet) {
    fmt::print("simulate {} ({}): {} plant, {} controller, {} samples of {} s to t = {} s\n", sc.name, o.file, r.plant,
               sim::controller_name(sc.controller), r.samples, sc.sampling_period, r.t_end);
    fmt::print("wall {:.3f} s (real-time factor {:.3g}), energy {:.6g} -> {:.6g} J (max drift {:.3g} J), {} event{}, "
               "max |u| {:.6g} (applied {:.6g}, clipped at {} samples)\n",
               r.wall_seconds, r.real_time_factor, r.energy_start, r.energy_end, r.energy_max_drift, r.events,
               r.events == 1 ? "" : "s", r.max_abs_u_demanded, r.max_abs_u_applied, r.clipped_samples);
  }
  if (o.plot) run_python("plot_run.py", o.out, "--plot");
  if (!o.quiet)
    fmt::print("wrote {}: timeseries.csv, events.csv, summary.json{}\n", o.out, o.plot ? ", *.png" : "");
  return 0;
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "run a scenario: plant and controller in the sampled-data loop");
  cmd->footer(kFooter);
  cmd->add_option("SCENARIO", o->file, "scenario file")->required()->type_name("YAML");
  cmd->add_option("--out", o->out, "output directory (created if missing)")->required()->type_name("DIR");
  cmd->add_option("--plant", o->plant,
                  "the plant backend: native | mujoco (default: the scenario's plant.backend, else native)")
      ->check(CLI::IsMember({"native", "mujoco"}));
  cmd->add_option("--trace", o->trace,
                  "also write DIR/controller.csv: per cycle the controller graph's signals of this comma-separated "
                  "list, or 'all' (names: dyadic controller show SCENARIO)")
      ->type_name("SIGNALS");
  cmd->add_flag("--plot", o->plot, "also write PNG plots (python/plot_run.py)");
  cmd->add_flag("--quiet", o->quiet, "no progress bar and no report on stdout");
  return {cmd, [o] { return run_simulate(*o); }};
}

}  // namespace dyadic::app
