// The sampled-data loop (docs/scenario-format.md): a Plant and a Controller
// meet here and nowhere else.
//
// At every sampling instant t_k = k T (k = 0..K, computed as k * T, never accumulated):
//   1. y_k = sensors.measure(t_k, plant.state(), plant.dof_held())
//   2. controller.step(t_k, y_k, u_demanded)
//   3. u_applied = clip(u_demanded of sample k - delay, [u_lower, u_upper]) per actuator (zero
//      before the first input computed with the delay has arrived)
//   4. plant.set_input(u_applied)                 (held over [t_k, t_k+1): zero-order hold)
//   5. the sample is handed to the observer: true state, y_k, both u, dof forces, held flags, energy
//   6. k < K: plant.advance(t_k+1), its events handed to the observer; disturbances (RunSetup)
//      with times in [t_k, t_k+1) split it: advance to the time, then plant.apply_impulse or
//      plant.set_external_force (a force's start and end are such times), so they need not fall
//      on sampling instants; one at t_k acts after the measurement of t_k
// The run starts with plant.reset(initial, 0) and ends at t_K after step 5 (completed), at t_k
// after step 5 if RunSetup::stop says so (stopped, e.g. after a fall), or, if the
// plant fails in step 6 (throws std::runtime_error, e.g. the native plant's "integration failed"
// after the robot fell, or stops short of t_k+1), at t_k: the samples up to t_k stand, and the
// summary says it ended with plant_failed, when and why (RunSetup::stop_at_plant_failure).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dyadic/model/model.hpp"
#include "dyadic/sim/controller.hpp"
#include "dyadic/sim/plant.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::sim {

/// What the loop saw at one sampling instant (views valid during the observer call only).
struct Sample {
  long long k = 0;
  double t = 0.0;
  const model::State* state = nullptr;  ///< the plant's true state
  std::span<const double> q, qdot;      ///< true dof coordinates and rates (Model::dofs; pins unwrapped)
  const Measurement* y = nullptr;       ///< what the controller got
  std::span<const double> u_demanded;   ///< the controller's output (Model::actuators)
  std::span<const double> u_applied;    ///< after clipping: what the plant holds until t_k+1
  std::span<const double> dof_forces;   ///< Plant::dof_forces with u_applied set
  std::span<const char> held;           ///< Plant::dof_held
  double energy = 0.0;                  ///< Plant::energy
};

/// Receives the run as it happens (e.g. CsvRecorder). Default: ignore.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_sample(const Sample& /*sample*/) {}
  virtual void on_event(const PlantEvent& /*event*/) {}
};

struct RunSetup {
  double period = 0.01;                  ///< T [s] > 0
  long long periods = 0;                 ///< K >= 0: the run ends at K T
  std::vector<double> u_lower, u_upper;  ///< per actuator (empty: no limits)
  std::vector<double> q_hint;            ///< per dof, or empty: where pin angles start (DofTracker::reset)
  int delay = 0;                         ///< samples from a measurement to its input taking effect (>= 0)
  /// Called after every sample with (k, K); may be empty.
  std::function<void(long long k, long long periods)> progress;
  /// Applied to the plant at their times (step 6); the controller is told nothing of them.
  std::vector<Disturbance> disturbances;
  /// A plant that fails between two samples ends the run at the last sample (RunSummary::ending
  /// false, ended_t, ended_reason); false: run() rethrows the plant's error.
  bool stop_at_plant_failure = true;
  /// Asked after every sample (step 5) with its time; a non-empty answer ends the run there, the
  /// answer its reason (RunEnding::stopped). May be empty.
  std::function<std::string(double t)> stop;
};

/// How a run ended: it reached K T; RunSetup::stop ended it at its last sample (no failure); or the
/// plant failed after its last sample (RunSetup::stop_at_plant_failure).
enum class RunEnding { completed, stopped, plant_failed };

struct RunSummary {
  std::string plant;            ///< Plant::name
  double t_end = 0.0;           ///< the last sample's time: K T, or t_k of a run the plant ended [s]
  long long samples = 0;        ///< K + 1 (k + 1)
  RunEnding ending = RunEnding::completed;
  bool completed() const { return ending == RunEnding::completed; }
  bool stopped() const { return ending == RunEnding::stopped; }
  bool plant_failed() const { return ending == RunEnding::plant_failed; }
  double ended_t = 0.0;         ///< completed or stopped: t_end; else the plant's time when it failed [s]
  std::string ended_reason;     ///< completed: empty; else RunSetup::stop's answer or the plant's error message
  double wall_seconds = 0.0;    ///< of the whole loop
  double real_time_factor = 0.0;  ///< t_end / wall_seconds (simulated seconds per second)
  double energy_start = 0.0, energy_end = 0.0;
  double energy_max_drift = 0.0;  ///< max_k |E(t_k) - E(0)| (the inputs may do work)
  long long events = 0;
  double max_abs_u_demanded = 0.0, max_abs_u_applied = 0.0;
  long long clipped_samples = 0;  ///< samples at which at least one input was clipped
  std::vector<Disturbance> disturbances;  ///< those the run reached (started), in time order
  model::State final_state;
  std::vector<double> final_q, final_qdot;  ///< true, per dof
};

/// Runs the loop of the top of this file. Throws std::runtime_error if the controller returns a
/// non-finite input (and, with stop_at_plant_failure false, if the plant fails or does not reach a
/// sampling instant), std::invalid_argument on sizes.
RunSummary run(Plant& plant, Controller& controller, Sensors& sensors, const model::State& initial,
               const RunSetup& setup, RunObserver* observer = nullptr);

/// Writes the time series and events as CSV (columns: docs/scenario-format.md). The header is
/// written by the constructor; a time-series row for every `every`-th sample and for the last one.
class CsvRecorder final : public RunObserver {
 public:
  CsvRecorder(const model::Model& model, const Sensors& sensors, std::ostream* timeseries, std::ostream* events,
              int every = 1, long long last_k = -1);
  void on_sample(const Sample& s) override;
  void on_event(const PlantEvent& e) override;

 private:
  const model::Model& model_;
  std::ostream* ts_;
  std::ostream* ev_;
  int every_;
  long long last_k_;
  std::string row_;
};

// ---- assembling a run from a scenario --------------------------------------------------------

/// The controller the scenario names, built for its controller model: zero, constant, pd, or a
/// registered type by its ExternalControllerType::build (e.g. the types of dyadic::control).
std::unique_ptr<Controller> make_controller(const Scenario& scenario);

/// Whether this build has the plant backend ("native", "mujoco").
bool plant_available(const std::string& backend);
/// The backend's plant for scenario.model (which must outlive it). Throws std::invalid_argument
/// for an unknown backend and std::runtime_error for one this build does not have.
std::unique_ptr<Plant> make_plant(const std::string& backend, const Scenario& scenario);

/// RunSetup of a scenario (period, K, limits, initial pin angles).
RunSetup run_setup(const Scenario& scenario);

/// summary.json of a run: one JSON object (keys: docs/scenario-format.md). The members of `extra`
/// (an object, may be null), e.g. the scores of observers such as WalkRecorder, follow the run's own.
std::string summary_json(const Scenario& scenario, const RunSummary& summary,
                         const nlohmann::ordered_json* extra = nullptr);

/// How the run ended, as summary.json and the reports' rows write it: sets "completed", "stopped"
/// and "ended" {t, reason} in j.
void add_ending(const RunSummary& summary, nlohmann::ordered_json& j);

}  // namespace dyadic::sim
