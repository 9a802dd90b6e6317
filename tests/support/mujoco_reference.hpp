// MuJoCo as an independent reference engine for our kinematics and dynamics (docs/mjcf.md,
// "The MuJoCo reference"): a sim::MujocoModel (the exported model compiled in
// MuJoCo, and the maps to our coordinates, src/dyadic/sim/mujoco_model.hpp) with one mjData, set
// from MuJoCo's own vectors, plus random MuJoCo states for the tests.
//
//  * set(qpos, qvel) puts MuJoCo's state and runs mj_forward; qpos/qvel are MuJoCo's vectors
//    (nq, nv): per pin/slide joint our phi' / s' and its rate (sign +1), per ball joint the
//    quaternion and the local angular velocity, per floating root its free or planar coordinates.
//  * state(), dof_accelerations(u), body_accelerations(): sim::MujocoModel's maps on that mjData.
#pragma once

#include <mujoco/mujoco.h>

#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dyadic/model/mjcf_export.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/mujoco_model.hpp"

namespace dyadic::testing {

using BodyAccelerations = sim::BodyAccelerations;

/// A sim::MujocoModel with one mjData of its own.
class MujocoReference : public sim::MujocoModel {
 public:
  /// Exports `model`, loads it in MuJoCo (sim::MujocoModel's exceptions). The state is qpos0 with
  /// zero velocity and zero controls.
  explicit MujocoReference(model::Model model, model::MjcfOptions options = {});
  ~MujocoReference();

  mjData* mj_data() const { return d_; }

  /// MuJoCo's state (sizes nq, nv), then mj_forward (with the controls last set).
  void set(const std::vector<double>& qpos, const std::vector<double>& qvel);
  std::vector<double> qpos() const;
  std::vector<double> qvel() const;
  std::vector<double> qpos0() const;  ///< MuJoCo's qpos0 (closed loops, floating roots' reference)

  /// Random MuJoCo coordinates around qpos0: pins uniform in qpos0 +- angle, slides (floating
  /// roots' too) in qpos0 +- length, both intersected with the joint range if limited; balls and
  /// free rotations uniform, free positions qpos0 +- length. Loops are not closed.
  std::vector<double> random_qpos(std::mt19937_64& rng, double angle = std::numbers::pi, double length = 1.0) const;
  /// Uniform in [-scale, scale] for every MuJoCo velocity coordinate.
  std::vector<double> random_qvel(std::mt19937_64& rng, double scale = 1.0) const;
  void set_random(std::mt19937_64& rng) { set(random_qpos(rng), random_qvel(rng)); }

  /// Our full redundant state of MuJoCo's current configuration and velocity.
  model::State state() const { return MujocoModel::state(d_); }
  /// Sets ctrl from our actuator vector u (size Model::actuators; every motor of actuator p gets
  /// u[p], clamped by MuJoCo to ctrlrange), runs mj_forward, returns our dof accelerations.
  std::vector<double> dof_accelerations(const std::vector<double>& u);
  /// Body accelerations of the current state and controls (after set() or dof_accelerations()).
  BodyAccelerations body_accelerations() { return MujocoModel::body_accelerations(d_); }

 private:
  mjData* d_ = nullptr;
};

}  // namespace dyadic::testing
