// The ground profile (scenario `ground:`, src/dyadic/model/ground.hpp): h(x) itself, the scenario
// key, and both plants on it — a ball and a two-point foot resting, landing and sliding on a slope
// and on a step, held at the profile's height with the contact force along its normal and tangent
// (native: rigid, exact; MuJoCo: boxes under soft contacts), and the flat profile unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/model/ground.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/model/mjcf_export.hpp"
#include "dyadic/sim/mujoco_plant.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::sim {
namespace {

using model::GroundProfile;
constexpr double kG = 9.81;

GroundProfile profile(std::vector<double> x, std::vector<double> h) { return {std::move(x), std::move(h)}; }
const GroundProfile kSlope5 = profile({-10, 10}, {-0.5, 0.5});       // 5 % up through (0, 0)
const GroundProfile kStepUp = profile({-0.5, -0.49}, {0.0, 0.03});   // 3 cm up at x = -0.5 (1 cm ramp)

// A contact hinge from the ground to `body` whose contact point is at body coordinate (xc, 0): the
// pin and the slides t (friction mu) and n (contact, surface 0) in the ground's frame, so the
// contact point is at (s'_t, s'_n) in the world.
std::string contact_hinge(const std::string& name, const std::string& body, double xc, double mu) {
  return "  - name: " + name + "\n    alpha: ground\n    beta: " + body + "\n    links:\n      - offset: [" +
         std::to_string(-xc) + ", 0]\n      - {rotation: pin, slides: [{axis: [1, 0], name: " + name +
         ".t, friction: " + std::to_string(mu) + "}, {axis: [0, 1], name: " + name + ".n, contact: true, limits: [0, ~]}]}\n";
}
// A ball: one contact point at the centre of mass (so friction exerts no torque).
model::Model ball(double mu) {
  return model::load_model_string("name: ball\nspace: planar\nbodies:\n  - {name: ball, mass: 1.0, inertia: 0.01}\nhinges:\n" +
                                      contact_hinge("c", "ball", 0.0, mu),
                                  "ball.yaml");
}
// A foot: contact points (ball, heel) at +-0.1 e1 of the centre, 2 kg, as the biped's.
model::Model foot(double mu) {
  return model::load_model_string("name: foot\nspace: planar\nbodies:\n  - {name: foot, mass: 2.0, inertia: 0.02}\nhinges:\n" +
                                      contact_hinge("ball", "foot", 0.1, mu) + contact_hinge("heel", "foot", -0.1, mu),
                                  "foot.yaml");
}
int dof(const model::Model& m, const std::string& n) { return m.dof_index(n); }
double& s_of(const model::Model& m, model::State& s, const std::string& n) { return s.s[m.dofs[dof(m, n)].index_in_kind]; }
double s_of(const model::Model& m, const model::State& s, const std::string& n) { return s.s[m.dofs[dof(m, n)].index_in_kind]; }
double sdot_of(const model::Model& m, const model::State& s, const std::string& n) { return s.sdot[m.dofs[dof(m, n)].index_in_kind]; }

void complete(const model::Model& m, model::State& s) {
  mechanics::Kinematics kin(m);
  mechanics::complete_state(m, mechanics::spanning_tree(m), s, kin);
}
// The ball at (x, y), at rest.
model::State ball_at(const model::Model& m, double x, double y) {
  model::State s(m);
  s_of(m, s, "c.t") = x, s_of(m, s, "c.n") = y;
  complete(m, s);
  return s;
}
// The foot with its ball point at (x, y) and its heel at (x, y) - 0.2 (cos phi, sin phi).
model::State foot_at(const model::Model& m, double x, double y, double phi) {
  model::State s(m);
  for (const auto& h : m.hinges) s.link_spinor[h.links[1].spinor] = ga::from_axis_angle({0, 0, 1}, phi);
  s_of(m, s, "ball.t") = x, s_of(m, s, "ball.n") = y;
  s_of(m, s, "heel.t") = x - 0.2 * std::cos(phi), s_of(m, s, "heel.n") = y - 0.2 * std::sin(phi);
  complete(m, s);
  return s;
}

std::unique_ptr<Plant> plant_on(const std::string& backend, const model::Model& m, const GroundProfile& g) {
  if (backend == "native") {
    NativePlantOptions o;
    o.ground = g;
    return std::make_unique<NativePlant>(m, o);
  }
  MujocoPlantOptions o;
  o.ground = g;
  return std::make_unique<MujocoPlant>(m, o);
}

// Height of a contact point above the profile.
double clearance(const model::Model& m, const model::State& s, const GroundProfile& g, const std::string& hinge) {
  return s_of(m, s, hinge + ".n") - g.height(s_of(m, s, hinge + ".t"));
}

// ---- the profile

TEST(GroundProfile, IsPiecewiseLinearAndConstantBeyondItsEnds) {
  const GroundProfile g = profile({0, 1, 3}, {0, 0.1, -0.1});
  EXPECT_EQ(g.height(-5), 0.0);
  EXPECT_DOUBLE_EQ(g.height(0.5), 0.05);
  EXPECT_DOUBLE_EQ(g.height(2), 0.0);
  EXPECT_DOUBLE_EQ(g.height(7), -0.1);
  EXPECT_EQ(g.slope(-1), 0.0);
  EXPECT_DOUBLE_EQ(g.slope(0.5), 0.1);
  EXPECT_DOUBLE_EQ(g.slope(1.0), -0.1);  // at a kink: the segment to its right
  EXPECT_EQ(g.slope(3.0), 0.0);
  EXPECT_FALSE(g.flat());
  EXPECT_TRUE(profile({0, 1}, {0, 0}).flat());
  EXPECT_TRUE(GroundProfile{}.flat());
}

TEST(GroundProfile, ContactsMustBeVerticalSlidesOnTheGround) {
  EXPECT_EQ(model::ground_contacts(foot(0.5)).size(), 2u);
  const model::Model cartpole = model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cartpole.yaml");
  try {
    model::ground_contacts(cartpole);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no contacts"), std::string::npos) << e.what();
  }
}

TEST(GroundProfile, TheScenarioKeyReachesBothPlantsAndTheSwitches) {
  const Scenario sc = load_scenario_string("model: biped/biped.yaml\nduration: 1\nsampling_period: 0.01\n"
                                           "ground: {profile: [[2.0, 0], [2.01, 0.03]]}\n", "t.yaml", DYADIC_EXAMPLES_DIR);
  EXPECT_EQ(sc.ground.x, (std::vector<double>{2.0, 2.01}));
  EXPECT_EQ(sc.ground.h, (std::vector<double>{0.0, 0.03}));
  EXPECT_EQ(sc.measurement.ground.h, sc.ground.h);
  // A flat profile needs no contacts: the cart-pole takes it (and nothing changes).
  const Scenario cp = load_scenario_string("model: cartpole/cartpole.yaml\nduration: 1\nsampling_period: 0.01\n"
                                           "ground: {profile: [[0, 0], [1, 0]]}\n", "t.yaml", DYADIC_EXAMPLES_DIR);
  EXPECT_TRUE(cp.ground.flat());
}

// ---- the native plant

TEST(GroundNative, ABallAtRestOnAFivePercentSlopeSticksOnItWithTheForceInTheCone) {
  const model::Model m = ball(0.5);
  NativePlant plant(m, {.ground = kSlope5});
  plant.reset(ball_at(m, 0.3, kSlope5.height(0.3)));
  plant.set_input(std::vector<double>{});
  plant.advance(1.0);
  const model::State& s = plant.state();
  EXPECT_NEAR(s_of(m, s, "c.t"), 0.3, 1e-12);
  EXPECT_NEAR(clearance(m, s, kSlope5, "c"), 0.0, 1e-12);
  EXPECT_TRUE(plant.dof_held()[dof(m, "c.n")] && plant.dof_held()[dof(m, "c.t")]);
  // Static: the ground carries m g; along the normal m g cos, along the tangent m g sin (< mu).
  const double fx = plant.dof_forces()[dof(m, "c.t")], fy = plant.dof_forces()[dof(m, "c.n")];
  EXPECT_NEAR(fx, 0.0, 1e-9);
  EXPECT_NEAR(fy, kG, 1e-9);
}

TEST(GroundNative, ABallSlidesDownAFortyFiveDegreeSlopeAtGTimesSinMinusMuCos) {
  const model::Model m = ball(0.5);
  const GroundProfile g = profile({-10, 10}, {10, -10});  // 45 deg, down towards +x
  NativePlant plant(m, {.ground = g});
  plant.reset(ball_at(m, 0.0, 0.0));
  plant.set_input(std::vector<double>{});
  const double a = kG * (std::sqrt(0.5) - 0.5 * std::sqrt(0.5));  // along the slope
  for (int k = 1; k <= 50; ++k) {
    plant.advance(0.01 * k);
    const model::State& s = plant.state();
    const double t = 0.01 * k, along = 0.5 * a * t * t;
    ASSERT_NEAR(s_of(m, s, "c.t"), along * std::sqrt(0.5), 1e-7) << "t = " << t;
    ASSERT_NEAR(clearance(m, s, g, "c"), 0.0, 1e-10) << "t = " << t;
    ASSERT_NEAR(sdot_of(m, s, "c.n") + sdot_of(m, s, "c.t"), 0.0, 1e-9) << "t = " << t;  // along the slope
  }
  // The contact force: normal f_n = m g cos 45 along n = (1, 1)/sqrt 2, friction -mu f_n along t = (1, -1)/sqrt 2.
  const double fx = plant.dof_forces()[dof(m, "c.t")], fy = plant.dof_forces()[dof(m, "c.n")];
  const double fn = (fx + fy) * std::sqrt(0.5), ft = (fx - fy) * std::sqrt(0.5);
  EXPECT_NEAR(fn, kG * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(ft, -0.5 * fn, 1e-9);
}

TEST(GroundNative, ABallDroppedOnTheStepTopLandsAndRestsAtItsHeight) {
  const model::Model m = ball(0.5);
  NativePlant plant(m, {.ground = kStepUp});
  plant.reset(ball_at(m, -0.3, 0.13));
  plant.set_input(std::vector<double>{});
  std::vector<PlantEvent> events;
  for (int k = 1; k <= 50; ++k) {
    plant.advance(0.01 * k);
    for (const PlantEvent& e : plant.take_events()) events.push_back(e);
  }
  const model::State& s = plant.state();
  EXPECT_NEAR(s_of(m, s, "c.n"), 0.03, 1e-12);
  EXPECT_NEAR(s_of(m, s, "c.t"), -0.3, 1e-12);
  EXPECT_TRUE(plant.dof_held()[dof(m, "c.n")]);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].what, "lower bound reached");
  EXPECT_NEAR(events[0].t, std::sqrt(2 * 0.1 / kG), 1e-6);  // fell 10 cm, not 13
}

