// The scenario file (docs/scenario-format.md): one simulation run of the sampled-data loop — the
// plant's model, optionally a different model for the controller (parameter-error studies), the
// initial state, duration and sampling period, the plant's integrator options, actuator limits,
// the measurement (dofs, noise, seed), the controller, disturbances, the output options and the
// report block of `dyadic report` (report_info.hpp).
//
// The loader checks the file as the model loader does (yaml_fields.hpp): every problem is a
// model::ModelError whose what() is one line "FILE:LINE: FIELD: what is wrong"; problems inside a
// referenced model file name that file.
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dyadic/model/ground.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/model/yaml_fields.hpp"
#include "dyadic/sim/basic_controllers.hpp"
#include "dyadic/sim/controller.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/report_info.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::sim {

struct Scenario;

/// The controller a scenario names (`controller:`).
struct ControllerSpec {
  /// external: a type the caller of the loader registered (ExternalControllerType), e.g. the
  /// hierarchical controllers of dyadic::control, which sim does not know.
  enum class Type { zero, constant, pd, external };
  Type type = Type::zero;
  std::string external_type;  ///< external: the type's name
  std::any external;          ///< external: what its reader returned
  /// external: the type's builder (ExternalControllerType::build), called by make_controller.
  std::function<std::unique_ptr<Controller>(const Scenario&)> build;
  /// `delay`: samples between a measurement and the input computed from it taking effect (0: at
  /// once; 1: at the next sampling instant, as a controller whose computation takes one period).
  int delay = 0;
  std::vector<double> u;      ///< constant: one value per actuator (Model::actuators order)
  std::vector<PdGain> gains;  ///< pd: one law per listed actuator (indices into the controller's model)
};

const char* to_string(ControllerSpec::Type type);
/// The type as the scenario file names it: to_string(type), or external_type for an external one.
const std::string& controller_name(const ControllerSpec& spec);

/// `plant.mujoco`: the options of the MuJoCo backend (MujocoPlantOptions) the file sets; the
/// others keep the backend's defaults.
struct MujocoSpec {
  std::optional<double> timestep;           ///< [s] > 0
  std::optional<std::string> integrator;    ///< "Euler", "RK4" or "implicit"
  std::vector<std::string> drop_hinges;     ///< hinge names of the plant's model
  std::optional<bool> contacts;             ///< ground-contact hinges as MuJoCo contacts
  std::optional<double> contact_timeconst;  ///< [s] > 0: the contacts' solref time constant
  std::optional<std::string> on_warning;    ///< "stop" (end the run at an instability) or "count"
};

/// A controller type the scenario loader accepts besides zero, constant and pd, registered in one
/// place by the library that defines it: `read` gets the controller map (its keys: "type", "delay"
/// and its own; check them with yaml::Map) and the scenario as loaded so far (models, timing,
/// limits, measurement); it reports problems with reader.fail(...) and returns the parsed options
/// (stored in ControllerSpec::external). `build` makes the controller of a loaded scenario.
struct ExternalControllerType {
  std::string name;
  std::function<std::any(const model::yaml::Reader& reader, const model::yaml::Field& f, const Scenario& scenario)> read;
  std::function<std::unique_ptr<Controller>(const Scenario& scenario)> build;
};

struct Scenario {
  std::string file;        ///< the scenario file as given (FILE of messages)
  std::string name;        ///< `name`, default the file name without directory and extension
  std::string model_file;  ///< the plant's model file, resolved against the scenario's directory
  model::Model model;      ///< the plant's model
  /// The controller's model file (`controller_model`), empty if it is the plant's.
  std::string controller_model_file;
  std::optional<model::Model> controller_model_override;
  /// The model the controller is built for: `controller_model_override` or `model`. It has the
  /// plant model's dofs and actuators (same names, same order); masses, lengths etc. may differ.
  const model::Model& controller_model() const { return controller_model_override ? *controller_model_override : model; }

  std::vector<double> initial_q;     ///< per dof (Model::dofs): pin angle phi [rad], slide s' [m], ball rotation-vector component; default 0
  std::vector<double> initial_qdot;  ///< per dof: theta' [rad/s] or sdot' [m/s]; default 0

  double duration = 0.0;         ///< [s] as written, > 0
  double sampling_period = 0.0;  ///< T [s], 0 < T <= duration
  /// K: the run's sampling instants are t_k = k T, k = 0..K, and it ends at t_K = K T, the first
  /// instant >= duration (duration / T is rounded to the nearest whole number when within 1e-9 of it).
  long long periods = 0;

  /// `plant.backend`: the plant the scenario is meant for ("native" or "mujoco"); absent: not
  /// named, the caller's choice (`dyadic simulate --plant`, a report list's `plant`, else native).
  std::optional<std::string> backend;
  /// The plant to run: `chosen` (a caller's `--plant`, a report run's `plant`) unless empty, else
  /// `backend`, else native.
  std::string plant_backend(const std::string& chosen = {}) const;
  NativePlantOptions plant;               ///< `plant:` (the native plant's integrator)
  MujocoSpec mujoco;                      ///< `plant.mujoco:`
  std::vector<double> u_lower, u_upper;   ///< per actuator: the model's limits, `actuator_limits` applied
  SensorOptions measurement;              ///< `measurement:` (default: every dof, no noise, seed 1)
  ControllerSpec controller;              ///< `controller:` (default zero)
  /// `disturbances:` in file order (0 <= t < duration; the controller is told nothing of them).
  std::vector<Disturbance> disturbances;
  /// `ground.profile`: the ground's height profile under the contacts (both plants; the contact
  /// switches of `measurement`; the walk metrics). Flat (empty) by default; the controller is told
  /// nothing of it.
  model::GroundProfile ground;
  /// `stop_after_fall`: a legged run ends this long [s] after the walk metrics' fall (what a fallen
  /// robot does next is no walk, and on a plant whose bodies pass through the ground it may
  /// diverge); absent: the run goes on to its duration.
  std::optional<double> stop_after_fall;
  int csv_every = 1;                      ///< `output.csv_every`: a time-series row every N samples
  std::optional<ReportInfo> report;       ///< `report:` (for `dyadic report`; absent: none)
};

/// Where the controller's model (`controller_model`) believes other actuator limits than the plant
/// has: one line per such actuator, e.g. "u1: the plant [-inf, inf], the controller's model
/// [-20, 20]". Empty without a controller_model or when they agree.
std::vector<std::string> limit_differences(const Scenario& scenario);


/// K of Scenario::periods: the first whole number of periods whose end is >= duration (r = duration
/// / period rounded to the nearest whole number when within 1e-9 of it).
long long sampling_periods(double duration, double period);

/// Reads the scenario file at `path` and the model file(s) it names (relative to its directory).
Scenario load_scenario_file(const std::string& path, std::span<const ExternalControllerType> extra = {});

/// A scenario given as YAML text; `filename` is the FILE of messages, model paths are relative to
/// `base_dir`.
Scenario load_scenario_string(const std::string& yaml, const std::string& filename = "<string>",
                              const std::string& base_dir = ".", std::span<const ExternalControllerType> extra = {});

/// The initial state of the plant's model: link spinors and hinge rates from initial_q and
/// initial_qdot, body poses and velocities along mechanics::spanning_tree (hinges closing loops
/// are left to the plant's reset, which makes every constraint consistent).
model::State initial_state(const Scenario& scenario);

}  // namespace dyadic::sim
