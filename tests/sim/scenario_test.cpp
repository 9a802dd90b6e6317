// Tests of the scenario file loader (src/dyadic/sim/scenario.cpp, docs/scenario-format.md): the
// example scenarios load with what they say, defaults are as documented, the initial state is
// built from hinge coordinates, and every invalid input is a ModelError "FILE:LINE: FIELD: ..."
// with the message checked.
#include "dyadic/sim/scenario.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/run.hpp"

namespace dyadic::sim {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;

Scenario load(const std::string& yaml) { return load_scenario_string(yaml, "t.yaml", kExamples); }

/// what() of loading `yaml` as "t.yaml" (models relative to examples/), or "(loaded)".
std::string error_of_text(const std::string& yaml) {
  try {
    load(yaml);
    return "(loaded)";
  } catch (const model::ModelError& e) {
    return e.what();
  }
}

// The table of bad scenario files (scenario_errors.yaml): a valid base scenario and the edits
// that break it, each with the error it must give.
const YAML::Node& error_table() {
  static const YAML::Node table = YAML::LoadFile(std::string(DYADIC_SIM_TEST_DIR) + "/scenario_errors.yaml");
  return table;
}

/// The valid cart-pole scenario the error cases edit (the table's `base`).
std::string base_scenario() { return error_table()["base"].as<std::string>(); }

/// `text` with `${EXAMPLES}` replaced by the examples directory.
std::string expand(std::string text) {
  for (auto pos = text.find("${EXAMPLES}"); pos != std::string::npos; pos = text.find("${EXAMPLES}"))
    text.replace(pos, 11, kExamples);
  return text;
}

TEST(Scenario, ValidBaseLoadsWithWhatItSays) {
  const Scenario s = load(base_scenario());
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.model.name, "cartpole");
  EXPECT_EQ(s.duration, 2.0);
  EXPECT_EQ(s.sampling_period, 0.01);
  EXPECT_EQ(s.periods, 200);  // 2 / 0.01 is rounded to the nearest whole number, not ceil'ed
  // dofs: phi (rotation) first, then x
  ASSERT_EQ(s.model.dofs[0].name, "phi");
  EXPECT_EQ(s.initial_q[0], -kPi / 2);
  EXPECT_EQ(s.initial_q[1], 1.0);
  EXPECT_EQ(s.initial_qdot[1], 0.5);
  EXPECT_EQ(s.measurement.dofs, (std::vector<int>{1, 0}));
  EXPECT_EQ(s.measurement.sigma_q, (std::vector<double>{0.1, 0.01}));
  EXPECT_EQ(s.measurement.sigma_qdot, (std::vector<double>{0.2, 0.0}));
  EXPECT_EQ(s.measurement.seed, 42u);
  ASSERT_EQ(s.controller.type, ControllerSpec::Type::pd);
  ASSERT_EQ(s.controller.gains.size(), 1u);
  EXPECT_EQ(s.controller.gains[0].actuator, 0);
  EXPECT_EQ(s.controller.gains[0].dof, 1);  // u1 drives x
  EXPECT_EQ(s.controller.gains[0].kp, 10.0);
  EXPECT_EQ(s.controller.gains[0].kd, 2.0);
  EXPECT_EQ(s.controller.gains[0].q_ref, 0.5);
  EXPECT_EQ(s.u_lower, (std::vector<double>{-20.0}));  // the model's limits
  EXPECT_EQ(s.u_upper, (std::vector<double>{20.0}));
  EXPECT_EQ(s.csv_every, 1);
  EXPECT_FALSE(s.controller_model_override);
  EXPECT_EQ(&s.controller_model(), &s.model);
  EXPECT_FALSE(s.report);  // no `report:` block
}