TEST(GroundNative, ABallLandingOnASlopeLosesItsNormalVelocityAndSlidesOnAlongIt) {
  // Thrown at the 45 deg slope of the last test with mu = 0.5: the plastic impact stops it (it
  // sticks first), the boundary test lets it slide along the slope (n . v = 0 from then on).
  const model::Model m = ball(0.5);
  const GroundProfile g = profile({-10, 10}, {10, -10});
  NativePlant plant(m, {.ground = g});
  model::State s0 = ball_at(m, 0.0, 0.05);
  s0.sdot[m.dofs[dof(m, "c.t")].index_in_kind] = 1.0;  // forward, over the slope falling away
  complete(m, s0);
  plant.reset(s0);
  plant.set_input(std::vector<double>{});
  bool landed = false;
  for (int k = 1; k <= 100; ++k) {
    plant.advance(0.005 * k);
    for (const PlantEvent& e : plant.take_events()) landed = landed || e.what == "lower bound reached";
    const model::State& s = plant.state();
    EXPECT_GE(clearance(m, s, g, "c"), -1e-10) << "t = " << plant.time();
    if (landed) {
      ASSERT_NEAR(clearance(m, s, g, "c"), 0.0, 1e-10) << "t = " << plant.time();
      ASSERT_NEAR(sdot_of(m, s, "c.n") + sdot_of(m, s, "c.t"), 0.0, 1e-9) << "t = " << plant.time();
    }
  }
  EXPECT_TRUE(landed);
  EXPECT_GT(sdot_of(m, plant.state(), "c.t"), 0.1);  // sliding down
}

