// The biped controller of section 6.2.2: its coordination nodes against the thesis' Examples
// 6.5-6.8 and hand-computed cases, the contact states of Table 6.16 on constructed states, the
// estimate of the information processing level, and the standing biped in closed loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <any>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "dyadic/control/biped_contact_forces.hpp"
#include "dyadic/control/biped_controller.hpp"
#include "dyadic/control/biped_demanded_accelerations.hpp"
#include "dyadic/control/biped_feet_coordination.hpp"
#include "dyadic/control/biped_state_detection.hpp"
#include "dyadic/control/biped_velocity_demand.hpp"
#include "dyadic/control/boundary_test.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/model_signals.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace {

using namespace dyadic;
namespace fz = control::fuzzy;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

model::Model biped() { return model::load_model_file(kExamples + "/biped/biped.yaml"); }

std::array<double, fz::count> detect(double x1, double v1, double x4, double x7, std::array<double, 4> c,
                                     std::array<double, 4> tb = {1, 1, 1, 1}, std::array<double, 4> tbd = {1, 1, 1, 1},
                                     double rl = -1.0, double v1y = 0.0) {
  std::array<double, fz::count> out{};
  control::StateDetection::compute(x1, v1, v1y, x4, 0.0, x7, 0.0, c, tb, tbd, out, {.rl = rl});
  return out;
}

// ---- State Detection (Tables 6.8-6.10)

TEST(BipedStateDetection, Example65RightFootFartherGivesRlOne) {
  // Right foot 0.06 m farther from the torso than the left: RL = 1.
  EXPECT_DOUBLE_EQ(detect(0.0, 0.0, -0.36, 0.30, {1, 1, 1, 1})[fz::RL], 1.0);
  // Left foot 0.025 m farther: RL = 0.25 (the example's "-0.25" lost nothing but the sign's reading:
  // interp from (-0.05, 0) to (0.05, 1) at x = -0.025).
  EXPECT_NEAR(detect(0.0, 0.0, -0.2, 0.225, {1, 1, 1, 1})[fz::RL], 0.25, 1e-12);
}

TEST(BipedStateDetection, IsStepsWhenTheCapturePointPassesTheFrontFoot) {
  // Walking forward (v1 = 0.5): x = 2 (X1 + 0.09) - (X4 + X7) - |X4 - X7| = 2 (X1 + 0.09 - front foot).
  EXPECT_EQ(detect(0.0, 0.5, -0.2, 0.08, {1, 1, 1, 1})[fz::IS], 0.0);   // x = 0.02: still stable
  EXPECT_EQ(detect(0.0, 0.5, -0.2, 0.079, {1, 1, 1, 1})[fz::IS], 1.0);  // x = 0.022: step
  EXPECT_EQ(detect(0.0, 0.0, 0.0, 0.0, {1, 1, 1, 1})[fz::IS], 0.0);     // standing over both feet
}

TEST(BipedStateDetection, IsHysteresisHoldsAStepOnceBegun) {
  // is_hysteresis (ours): x = 0.016 (front foot at 0.082) is below the thesis' step; IS is 0 there
  // unless it was 1 in the previous cycle and the band is 0.02; at x = -0.002 it is 0 again.
  std::array<double, fz::count> out{};
  const std::array<double, 4> on{1, 1, 1, 1};
  const auto is = [&](double x7, double band, bool prev) {
    control::StateDetection::compute(0.0, 0.5, 0.0, -0.2, 0.0, x7, 0.0, on, on, on, out, {.is_band = band, .is_prev = prev});
    return out[fz::IS];
  };
  EXPECT_EQ(is(0.082, 0.0, true), 0.0);    // the thesis' IS
  EXPECT_EQ(is(0.082, 0.02, false), 0.0);  // not yet stepping
  EXPECT_EQ(is(0.082, 0.02, true), 1.0);   // stepping: held
  EXPECT_EQ(is(0.091, 0.02, true), 0.0);   // x = -0.002: below the band
}

TEST(BipedStateDetection, Example66RightStepNeedsInstabilityAndTheLeftFootDown) {
  // Unstable, right foot farther (RL = 1), not at the end of a step, left foot down: SR_d = 1, SL_d = 0.
  auto f = detect(0.3, 0.5, -0.3, 0.0, {1, 1, 1, 1});
  EXPECT_EQ(f[fz::IS], 1.0);
  EXPECT_EQ(f[fz::RL], 1.0);
  EXPECT_EQ(f[fz::SR_d], 1.0);
  EXPECT_EQ(f[fz::SL_d], 0.0);
  EXPECT_EQ(f[fz::BP], 0.0);
  // The left foot in the air: no right step (CL = 0), and the left one goes on (SL = 1).
  f = detect(0.3, 0.5, -0.3, 0.0, {1, 1, 0, 0});
  EXPECT_EQ(f[fz::SR_d], 0.0);
  EXPECT_EQ(f[fz::SL], 1.0);
  EXPECT_EQ(f[fz::BP], 1.0);
  // The right foot in the air and not yet far enough ahead: its step goes on (1 - CR = 1).
  f = detect(0.3, 0.5, 0.1, 0.0, {0, 0, 1, 1});
  EXPECT_EQ(f[fz::SR_d], 1.0);
  // ... and ends once it is 0.6 m ahead of the left (ER = 1).
  f = detect(0.3, 0.5, 0.65, 0.0, {0, 0, 1, 1});
  EXPECT_EQ(f[fz::ER], 1.0);
  EXPECT_EQ(f[fz::SR_d], 0.0);
}

TEST(BipedStateDetection, Example67HeelContactKeptAtTheEndOfAStep) {
  // Heel on the ground (TB_5 = 1), no step: TB_d5 = TB_5 = 1.
  EXPECT_EQ(detect(0.0, 0.0, 0.0, 0.0, {1, 1, 1, 1})[fz::TB_d5], 1.0);
  // A right step (SR = 1): the heel's demanded contact goes to 0.
  EXPECT_EQ(detect(0.3, 0.5, -0.3, 0.0, {1, 1, 1, 1})[fz::TB_d5], 0.0);
  // End of a step (ER = 0.15 > 0.1), the heel lost by an impact (TB_5 = 0) but demanded before:
  // still demanded, 10 * 1 * 0.15 >= 1.
  const auto f = detect(0.25, 0.5, 0.43, 0.0, {0, 1, 1, 1}, {0, 0, 1, 1}, {1, 1, 1, 1});
  EXPECT_NEAR(f[fz::ER], 0.15, 1e-12);
  EXPECT_EQ(f[fz::TB_d5], 1.0);
}

TEST(BipedStateDetection, AStepHeelThatLeftOnceNoLongerKeepsItsBall) {
  // A right step (SR = 1) with the right foot flat: Table 6.10's c_4 c_5 keeps the ball demanded.
  // Once the latch (ours, heel_off_latch) has seen the heel leave, flat = 0 drops that term, so a
  // heel that touches again does not take the ball back; the left foot's term is untouched.
  std::array<double, fz::count> out{};
  const std::array<double, 4> on{1, 1, 1, 1};
  control::StateDetection::compute(0.3, 0.5, 0.0, -0.3, 0.0, 0.0, 0.0, on, on, on, out, {.rl = 1.0});
  ASSERT_EQ(out[fz::SR], 1.0);
  EXPECT_EQ(out[fz::TB_d4], 1.0);
  control::StateDetection::compute(0.3, 0.5, 0.0, -0.3, 0.0, 0.0, 0.0, on, on, on, out, {.rl = 1.0, .flat = {0.0, 1.0}});
  EXPECT_EQ(out[fz::TB_d4], 0.0);
  EXPECT_EQ(out[fz::TB_d9], 1.0);
}

TEST(BipedStateDetection, TheRearHeelIsGivenUpInDoubleSupportOnceTheTorsoHasPassedIt) {
  // toe_off (ours), d = 0.25: walking forward, the left foot 0.31 m behind the torso, the right
  // 0.3 m ahead: the left heel is given up fully, the right not; at 0.275 m behind, half; at a
  // demand of 0 neither; walking backwards the roles swap.
  using SD = control::StateDetection;
  EXPECT_EQ(SD::toe_off(0.0, 0.3, -0.31, 0.5, 0.25)[1], 1.0);
  EXPECT_EQ(SD::toe_off(0.0, 0.3, -0.3, 0.5, 0.25)[0], 0.0);
  EXPECT_NEAR(SD::toe_off(0.0, 0.3, -0.275, 0.5, 0.25)[1], 0.5, 1e-12);
  EXPECT_EQ(SD::toe_off(0.0, 0.3, -0.3, 0.0, 0.25)[1], 0.0);
  EXPECT_EQ(SD::toe_off(0.0, 0.31, -0.3, -0.5, 0.25)[0], 1.0);
  EXPECT_EQ(SD::toe_off(0.0, 0.3, -0.3, -0.5, 0.25)[1], 0.0);
  // In Table 6.10: with both feet down (BP = 0) and no step (SR = SL = 0) the left heel's TB_d10
  // follows 1 - toe; with the right foot in the air (BP = 1) the toe-off does not act.
  std::array<double, fz::count> out{};
  const std::array<double, 4> on{1, 1, 1, 1};
  SD::compute(0.0, 0.0, 0.0, 0.3, 0.0, -0.3, 0.0, on, on, on, out, {.toe = {0.0, 0.5}});
  ASSERT_EQ(out[fz::BP], 0.0);
  ASSERT_EQ(out[fz::SL], 0.0);
  EXPECT_DOUBLE_EQ(out[fz::TB_d10], 0.5);
  EXPECT_EQ(out[fz::TB_d5], 1.0);
  SD::compute(0.0, 0.0, 0.0, 0.3, 0.0, -0.3, 0.0, {0, 0, 1, 1}, {0, 0, 1, 1}, on, out, {.toe = {0.0, 1.0}});
  ASSERT_EQ(out[fz::BP], 1.0);
  EXPECT_EQ(out[fz::TB_d10], 1.0);
}

TEST(BipedStateDetection, MovingBackwardsAMirroredIsStepsOnlyBehindTheRearFoot) {
  // Feet at -0.3 and +0.24, the torso between them rocking back at 0.05 m/s: Table 6.8's IS for
  // Xdot1_1 < 0 is x = 2 (X1 + 0.18 Xdot1) - (X4 + X7) + |X4 - X7| = 0.462 > 0.02: a step. The
  // mirrored IS (ours, is_mirrored) is -(2 (X1 + 0.18 Xdot1) - (X4 + X7)) - |X4 - X7| = -0.462: no
  // step; with the capture point 0.05 m behind the rear foot it steps.
  std::array<double, fz::count> out{};
  const std::array<double, 4> on{1, 1, 1, 1};
  control::StateDetection::compute(0.0, -0.05, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out);
  EXPECT_EQ(out[fz::IS], 1.0);
  control::StateDetection::compute(0.0, -0.05, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out, {.is_mirrored = true});
  EXPECT_EQ(out[fz::IS], 0.0);
  control::StateDetection::compute(-0.281, -0.05, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out, {.is_mirrored = true});
  EXPECT_EQ(out[fz::IS], 1.0);
  // Moving forward the mirrored reading changes nothing.
  for (double x1 : {-0.1, 0.2, 0.3}) {
    control::StateDetection::compute(x1, 0.5, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out);
    const double thesis = out[fz::IS];
    control::StateDetection::compute(x1, 0.5, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out, {.is_mirrored = true});
    EXPECT_EQ(out[fz::IS], thesis) << x1;
  }
}

