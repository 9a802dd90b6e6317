// Demanded Contact Forces (coordination level of the biped, section 6.2.2, (6.25)-(6.33), Tables
// 6.12, 6.13): a rough estimate of the contact forces that realise the demanded accelerations of
// the torso — all dynamics but the torso's disregarded, all masses at rest, no sliding — so the
// dynamical constraints can be told which forces the feet can transmit (Example 6.3).
//
// Demanded torso accelerations (6.28)-(6.30):
//   omegadot_d1_3 = 20 (0 - 2 atan(b1_3 / a1)) + 2 sqrt(20) (0 - omega1_3)
//   Xddot_d1_1    = limit_[-2,2](2 sqrt(5) (Xdot_d1_1 - Xdot1_1))      (Xdot_d1_1: the feed-forward velocity)
//   Xddot_d1_2    = 10 (X_d1_2 - X1_2) + 2 sqrt(10) (0 - Xdot1_2)
// Unknowns (6.31) z = [omegadot_d1_3, Xddot_d1_1, Xddot_d1_2, f^_d4_1, f^_d4_2, f^_d5_1, f^_d5_2,
// f^_d9_1, f^_d9_2, f^_d10_1, f^_d10_2]; rows (Table 6.12): z_1..3 = the demands above (1e-4),
// f^ = 0 (1e-4 (1 - TB_d_a2) + 1e-10), and with weight 1 the balances
//   sum_a f^_a2 (x_a - X1_1) + sum_a f^_a1 (X1_2 - y_a) + sum_{alpha>1} m_alpha g (X1_1 - X_alpha_1) - I1 omegadot_d1 = 0   (6.25)
//   sum_a f^_a1 - m1 Xddot_d1_1 = 0                                                    (6.26)
//   sum_a f^_a2 - M g - m1 Xddot_d1_2 = 0                                              (6.27)
// with (x_a, y_a) the contact point of hinge a (the text has s'_a2_1 and 0: its ground frame).
// Post-processing: the vertical forces of a foot's heel and ball share a deficit below 2 N and are
// kept in [2, 1600] N (6.33); the horizontal ones are clipped to the friction cone mu0 f_da2 (6.32;
// the OCR lost mu0). Weights for the dynamical constraints (Table 6.13):
//   d_omegadot3 = 1e-4 (CR CL (1 - SR)(1 - SL) + 1), d_xddot1 = 2e-5 (same + 1), d_xddot2 = 1e-5 (CR + CL + 1)
//   d_fa1 = interp{(-100,1e-10),(-50,1e-10),(0,1e-4),(50,1e-4)}(|f^_da1| - mu0 f^_da2)
//   d_fa2 = interp{(0,1e-4),(1,1e-4),(100,1e-8),(200,1e-10),(300,1e-10)}(f_da2)
//
// Inputs: `fuzzy`, `velocity demand` [1]; the estimate through a shared EstimateKinematics.
// Outputs: `torso demand` [3] (the realisable omegadot_d1_3, Xddot_d1_1, Xddot_d1_2), `torso weights`
// [3], `contact force demand` [8] (f_d4_1, f_d4_2, f_d5_1, ... f_d10_2), `contact force weights` [8].
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"

namespace dyadic::control {

struct ContactForcesOptions {
  double height = 1.19;  ///< [m] X_d1_2 of (6.30): the torso centre's demanded height (not given in the text)
  double mu0 = 0.5;      ///< friction coefficient of (6.32) (the model's, set by the builder)
  /// Our change: re-solve with every vertical force below min_normal TB_d_a2 held there, so the
  /// torso demands are realisable (false: the thesis' single solve, forces may pull).
  bool realisable = true;
  double min_normal = 2.0;  ///< [N] the floor of (6.33)
  /// Ours: [1/s^2] gain (1 - IS) k (x_support - x_com) added to (6.29), x_support the mean x of the
  /// contact points to keep (TB_d >= 0.5), x_com the whole robot's; 0 = the thesis' (6.29).
  double balance_gain = 5.0;
  bool balance_one_sided = true;  ///< ours: the balance term does not oppose a demanded velocity
  /// Ours (0: off), only while walking backwards (`backwards`): in the realisable re-solve the heel of
  /// a foot whose ball and heel are both kept is held at least at this share of the foot's load
  /// (the first solve's f^_ball_2 + f^_heel_2). Walking backwards the demands put the centre of
  /// pressure on the balls (the heels at 4 N), the ankle stands over the heel, and a heel lifted
  /// before any step (docs/biped.md).
  double backward_heel_share = 0.0;
  /// Ours: such a heel's vertical force is demanded of the dynamical constraints with at least this
  /// weight (Table 6.13's d_fa2 is about 3e-9 at 170 N: the plan lifted the heel regardless).
  double backward_heel_weight = 0.0;
  std::string fuzzy = "fuzzy", velocity = "velocity demand";
  std::string backwards = "backwards";  ///< [1] > 0.5: walking backwards (VelocityDemandOptions::backwards)
  std::string torso_demand = "torso demand", torso_weights = "torso weights";
  std::string force_demand = "contact force demand", force_weights = "contact force weights";
};

class DemandedContactForces final : public Node {
 public:
  DemandedContactForces(const model::Model& model, const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                        ContactForcesOptions options, std::string name = "demanded contact forces");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  std::optional<ImplicitInfo> implicit() const override { return lsq_.info(); }

  /// The subtask for a state, the fuzzy variables and the demanded velocity; writes the four outputs.
  /// `backwards`: walking backwards (backward_heel_share).
  void compute(const model::State& s, std::span<const double> fuzzy, double velocity, std::span<double> torso,
               std::span<double> torso_w, std::span<double> force, std::span<double> force_w,
               bool backwards);
  /// z of the last solve (11), before post-processing.
  std::span<const double> z() const { return lsq_.z(); }

 private:
  const model::Model& m_;
  BipedParts p_;  ///< indices only: copied, so the node needs nothing outside the graph
  std::shared_ptr<const EstimateKinematics> est_;
  ContactForcesOptions o_;
  LsqTask lsq_;
  /// Slots in A of the balances' entries: (6.25) on omegadot, on f^_a2 and f^_a1 per contact;
  /// (6.26) on f^_a1 and (6.27) on f^_a2 per contact; (6.26) on Xddot_d1_1, (6.27) on Xddot_d1_2.
  int moment_w_ = -1, slot_x_ = -1, slot_y_ = -1;
  std::array<int, 4> moment_fy_{}, moment_fx_{}, sum_fx_{}, sum_fy_{};
  SignalId fuzzy_, vel_, backwards_, td_, tw_, fd_, fw_;
};

}  // namespace dyadic::control