TEST(GroundNative, AFootSlidesDownASteepRampOnBothPointsWithoutLeavingIt) {
  // Both points on a ramp of slope -3 (the 1 cm ramp of a 3 cm step), mu = 0.5: the foot slides
  // down at g (sin - mu cos) and stays on it. (The two contact hinges close a loop: a projection
  // that moved a sliding point's x would leave its snapped height 3 dx off, growing each step.)
  const model::Model m = foot(0.5);
  const GroundProfile g = profile({-1, 1}, {3, -3});
  NativePlant plant(m, {.ground = g});
  plant.reset(foot_at(m, 0.05, g.height(0.05), std::atan(-3.0)));  // the heel uphill of the ball
  plant.set_input(std::vector<double>{});
  const double c = 1 / std::sqrt(10.0), a = kG * (3 * c - 0.5 * c);
  for (int k = 1; k <= 30; ++k) {
    plant.advance(0.01 * k);
    const model::State& s = plant.state();
    ASSERT_NEAR(clearance(m, s, g, "ball"), 0.0, 1e-10) << "t = " << plant.time();
    ASSERT_NEAR(clearance(m, s, g, "heel"), 0.0, 1e-10) << "t = " << plant.time();
  }
  EXPECT_NEAR(s_of(m, plant.state(), "ball.t") - 0.05, 0.5 * a * 0.09 * c, 1e-7);
}