// The `report:` block of dyadic report (docs/scenario-format.md): every key as written, the
// numbers and tolerances in file order; the rest of the scenario as without it.
TEST(Scenario, ReportBlockIsReadAsWritten) {
  const Scenario s = load(base_scenario() +
                          "report:\n"
                          "  title: \"Case 2: p21 = 120\"\n"
                          "  group: tuning\n"
                          "  groups: [noise, sampling]\n"
                          "  start: B\n"
                          "  thesis: \"up in the 1st try, about 100 N\"\n"
                          "  thesis_outcome: failure\n"
                          "  figures: 6.28-6.30\n"
                          "  thesis_numbers: {peak_force: 100, tries: 1}\n"
                          "  tolerance: {peak_force: 0.5}\n"
                          "  note: >-\n"
                          "    two\n"
                          "    lines\n");
  ASSERT_TRUE(s.report);
  const sim::ReportInfo& r = *s.report;
  EXPECT_EQ(r.title, "Case 2: p21 = 120");
  EXPECT_EQ(r.group, "tuning");
  EXPECT_EQ(r.groups, (std::vector<std::string>{"noise", "sampling"}));
  EXPECT_EQ(r.start, "B");
  EXPECT_EQ(r.thesis, "up in the 1st try, about 100 N");
  EXPECT_FALSE(r.thesis_succeeds);
  EXPECT_EQ(r.figures, "6.28-6.30");
  EXPECT_EQ(r.thesis_numbers, (std::vector<std::pair<std::string, double>>{{"peak_force", 100.0}, {"tries", 1.0}}));
  EXPECT_EQ(r.tolerance, (std::vector<std::pair<std::string, double>>{{"peak_force", 0.5}}));
  EXPECT_EQ(r.note, "two lines");
  EXPECT_EQ(s.periods, 200);
  // Only the title is required; a thesis' case succeeds unless it says otherwise.
  const Scenario t = load(base_scenario() + "report: {title: t}\n");
  ASSERT_TRUE(t.report);
  EXPECT_TRUE(t.report->thesis_succeeds);
  EXPECT_TRUE(t.report->thesis.empty());
  EXPECT_TRUE(t.report->thesis_numbers.empty());
}

TEST(Scenario, ContactDebounceIsOneNumberForBothOrOnePerDirection) {
  const auto with = [](const std::string& line) {
    std::string text = base_scenario();
    text.replace(text.find("seed: 42"), 8, line);
    return load(text).measurement;
  };
  const SensorOptions both = with("contact_debounce: 3");
  EXPECT_EQ(both.contact_debounce_on, 3);
  EXPECT_EQ(both.contact_debounce_off, 3);
  const SensorOptions each = with("contact_debounce: {on: 1, off: 2}");
  EXPECT_EQ(each.contact_debounce_on, 1);
  EXPECT_EQ(each.contact_debounce_off, 2);
  const SensorOptions off_only = with("contact_debounce: {off: 4}");
  EXPECT_EQ(off_only.contact_debounce_on, 1);
  EXPECT_EQ(off_only.contact_debounce_off, 4);
}

TEST(Scenario, DefaultsAreAsDocumented) {
  const Scenario s = load("model: pendulum.yaml\nduration: 1\nsampling_period: 0.1\n");
  EXPECT_EQ(s.periods, 10);
  EXPECT_EQ(s.measurement.dofs, (std::vector<int>{0}));  // every dof
  EXPECT_EQ(s.measurement.sigma_q, (std::vector<double>{0.0}));
  EXPECT_EQ(s.measurement.seed, 1u);
  EXPECT_EQ(s.measurement.contact_debounce_on, 1);  // switches as read
  EXPECT_EQ(s.measurement.contact_debounce_off, 1);
  EXPECT_EQ(s.controller.type, ControllerSpec::Type::zero);
  EXPECT_EQ(s.plant.method, NativePlantOptions::Method::kutta_merson);
  EXPECT_FALSE(s.backend);  // the file names no plant: the caller's choice, else native
  EXPECT_EQ(s.plant_backend(), "native");
  EXPECT_EQ(s.initial_q, (std::vector<double>{0.0}));
  EXPECT_TRUE(std::isinf(s.u_lower[0]) && s.u_lower[0] < 0);
  EXPECT_EQ(s.model_file, kExamples + "/pendulum.yaml");
}

