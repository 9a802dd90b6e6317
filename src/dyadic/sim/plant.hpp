// The controlled system as the sampled-data loop sees it: a Plant is advanced from sampling
// instant to sampling instant with its inputs held (zero-order hold). Two implementations: the
// native plant (native_plant.hpp: the model's own constraint tasks, Kutta-Merson, rigid
// unilateral constraints) and MuJoCo (mujoco_plant.hpp: the exported MJCF).
//
// The state is always reported in our redundant coordinates (model::State), whatever the backend
// integrates, so measurements, controllers and outputs are backend-independent.
#pragma once

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dyadic/model/model.hpp"

namespace dyadic::sim {

/// An external push on a body (scenario `disturbances`): an impulse at t, or a constant force over
/// [t, t + duration).
struct Disturbance {
  enum class Kind { impulse, force };
  double t = 0.0;           ///< [s]
  int body = 1;             ///< Model::bodies index (>= 1)
  Kind kind = Kind::impulse;
  ga::Vec3 value;           ///< impulse [N s] or force [N], world frame, at the centre of mass
  double duration = 0.0;    ///< force: [s] > 0; impulse: 0
};

/// For the plants' set_external_force and apply_impulse: throws std::invalid_argument ("WHO: ...")
/// unless `body` is a moving body of `model` and `v` is finite.
inline void check_disturbance(const model::Model& model, int body, const ga::Vec3& v, const std::string& who) {
  if (body < 1 || body > model.num_bodies()) throw std::invalid_argument(who + ": no body " + std::to_string(body));
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) throw std::invalid_argument(who + ": not finite");
}

/// Something discrete that happened inside an advance: a dof reached or left a bound or contact,
/// a contact started or stopped sliding, an impact.
struct PlantEvent {
  double t = 0.0;
  int dof = -1;          ///< Model::dofs index
  std::string what;      ///< "bound reached", "bound released", "stick", "slip", "impact", ...
  double value = 0.0;    ///< e.g. the impact's approach velocity or the releasing force
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual const model::Model& model() const = 0;
  virtual const char* name() const = 0;

  /// Starts at `state` (hinge coordinates authoritative; the plant makes the body coordinates and
  /// all velocities consistent with every constraint) at time t.
  virtual void reset(const model::State& state, double t = 0.0) = 0;
  /// Actuator inputs (Model::actuators order), held until the next call. The caller clips them.
  virtual void set_input(std::span<const double> u) = 0;
  /// Integrates to t_end exactly (events inside are located, handled and recorded).
  virtual void advance(double t_end) = 0;
  /// Disturbances (docs/scenario-format.md, "disturbances"; the run loop schedules them, splitting
  /// advance() at their times). `body`: Model::bodies index >= 1; vectors in the world frame
  /// (planar: x, y); both act at the body's centre of mass. Throw std::invalid_argument for a bad
  /// body or a non-finite vector.
  /// A force held, like the inputs, until the next call for the body; zero after reset().
  virtual void set_external_force(int body, const ga::Vec3& force) = 0;
  /// An impulse [N s] at time(): the body's momentum jumps by it, less what the constraints take.
  virtual void apply_impulse(int body, const ga::Vec3& impulse) = 0;

  virtual double time() const = 0;
  virtual const model::State& state() const = 0;
  /// Force (translational dofs) or torque (rotational dofs) the joint transmits along each dof at
  /// the current state (Model::dofs order): the constraint force of a held dof, else actuator +
  /// passive force.
  virtual std::span<const double> dof_forces() const = 0;
  /// Per dof: 1 while held at a bound or in contact, else 0.
  virtual std::span<const char> dof_held() const = 0;
  /// Events since the last call, then cleared.
  virtual std::vector<PlantEvent> take_events() = 0;
  /// Kinetic + gravitational potential energy (+ spring energy) of the current state [J].
  virtual double energy() const = 0;
  /// The simulator's warnings so far, by kind (MuJoCo's instability, bad qacc, ...); none by default.
  virtual std::vector<std::pair<std::string, long>> warning_counts() const { return {}; }
};

}  // namespace dyadic::sim