TEST(GroundNative, AFlatProfileIsTheFlatGroundBitForBit) {
  const model::Model m = foot(0.5);
  model::State s0 = foot_at(m, 0.2, 0.1, 0.15);
  s0.sdot[m.dofs[dof(m, "ball.t")].index_in_kind] = 0.3;
  model::State s0c = s0;
  NativePlant flat(m), zero(m, {.ground = profile({0, 1}, {0, 0})});
  flat.reset(s0), zero.reset(s0c);
  flat.set_input(std::vector<double>{}), zero.set_input(std::vector<double>{});
  for (int k = 1; k <= 60; ++k) flat.advance(0.01 * k), zero.advance(0.01 * k);
  EXPECT_EQ(flat.state().s, zero.state().s);
  EXPECT_EQ(flat.state().sdot, zero.state().sdot);
  EXPECT_EQ(flat.statistics().steps, zero.statistics().steps);
}

TEST(GroundNative, AFlatProfileAtAHeightIsTheModelsSurfaceRaised) {
  // A profile constant at 0.2 m (not "flat": the terrain code path) against the same ball whose
  // contact surface is 0.2 m: the same landing and rest.
  const model::Model m = ball(0.5);
  std::string text = "name: ball\nspace: planar\nbodies:\n  - {name: ball, mass: 1.0, inertia: 0.01}\nhinges:\n" +
                     contact_hinge("c", "ball", 0.0, 0.5);
  text.replace(text.find("limits: [0, ~]"), 14, "limits: [0.2, ~]");
  const model::Model raised = model::load_model_string(text, "raised.yaml");
  NativePlant a(m, {.ground = profile({-1, 1}, {0.2, 0.2})}), b(raised);
  model::State s0 = ball_at(m, 0.0, 0.5);
  s0.sdot[m.dofs[dof(m, "c.t")].index_in_kind] = 0.4;
  model::State s1 = s0;
  a.reset(s0), b.reset(s1);
  a.set_input(std::vector<double>{}), b.set_input(std::vector<double>{});
  for (int k = 1; k <= 50; ++k) {
    a.advance(0.01 * k), b.advance(0.01 * k);
    ASSERT_NEAR(s_of(m, a.state(), "c.n"), s_of(m, b.state(), "c.n"), 1e-9) << "t = " << a.time();
    ASSERT_NEAR(s_of(m, a.state(), "c.t"), s_of(m, b.state(), "c.t"), 1e-9) << "t = " << a.time();
  }
  EXPECT_NEAR(s_of(m, a.state(), "c.n"), 0.2, 1e-12);
}