TEST(Scenario, DisturbancesAsWritten) {
  const Scenario s = load(base_scenario() +
                          "disturbances:\n"
                          "  - {t: 1.5, body: pole, impulse: [-2, 0.5]}\n"
                          "  - {t: 0.25, body: cart, force: [3, -pi], duration: 0.1}\n");
  ASSERT_EQ(s.disturbances.size(), 2u);  // in file order
  const Disturbance& a = s.disturbances[0];
  EXPECT_EQ(a.kind, Disturbance::Kind::impulse);
  EXPECT_EQ(a.t, 1.5);
  EXPECT_EQ(a.body, 2);  // Model::bodies: ground, cart, pole
  EXPECT_EQ(a.value, (ga::Vec3{-2, 0.5, 0}));
  EXPECT_EQ(a.duration, 0.0);
  const Disturbance& b = s.disturbances[1];
  EXPECT_EQ(b.kind, Disturbance::Kind::force);
  EXPECT_EQ(b.body, 1);
  EXPECT_EQ(b.value, (ga::Vec3{3, -kPi, 0}));
  EXPECT_EQ(b.duration, 0.1);
  EXPECT_TRUE(load(base_scenario()).disturbances.empty());
  EXPECT_EQ(run_setup(s).disturbances.size(), 2u);
  // Spatial models take three components.
  const Scenario sp = load("model: floating_body.yaml\nduration: 1\nsampling_period: 0.1\n"
                           "disturbances: [{t: 0, body: box, impulse: [1, 2, 3]}]\n");
  ASSERT_EQ(sp.disturbances.size(), 1u);
  EXPECT_EQ(sp.disturbances[0].value, (ga::Vec3{1, 2, 3}));
}

TEST(Scenario, DurationNotAWholeNumberOfPeriodsEndsAtTheNextInstant) {
  const Scenario s = load("model: pendulum.yaml\nduration: 1.05\nsampling_period: 0.1\n");
  EXPECT_EQ(s.periods, 11);
}

TEST(Scenario, ActuatorLimitsChangeWhatTheControllerBelievesUnlessItHasItsOwnModel) {
  // A limit the scenario changes is the physical actuator's: the controller, built for the same
  // model, knows it. Only a controller_model may believe otherwise, and then the difference is said.
  const std::string base = "model: double_pendulum.yaml\nduration: 1\nsampling_period: 0.01\nactuator_limits: {tau2: [-3, ~]}\n";
  const Scenario same = load(base);
  EXPECT_EQ(same.controller_model().actuators[1].lower, -3.0);
  EXPECT_EQ(same.model.actuators[1].lower, -3.0);
  EXPECT_TRUE(limit_differences(same).empty());
  const Scenario own = load(base + "controller_model: double_pendulum.yaml\n");
  EXPECT_TRUE(std::isinf(own.controller_model().actuators[1].lower));  // its file's limits
  EXPECT_EQ(own.u_lower[1], -3.0);                                     // the plant's
  const std::vector<std::string> d = limit_differences(own);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].find("tau2"), std::string::npos) << d[0];
  EXPECT_NE(d[0].find("[-3, inf]"), std::string::npos) << d[0];
  EXPECT_NE(d[0].find("[-inf, inf]"), std::string::npos) << d[0];
}

TEST(Scenario, StopAfterFallIsSecondsOfALeggedRun) {
  const std::string head = "model: biped/biped.yaml\nduration: 2\nsampling_period: 0.01\n";
  EXPECT_EQ(load(head + "stop_after_fall: 0.25\n").stop_after_fall, 0.25);
  EXPECT_EQ(load(head + "stop_after_fall: 0\n").stop_after_fall, 0.0);  // at the fall's own sample
  EXPECT_FALSE(load(head).stop_after_fall.has_value());                  // run to the duration
}