TEST(BipedStateDetection, BackwardsAStepIsCalledAndEndedEarlier) {
  // The front foot at 0.3, the rear one at -0.24, the torso at -0.2 moving back at 0.05 m/s: the
  // mirrored IS's argument is -(2 (-0.2 - 0.009) - 0.06) - 0.54 = -0.062 (no step); with
  // backward_start 0.05 it gains 0.1 and is 0.038 > 0.02 (a step once the capture point passes
  // 0.04 m ahead of the rear foot's centre).
  std::array<double, fz::count> out{};
  const std::array<double, 4> on{1, 1, 1, 1};
  control::StateDetection::compute(-0.2, -0.05, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out, {.is_mirrored = true});
  EXPECT_EQ(out[fz::IS], 0.0);
  control::StateDetection::compute(-0.2, -0.05, 0.0, 0.3, 0.0, -0.24, 0.0, on, on, on, out,
                                   {.is_mirrored = true, .backward_start = 0.05});
  EXPECT_EQ(out[fz::IS], 1.0);
  // The right foot 0.5 m behind the left: Table 6.8's ER = interp{(0.4, 0), (0.6, 1)}(0.5) = 0.5;
  // with backward_end 0.05 its argument is 0.55, ER = 0.75. Moving forward nothing changes.
  control::StateDetection::compute(-0.2, -0.3, 0.0, -0.5, 0.0, 0.0, 0.0, on, on, on, out, {.is_mirrored = true});
  EXPECT_DOUBLE_EQ(out[fz::ER], 0.5);
  control::StateDetection::compute(-0.2, -0.3, 0.0, -0.5, 0.0, 0.0, 0.0, on, on, on, out,
                                   {.is_mirrored = true, .backward_start = 0.05, .backward_end = 0.05});
  EXPECT_DOUBLE_EQ(out[fz::ER], 0.75);
  control::StateDetection::compute(-0.2, 0.3, 0.0, 0.5, 0.0, 0.0, 0.0, on, on, on, out, {.backward_start = 0.05, .backward_end = 0.05});
  EXPECT_DOUBLE_EQ(out[fz::ER], 0.5);
}

TEST(BipedStateDetection, StumblingFromTheTorsoFallingSpeed) {
  EXPECT_EQ(detect(0, 0, 0, 0, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, -1, -0.5)[fz::ST], 0.0);
  EXPECT_NEAR(detect(0, 0, 0, 0, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, -1, -0.85)[fz::ST], 0.5, 1e-12);
  EXPECT_EQ(detect(0, 0, 0, 0, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, -1, -1.2)[fz::ST], 1.0);
}

