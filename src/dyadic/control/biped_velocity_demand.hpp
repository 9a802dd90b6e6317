// Demanded Velocity (coordination level of the biped, section 6.2.2): the feed-forward signal
// Xdot_d1_1 of (6.29), the scenario's demand v_d(t) (piecewise linear in t).
//
// Ours (`mean_gain` > 0): the demand handed on is corrected by the error of the mean velocity,
//   vbar += (T / tau) (Xdot1_1 - vbar)                       (a low-pass over about a step)
//   c    += T k (v_d - vbar),   c clipped to +-max_fraction |v_d|
//   Xdot_d1_1 = v_d + c.
// (6.29) draws the torso's velocity to the demand only while the support can brake it; in single
// support the torso gains speed as an inverted pendulum, so the velocity's minimum in each step is
// at the demand and its mean 25-40 % above (docs/biped.md). The correction makes the mean velocity,
// not the minimum, the demand's. With v_d = 0 the clip makes it 0: standing is the thesis'.
//
// Ours (`backwards`, one place for the nodes that walk backwards differently): 1 while v_d < 0,
// and also while the torso's velocity, low-passed with backward_tau, is below backward_below —
// so a robot still walking backwards under a demand that has turned forwards (or pushed
// backwards) keeps stepping as a backward walker until it has turned (docs/biped.md, "Stopping
// and walking backwards"); else 0.
//
// Inputs: `time`, the estimate through a shared EstimateKinematics. Outputs: `velocity demand` [1],
// `backwards` [1].
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"
#include "dyadic/control/weights.hpp"

namespace dyadic::control {

struct VelocityDemandOptions {
  std::string time = "time", output = "velocity demand";
  std::vector<std::pair<double, double>> velocity{{0.0, 0.5}};  ///< (t, v_d) points [s, m/s]
  double period = 0.01;        ///< [s] T
  double mean_gain = 0.0;      ///< [1/s] k (0: the thesis' feed-forward v_d alone)
  double mean_tau = 1.0;       ///< [s] tau of the mean velocity's low-pass
  double max_fraction = 0.6;   ///< |c| <= max_fraction |v_d|
  std::string backwards = "backwards";  ///< the output [1]: 1 while walking backwards
  /// [m/s] the low-passed torso velocity below which the robot walks backwards under any demand;
  /// -inf: only a demand < 0 makes it walk backwards.
  double backward_below = -0.05;
  double backward_tau = 0.3;   ///< [s] tau of that low-pass
};

class VelocityDemand final : public Node {
 public:
  VelocityDemand(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate, VelocityDemandOptions options,
                 std::string name = "demanded velocity");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override { mean_ = correction_ = moving_ = 0.0; }

 private:
  int torso_;
  std::shared_ptr<const EstimateKinematics> est_;
  VelocityDemandOptions o_;
  Interp demand_;
  double mean_ = 0.0, correction_ = 0.0, moving_ = 0.0;
  SignalId time_, out_, backwards_;
};

}  // namespace dyadic::control
