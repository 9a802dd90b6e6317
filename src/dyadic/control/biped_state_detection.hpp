// State Detection (coordination level of the biped, section 6.2.2, Tables 6.8-6.10): the binary
// and fuzzy variables that describe the biped's situation, from the estimate, the contact switches
// (6.19) and the boundary flags TB_a2 of the previous cycle.
//
//   IS  "initialize step": interp{(0,0),(0.02,0),(0.02+,1),(0.03,1)}(x),
//       x = 2 (X1_1 + 0.18 Xdot1_1) - (X4_1 + X7_1) - sgn(Xdot1_1) |X4_1 - X7_1|        (Table 6.8)
//   RL  right foot farther from the torso: interp{(-0.1,0),(-0.05,0),(0.05,1),(0.1,1)}(|X1_1 - X4_1| - |X1_1 - X7_1|)
//   ER, EL  end of a step: interp{(0,0),(0.4,0),(0.6,1),(1,1)}(sgn(Xdot1_1) (X4_1 + 0.05 Xdot4_1 - X7_1 - 0.05 Xdot7_1)), EL mirrored
//   CR, CL  limit_[0,1](c_4 + c_5), limit_[0,1](c_9 + c_10);  ST  stumbling: interp{(-1.5,1),(-1,1),(-0.7,0),(0,0)}(Xdot1_2)
//   BP = limit_[0,1](2 - CR - CL)                                                     (Table 6.9)
//   SR_d = limit_[0,1]((IS RL + 1 - CR)(1 - ER) CL),  SL_d = limit_[0,1]((IS (1 - RL) + 1 - CL)(1 - EL) CR)
//   SR = limit_[0,1](SR_d + 1 - CR),  SL = limit_[0,1](SL_d + 1 - CL)
//   TB_d4_2 = limit_[0,1]((1 - SR) TB_4_2 + 10 TB_d4_2 ER (1 - TB_4_2) + c_4 c_5)      (Table 6.10)
//   TB_d5_2 = limit_[0,1]((1 - SR) TB_5_2 + 10 TB_d5_2 ER (1 - TB_5_2)), TB_d9_2, TB_d10_2 alike with SL, EL
// The OCR lost the absolute-value bars of IS and RL (read as above; Example 6.5 fixes RL's sign),
// writes limit_{0,1} for limit_[0,1], and Table 6.10 has TB_d on both sides: the right side is the
// previous cycle's value (feedback). X_alpha_1 is body alpha's centre, horizontal; bodies 4, 7
// are the feet.
// Ours (`rl_hysteresis` > 0): RL is binary, 1 once the right foot is farther than the left by more
// than the band, 0 once the left is, and unchanged inside the band (the right foot first from
// level feet). The thesis' fuzzy RL is 0.5 for level feet, so SR_d = SL_d = IS / 2: both feet are
// half released at once and a start from feet side by side falls (docs/biped.md).
// Ours (`is_hysteresis` > 0): once IS is 1 it stays 1 until its argument x falls below
// 0.02 - is_hysteresis. With the thesis' step at 0.02, IS flickered from cycle to cycle when the
// torso crept forward at a small demanded velocity, and each flicker gave up and took back the
// stepping heel (docs/biped.md).
// Ours (`heel_off_latch`): flat = 0 drops Table 6.10's c_4 c_5 (c_9 c_10) once the stepping foot's
// heel has left the ground while SR > 0.5, until its ball leaves too or SR falls: a heel that
// bounces back onto the ground would otherwise keep the ball again for a cycle, and each flicker
// switched the planned torques by 50-80 N m (the robot 1 % lighter than its model fell so).
// Ours (`toe_off` d > 0): in double support (BP = 0), while a velocity is demanded, the rear
// foot's heel is given up as the torso passes d ahead of it: TB_d5_2 = limit((1 - SR)(1 - (1 - BP)
// toe) TB_5_2 + ...), toe = interp{(d, 0), (d + 0.05, 1)}(sgn(v_d) (X1_1 - X4_1)) for the rear foot.
// The thesis lifts a heel only when a step is demanded or the plan lifts it; a robot heavier than
// its model kept its rear heel down, its rear leg straight, and stood in a wide stance.
// Ours (`is_mirrored`): while the demanded velocity is <= 0 or `backwards` is 1, and the torso
// moves backwards, IS's argument is -(2 (X1_1 + 0.18 Xdot1_1) - (X4_1 + X7_1)) - |X4_1 - X7_1|: a step once the capture
// point passes behind the rear foot. Table 6.8's form for Xdot1_1 < 0 is positive as soon as the
// capture point is ahead of the rear foot, so a robot that had stopped and rocked back by a few
// cm/s was made to step (and fell, 4 of 5 stopping ramps). With a forward demand it is the thesis'.
// Ours (`backward_start` s, `backward_end` e, only while `backwards` is 1 and the torso moves
// backwards): IS's mirrored argument gains 2 s (a step once the capture point passes s ahead
// of the rear foot's centre) and ER's, EL's arguments gain e (the step ends e earlier). The ankle
// stands over the heel, 0.1 m behind the foot's centre, so a backward single support has no foot
// behind the ankle to brake on: it must start earlier and be shorter than a forward one.
//
// Inputs: the contact switches [model's contacts], the boundary flags [bounded dofs] (TB_a2 at
// the contacts' normal dofs), its own output (previous cycle), the velocity demand [1] (its sign
// for toe_off and is_mirrored), `backwards` [1]; the estimate through a shared
// EstimateKinematics. Outputs: `fuzzy` [fuzzy::count], `contacts kept` [4].
#pragma once

