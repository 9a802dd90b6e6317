// The measurement model of the sampled-data loop (thesis 6.1.1, 6.19; docs/scenario-format.md):
// what the controller sees of the plant at a sampling instant.
//
//  * q of a dof: a pin's angle phi = 2 atan2(b', a') of its link spinor S' = a' + i b' axis,
//    unwrapped continuously over the samples (the change between two samples is taken in
//    [-pi, pi], so a pin may turn less than half a revolution per sampling period); a slide's s'
//    [m]; a ball dof's component of the rotation vector phi n of its link spinor (a' >= 0, not
//    unwrapped);
//  * qdot of a dof: theta' (rotations) or sdot' (slides), the state's hinge rates;
//  * contact switches (6.19): one per contact normal dof of the model (Model::dofs order), 1 if
//    s' <= lower + contact_tolerance (the contact surface is the dof's lower bound, 0 unless the
//    model says otherwise; raised by h(x) under the contact point on a ground profile, a switch on
//    the foot that touches the real ground) or if the plant reports the dof held, else 0; with
//    contact_debounce_on (_off) n > 1 a switch turns on (off) only after n consecutive samples
//    have read the other way (the first sample after a reset is taken as read);
//  * noise: q and qdot of every measured dof get independent Gaussian noise N(0, sigma^2) with the
//    dof's own sigmas, drawn from a std::mt19937_64 seeded by the scenario. The draws happen for
//    every measured dof in order (q, then qdot), whatever its sigma, so changing one sigma does not
//    change the noise of the others. Contact switches are exact.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "dyadic/mechanics/bounds.hpp"
#include "dyadic/model/ground.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/controller.hpp"

namespace dyadic::sim {

/// The coordinate of dof `d` in `state` as defined above, without unwrapping: a pin's angle in
/// (-2 pi, 2 pi] (both signs of the spinor give angles 2 pi apart).
double dof_coordinate(const model::Model& model, const model::State& state, int d);
/// theta' or sdot' of dof `d` (mechanics/bounds.hpp).
using mechanics::dof_rate;
/// The inverse of both: the link spinors, slides s' and hinge rates (theta', sdot') of `state`
/// from each dof's coordinate `q` and rate `qdot` (Model::dofs order, as above). The bodies' poses
/// and velocities are left as they are (mechanics::complete_state makes them). Allocates nothing.
void set_dof_values(const model::Model& model, std::span<const double> q, std::span<const double> qdot,
                    model::State& state);

/// The coordinates and rates of every dof (Model::dofs order), pins unwrapped over the updates.
class DofTracker {
 public:
  explicit DofTracker(const model::Model& model);

  /// Starts at `state`. A pin's angle starts at the value of phi + 2 pi n nearest to hint[d] if
  /// `hint` (one value per dof) is given, else in [-pi, pi].
  void reset(const model::State& state, std::span<const double> hint = {});
  /// Moves on to the next sample's state.
  void update(const model::State& state);

  std::span<const double> q() const { return q_; }       ///< per dof
  std::span<const double> qdot() const { return qdot_; } ///< per dof

 private:
  const model::Model& model_;
  std::vector<double> q_, qdot_;
  std::vector<char> unwrap_;  ///< per dof: a pin
};

struct SensorOptions {
  std::vector<int> dofs;           ///< measured dofs (Model::dofs indices), the order of Measurement::q
  std::vector<double> sigma_q;     ///< per measured dof, >= 0 [rad or m]; empty: all 0
  std::vector<double> sigma_qdot;  ///< per measured dof, >= 0 [rad/s or m/s]; empty: all 0
  std::uint64_t seed = 1;          ///< of the noise generator
  double contact_tolerance = 1e-9; ///< [m] a contact normal dof this close to its surface is "in contact"
  /// A switch turns on only when its contact has read touching at `contact_debounce_on`
  /// consecutive samples, and off only when it has read free at `contact_debounce_off` (1: every
  /// sample as read). A soft plant's contacts chatter (MuJoCo's loaded foot leaves the ground by
  /// micrometres every other sample, a landing ball bounces off between samples): a release
  /// debounced and a touch taken at once sees neither as a lift-off.
  int contact_debounce_on = 1;
  int contact_debounce_off = 1;
  /// The ground profile the contacts touch (scenario `ground:`; flat by default). Only the
  /// switches use it: the measured q and qdot are the hinge coordinates, whatever the ground.
  model::GroundProfile ground{};
};

class Sensors {
 public:
  /// Throws std::invalid_argument on a dof index out of range or sigmas of the wrong length or < 0.
  Sensors(const model::Model& model, SensorOptions options);

  /// Starts at `state` (see DofTracker::reset) and re-seeds the noise generator: a reset sensor
  /// produces the same noise sequence again.
  void reset(const model::State& state, std::span<const double> hint = {});
  /// The measurement at time t of `state`, whose held flags (Plant::dof_held, per dof; may be empty)
  /// the plant reports. Call once per sample, in time order (it advances the unwrapping and the
  /// noise). The reference stays valid until the next call.
  const Measurement& measure(double t, const model::State& state, std::span<const char> held);

  const SensorOptions& options() const { return options_; }
  /// The contact normal dofs, the order of Measurement::contact.
  const std::vector<int>& contact_dofs() const { return contact_dofs_; }
  /// The true (noise-free) coordinates and rates of every dof at the last measurement.
  const DofTracker& truth() const { return truth_; }

 private:
  const model::Model& model_;
  SensorOptions options_;
  std::vector<int> contact_dofs_;
  std::vector<double> contact_x_offset_;  ///< per contact on a non-flat ground: x of s'_t = 0
  std::vector<int> contact_tangent_;      ///< per contact on a non-flat ground: its tangential dof
  DofTracker truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Measurement y_;
  std::vector<int> other_;  ///< per contact: consecutive samples that read against the switch
  bool first_ = true;       ///< the next measurement is the first after a reset
};

}  // namespace dyadic::sim