TEST(Scenario, PlantLimitsOutputAndConstantInputs) {
  const Scenario s = load(R"(model: double_pendulum.yaml
duration: 1
sampling_period: 0.01
plant: {backend: mujoco, method: rk4, rk4_step: 0.0005, rtol: 1e-9, atol: 1e-11, max_step: 0.005, projection_tol: 1e-13,
        mujoco: {timestep: 0.0002, integrator: implicit, contacts: false, contact_timeconst: 0.02, drop_hinges: [elbow]}}
actuator_limits: {tau2: [-3, ~]}
controller: {type: constant, u: {tau2: 1.5}}
output: {csv_every: 10}
)");
  EXPECT_EQ(s.backend, "mujoco");
  EXPECT_EQ(s.plant_backend(), "mujoco");
  EXPECT_EQ(s.plant.method, NativePlantOptions::Method::rk4);
  EXPECT_EQ(s.plant.rk4_step, 0.0005);
  EXPECT_EQ(s.plant.rtol, 1e-9);
  EXPECT_EQ(s.plant.atol, 1e-11);
  EXPECT_EQ(s.plant.max_step, 0.005);
  EXPECT_EQ(s.plant.projection_tol, 1e-13);
  EXPECT_EQ(s.mujoco.timestep, 0.0002);
  EXPECT_EQ(s.mujoco.integrator, "implicit");
  EXPECT_EQ(s.mujoco.contacts, false);
  EXPECT_EQ(s.mujoco.contact_timeconst, 0.02);
  EXPECT_EQ(s.mujoco.drop_hinges, (std::vector<std::string>{"elbow"}));
  EXPECT_EQ(s.u_lower[1], -3.0);
  EXPECT_TRUE(std::isinf(s.u_upper[1]));
  EXPECT_TRUE(std::isinf(s.u_lower[0]));  // tau1 untouched: the model has no limits
  EXPECT_EQ(s.controller.type, ControllerSpec::Type::constant);
  EXPECT_EQ(s.controller.u, (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(s.csv_every, 10);

  const Scenario l = load("model: double_pendulum.yaml\nduration: 1\nsampling_period: 0.01\n"
                          "controller: {type: constant, u: [1, -2]}\n");
  EXPECT_EQ(l.controller.u, (std::vector<double>{1.0, -2.0}));
}

TEST(Scenario, ControllerModelWithOtherParameters) {
  // The thesis' case 5 (Table 6.3): the controller's model has other masses and pole length.
  const std::string cm = R"(name: cartpole_wrong
bodies:
  - {name: cart, mass: 0.8, inertia: 0}
  - {name: pole, mass: 0.12, inertia: 0}
hinges:
  - {name: track, alpha: ground, beta: cart, links: [{slides: [{axis: [1, 0], name: x, limits: [-5, 5]}]}]}
  - {name: pivot, alpha: cart, beta: pole, links: [{offset: [1.2, 0]}, {rotation: pin, dof: {name: phi}}]}
actuators:
  - {name: u1, dof: x, limits: [-20, 20]}
)";
  const std::string dir = ::testing::TempDir();
  {
    std::FILE* f = std::fopen((dir + "/cartpole_wrong.yaml").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(cm.c_str(), f);
    std::fclose(f);
  }
  const std::string yaml = "model: " + kExamples + "/cartpole/cartpole.yaml\ncontroller_model: " + dir +
                           "/cartpole_wrong.yaml\nduration: 1\nsampling_period: 0.01\n";
  const Scenario s = load_scenario_string(yaml, "t.yaml", dir);
  ASSERT_TRUE(s.controller_model_override);
  EXPECT_EQ(s.controller_model().bodies[1].mass, 0.8);
  EXPECT_EQ(s.model.bodies[1].mass, 1.0);
  EXPECT_EQ(s.controller_model_file, dir + "/cartpole_wrong.yaml");

  // A controller model with other dofs is refused.
  const std::string pendulum = "model: " + kExamples + "/cartpole/cartpole.yaml\ncontroller_model: " + kExamples +
                               "/pendulum.yaml\nduration: 1\nsampling_period: 0.01\n";
  try {
    load_scenario_string(pendulum, "t.yaml", dir);
    FAIL() << "loaded";
  } catch (const model::ModelError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "controller_model");
    EXPECT_NE(e.message().find("must have the plant model's dofs"), std::string::npos) << e.what();
  }
}

TEST(Scenario, ExampleScenariosLoad) {
  for (const char* name : {"cartpole_end_stop", "pendulum_release", "double_pendulum_passive", "biped_standing"}) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario_file(kExamples + "/scenarios/" + name + ".yaml");
    EXPECT_GT(s.periods, 0);
    EXPECT_FALSE(s.model.dofs.empty());
  }
  const Scenario cp = load_scenario_file(kExamples + "/scenarios/cartpole_end_stop.yaml");
  EXPECT_EQ(cp.controller.type, ControllerSpec::Type::constant);
  EXPECT_GT(cp.controller.u[0], 0.0);  // pushes towards +5 m
  const Scenario p = load_scenario_file(kExamples + "/scenarios/pendulum_release.yaml");
  EXPECT_NEAR(p.initial_q[0], kPi / 2, 1e-15);  // horizontal
  const Scenario b = load_scenario_file(kExamples + "/scenarios/biped_standing.yaml");
  EXPECT_EQ(b.controller.type, ControllerSpec::Type::pd);
  EXPECT_EQ(b.controller.gains.size(), b.model.actuators.size());
}