// ---- both plants: the same heights

// A foot set down level-with-the-ground on `g` (both points on it) and left for a second: it stays
// where it was put, both points at the profile's height.
struct Rest {
  double ball = 0, heel = 0, drift = 0;  // clearances [m], horizontal drift [m]
};
Rest foot_at_rest(const std::string& backend, const GroundProfile& g, double x, double phi) {
  const model::Model m = foot(0.8);
  auto plant = plant_on(backend, m, g);
  plant->reset(foot_at(m, x, g.height(x), phi));
  plant->set_input(std::vector<double>{});
  plant->advance(1.0);
  const model::State& s = plant->state();
  return {clearance(m, s, g, "ball"), clearance(m, s, g, "heel"), std::abs(s_of(m, s, "ball.t") - x)};
}

TEST(GroundBothPlants, AFootRestsOnAFivePercentSlopeAndOnTheStepTopAtTheProfilesHeight) {
  const double phi = std::atan(0.05);
  for (const char* backend : {"native", "mujoco"}) {
    if (!plant_available(backend)) continue;
    SCOPED_TRACE(backend);
    const bool native = std::string(backend) == "native";
    const double tol = native ? 1e-12 : 2e-5;  // MuJoCo's soft contacts sink in a little
    const Rest slope = foot_at_rest(backend, kSlope5, 0.3, phi);
    std::printf("%s on the 5 %% slope: clearances %.2e %.2e m, drift %.2e m\n", backend, slope.ball, slope.heel, slope.drift);
    EXPECT_NEAR(slope.ball, 0.0, tol);
    EXPECT_NEAR(slope.heel, 0.0, tol);
    EXPECT_LT(slope.drift, native ? 1e-12 : 1e-4);  // mu = 0.8 > 0.05: it sticks
    const Rest step = foot_at_rest(backend, kStepUp, 0.0, 0.0);  // heel at -0.2, on the top
    std::printf("%s on the step top: clearances %.2e %.2e m, drift %.2e m\n", backend, step.ball, step.heel, step.drift);
    EXPECT_NEAR(step.ball, 0.0, tol);
    EXPECT_NEAR(step.heel, 0.0, tol);
    EXPECT_LT(step.drift, native ? 1e-12 : 1e-4);
  }
}

TEST(GroundBothPlants, ABallDroppedOnTheStepTopRestsAtTheSameHeightOnBoth) {
  double y[2] = {0, 0};
  int i = 0;
  for (const char* backend : {"native", "mujoco"}) {
    if (!plant_available(backend)) continue;
    const model::Model m = ball(0.5);
    auto plant = plant_on(backend, m, kStepUp);
    plant->reset(ball_at(m, -0.3, 0.13));
    plant->set_input(std::vector<double>{});
    plant->advance(0.6);
    y[i++] = s_of(m, plant->state(), "c.n");
  }
  if (i < 2) GTEST_SKIP() << "one plant only";
  std::printf("ball on the step top: native %.9f m, MuJoCo %.9f m\n", y[0], y[1]);
  EXPECT_NEAR(y[0], 0.03, 1e-12);
  EXPECT_NEAR(y[1], y[0], 2e-5);
}