#include <array>
#include <memory>
#include <string>

#include "dyadic/control/biped_parts.hpp"
#include "dyadic/control/estimate_kinematics.hpp"
#include "dyadic/control/node.hpp"
#include "dyadic/control/weights.hpp"

namespace dyadic::control {

/// Indices into the `fuzzy` signal.
namespace fuzzy {
enum : int { IS, RL, ER, EL, CR, CL, ST, BP, SR_d, SL_d, SR, SL, TB_d4, TB_d5, TB_d9, TB_d10, count };
const char* name(int i);
}  // namespace fuzzy

struct StateDetectionOptions {
  std::string contact = "meas.contact", boundary_active = "boundary active", output = "fuzzy";
  std::string kept = "contacts kept";  ///< [4] TB_d4_2 ... TB_d10_2 alone, for the boundary test
  int boundary_width = 0;             ///< width of the boundary flags' signal
  std::array<int, 4> tb_index{};      ///< where TB_a2 of ball_r, heel_r, ball_l, heel_l sit in it
  double rl_hysteresis = 0.02;        ///< [m] binary RL with this band; 0: the thesis' fuzzy RL
  double is_hysteresis = 0.0;         ///< IS's band below its step at x = 0.02; 0: the thesis' IS
  bool heel_off_latch = true;         ///< a stepping heel that left once does not re-keep its ball
  double toe_off = 0.0;               ///< [m] the rear heel is given up this far behind the torso; 0: off
  bool is_mirrored = false;           ///< at a demand <= 0 moving backwards, IS steps once the capture point passes the rear foot
  double backward_start = 0.0;        ///< [m] walking backwards (`backwards`), a step called this much earlier
  double backward_end = 0.0;          ///< [m] walking backwards (`backwards`), a step ended this much earlier
  std::string velocity = "velocity demand";  ///< [1] its sign is the walking direction (toe_off, is_mirrored)
  std::string backwards = "backwards";  ///< [1] > 0.5: walking backwards (VelocityDemandOptions::backwards)
};

/// Our additions to Tables 6.8-6.10, as compute() takes them (each neutral by default).
struct StateDetectionAdditions {
  double rl = -1.0;                      ///< >= 0 replaces Table 6.8's RL (the hysteresis decision)
  double is_band = 0.0;                  ///< is_hysteresis
  bool is_prev = false;                  ///< the previous cycle's IS > 0.5
  std::array<double, 2> flat{1.0, 1.0};  ///< per foot: 0 drops Table 6.10's c_4 c_5 (heel_off_latch)
  std::array<double, 2> toe{0.0, 0.0};   ///< per foot: in double support, how far its heel is given up (toe_off)
  bool is_mirrored = false;              ///< IS for Xdot1_1 < 0 mirrors the forward one (is_mirrored)
  double backward_start = 0.0, backward_end = 0.0;  ///< for Xdot1_1 < 0 (backward_start, backward_end)
};

class StateDetection final : public Node {
 public:
  StateDetection(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                 StateDetectionOptions options, std::string name = "state detection");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override { right_ = true, heel_left_ = {}; }

  using Ours = StateDetectionAdditions;
  /// Tables 6.8-6.10 as a pure function (tested on constructed cases): x1, v1 torso x and xdot,
  /// v1y torso ydot, x4, v4, x7, v7 the feet's x and xdot, c = switches of ball_r, heel_r, ball_l,
  /// heel_l, tb = TB_a2 of the same, tb_d_prev = last cycle's TB_d; writes out[fuzzy::count].
  static void compute(double x1, double v1, double v1y, double x4, double v4, double x7, double v7,
                      const std::array<double, 4>& c, const std::array<double, 4>& tb,
                      const std::array<double, 4>& tb_d_prev, std::span<double> out, const Ours& ours = {});
  /// Ours (toe_off): per foot, how far its heel is given up in double support: 0 for the front
  /// foot and at v_d = 0, else interp{(d, 0), (d + 0.05, 1)}(sgn(v_d) (X1_1 - X_foot_1)).
  static std::array<double, 2> toe_off(double x1, double x4, double x7, double v_d, double d);

 private:
  BipedParts p_;  ///< indices only: copied, so the node needs nothing outside the graph
  std::shared_ptr<const EstimateKinematics> est_;
  StateDetectionOptions o_;
  bool right_ = true;
  std::array<bool, 2> heel_left_{};  ///< per foot: its heel left during this step demand
  SignalId contact_, tb_, out_, kept_, vel_, backwards_;
};

}  // namespace dyadic::control