// The initial state: link spinors from the angles, rates, bodies along the spanning tree.
TEST(Scenario, InitialStateFromHingeCoordinates) {
  const Scenario s = load("model: pendulum.yaml\nduration: 1\nsampling_period: 0.1\n"
                          "initial: {phi: {position: pi/2, rate: 2}}\n");
  const model::State st = initial_state(s);
  EXPECT_NEAR(st.link_spinor[0].a, std::cos(kPi / 4), 1e-15);
  EXPECT_NEAR(st.link_spinor[0].b.z, std::sin(kPi / 4), 1e-15);
  EXPECT_EQ(st.theta[0], 2.0);
  // Horizontal: the rod's centre 0.5 m along +e1, moving at 2 * 0.5 m/s along +e2.
  EXPECT_NEAR(st.X[1].x, 0.5, 1e-15);
  EXPECT_NEAR(st.X[1].y, 0.0, 1e-15);
  EXPECT_NEAR(st.Xdot[1].y, 1.0, 1e-15);
  EXPECT_NEAR(st.omega[1].z, 2.0, 1e-15);
}

// The biped's standing scenario satisfies every hinge, loops (heels, left hip) included.
TEST(Scenario, BipedStandingStartsConsistent) {
  const Scenario s = load_scenario_file(kExamples + "/scenarios/biped_standing.yaml");
  const model::State st = initial_state(s);
  mechanics::Kinematics kin(s.model);
  kin.update(s.model, st);
  for (int a = 0; a < s.model.num_hinges(); ++a) {
    SCOPED_TRACE(s.model.hinges[a].name);
    const int beta = s.model.hinges[a].beta;
    EXPECT_LT(ga::norm(kin.end(a).s - st.X[beta]), 1e-12);
    EXPECT_GT(std::abs(ga::dot4(kin.end(a).S, st.R[beta])), 1.0 - 1e-12);
  }
  // Both feet flat on the ground, the torso upright above them.
  for (const char* foot : {"foot_r", "foot_l"})
    for (int b = 1; b <= s.model.num_bodies(); ++b)
      if (s.model.bodies[b].name == foot) {
        EXPECT_NEAR(st.X[b].y, 0.0, 1e-12);
      }
  EXPECT_NEAR(st.R[1].b.z, 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Bad files: each message checked

TEST(ScenarioErrors, EveryCaseOfTheTableGivesItsMessage) {
  const std::string base = base_scenario();
  ASSERT_EQ(error_of_text(base), "(loaded)");
  const YAML::Node cases = error_table()["cases"];
  ASSERT_GE(cases.size(), 60u);
  for (const YAML::Node& c : cases) {
    const int table_line = c.Mark().line + 1;
    SCOPED_TRACE("tests/sim/scenario_errors.yaml:" + std::to_string(table_line));
    std::string yaml = base;
    if (c["text"]) {
      yaml = c["text"].as<std::string>();
    } else if (c["append"]) {
      yaml += c["append"].as<std::string>();
    } else {
      const std::string from = c["replace"].as<std::string>();
      const auto pos = yaml.find(from);
      ASSERT_NE(pos, std::string::npos) << "the base has no '" << from << "'";
      yaml.replace(pos, from.size(), c["with"].as<std::string>());
    }
    const std::string what = error_of_text(yaml);
    const std::string prefix = "t.yaml:" + c["line"].as<std::string>() + ": " + c["field"].as<std::string>() + ": ";
    EXPECT_EQ(what.substr(0, prefix.size()), prefix) << what;
    EXPECT_NE(what.find(expand(c["message"].as<std::string>())), std::string::npos)
        << "expected '" << expand(c["message"].as<std::string>()) << "' in\n" << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// A problem inside the model file names the model file; a missing scenario file is an error too.
TEST(ScenarioErrors, ModelFileProblemsNameTheModelFile) {
  const std::string bad_model = ::testing::TempDir() + "/bad_model.yaml";
  {
    std::ofstream f(bad_model);
    f << "name: m\nbodies:\n  - {name: a, mass: -1, inertia: 0}\nhinges: []\n";
  }
  std::string yaml = base_scenario();
  yaml.replace(yaml.find("cartpole/cartpole.yaml"), 22, bad_model);
  EXPECT_EQ(error_of_text(yaml), bad_model + ":3: bodies[0].mass: the mass must be > 0, got -1");
  try {
    load_scenario_file("/nonexistent/s.yaml");
    FAIL();
  } catch (const model::ModelError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/s.yaml:1: file: no such file");
  }
}

}  // namespace
}  // namespace dyadic::sim