TEST(GroundBothPlants, ABallSlidesDownTheSlopeAsFarOnBoth) {
  const GroundProfile g = profile({-10, 10}, {10, -10});
  double x[2] = {0, 0};
  int i = 0;
  for (const char* backend : {"native", "mujoco"}) {
    if (!plant_available(backend)) continue;
    const model::Model m = ball(0.5);
    auto plant = plant_on(backend, m, g);
    plant->reset(ball_at(m, 0.0, 0.0));
    plant->set_input(std::vector<double>{});
    plant->advance(0.5);
    x[i] = s_of(m, plant->state(), "c.t");
    EXPECT_NEAR(clearance(m, plant->state(), g, "c"), 0.0, 5e-4) << backend;  // MuJoCo's sliding contacts hop
    ++i;
  }
  if (i < 2) GTEST_SKIP() << "one plant only";
  std::printf("ball down the 45 deg slope in 0.5 s: native x = %.6f m, MuJoCo %.6f m\n", x[0], x[1]);
  EXPECT_NEAR(x[1], x[0], 0.02 * x[0]);
}

TEST(GroundMjcf, AProfileBecomesOneBoxPerSegmentWithAPairPerContact) {
  model::MjcfOptions o;
  o.contacts = true;
  o.ground = profile({0, 1, 2}, {0, 0.1, 0.1});
  const model::MjcfLayout L = model::mjcf_layout(foot(0.5), o);
  ASSERT_EQ(L.planes.size(), 1u);
  ASSERT_EQ(L.planes[0].boxes.size(), 4u);  // the left end, 2 segments, the right end
  const std::string xml = model::export_mjcf(foot(0.5), o);
  EXPECT_EQ(xml.find("type=\"plane\""), std::string::npos);
  EXPECT_NE(xml.find("<pair name=\"heel.3\" geom1=\"ground.3\""), std::string::npos) << xml;
  // The box of segment 1 (0, 0) - (1, 0.1): its top face's centre, lowered by the sphere radius.
  const auto& b = L.planes[0].boxes[1];
  const double n = std::sqrt(1.01);
  EXPECT_NEAR(b.centre.x + b.half_thickness * (-0.1 / n) + o.contact_radius * (-0.1 / n), 0.5, 1e-12);
  EXPECT_NEAR(b.centre.y + (b.half_thickness + o.contact_radius) / n, 0.05, 1e-12);
}

// ---- the contact switches touch the real ground (the controller is told nothing else)

TEST(GroundSensors, ASwitchReadsTheGroundUnderItsContact) {
  const model::Model m = ball(0.5);
  SensorOptions o;
  o.dofs = {dof(m, "c.t")};
  o.ground = profile({0.0, 0.01}, {0.0, -0.03});  // 3 cm down at x = 0
  Sensors on_profile(m, o);
  o.ground = {};
  Sensors flat(m, o);
  for (const auto& [x, y, on, off] : std::vector<std::tuple<double, double, int, int>>{
           {-0.2, 0.0, 1, 1}, {0.2, 0.0, 0, 1}, {0.2, -0.03, 1, 1}}) {
    const model::State s = ball_at(m, x, y);
    on_profile.reset(s), flat.reset(s);
    EXPECT_EQ(on_profile.measure(0.0, s, {}).contact[0], on) << x << " " << y;
    EXPECT_EQ(flat.measure(0.0, s, {}).contact[0], off) << x << " " << y;
  }
}

}  // namespace
}  // namespace dyadic::sim