TEST(BipedStateDetection, LevelFeetHalveBothStepsUnlessRlIsDecided) {
  // The thesis' fuzzy RL for level feet is 0.5: both feet half released (docs/biped.md).
  auto f = detect(0.3, 0.5, 0.0, 0.0, {1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(f[fz::SR_d], 0.5);
  EXPECT_DOUBLE_EQ(f[fz::SL_d], 0.5);
  // Ours decides (RL = 1): one step at a time.
  f = detect(0.3, 0.5, 0.0, 0.0, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, 1.0);
  EXPECT_EQ(f[fz::SR_d], 1.0);
  EXPECT_EQ(f[fz::SL_d], 0.0);
}

// ---- Feet Coordination (Table 6.11)

struct FeetFixture {
  model::Model m = biped();
  control::BipedParts parts{m};
  std::shared_ptr<control::EstimateKinematics> est = std::make_shared<control::EstimateKinematics>(m);
  control::FeetCoordination feet{parts, est, {}};
};

TEST(BipedFeetCoordination, Example68StepStartsByLiftingAndThenGuidesTheFoot) {
  FeetFixture f;
  std::array<double, fz::count> fuzzy{};
  std::array<double, 6> z{};
  // Both feet down (BP = 0), right step demanded (SR_d = 1), no stumbling: rule 2 off, rule 9 on.
  fuzzy[fz::SR_d] = 1.0;
  f.feet.solve(0.1, 0.5, -0.2, 0.3, fuzzy, z);
  EXPECT_NEAR(z[0], -0.2, 1e-12);   // rule 1: the right foot stays where it is
  EXPECT_NEAR(z[1], 0.14, 1e-12);   // rule 9: lifted to 0.14
  EXPECT_NEAR(z[2], 0.3, 1e-12);    // rule 3
  EXPECT_NEAR(z[3], -0.02, 1e-12);  // rule 4: the left foot pressed down
  EXPECT_NEAR(z[4], 0.0, 1e-12);
  // The right foot off the ground (BP = 1): rules 1, 5 off, 7, 8 on; the left foot stays (rule 3),
  // so the right is placed at 2 (X1 + 0.8 Xdot1) - X_d7_1 and moves at 2 Xdot1 - Xdot_d7_1.
  fuzzy[fz::BP] = 1.0;
  f.feet.solve(0.1, 0.5, -0.2, 0.3, fuzzy, z);
  EXPECT_NEAR(z[2], 0.3, 1e-9);
  EXPECT_NEAR(z[0], 2.0 * (0.1 + 0.8 * 0.5) - 0.3, 1e-9);
  EXPECT_NEAR(z[4], 2.0 * 0.5, 1e-9);
  EXPECT_NEAR(z[5], 0.0, 1e-9);
  // Stumbling (ST = 1): the step height rule is off, the foot is put down again.
  fuzzy[fz::ST] = 1.0;
  f.feet.solve(0.1, 0.5, -0.2, 0.3, fuzzy, z);
  EXPECT_NEAR(z[1], -0.02, 1e-12);
}

TEST(BipedFeetCoordination, WalkingBackwardsRuleSevenLeadsByTheBackwardLead) {
  // Ours (backward_lead): while the demanded velocity is < 0, rule 7 places the stepping foot at
  // 2 (X1 + 1.0 Xdot1) - X_d7_1 instead of 2 (X1 + 0.8 Xdot1) - X_d7_1; rule 8 is unchanged.
  model::Model m = biped();
  control::BipedParts parts{m};
  auto est = std::make_shared<control::EstimateKinematics>(m);
  control::FeetCoordination feet{parts, est, {.backward_lead = 1.0}};
  std::array<double, fz::count> fuzzy{};
  fuzzy[fz::SR_d] = fuzzy[fz::BP] = 1.0;  // the right foot in the air, a right step
  std::array<double, 6> z{};
  feet.solve(0.1, -0.4, 0.2, -0.1, fuzzy, z, true);
  EXPECT_NEAR(z[2], -0.1, 1e-9);
  EXPECT_NEAR(z[0], 2.0 * (0.1 - 1.0 * 0.4) + 0.1, 1e-9);  // -0.5: 0.6 m behind the torso
  EXPECT_NEAR(z[4], 2.0 * -0.4, 1e-9);
  feet.solve(0.1, -0.4, 0.2, -0.1, fuzzy, z, false);  // a forward walk demanded: the thesis' 0.8 s
  EXPECT_NEAR(z[0], 2.0 * (0.1 - 0.8 * 0.4) + 0.1, 1e-9);
}

// ---- Demanded Contact Forces (6.25)-(6.33)

model::State standing_state() {
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/stand.yaml");
  auto plant = sim::make_plant("native", sc);
  plant->reset(sim::initial_state(sc), 0.0);
  return plant->state();
}

namespace {
// Demanded contact forces on the standing biped, both feet down and kept, the torso moving back at
// 0.4 m/s against a demanded 0.5 m/s: Xddot_d1_1 = limit(2 sqrt 5 * 0.9) = 2.
struct StandingForces {
  std::vector<double> z;  ///< the solve's z (6.31), before post-processing
  std::array<double, 3> torso{}, torso_w{};
  std::array<double, 8> f{}, fw{};
};
StandingForces standing_forces(const control::ContactForcesOptions& o) {
  const model::Model m = biped();
  const control::BipedParts parts(m);
  auto est = std::make_shared<control::EstimateKinematics>(m);
  control::DemandedContactForces node(m, parts, est, o);
  model::State s = standing_state();
  s.Xdot[parts.torso].x = -0.4;
  std::array<double, fz::count> fuzzy{};
  fuzzy[fz::CR] = fuzzy[fz::CL] = 1.0;
  for (int i = 0; i < 4; ++i) fuzzy[fz::TB_d4 + i] = 1.0;
  StandingForces r;
  node.compute(s, fuzzy, 0.5, r.torso, r.torso_w, r.f, r.fw, false);
  r.z.assign(node.z().begin(), node.z().end());
  return r;
}
}  // namespace

TEST(BipedContactForces, BalancesHoldAndThePostProcessingKeepsForcesPushingAndInTheCone) {
  const control::BipedParts parts(biped());
  const StandingForces r = standing_forces({});
  const auto& z = r.z;
  const auto& f = r.f;
  const auto& torso_w = r.torso_w;
  const double g = 9.81, m1 = 47.0;
  double fx = 0, fy = 0;
  for (int c = 0; c < 4; ++c) fx += z[3 + 2 * c], fy += z[4 + 2 * c];
  // (6.26), (6.27) carry weight 1 against 1e-4 on the demands: they hold to a small residual.
  EXPECT_NEAR(fx - m1 * z[1], 0.0, 1e-3);
  EXPECT_NEAR(fy - parts.total_mass * g - m1 * z[2], 0.0, 1e-3);
  // (6.29) is clipped at 2 m/s^2, which needs the centre of pressure behind the heels: the re-solve
  // holds the balls at the 2 N floor (no foot pulls) and hands on a smaller, realisable demand.
  for (int c = 0; c < 4; ++c) EXPECT_GE(z[4 + 2 * c], 2.0 - 1e-6) << "contact " << c;
  EXPECT_NEAR(z[4], 2.0, 1e-3);  // the right ball at its floor
  EXPECT_GT(z[1], 0.5);
  EXPECT_LT(z[1], 1.9);
  for (int c = 0; c < 4; ++c) {
    EXPECT_GE(f[2 * c + 1], 2.0);                          // (6.33)
    EXPECT_LE(std::abs(f[2 * c]), 0.5 * f[2 * c + 1] + 1e-12);  // (6.32), mu0 = 0.5
  }
  // Both feet stand and nobody steps: Table 6.13 doubles the torso weights.
  EXPECT_DOUBLE_EQ(torso_w[0], 2e-4);
  EXPECT_DOUBLE_EQ(torso_w[2], 3e-5);
}

TEST(BipedContactForces, TheThesisSingleSolveLetsABallPullForTheFullDemand) {
  control::ContactForcesOptions o;
  o.realisable = false;
  const StandingForces r = standing_forces(o);
  const auto& z = r.z;
  const auto& f = r.f;
  EXPECT_GT(z[1], 1.5);  // the demand passes nearly as it is (the torso rotation (6.25) takes a little)
  EXPECT_LT(std::min(z[4], z[8]), -10.0);  // and the balls would have to pull
  EXPECT_GE(f[1], 2.0);  // which (6.33) hides from the dynamics
}

TEST(BipedContactForces, TheBalanceTermNeverHoldsTheRobotBackAgainstTheDemandedVelocity) {
  // Ours: while no step is wanted (IS = 0), (6.29) gets 5 (x_support - x_com). With the upper
  // bodies 5 cm ahead (the centre of mass about 4 cm ahead of where it stands) and the robot at
  // rest, a demanded 0.1 m/s asks 2 sqrt 5 * 0.1 = 0.447 m/s^2 forward and the one-sided term takes
  // nothing from it; the two-sided term holds the robot back (measured 0.30 m/s^2); at a demanded 0
  // both pull it back over its feet alike.
  const model::Model m = biped();
  const control::BipedParts parts(m);
  auto est = std::make_shared<control::EstimateKinematics>(m);
  model::State s = standing_state();
  double moved = 0.0;
  for (int b = 1; b <= m.num_bodies(); ++b)
    if (b != parts.foot_r && b != parts.foot_l) s.X[b].x += 0.05, moved += m.bodies[b].mass;
  const double lean = 0.05 * moved / parts.total_mass;
  std::array<double, fz::count> fuzzy{};
  fuzzy[fz::CR] = fuzzy[fz::CL] = 1.0;
  for (int i = 0; i < 4; ++i) fuzzy[fz::TB_d4 + i] = 1.0;
  const auto torso_demand = [&](bool one_sided, double velocity) {
    control::ContactForcesOptions o;
    o.balance_one_sided = one_sided;
    control::DemandedContactForces node(m, parts, est, o);
    std::array<double, 3> torso{}, torso_w{};
    std::array<double, 8> f{}, fw{};
    node.compute(s, fuzzy, velocity, torso, torso_w, f, fw, velocity < 0);
    return node.z()[1];  // Xddot_1_1 of the solve: the balances allow it with both feet down
  };
  EXPECT_GT(lean, 0.035);
  EXPECT_NEAR(torso_demand(true, 0.1), 2.0 * std::sqrt(5.0) * 0.1, 2e-3);
  EXPECT_LT(torso_demand(false, 0.1), 2.0 * std::sqrt(5.0) * 0.1 - 0.1);
  EXPECT_LT(torso_demand(true, 0.0), -0.05);
  EXPECT_DOUBLE_EQ(torso_demand(true, 0.0), torso_demand(false, 0.0));
}

TEST(BipedContactForces, WalkingBackwardsTheKeptHeelsCarryTheirShareWithTheirWeight) {
  // The robot standing at rest with a demand of -0.5 m/s: (6.29) asks 2 sqrt 5 * 0.5 = 2.2 m/s^2
  // backwards (clipped at 2), which needs the centre of pressure ahead of the centre of mass: the
  // heels come out at their floor. With backward_heel_share 0.3 (ours) each heel is held at 0.3 of
  // its foot's first-solve load and its vertical force is weighted at least backward_heel_weight;
  // forwards the share changes nothing.
  const model::Model m = biped();
  const control::BipedParts parts(m);
  auto est = std::make_shared<control::EstimateKinematics>(m);
  const model::State s = standing_state();
  std::array<double, fz::count> fuzzy{};
  fuzzy[fz::CR] = fuzzy[fz::CL] = 1.0;
  for (int i = 0; i < 4; ++i) fuzzy[fz::TB_d4 + i] = 1.0;
  struct Out {
    std::vector<double> z;
    std::array<double, 8> f{}, fw{};
  };
  const auto solve = [&](double share, double velocity) {
    control::ContactForcesOptions o;
    o.backward_heel_share = share, o.backward_heel_weight = share > 0 ? 1e-7 : 0.0;
    control::DemandedContactForces node(m, parts, est, o);
    std::array<double, 3> torso{}, torso_w{};
    Out r;
    node.compute(s, fuzzy, velocity, torso, torso_w, r.f, r.fw, velocity < 0);
    r.z.assign(node.z().begin(), node.z().end());
    return r;
  };
  const Out off = solve(0.0, -0.5), on = solve(0.3, -0.5);
  for (int foot = 0; foot < 2; ++foot) {
    const int ball = 4 + 4 * foot, heel = 6 + 4 * foot;  // z: f^ of ball_r, heel_r, ball_l, heel_l from 3
    EXPECT_LT(off.z[heel], 5.0) << foot;
    EXPECT_GT(on.z[heel], 0.25 * (on.z[ball] + on.z[heel])) << foot;
    // Above 100 N Table 6.13's d_fa2 is below 1e-8: the heel's weight is backward_heel_weight.
    EXPECT_GT(on.f[4 * foot + 3], 100.0) << foot;
    EXPECT_DOUBLE_EQ(on.fw[4 * foot + 3], 1e-7) << foot;
  }
  const Out fwd_off = solve(0.0, 0.5), fwd_on = solve(0.3, 0.5);
  EXPECT_EQ(fwd_off.z, fwd_on.z);
  EXPECT_EQ(fwd_off.fw, fwd_on.fw);
}

namespace {
// The right foot's demanded roll acceleration and its weight, after a cycle of the node's graph.
std::pair<double, double> right_foot_roll(const model::Model& m, const control::BipedParts& parts, control::Signals& sig,
                                          const control::DemandedAccelerations& node) {
  const auto& cols = node.demand_columns();
  const auto at = std::find(cols.begin(), cols.end(), "ddrot:" + m.bodies[parts.foot_r].name + ".z");
  EXPECT_NE(at, cols.end());
  const auto i = static_cast<std::size_t>(at - cols.begin());
  return {sig[sig.id("acceleration demand")][i], sig[sig.id("acceleration weights")][i]};
}
}  // namespace

TEST(BipedDemandedAccelerations, WalkingBackwardsAFootOnItsBallAloneIsRolledHeelDown) {
  // The standing robot, its right heel's switch off (the right foot on its ball alone, not
  // stepping), the torso moving back at 0.3 m/s, the right foot turning at 0.2 rad/s. Demanded
  // -0.5 m/s, ours (heel_down 1.5): omegadot_d = 20 (1.5 - 0.2) = 26 with the ball weight. At a
  // forward demand the ball damping instead: -10 * 0.2 = -2.
  const model::Model m = biped();
  const control::BipedParts parts(m);
  auto est = std::make_shared<control::EstimateKinematics>(m);
  model::State s = standing_state();
  s.Xdot[parts.torso].x = -0.3;
  s.omega[parts.foot_r].z = 0.2;
  const mechanics::StateVector sv(m);
  std::vector<double> v(sv.size());
  sv.pack(s, v);
  est->update(v);
  const auto demand = [&](double velocity) {
    control::Graph g;
    g.input("fuzzy", fz::count), g.input("feet demand", 6), g.input("contact force demand", 8);
    g.input("meas.contact", parts.num_switches), g.input("velocity demand", 1), g.input("backwards", 1);
    control::DemandedAccelerationsOptions o;
    o.ball_damping = 10.0, o.heel_down = 1.5;
    auto& node = g.add(std::make_unique<control::DemandedAccelerations>(m, parts, est, o));
    g.finalize();
    control::Signals& sig = g.signals();
    auto sw = sig[sig.id("meas.contact")];
    for (int c = 0; c < 4; ++c) sw[parts.contacts[c].switch_index] = c == 1 ? 0.0 : 1.0;  // heel_r off
    sig[sig.id("velocity demand")][0] = velocity;
    sig[sig.id("backwards")][0] = velocity < 0 ? 1.0 : 0.0;
    g.cycle();
    return right_foot_roll(m, parts, sig, node);
  };
  const auto [back, back_w] = demand(-0.5);
  EXPECT_NEAR(back, 20.0 * (1.5 - 0.2), 1e-12);
  EXPECT_DOUBLE_EQ(back_w, 3e-7);
  const auto [fwd, fwd_w] = demand(0.5);
  EXPECT_NEAR(fwd, -10.0 * 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(fwd_w, 3e-7);
}

TEST(BipedDemandedAccelerations, WalkingForwardsAStanceHeelLiftedUnderTheTorsoIsRolledBackDown) {
  // The standing robot (torso above the heels, the balls 0.2 m ahead), its right foot on its ball
  // alone (heel switch off, not stepping), turning at 0.2 rad/s, the left foot in the air; demanded
  // +0.5 m/s. Ours (heel_down_forward): the torso is over the foot and the capture point
  // x1 + 0.18 v1 lies behind the ball, so omegadot_d = 20 (1.5 - 0.2) = 26 with the ball weight. The ball damping (-10 * 0.2)
  // instead: in double support, with the capture point near the ball (v1 = 1 m/s), for a foot that
  // landed on its ball (its heel not down since it was in the air), and with the option off.
  const model::Model m = biped();
  const control::BipedParts parts(m);
  auto est = std::make_shared<control::EstimateKinematics>(m);
  const mechanics::StateVector sv(m);
  struct Case {
    double v1 = 0.0;
    bool on = true, left_down = false, landed_on_ball = false;
  };
  const auto demand = [&](const Case& c) {
    model::State s = standing_state();
    s.Xdot[parts.torso].x = c.v1;
    s.omega[parts.foot_r].z = 0.2;
    std::vector<double> v(sv.size());
    sv.pack(s, v);
    est->update(v);
    const double x1 = s.X[parts.torso].x, heel = parts.contacts[1].point(s).x, ball = parts.contacts[0].point(s).x;
    EXPECT_NEAR(ball - heel, 0.2, 1e-9);
    EXPECT_GT(x1, heel + 0.05);
    control::Graph g;
    g.input("fuzzy", fz::count), g.input("feet demand", 6), g.input("contact force demand", 8);
    g.input("meas.contact", parts.num_switches), g.input("velocity demand", 1), g.input("backwards", 1);
    control::DemandedAccelerationsOptions o;
    o.ball_damping = 10.0, o.heel_down = 1.5, o.heel_down_forward = c.on;
    auto& node = g.add(std::make_unique<control::DemandedAccelerations>(m, parts, est, o));
    g.finalize();
    control::Signals& sig = g.signals();
    auto sw = sig[sig.id("meas.contact")];
    sig[sig.id("velocity demand")][0] = 0.5;
    if (c.landed_on_ball) {  // a cycle with the right foot in the air first
      for (int k = 0; k < 4; ++k) sw[parts.contacts[k].switch_index] = 0.0;
      g.cycle();
    }
    for (int k = 0; k < 4; ++k) sw[parts.contacts[k].switch_index] = k == 0 || (k >= 2 && c.left_down) ? 1.0 : 0.0;
    g.cycle();
    return right_foot_roll(m, parts, sig, node);
  };
  const auto [down, down_w] = demand({});
  EXPECT_NEAR(down, 20.0 * (1.5 - 0.2), 1e-12);
  EXPECT_DOUBLE_EQ(down_w, 3e-7);
  EXPECT_NEAR(demand({.left_down = true}).first, -10.0 * 0.2, 1e-12);
  EXPECT_NEAR(demand({.v1 = 1.0}).first, -10.0 * 0.2, 1e-12);
  EXPECT_NEAR(demand({.landed_on_ball = true}).first, -10.0 * 0.2, 1e-12);
  EXPECT_NEAR(demand({.on = false}).first, -10.0 * 0.2, 1e-12);
}

namespace {
// The dynamical constraints of the biped standing on its four (active) contacts, u free, with one
// demand and optionally force floors on the contacts, their tangential dofs held static too
// (static_tangents) and friction caps; returns per contact its hinge force (x, y).
struct ContactForces {
  std::vector<double> t, n;  // contacts: ball_r, heel_r, ball_l, heel_l
};
ContactForces standing_dynamics(const std::string& column, double value, double weight, bool floors, bool static_tangents = false,
                                bool caps = false) {
  const model::Model m = biped();
  const control::BipedParts parts(m);
  const mechanics::StateVector sv(m);
  control::DynamicalConstraintsOptions o;
  for (size_t a = 0; a < m.actuators.size(); ++a) o.d0["u:" + m.actuators[a].name] = 1e-19;
  o.demands = {{column, "a", "w"}};
  for (const control::BipedContact& c : parts.contacts) {
    o.bounded.push_back(c.normal);
    if (static_tangents) o.bounded.push_back(c.tangent);
    if (floors) o.floors.push_back({c.normal, "f:" + m.hinges[c.hinge].name + ".y", "hold", 0, 1, caps});
  }
  if (caps) o.floor_passes = 4;
  control::Graph g;
  const int nb = static_cast<int>(o.bounded.size());
  g.input("estimate", sv.size()), g.input("a", 1), g.input("w", 1), g.input("hold", 1);
  for (const char* n : {"boundary active", "boundary weight", "boundary demand", "boundary sliding"}) g.input(n, nb);
  g.add(std::make_unique<control::DynamicalConstraints>(m, o));
  g.finalize();
  control::Signals& s = g.signals();
  sv.pack(standing_state(), s[s.id("estimate")]);
  s.scalar(s.id("a")) = value, s.scalar(s.id("w")) = weight, s.scalar(s.id("hold")) = 1.0;
  for (int i = 0; i < nb; ++i) s[s.id("boundary active")][i] = 1.0, s[s.id("boundary weight")][i] = 1.0;
  g.cycle();
  ContactForces f;
  const auto hf = s[s.id("hinge forces")];
  for (const control::BipedContact& c : parts.contacts) f.t.push_back(hf[3 * c.hinge + 1]), f.n.push_back(hf[3 * c.hinge + 2]);
  return f;
}
}  // namespace

TEST(DynamicalConstraints, ADemandOnAContactForceIsMet) {
  // The dynamical task marks z_d non-zero only on u, the accelerations and the dofs; a demand on a
  // hinge force column (the demanded contact forces of section 6.2.2) must reach the solve too.
  const auto f = standing_dynamics("f:heel_r.y", 300.0, 1e-2, false).n;
  EXPECT_NEAR(f[1], 300.0, 1e-3);  // contacts: ball_r, heel_r, ball_l, heel_l
}

TEST(DynamicalConstraints, AForceFloorKeepsAHeldContactFromPulling) {
  // The torso demanded down at 30 m/s^2 (faster than g) with weight 1: the solve pulls the feet to
  // do it. With floors on the held contacts' normal forces every one stays at or above 2 N.
  const auto free = standing_dynamics("ddX:torso.y", -30.0, 1.0, false).n;
  const auto held = standing_dynamics("ddX:torso.y", -30.0, 1.0, true).n;
  EXPECT_LT(*std::min_element(free.begin(), free.end()), -10.0);
  for (double f : held) EXPECT_GE(f, 2.0 - 1e-6);
}

TEST(DynamicalConstraints, AFrictionCapKeepsAStaticContactInsideItsCone) {
  // The torso demanded forward at 8 m/s^2 with weight 1: the feet would have to push about 650 N
  // horizontally on about 830 N of weight, beyond mu = 0.5. Without caps the static plan asks
  // more than mu f_n of some contact (the boundary test would flag it sliding next cycle); with
  // caps every contact stays within friction_margin (0.8) of its cone, and still pushes forward.
  const auto free = standing_dynamics("ddX:torso.x", 8.0, 1.0, true, true, false);
  const auto capped = standing_dynamics("ddX:torso.x", 8.0, 1.0, true, true, true);
  double worst_free = 0.0, push = 0.0;
  for (int c = 0; c < 4; ++c) {
    worst_free = std::max(worst_free, std::abs(free.t[c]) / std::max(free.n[c], 1e-9));
    EXPECT_LE(std::abs(capped.t[c]), 0.8 * 0.5 * capped.n[c] + 1e-6) << "contact " << c;
    EXPECT_GE(capped.n[c], 2.0 - 1e-6) << "contact " << c;
    push += capped.t[c];
  }
  EXPECT_GT(worst_free, 0.5);
  EXPECT_GT(push, 0.0);  // the demand is still served, in the cones
}

// ---- Boundary Test of contacts (Table 6.16)

// The boundary test of the right heel alone, on the standing state, its inputs set by hand.
class BipedBoundaryTest : public ::testing::Test {
 protected:
  const model::Model m = biped();
  const control::BipedParts parts{m};
  const mechanics::StateVector sv{m};
  const control::BipedContact& heel = parts.contacts[1];
  const int N = m.num_bodies();
  const model::State st = standing_state();
  control::Graph g;
  // With keep: the boundary test's contact_keep reads the input signal "keep" [1].
  control::Signals& build(bool keep = false, double release_force = 0.0) {
    control::BoundaryTestOptions o;
    o.contacts = {heel.normal}, o.k = 100, o.contact_eps = 0.01, o.release_force = release_force;
    g.input("estimate", sv.size()), g.input("accelerations", control::accelerations_width(m)),
        g.input("constraint forces", static_cast<int>(m.dofs.size())), g.input("meas.contact", parts.num_switches);
    if (keep) o.contact_keep = "keep", g.input("keep", 1);
    g.add(std::make_unique<control::BoundaryTest>(m, o));
    g.finalize();
    g.reset();
    control::Signals& s = g.signals();
    sv.pack(st, s[s.id("estimate")]);
    return s;
  }
  // With keep: the heel lands (switch on, predicted into the ground) kept, one cycle.
  struct Io {
    std::span<double> active, acc, cf, sw, keep;
  };
  Io landed_and_kept(double release_force) {
    auto& s = build(true, release_force);
    Io io{s[s.id("boundary active")], s[s.id("accelerations")], s[s.id("constraint forces")], s[s.id("meas.contact")],
          s[s.id("keep")]};
    io.sw[heel.switch_index] = 1.0, io.acc[6 * N + heel.normal] = -1.0, io.keep[0] = 1.0;
    g.cycle();
    return io;
  }
};

TEST_F(BipedBoundaryTest, AHeelLandsSticksSlidesAndLifts) {
  auto& s = build();
  const auto active = s[s.id("boundary active")], sliding = s[s.id("boundary sliding")];
  auto acc = s[s.id("accelerations")], cf = s[s.id("constraint forces")], sw = s[s.id("meas.contact")];
  // In the air: free.
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
  // Lands: the switch comes on and the predicted motion goes into the ground -> active, static.
  sw[heel.switch_index] = 1.0, acc[6 * N + heel.normal] = -1.0;
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  EXPECT_EQ(active[1], 1.0);
  // Pushing with 200 N and 50 N sideways: inside the cone (mu0 200 = 100), sticks.
  acc[6 * N + heel.normal] = 0.0, cf[heel.normal] = 200.0, cf[heel.tangent] = 50.0;
  g.cycle();
  EXPECT_EQ(active[1], 1.0);
  // 150 N sideways: outside the cone, slides (Coulomb row) in the direction of its velocity.
  cf[heel.tangent] = 150.0;
  model::State moving = st;
  moving.sdot[m.dofs[heel.tangent].index_in_kind] = -0.2;
  sv.pack(moving, s[s.id("estimate")]);
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  EXPECT_EQ(active[1], 0.0);
  EXPECT_EQ(sliding[1], -1.0);
  // The demanded motion lifts the heel (predicted acceleration above eps): released (Remark 6.2).
  sv.pack(st, s[s.id("estimate")]);
  cf[heel.tangent] = 0.0, acc[6 * N + heel.normal] = 0.05;
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
  // Down again, then the switch goes off: released.
  acc[6 * N + heel.normal] = -1.0;
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  sw[heel.switch_index] = 0.0;
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
}

TEST_F(BipedBoundaryTest, AKeptContactIsNotReleasedByAPredictedLiftButByItsSwitch) {
  // With `contact_keep`, a contact the coordination level keeps (>= 0.5) stays active when the
  // predicted motion lifts it (our change to Remark 6.2's rule); one it gives up is released.
  auto [active, acc, cf, sw, keep] = landed_and_kept(0.0);
  ASSERT_EQ(active[0], 1.0);
  cf[heel.normal] = 300.0, acc[6 * N + heel.normal] = 0.05;  // kept and predicted to lift: stays
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  cf[heel.normal] = -5.0;  // pulling: released even though kept
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
  cf[heel.normal] = 300.0, acc[6 * N + heel.normal] = -1.0;
  g.cycle();
  ASSERT_EQ(active[0], 1.0);
  keep[0] = 0.0, acc[6 * N + heel.normal] = 0.05;  // given up and predicted to lift: released
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
  keep[0] = 1.0, acc[6 * N + heel.normal] = -1.0;
  g.cycle();
  ASSERT_EQ(active[0], 1.0);
  sw[heel.switch_index] = 0.0;  // the switch goes off: released
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
}

TEST_F(BipedBoundaryTest, AGivenUpContactIsReleasedOnceItsPlannedForceIsBelowTheReleaseForce) {
  // release_force (ours): a contact the coordination level gives up and the plan has unloaded
  // (planned force 4 N < 5 N) is released though the predicted motion does not lift it; kept, or
  // carrying 6 N, it stays.
  auto [active, acc, cf, sw, keep] = landed_and_kept(5.0);
  ASSERT_EQ(active[0], 1.0);
  acc[6 * N + heel.normal] = 0.0, cf[heel.normal] = 4.0;  // kept, unloaded: stays
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  keep[0] = 0.0, cf[heel.normal] = 6.0;  // given up, still carrying 6 N: stays
  g.cycle();
  EXPECT_EQ(active[0], 1.0);
  cf[heel.normal] = 4.0;  // given up and unloaded: released
  g.cycle();
  EXPECT_EQ(active[0], 0.0);
}

TEST(BipedBoundaryTestOfAHinge, AnElbowJustBeyondItsStopAtMinusPiIsHeldThereNotReadAsBeyondTheUpperStop) {
  // Table 6.6's elbow: sin(-pi/2) <= b' <= 0, i.e. -pi <= phi <= 0. Folded to phi = -pi - 0.01 and
  // still folding (theta' = -0.5 rad/s), it is beyond its lower stop: (6.16) demands +k 0.5 > the
  // predicted 0, so Table 6.16 activates the lower bound. Taken with a' >= 0, b' reads +0.99999,
  // beyond neither bound as b' - b_l and b_u - b' -- the blind spot the signs of the gap avoid.
  const model::Model m = biped();
  const mechanics::StateVector sv{m};
  const int elbow = m.dof_index("elbow_1");
  control::BoundaryTestOptions o;
  o.dofs = {elbow}, o.k = 100;
  control::Graph g;
  g.input("estimate", sv.size()), g.input("accelerations", control::accelerations_width(m)),
      g.input("constraint forces", static_cast<int>(m.dofs.size()));
  g.add(std::make_unique<control::BoundaryTest>(m, o));
  g.finalize();
  g.reset();
  control::Signals& s = g.signals();
  const auto at = [&](double phi, double rate) {
    model::State st = standing_state();
    const model::Dof& d = m.dofs[elbow];
    ga::Spinor& S = st.link_spinor[m.hinges[d.hinge].links[d.link].spinor];
    S.a = std::cos(phi / 2), S.b = std::sin(phi / 2) * d.axis;
    st.theta[d.index_in_kind] = rate;
    sv.pack(st, s[s.id("estimate")]);
    g.cycle();
    return s[s.id("boundary active")][0];
  };
  constexpr double pi = std::numbers::pi;
  EXPECT_EQ(at(-pi + 0.01, -0.5), 0.0);  // inside, folding towards the stop: free
  EXPECT_EQ(at(-pi - 0.01, -0.5), 1.0);  // beyond -pi, folding on: held at the lower stop
  g.reset();
  EXPECT_EQ(at(-pi - 0.01, +0.5), 0.0);  // beyond, but coming back inside by itself: not held
  g.reset();
  EXPECT_EQ(at(0.01, 0.5), 1.0);  // beyond the upper stop at 0, opening on: held there
}

// ---- the estimate (information processing level)

TEST(BipedEstimate, RecoversTheTorsoPitchAndHeightFromJointAnglesAndContacts) {
  // The standing posture, and the singular one of straight legs (knees, ankles and hips at 0: the
  // feet's height does not depend on the knees to first order): the estimate is the truth.
  for (const bool straight : {false, true}) {
    sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/stand.yaml");
    if (straight)
      for (const char* d : {"knee_r", "knee_l", "ankle_r", "ankle_l", "hip_r", "hip_l"}) sc.initial_q[sc.model.dof_index(d)] = 0.0;
    auto plant = sim::make_plant("native", sc);
    plant->reset(sim::initial_state(sc), 0.0);
    sim::Sensors sensors(sc.model, sc.measurement);
    sensors.reset(plant->state());
    const sim::Measurement& y = sensors.measure(0.0, plant->state(), plant->dof_held());
    auto g = control::make_graph(sc);
    auto& s = g->signals();
    const mechanics::StateVector sv(sc.model);
    model::State e(sc.model);
    const model::State& truth = plant->state();
    const auto pitch = [](const model::State& x) { return 2.0 * std::atan2(x.R[1].b.z, x.R[1].a); };
    for (int k = 0; k < 40; ++k) {
      std::copy(y.q.begin(), y.q.end(), s[s.id("meas.q")].begin());
      std::copy(y.qdot.begin(), y.qdot.end(), s[s.id("meas.qdot")].begin());
      for (size_t i = 0; i < y.contact.size(); ++i) s[s.id("meas.contact")][i] = y.contact[i];
      for (control::Node* n : g->order())
        if (n->level() == control::Level::information) n->evaluate(s);
    }
    sv.unpack(s[s.id("estimate")], e);
    EXPECT_NEAR(pitch(e), pitch(truth), 1e-6) << straight;
    EXPECT_NEAR(e.X[1].y, truth.X[1].y, 1e-6) << straight;
    // The horizontal position is only known through the feet: the estimate's torso stands over its feet as the true one does.
    EXPECT_NEAR(e.X[1].x - e.X[4].x, truth.X[1].x - truth.X[4].x, 1e-6) << straight;
    if (straight) {
      EXPECT_GT(truth.X[1].y, 1.215);  // the legs are straight: higher than standing (1.214)
    }
  }
}

TEST(BipedEstimate, AContactThatIsOnHoldsItsPointThroughTheExtrapolation) {
  // A switch that is on measures its point held (s' on the surface, sdot' = 0) at t + dt as well:
  // the predicted acceleration of a contact the dynamics let slide or lift (a landing foot, while
  // the boundary test has not yet made it active) is not extrapolated into its rates. Before, a
  // landed ball that stood still in the plant was estimated sliding at 0.3-0.6 m/s, alternating
  // in sign from cycle to cycle, and walk_0.5 fell at 2.5 s. Off, the contact point follows the
  // prediction (6.6).
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/stand.yaml");
  const model::Model& m = sc.model;
  auto g = control::make_graph(sc);
  auto& s = g->signals();
  for (size_t i = 0; i < 4; ++i) s[s.id("meas.contact")][i] = 1.0;
  control::Node* update = g->order()[0];
  ASSERT_EQ(update->name(), "update & extrapolation");
  update->evaluate(s);  // the first cycle's consistent estimate
  const int N = m.num_bodies(), t = m.dof_index("ball_r.2.t1"), n = m.dof_index("ball_r.2.t2");
  auto acc = s[s.id("accelerations")];
  acc[6 * N + t] = 50.0, acc[6 * N + n] = 30.0;
  const mechanics::StateVector sv(m);
  model::State e(m);
  std::copy(s[s.id("extrapolated")].begin(), s[s.id("extrapolated")].end(), s[s.id("estimate")].begin());
  update->evaluate(s);
  sv.unpack(s[s.id("extrapolated")], e);
  EXPECT_EQ(e.sdot[m.dofs[t].index_in_kind], 0.0);
  EXPECT_EQ(e.sdot[m.dofs[n].index_in_kind], 0.0);
  EXPECT_EQ(e.s[m.dofs[n].index_in_kind], 0.0);  // on the surface
  s[s.id("meas.contact")][0] = 0.0;  // ball_r's switch off: the point follows the prediction
  update->evaluate(s);
  sv.unpack(s[s.id("extrapolated")], e);
  EXPECT_NEAR(e.sdot[m.dofs[t].index_in_kind], 0.01 * 50.0, 1e-12);
  EXPECT_NEAR(e.sdot[m.dofs[n].index_in_kind], 0.01 * 30.0, 1e-12);
}

TEST(BipedEstimate, FusedRatesAreTakenAsMeasuredInTheCycleOfAnImpact) {
  // With a fusion (here p = 0 for the rates: the prediction alone) a measured rate reaches the
  // estimate only in a cycle in which a contact switch has come on, i.e. at an impact, which the
  // predicted rates know nothing of; a switch going off is no impact.
  sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/stand.yaml");
  const size_t nm = sc.measurement.dofs.size();
  control::FusionGains& f = std::any_cast<control::BipedControllerOptions&>(sc.controller.external).fusion;
  f.p_q.assign(nm, 1.0), f.p_qdot.assign(nm, 0.0), f.k_q_qdot.assign(nm, 0.0), f.k_qdot_q.assign(nm, 0.0);
  const model::Model& m = sc.model;
  auto g = control::make_graph(sc);
  auto& s = g->signals();
  auto sw = s[s.id("meas.contact")];
  std::fill(sw.begin(), sw.end(), 1.0);
  control::Node* update = g->order()[0];
  ASSERT_EQ(update->name(), "update & extrapolation");
  update->evaluate(s);  // the first cycle: built from the measurement, every rate 0
  const int knee = m.dof_index("knee_r");
  const auto i = static_cast<size_t>(std::find(sc.measurement.dofs.begin(), sc.measurement.dofs.end(), knee) - sc.measurement.dofs.begin());
  ASSERT_LT(i, nm);
  const mechanics::StateVector sv(m);
  model::State e(m);
  const auto rate_after = [&](double measured, double switch2) {
    std::copy(s[s.id("extrapolated")].begin(), s[s.id("extrapolated")].end(), s[s.id("estimate")].begin());
    s[s.id("meas.qdot")][i] = measured;
    sw[2] = switch2;
    update->evaluate(s);
    sv.unpack(s[s.id("extrapolated")], e);
    return e.theta[m.dofs[knee].index_in_kind];
  };
  EXPECT_EQ(rate_after(0.7, 1.0), 0.0);  // no impact: the prediction (accelerations 0)
  EXPECT_EQ(rate_after(0.7, 0.0), 0.0);  // a switch goes off: still the prediction
  EXPECT_EQ(rate_after(0.7, 1.0), 0.7);  // it comes on: the measurement as read
  EXPECT_EQ(rate_after(0.9, 1.0), 0.7);  // the next cycle: the prediction again
}

namespace {

// A biped scenario's first lines up to its controller (line 6), and the message of loading `text`
// as walk.yaml (empty if it loads).
const std::string kBipedHead = "version: 1\nmodel: " + kExamples + "/biped/biped.yaml\nduration: 1\nsampling_period: 0.01\n"
                               "measurement: {dofs: [hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l, shoulder_1, elbow_1, shoulder_2, elbow_2]}\n";
std::string load_error(const std::string& text) {
  try {
    control::load_scenario_string(text, "walk.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(BipedScenario, FusionIsTheSteadyStateGainOfItsSigmas) {
  const std::string& head = kBipedHead;
  const sim::Scenario sc = control::load_scenario_string(
      head + "controller: {type: biped_hierarchical, fusion: {steady_state: {sigma_q: 0.01, sigma_qdot: 0.1, sigma_a: 10}}}\n");
  const control::FusionGains& f = std::any_cast<const control::BipedControllerOptions&>(sc.controller.external).fusion;
  const control::FusionGain k = control::steady_state_gain(0.01, 0.01, 0.1, 10.0);
  ASSERT_EQ(f.p_q.size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(f.p_q[i], k.qq);
    EXPECT_EQ(f.k_q_qdot[i], k.qv);
    EXPECT_EQ(f.k_qdot_q[i], k.vq);
    EXPECT_EQ(f.p_qdot[i], k.vv);
  }
  EXPECT_TRUE(std::any_cast<const control::BipedControllerOptions&>(
                  control::load_scenario_string(head + "controller: {type: biped_hierarchical}\n").controller.external)
                  .fusion.p_q.empty());  // default: the thesis' p = 1
  const std::string e = load_error(head + "controller: {type: biped_hierarchical, fusion: 1.5}\n");
  EXPECT_NE(e.find("walk.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("must lie in [0, 1]"), std::string::npos) << e;
}

TEST(BipedScenario, BackwardMotionIsAThresholdAndATimeConstantOrOff) {
  const std::string& head = kBipedHead;
  const auto options = [&](const std::string& keys) {
    return std::any_cast<const control::BipedControllerOptions&>(
        control::load_scenario_string(head + "controller: {type: biped_hierarchical" + keys + "}\n").controller.external);
  };
  EXPECT_EQ(options("").backward_below, -0.05);  // the default
  EXPECT_EQ(options("").backward_tau, 0.3);
  const control::BipedControllerOptions set = options(", backward_motion: {below: -0.1, tau: 0.5}");
  EXPECT_EQ(set.backward_below, -0.1);
  EXPECT_EQ(set.backward_tau, 0.5);
  EXPECT_EQ(options(", backward_motion: false").backward_below, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(options(", backward_motion: true").backward_below, -0.05);
  const std::string above = load_error(head + "controller: {type: biped_hierarchical, backward_motion: {below: 0.1}}\n");
  EXPECT_NE(above.find("walk.yaml:6"), std::string::npos) << above;
  EXPECT_NE(above.find("must be <= 0 m/s"), std::string::npos) << above;
  const std::string tau = load_error(head + "controller: {type: biped_hierarchical, backward_motion: {tau: 0}}\n");
  EXPECT_NE(tau.find("must be > 0"), std::string::npos) << tau;
  const std::string key = load_error(head + "controller: {type: biped_hierarchical, backward_motion: {below: -0.1, tua: 1}}\n");
  EXPECT_NE(key.find("tua"), std::string::npos) << key;
}

TEST(BipedEstimate, AContactThatIsOffCanBeHeldOnTheSurface) {
  // hold_off_contacts (ours, off by default): the whole robot estimated 1 cm low while every switch
  // is off (the extrapolation clamps the contact slides to the surface). The thesis' weights
  // (slides of a foot in the air 1e-10) put the feet 1 cm into the ground; held, the positional fit
  // moves the robot up instead, since the switches say no point is below the ground.
  for (const bool hold : {false, true}) {
    sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/stand.yaml");
    std::any_cast<control::BipedControllerOptions&>(sc.controller.external).hold_off_contacts = hold;
    const model::Model& m = sc.model;
    auto g = control::make_graph(sc);
    auto& s = g->signals();
    model::State x = standing_state();
    for (int b = 1; b <= m.num_bodies(); ++b) x.X[b].y -= 0.01;
    const mechanics::StateVector sv(m);
    sv.pack(x, s[s.id("extrapolated")]);
    for (size_t i = 0; i < 4; ++i) s[s.id("meas.contact")][i] = 0.0;
    control::Node* fit = nullptr;
    for (control::Node* n : g->order())
      if (n->name() == "positional constraints") fit = n;
    ASSERT_NE(fit, nullptr);
    fit->evaluate(s);
    model::State e(m);
    sv.unpack(s[s.id("positions fitted")], e);
    const double heel = e.s[m.dofs[m.dof_index("heel_r.2.t2")].index_in_kind];
    if (hold) {
      EXPECT_GT(heel, -5e-4);  // of the 1 cm, the weights' trade (1e-2 against the bodies' 1e-4) leaves 0.2 mm
      EXPECT_NEAR(e.X[1].y, x.X[1].y + 0.01, 5e-4);
    } else {
      EXPECT_NEAR(heel, -0.01, 1e-4);
      EXPECT_NEAR(e.X[1].y, x.X[1].y, 1e-4);
    }
  }
}

// ---- closed loop

namespace {
// The scenario's first `seconds` on a plant (native by default) with its own controller and sensors.
sim::RunSummary run_for(const sim::Scenario& scenario, double seconds, sim::RunObserver* observer = nullptr,
                        const std::string& backend = "native") {
  sim::Scenario sc = scenario;
  sc.periods = sim::sampling_periods(seconds, sc.sampling_period);
  auto plant = sim::make_plant(backend, sc);
  auto c = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  return sim::run(*plant, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), observer);
}

// A case of examples/biped/cases with controller keys ("  key: value" lines) added after its
// velocity line.
sim::Scenario biped_case_with(const std::string& file, const std::string& keys) {
  std::ifstream in(kExamples + "/biped/cases/" + file);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find("\n  velocity: ");
  if (at == std::string::npos) throw std::runtime_error(file + " has no controller velocity line");
  yaml.insert(yaml.find('\n', at + 1), "\n" + keys);
  return control::load_scenario_string(yaml, file, kExamples + "/biped/cases");
}

// The walk's scores over the scenario's first `seconds` on the native plant.
sim::WalkMetrics walk_for(const sim::Scenario& scenario, double seconds) {
  sim::WalkRecorder walk(scenario.model);
  run_for(scenario, seconds, &walk);
  return walk.metrics();
}
}  // namespace

TEST(BipedController, StandsTenSecondsOnTheNativePlant) {
  const sim::RunSummary r = run_for(control::load_scenario_file(kExamples + "/biped/cases/stand.yaml"), 10.0);
  EXPECT_GT(r.final_state.X[1].y, 1.15);
  EXPECT_LT(std::abs(2.0 * std::atan2(r.final_state.R[1].b.z, r.final_state.R[1].a)), 0.05);
  EXPECT_LT(std::abs(r.final_state.X[1].x), 0.05);
  EXPECT_LT(r.max_abs_u_applied, 200.0);
}

namespace {
// The first 1.2 s of walk_0.5 (feet side by side, demanded 0.5 m/s): when the right foot first left
// the ground (both switches off) and its knee then, where it last came down, how far its knee
// straightened and how fast it turned while lifting off (the first 0.6 s).
struct FirstStep : sim::RunObserver {
  double t_off = -1, x_down = 0, torso_y = 0, knee_min = 10, knee_rate_max = 0, knee_at_off = 0;
  int knee = -1;
  bool was_off = false;
  void on_sample(const sim::Sample& s) override {
    const bool off = s.y->contact[0] < 0.5 && s.y->contact[1] < 0.5;  // ball_r, heel_r
    if (off && t_off < 0) t_off = s.t, knee_at_off = s.q[knee];
    if (!off && was_off) x_down = s.state->X[4].x;  // foot_r
    was_off = off;
    torso_y = s.state->X[1].y;
    if (s.t <= 0.6) knee_min = std::min(knee_min, s.q[knee]), knee_rate_max = std::max(knee_rate_max, std::abs(s.qdot[knee]));
  }
};
FirstStep first_step(bool swing_lift, double knee_flex = control::BipedControllerOptions{}.knee_flex) {
  sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/walk_0.5.yaml");
  auto& o = std::any_cast<control::BipedControllerOptions&>(sc.controller.external);
  o.swing_lift = swing_lift, o.knee_flex = knee_flex;
  FirstStep f;
  f.knee = sc.model.dof_index("knee_r");
  run_for(sc, 1.2, &f);
  return f;
}
}  // namespace

TEST(BipedController, TakesItsFirstStep) {
  // The swing foot is lifted once state detection gives up its contacts (ours, docs/biped.md):
  // it leaves the ground within 0.5 s and comes down at least 0.3 m ahead, the torso still up.
  const FirstStep with = first_step(true);
  EXPECT_GE(with.t_off, 0.0);
  EXPECT_LT(with.t_off, 0.5);
  EXPECT_GT(with.x_down, 0.3);
  EXPECT_GT(with.torso_y, 1.0);
  // Without the swing lift the foot leaves only once the boundary test's release of an unloaded
  // contact lets it go, more than 0.3 s later.
  const FirstStep without = first_step(false);
  EXPECT_TRUE(without.t_off < 0 || without.t_off > with.t_off + 0.3) << without.t_off;
}

TEST(BipedController, FlexesTheKneeBeforeLiftingTheFoot) {
  // knee_flex (ours): the stepping knee bends before the foot's height is demanded. With it the
  // foot leaves the ground on a knee bent by about 0.54 rad that never straightens below its start
  // of 0.1 rad; without it the foot is lifted off a nearly straight knee (0.07 rad), which first
  // straightens towards its stop (0.04 rad). (Before the estimate held landed contacts through its
  // extrapolation, the straight-knee lift-off whipped the knee to -0.03 rad at 12 rad/s.)
  const FirstStep flexed = first_step(true);
  EXPECT_GE(flexed.knee_min, 0.1 - 1e-3);
  EXPECT_GT(flexed.knee_at_off, 0.4);
  EXPECT_LT(flexed.knee_rate_max, 8.0);
  const FirstStep straight = first_step(true, 0.0);
  EXPECT_LT(straight.knee_at_off, 0.15);
  EXPECT_LT(straight.knee_min, 0.06);
}

TEST(BipedController, WalksTenStepsAtHalfAMeterPerSecondOnTheNativePlant) {
  // walk_0.5 with the thesis' sensors (joint angles and rates, the four contact switches): over
  // 15 s at least 10 foot strikes, no fall, and a mean velocity after the first 5 s within
  // 0.3-0.9 m/s of the demanded 0.5 (measured: 0.52 m/s over 30 s, 25 strikes, no fall).
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/walk_0.5.yaml");
  sim::WalkRecorder walk(sc.model);
  run_for(sc, 15.0, &walk);
  const sim::WalkMetrics w = walk.metrics();
  EXPECT_FALSE(w.fell) << w.fall_cause << " at " << w.t_fall.value_or(-1);
  EXPECT_GE(w.steps, 10);
  ASSERT_TRUE(w.mean_velocity.has_value());
  EXPECT_GT(*w.mean_velocity, 0.3);
  EXPECT_LT(*w.mean_velocity, 0.9);
}

TEST(BipedVelocityDemand, WalksBackwardsUnderADemandBelowZeroOrWhileTheMeanVelocityIsBelowTheThreshold) {
  // Ours (`backwards`): 1 while v_d < 0, or while the torso's velocity low-passed with tau is
  // below `below`. With T = 0.01, tau = 0.3 and the estimate moving at -1 m/s from rest, the
  // low-pass is -(1 - (1 - T / tau)^k) after k cycles: -0.033 after one, -0.066 after two, so
  // with below = -0.05 the signal turns on in the second cycle; one cycle at +1 m/s lifts the
  // low-pass to -0.066 + (1 + 0.066) / 30 = -0.031: off again.
  const model::Model m = model::load_model_file(kExamples + "/biped/biped.yaml");
  const control::BipedParts parts(m);
  const auto graph = [&](double demand) {
    auto est = std::make_shared<control::EstimateKinematics>(m);
    control::VelocityDemandOptions o;
    o.velocity = {{0.0, demand}}, o.period = 0.01, o.backward_below = -0.05, o.backward_tau = 0.3;
    auto g = std::make_unique<control::Graph>();
    g->input("time", 1), g->input("estimate", mechanics::StateVector(m).size());
    g->add(std::make_unique<control::EstimateKinematicsNode>(est));
    g->add(std::make_unique<control::VelocityDemand>(parts, est, o));
    g->finalize();
    g->reset();
    return g;
  };
  model::State s(m);
  mechanics::Kinematics kin(m);
  mechanics::complete_state(m, mechanics::spanning_tree(m), s, kin);
  const mechanics::StateVector sv(m);
  const auto step = [&](control::Graph& g, double vx) {
    control::Signals& sig = g.signals();
    s.Xdot[parts.torso].x = vx;
    sv.pack(s, sig[sig.id("estimate")]);
    g.cycle();
    return sig.scalar(sig.id("backwards"));
  };
  const auto forward = graph(0.3);
  EXPECT_EQ(step(*forward, -1.0), 0.0);  // low-pass -0.033
  EXPECT_EQ(step(*forward, -1.0), 1.0);  // -0.066
  EXPECT_EQ(step(*forward, 1.0), 0.0);   // -0.031
  const auto backward = graph(-0.2);     // a demand < 0 walks backwards whatever the motion
  EXPECT_EQ(step(*backward, 1.0), 1.0);
  control::VelocityDemandOptions bad;
  bad.backward_tau = 0.0;
  EXPECT_THROW(control::VelocityDemand(parts, std::make_shared<control::EstimateKinematics>(m), bad), std::invalid_argument);
}

TEST(BipedController, TurnsFromWalkingBackwardsToForwardsAsABackwardWalkerUntilItHasTurned) {
  // One of the random velocity schedules (python/biped_grid.py --grid random --seed 1 --schedule
  // 3 --velocities -0.5 1.0, run 4): from a bent start backwards at -0.157 m/s, then from 6 s to
  // 9.8 s a ramp to +0.107. Measured: with `backward_motion` (the default) it walks the schedule's
  // 40 s; with only the demand's sign deciding (`backward_motion: false`) the feet's lead, the
  // step's start and end and the heels' share switch to the forward walk while the robot still
  // walks backwards, and it falls at 10.17 s.
  std::ifstream in(kExamples + "/biped/cases/walk_0.5.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("  velocity: 0.5 ", "  velocity: [[0, -0.157], [6, -0.157], [9.778, 0.107]] ");
  for (const char* leg : {"r", "l"}) {
    replace(fmt::format("  knee_{}: 0.1\n", leg), fmt::format("  knee_{}: 0.191\n", leg));
    replace(fmt::format("  ankle_{}: -0.15\n", leg), fmt::format("  ankle_{}: -0.284\n", leg));
    replace(fmt::format("  hip_{}: 0.05\n", leg), fmt::format("  hip_{}: 0.003\n", leg));
  }
  const auto walk = [&](const std::string& key) {
    std::string y = yaml;
    y.insert(y.find('\n', y.find("\n  velocity: ") + 1), key);
    return walk_for(control::load_scenario_string(y, "walk_0.5.yaml", kExamples + "/biped/cases"), 14.0);
  };
  const sim::WalkMetrics turned = walk("");
  EXPECT_FALSE(turned.fell) << turned.fall_cause << " at " << turned.t_fall.value_or(-1);
  EXPECT_GE(turned.steps, 4);  // measured 5 in 14 s (slow: -0.157, then +0.107 m/s)
  const sim::WalkMetrics by_sign = walk("\n  backward_motion: false");
  EXPECT_TRUE(by_sign.fell);
  EXPECT_GT(by_sign.t_fall.value_or(0.0), 9.0);  // in the turn, not before it
}

TEST(BipedController, TheMeanVelocityIsTheDemandNotTheMinimum) {
  // Ours (VelocityDemand, `mean_gain`): (6.29) draws the torso to the demand only while the
  // support can brake it, so each step's minimum velocity sat at the demand and the mean 34 %
  // above (0.67 m/s at 0.5). The demand corrected by the mean's error brings the mean to within
  // 10 % (measured over 5-15 s: 0.52 with the correction, 0.67 without). Measured with the
  // stance feet's ball damping off, as the correction was made (with it, walk_0.5 walks at 0.55
  // without the correction: most of the excess came from the push-off it damps; see below).
  const auto mean_velocity = [](const char* gain) {
    const sim::Scenario sc = biped_case_with("walk_0.5.yaml", std::string("  ball_damping: 0\n  mean_gain: ") + gain);
    EXPECT_EQ(std::any_cast<const control::BipedControllerOptions&>(sc.controller.external).mean_gain, std::stod(gain));
    const sim::WalkMetrics w = walk_for(sc, 15.0);
    EXPECT_FALSE(w.fell) << "mean_gain " << gain << ": " << w.fall_cause << " at " << w.t_fall.value_or(-1);
    return w.mean_velocity.value_or(0.0);
  };
  const double corrected = mean_velocity("0.3"), thesis = mean_velocity("0");
  EXPECT_NEAR(corrected, 0.5, 0.05);
  EXPECT_GT(thesis, 0.6);
}

TEST(BipedController, WalksAtOneMeterPerSecondWithTheStanceBallDamped) {
  // Ours (ball_damping, docs/biped.md): a standing foot on its ball alone has its roll damped.
  // Without it and without heel_roll (a foot on its heel alone rolled toes-down), Table G.3's
  // 1e-8 on the foot's rotation, the optimum rolls the stance foot over its ball at up to
  // 20 rad/s, throwing the robot up, and walk_1.0 falls (measured: at 13.3 s; at 14.16 s before
  // toe_off and heel_roll); with it walk_1.0 walks the 30 s at the demand (measured: 39 strikes,
  // mean 1.00 m/s). (Since session 14 the run without ball damping but with heel_roll and
  // toe_off walks its 30 s too: 39 strikes.)
  const auto run = [](const char* damping, double duration, const std::string& more) {
    const sim::Scenario sc = biped_case_with("walk_1.0.yaml", std::string("  ball_damping: ") + damping + more);
    EXPECT_EQ(std::any_cast<const control::BipedControllerOptions&>(sc.controller.external).ball_damping, std::stod(damping));
    return walk_for(sc, duration);
  };
  const sim::WalkMetrics damped = run("10", 30.0, "");
  EXPECT_FALSE(damped.fell) << damped.fall_cause << " at " << damped.t_fall.value_or(-1);
  EXPECT_GE(damped.steps, 30);
  EXPECT_NEAR(damped.mean_velocity.value_or(0.0), 1.0, 0.1);
  const sim::WalkMetrics thesis = run("0", 20.0, "\n  heel_roll: 0");
  EXPECT_TRUE(thesis.fell);
}

TEST(BipedController, AStepHeelThatBouncesBackDoesNotTakeBackItsBall) {
  // The tuning grid's knees 0.2 / ankles -0.25 at a demanded 0.9 m/s (python/biped_grid.py).
  // Without the latch the stepping heel lifts, touches again, and each touch keeps the ball for a
  // cycle: the planned torques switch by 50-80 N m from cycle to cycle and the robot falls before
  // its first strike (measured: 0.4 s). With it the step goes on (measured: 30 s, 37 strikes).
  const auto run = [](bool latch) {
    sim::Scenario sc = biped_case_with("walk_0.5.yaml", std::string("  heel_off_latch: ") + (latch ? "true" : "false"));
    for (const char* d : {"knee_r", "knee_l"}) sc.initial_q[sc.model.dof_index(d)] = 0.2;
    for (const char* d : {"ankle_r", "ankle_l"}) sc.initial_q[sc.model.dof_index(d)] = -0.25;
    auto& o = std::any_cast<control::BipedControllerOptions&>(sc.controller.external);
    EXPECT_EQ(o.heel_off_latch, latch);
    o.velocity = {{0.0, 0.9}};
    return walk_for(sc, latch ? 10.0 : 3.0);
  };
  const sim::WalkMetrics latched = run(true);
  EXPECT_FALSE(latched.fell) << latched.fall_cause << " at " << latched.t_fall.value_or(-1);
  EXPECT_GE(latched.steps, 10);
  const sim::WalkMetrics thesis = run(false);
  EXPECT_TRUE(thesis.fell);
  EXPECT_LT(thesis.steps, 2);
}

TEST(BipedController, StopsAndStandsAfterAVelocityRampToZero) {
  // walk_0.5's start, the demand ramped from 0.5 m/s at 8 s to 0 at 12 s and held there. With the
  // mirrored IS (ours, is_mirrored) the robot comes to stand and is still standing at 25 s
  // (measured to 30 s: 9 strikes, torso at rest within 1 mm/s over 25-30 s). With Table 6.8's IS
  // the stopped robot rocks back, IS calls a step, and it falls (measured: at 22.8 s).
  const auto run = [](bool mirrored) {
    sim::Scenario sc = biped_case_with("walk_0.5.yaml", std::string("  is_mirrored: ") + (mirrored ? "true" : "false"));
    auto& o = std::any_cast<control::BipedControllerOptions&>(sc.controller.external);
    o.velocity = {{0.0, 0.5}, {8.0, 0.5}, {12.0, 0.0}};
    sim::WalkRecorder walk(sc.model);
    const sim::RunSummary r = run_for(sc, 25.0, &walk);
    return std::pair{walk.metrics(), r.final_state.Xdot[1].x};
  };
  const auto [stopped, v_end] = run(true);
  EXPECT_FALSE(stopped.fell) << stopped.fall_cause << " at " << stopped.t_fall.value_or(-1);
  EXPECT_GE(stopped.steps, 5);
  EXPECT_LT(std::abs(v_end), 0.01);
  EXPECT_TRUE(run(false).first.fell);
}

TEST(BipedController, WalksBackwardsAtFourTenthsOfAMetrePerSecond) {
  // walk_0.5's start with a demand of -0.4 m/s. With the backward laws (ours: the kept heel's
  // share of its foot's load and its weight, a foot on its ball rolled heel-down, steps called
  // and ended earlier, rule 7's longer lead, the rear knee bent in a wide stance; docs/biped.md)
  // no fall in 30 s, backward strikes at the demand (measured: 26 strikes, mean -0.37 m/s after
  // 5 s). Without them the torso runs back
  // over a ball and falls (measured: at 3.8 s).
  const auto run = [](bool backward) {
    sim::Scenario sc = biped_case_with("walk_0.5.yaml", backward ? "" : "  backward_heel_share: 0\n  backward_heel_weight: 0\n  backward_heel_down: 0\n  backward_start: 0\n  backward_end: 0\n  backward_lead: 0.8\n  backward_knee_bend: 0");
    std::any_cast<control::BipedControllerOptions&>(sc.controller.external).velocity = {{0.0, -0.4}};
    return walk_for(sc, 30.0);
  };
  const sim::WalkMetrics back = run(true);
  EXPECT_FALSE(back.fell) << back.fall_cause << " at " << back.t_fall.value_or(-1);
  EXPECT_GE(back.steps, 20);
  ASSERT_TRUE(back.mean_velocity.has_value());
  EXPECT_LT(*back.mean_velocity, -0.3);
  EXPECT_GT(*back.mean_velocity, -0.5);
  const sim::WalkMetrics off = run(false);
  EXPECT_TRUE(off.fell);
  EXPECT_LT(off.t_fall.value_or(99.0), 5.0);
}

TEST(BipedController, WalksBackwardsAtAQuarterMetrePerSecondWithTheBackwardLead) {
  // walk_0.5's start, a demand of -0.25 m/s. With rule 7's lead at 1.0 s while walking backwards
  // (ours, backward_lead) no fall in 30 s (measured: 20 strikes, mean -0.26 m/s); with the
  // thesis' 0.8 s the first backward step does not catch the torso (measured: falls at 1.6 s).
  const auto run = [](double lead) {
    sim::Scenario sc = biped_case_with("walk_0.5.yaml", "  backward_lead: " + std::to_string(lead));
    std::any_cast<control::BipedControllerOptions&>(sc.controller.external).velocity = {{0.0, -0.25}};
    return walk_for(sc, 30.0);
  };
  const sim::WalkMetrics back = run(1.0);
  EXPECT_FALSE(back.fell) << back.fall_cause << " at " << back.t_fall.value_or(-1);
  EXPECT_GE(back.steps, 15);
  ASSERT_TRUE(back.mean_velocity.has_value());
  EXPECT_LT(*back.mean_velocity, -0.2);
  EXPECT_GT(*back.mean_velocity, -0.35);
  const sim::WalkMetrics thesis = run(0.8);
  EXPECT_TRUE(thesis.fell);
  EXPECT_LT(thesis.t_fall.value_or(99.0), 5.0);
}

TEST(BipedController, TurnsFromAForwardToABackwardWalkWithTheRearKneeBent) {
  // walk_0.5's start, 0.5 m/s until 8 s, then linearly to -0.5 m/s at 14 s. The forward walk stops
  // in a wide stance (feet about 0.68 m apart); with the rear stance knee bent there (ours,
  // backward_knee_bend) the robot walks back (measured: 24 strikes, ends 2.4 m behind its start,
  // -0.21 m/s); without it the two stance knees held at pi/18 keep the torso where it stopped
  // (measured: 8 strikes, no fall, 4.6 m ahead of the start).
  const auto run = [](double bend) {
    sim::Scenario sc = biped_case_with("walk_0.5.yaml", "  backward_knee_bend: " + std::to_string(bend));
    std::any_cast<control::BipedControllerOptions&>(sc.controller.external).velocity = {{0.0, 0.5}, {8.0, 0.5}, {14.0, -0.5}};
    return walk_for(sc, 30.0);
  };
  const sim::WalkMetrics bent = run(4.0);
  EXPECT_FALSE(bent.fell) << bent.fall_cause << " at " << bent.t_fall.value_or(-1);
  EXPECT_GE(bent.steps, 18);
  EXPECT_LT(bent.distance, 0.0);  // back past where it started
  const sim::WalkMetrics held = run(0.0);
  EXPECT_FALSE(held.fell);
  EXPECT_LE(held.steps, 10);
  EXPECT_GT(held.distance, 4.0);  // it never came back
}

TEST(BipedController, RejectsABackwardHeelShareAboveOneWithItsLine) {
  try {
    biped_case_with("walk_0.5.yaml", "  backward_heel_share: 1.5");
    FAIL() << "expected an error";
  } catch (const model::ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("walk_0.5.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find("backward_heel_share"), std::string::npos) << what;
    EXPECT_NE(what.find("must be in [0, 1] (a share of the foot's load), got 1.5"), std::string::npos) << what;
  }
}

TEST(BipedController, KeepsWalkingThroughTheTransitionsOfAVelocitySchedule) {
  // The schedule case's robot and start with a schedule of slow changes, 0 -> 0.5 -> 0.3 -> 0.6
  // -> 0.2 m/s with linear changes of 2-3 s. Over 30 s no fall, and the strikes go on after every
  // change (measured in session 11: 21 strikes, mean 0.47 m/s; the case file's own schedule, to
  // 1.0 m/s, fell at 23.4 s then and walks its 40 s since session 12).
  std::ifstream in(kExamples + "/biped/cases/schedule.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find("  velocity: [");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, yaml.find('\n', at) - at,
               "  velocity: [[0, 0], [2, 0], [5, 0.5], [10, 0.5], [13, 0.3], [18, 0.3], [21, 0.6], [26, 0.6], [28, 0.2]]");
  const sim::Scenario sc = control::load_scenario_string(yaml, "schedule.yaml", kExamples + "/biped/cases");
  sim::WalkRecorder walk(sc.model);
  struct Strikes final : sim::RunObserver {  // the walk scores, and the times the switches touch down
    explicit Strikes(sim::WalkRecorder& w) : walk(w) {}
    sim::WalkRecorder& walk;
    std::vector<double> t;
    bool down[2] = {true, true};
    void on_sample(const sim::Sample& s) override {
      walk.on_sample(s);
      for (int foot = 0; foot < 2; ++foot) {
        const bool d = s.y->contact[2 * foot] + s.y->contact[2 * foot + 1] > 0;
        if (d && !down[foot]) t.push_back(s.t);
        down[foot] = d;
      }
    }
  } strikes(walk);
  run_for(sc, 30.0, &strikes);
  const sim::WalkMetrics w = walk.metrics();
  EXPECT_FALSE(w.fell) << w.fall_cause << " at " << w.t_fall.value_or(-1);
  EXPECT_GE(w.steps, 15);
  // A touchdown after each change of the demand has ended (10, 18, 26 s): the walk goes on.
  for (double t_change : {10.0, 18.0, 26.0}) {
    bool after = false;
    for (double t : strikes.t) after |= t > t_change + 1.0;
    EXPECT_TRUE(after) << "no touchdown after " << t_change + 1.0 << " s";
  }
}

TEST(BipedController, WalksThroughABackwardPushOfTwentyNewtonSecondsButNotFourHundred) {
  // walk_0.5 with an impulse on the torso at t = 3 s (scenario `disturbances`; the controller is
  // told nothing). -20 N s: the torso's velocity drops from 0.53 to 0.16 m/s, the stance foot
  // slips and its heel lifts for 3 ms; it walks on to 8 s (measured: -30 N s survives too, -40 N s
  // and more fall within 1.5 s). -400 N s: torso low at 3.19 s.
  std::ifstream in(kExamples + "/biped/cases/walk_0.5.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const auto pushed = [&](const char* impulse, double seconds) {
    const sim::Scenario sc = control::load_scenario_string(
        text.str() + "disturbances:\n  - {t: 3, body: torso, impulse: [" + impulse + ", 0]}\n", "walk_0.5.yaml",
        kExamples + "/biped/cases");
    sim::WalkRecorder walk(sc.model);
    const sim::RunSummary r = run_for(sc, seconds, &walk);
    EXPECT_EQ(r.disturbances.size(), 1u);
    return walk.metrics();
  };
  const sim::WalkMetrics light = pushed("-20", 8.0);
  EXPECT_FALSE(light.fell) << light.fall_cause << " at " << light.t_fall.value_or(-1);
  EXPECT_GE(light.steps, 6);
  const sim::WalkMetrics hard = pushed("-400", 3.4);
  EXPECT_TRUE(hard.fell);
  EXPECT_LT(hard.t_fall.value_or(10.0), 3.4);
}

TEST(BipedController, WalksThroughATenNewtonSecondPushOnTheMujocoPlantButNotFourHundred) {
  // walk_0.5_mujoco with an impulse on the torso at t = 4 s. Measured (10 s runs): -10, -5 and
  // +10 N s at 4 s walk on; -400 N s falls at 4.20 s. On this plant the threshold depends on the
  // phase of the step (docs/biped.md, "Pushes": -5 N s at 2.5 s falls, -10 N s at 6 s walks).
  if (!sim::plant_available("mujoco")) GTEST_SKIP() << "the MuJoCo plant is not part of this build";
  std::ifstream in(kExamples + "/biped/cases/walk_0.5_mujoco.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const auto pushed = [&](const char* impulse, double seconds) {
    const sim::Scenario sc = control::load_scenario_string(
        text.str() + "disturbances:\n  - {t: 4, body: torso, impulse: [" + impulse + ", 0]}\n", "walk_0.5_mujoco.yaml",
        kExamples + "/biped/cases");
    sim::WalkRecorder walk(sc.model);
    const sim::RunSummary r = run_for(sc, seconds, &walk, "mujoco");
    EXPECT_EQ(r.disturbances.size(), 1u);
    return walk.metrics();
  };
  const sim::WalkMetrics light = pushed("-10", 9.0);
  EXPECT_FALSE(light.fell) << light.fall_cause << " at " << light.t_fall.value_or(-1);
  EXPECT_GE(light.steps, 8);
  const sim::WalkMetrics hard = pushed("-400", 4.6);
  EXPECT_TRUE(hard.fell);
  EXPECT_GT(hard.t_fall.value_or(0.0), 4.0);  // after the push, not before
}

TEST(BipedController, WalksTenStepsAtHalfAMeterPerSecondOnTheMujocoPlant) {
  // walk_0.5_mujoco: walk_0.5 with debounced contact switches (MuJoCo's soft contacts chatter
  // from sample to sample). Over 20 s at least 15 foot strikes and no fall, the mean velocity
  // within 20 % of the demand (measured: 30 s, 26 strikes, 0.51 m/s; without the mean-velocity
  // correction it fell at 12.26 s after 15, and with the switches as read at 1.4 s after 2).
  if (!sim::plant_available("mujoco")) GTEST_SKIP() << "the MuJoCo plant is not part of this build";
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/walk_0.5_mujoco.yaml");
  ASSERT_EQ(sc.measurement.contact_debounce_on, 1);
  ASSERT_EQ(sc.measurement.contact_debounce_off, 2);
  sim::WalkRecorder walk(sc.model);
  run_for(sc, 20.0, &walk, "mujoco");
  const sim::WalkMetrics w = walk.metrics();
  EXPECT_FALSE(w.fell) << w.fall_cause << " at " << w.t_fall.value_or(-1);
  EXPECT_GE(w.steps, 15);
  ASSERT_TRUE(w.mean_velocity.has_value());
  EXPECT_NEAR(*w.mean_velocity, 0.5, 0.1);
}

TEST(BipedController, WithNoisyJointsTheFusionKeepsAOneMetrePerSecondWalkUp) {
  // walk_1.0 with joint noise sigma 0.005 rad (0.05 rad/s on the rates), measurement seed 4:
  // measured as read (the thesis' p = 1) the robot falls at 5.07 s; with the steady-state fusion
  // of those sigmas it walks (30 s: 38 strikes). Over seeds 1-20, 16 of 20 walk against 6.
  sim::Scenario sc = biped_case_with("walk_1.0.yaml", "  fusion: {steady_state: {sigma_q: 0.005, sigma_qdot: 0.05, sigma_a: 10}}\n");
  const size_t nm = sc.measurement.dofs.size();
  sc.measurement.sigma_q.assign(nm, 0.005), sc.measurement.sigma_qdot.assign(nm, 0.05), sc.measurement.seed = 4;
  sim::WalkRecorder fused(sc.model);
  run_for(sc, 15.0, &fused);
  EXPECT_FALSE(fused.metrics().fell) << fused.metrics().fall_cause << " at " << fused.metrics().t_fall.value_or(-1);
  EXPECT_GE(fused.metrics().steps, 15);
  std::any_cast<control::BipedControllerOptions&>(sc.controller.external).fusion = {};
  sim::WalkRecorder as_read(sc.model);
  run_for(sc, 8.0, &as_read);
  EXPECT_TRUE(as_read.metrics().fell);
}

TEST(BipedScenario, VelocityScheduleAndItsErrors) {
  const std::string& head = kBipedHead;
  const sim::Scenario sc = control::load_scenario_string(head + "controller: {type: biped_hierarchical, velocity: [[0, 0], [2, 0.5]]}\n");
  const auto& o = std::any_cast<const control::BipedControllerOptions&>(sc.controller.external);
  ASSERT_EQ(o.velocity.size(), 2u);
  EXPECT_EQ(o.velocity[1].second, 0.5);
  const std::string e = load_error(head + "controller: {type: biped_hierarchical, velocity: [[1, 0], [0, 0.5]]}\n");
  EXPECT_NE(e.find("walk.yaml:6"), std::string::npos) << e;  // a decreasing schedule
  EXPECT_NE(e.find("velocity"), std::string::npos) << e;
  try {
    control::load_scenario_string(head.substr(0, head.find("measurement")) + "measurement: {dofs: [hip_r]}\n"
                                  "controller: {type: biped_hierarchical}\n", "walk.yaml");
    FAIL() << "unmeasured actuated joints must be rejected";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("must be measured"), std::string::npos) << e.what();
  }
  const sim::Scenario capped = control::load_scenario_string(head + "controller: {type: biped_hierarchical, friction_margin: 0.8}\n");
  EXPECT_EQ(std::any_cast<const control::BipedControllerOptions&>(capped.controller.external).friction_margin, 0.8);
  try {
    control::load_scenario_string(head + "controller: {type: biped_hierarchical, friction_margin: 1.5}\n", "walk.yaml");
    FAIL() << "a friction margin beyond the cone must be rejected";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("walk.yaml:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("friction_margin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be in [0, 1] (a fraction of the friction cone), got 1.5"), std::string::npos)
        << e.what();
  }
  try {
    control::load_scenario_string(head + "controller: {type: biped_hierarchical, friction_margin: -0.1}\n", "walk.yaml");
    FAIL() << "a negative friction margin must be rejected";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("must be in [0, 1]"), std::string::npos) << e.what();
  }
}

}  // namespace
