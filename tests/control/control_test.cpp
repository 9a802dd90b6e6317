// The controller framework (graph, signals, weights) and the standard nodes against hand-computed
// cases; the cart-pole controller in closed loop on both plants; scenario errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "dyadic/control/boundary_test.hpp"
#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/constraint_fits.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/graph.hpp"
#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/model_signals.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/control/update_extrapolation.hpp"
#include "dyadic/control/weights.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/task.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/run.hpp"

namespace {

using namespace dyadic;
using control::Graph;
using control::Level;
using control::Port;
using control::Signals;
using control::SignalId;

const std::string kExamples = DYADIC_EXAMPLES_DIR;
const double kPi = std::numbers::pi;

model::Model cartpole() { return model::load_model_file(kExamples + "/cartpole/cartpole.yaml"); }

// ---- weights (6.20), (6.21)

TEST(Weights, LimitClamps) {
  EXPECT_EQ(control::limit(0, 1, -0.5), 0.0);
  EXPECT_EQ(control::limit(0, 1, 0.25), 0.25);
  EXPECT_EQ(control::limit(0, 1, 3.0), 1.0);
}

TEST(Weights, InterpIsPiecewiseLinearAndConstantOutside) {
  // (6.22): interp{(-2, 1e-5), (-1, 1e-5), (0, 1e-6), (1, 1e-5), (2, 1e-5)}
  const control::Interp f{{-2, 1e-5}, {-1, 1e-5}, {0, 1e-6}, {1, 1e-5}, {2, 1e-5}};
  EXPECT_DOUBLE_EQ(f(-5), 1e-5);
  EXPECT_DOUBLE_EQ(f(-0.5), 0.5 * (1e-5 + 1e-6));
  EXPECT_DOUBLE_EQ(f(0), 1e-6);
  EXPECT_DOUBLE_EQ(f(0.25), 1e-6 + 0.25 * (1e-5 - 1e-6));
  EXPECT_DOUBLE_EQ(f(7), 1e-5);
  EXPECT_THROW(control::Interp({{0, 1}, {0, 2}}), std::invalid_argument);
  EXPECT_THROW(control::Interp(std::vector<std::pair<double, double>>{}), std::invalid_argument);
}

// ---- the graph: evaluation order and feedback

TEST(Graph, EvaluatesByLevelThenInsertionAndFeedbackSeesThePreviousCycle) {
  auto g = std::make_unique<Graph>();
  g->input("in", 1);
  std::string trace;
  // Added out of level order on purpose: execution first, then information, then coordination.
  g->add(std::make_unique<control::FunctionNode>("exec", Level::execution, std::vector<Port>{{"b", 1}},
                                                 std::vector<Port>{{"c", 1}},
                                                 [&](Signals& s, const auto& in, const auto& out) {
                                                   trace += "E";
                                                   s.scalar(out[0]) = s.scalar(in[0]) + 100;
                                                 }));
  g->add(std::make_unique<control::FunctionNode>("info", Level::information, std::vector<Port>{{"in", 1}, {"c", 1}},
                                                 std::vector<Port>{{"a", 1}},
                                                 [&](Signals& s, const auto& in, const auto& out) {
                                                   trace += "I";
                                                   s.scalar(out[0]) = s.scalar(in[0]) + 10 * s.scalar(in[1]);
                                                 }));
  g->add(std::make_unique<control::FunctionNode>("coord", Level::coordination, std::vector<Port>{{"a", 1}},
                                                 std::vector<Port>{{"b", 1}},
                                                 [&](Signals& s, const auto& in, const auto& out) {
                                                   trace += "C";
                                                   s.scalar(out[0]) = s.scalar(in[0]) + 1;
                                                 }));
  g->initial("c", {0.5});
  g->finalize();
  g->reset();
  const SignalId in = g->signals().id("in"), a = g->signals().id("a"), c = g->signals().id("c");
  g->signals().scalar(in) = 2;
  g->cycle();
  EXPECT_EQ(trace, "ICE");
  EXPECT_DOUBLE_EQ(g->signals().scalar(a), 2 + 10 * 0.5);  // c of "before the first cycle"
  EXPECT_DOUBLE_EQ(g->signals().scalar(c), 2 + 5 + 1 + 100);
  g->cycle();
  EXPECT_DOUBLE_EQ(g->signals().scalar(a), 2 + 10 * 108.0);  // c of the previous cycle
  EXPECT_TRUE(g->is_feedback(*g->order()[0], "c"));
  EXPECT_FALSE(g->is_feedback(*g->order()[1], "a"));
  EXPECT_NE(g->describe().find("in  c [1] from exec (previous cycle)"), std::string::npos);
  EXPECT_NE(g->dot().find("style=dashed"), std::string::npos);
  g->reset();
  EXPECT_DOUBLE_EQ(g->signals().scalar(c), 0.5);
}

TEST(Graph, RejectsMiswiredGraphsWithTheNodeAndSignal) {
  auto fn = [](Signals&, const auto&, const auto&) {};
  {
    Graph g;
    g.add(std::make_unique<control::FunctionNode>("n1", Level::information, std::vector<Port>{}, std::vector<Port>{{"x", 1}}, fn));
    g.add(std::make_unique<control::FunctionNode>("n2", Level::execution, std::vector<Port>{}, std::vector<Port>{{"x", 1}}, fn));
    try {
      g.finalize();
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'x' is produced by both 'n1' and 'n2'"), std::string::npos) << e.what();
    }
  }
  {
    Graph g;
    g.add(std::make_unique<control::FunctionNode>("n", Level::information, std::vector<Port>{{"y", 1}}, std::vector<Port>{}, fn));
    EXPECT_THROW(g.finalize(), std::invalid_argument);
  }
  {
    Graph g;
    g.input("y", 2);
    g.add(std::make_unique<control::FunctionNode>("n", Level::information, std::vector<Port>{{"y", 3}}, std::vector<Port>{}, fn));
    try {
      g.finalize();
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("reads 'y' with width 3"), std::string::npos) << e.what();
    }
  }
}

// ---- standard nodes

// A cart-pole state: cart at x, pole at angle phi, with rates, bodies completed by the kinematics.
model::State cartpole_state(const model::Model& m, double x, double phi, double xdot, double phidot) {
  model::State s(m);
  s.s[0] = x, s.sdot[0] = xdot;
  s.link_spinor[0] = ga::from_axis_angle({0, 0, 1}, phi);
  s.theta[0] = phidot;
  mechanics::Kinematics kin(m);
  mechanics::complete_state(m, mechanics::spanning_tree(m), s, kin);
  return s;
}

int dof(const model::Model& m, const std::string& name) { return m.dof_index(name); }

TEST(UpdateExtrapolation, FusesMeasurementsAndExtrapolatesEachVariable) {
  const model::Model m = cartpole();
  const int x = dof(m, "x"), phi = dof(m, "phi");
  control::UpdateExtrapolationOptions o;
  o.measured = {x, phi}, o.fusion.p_q = {0.5, 0.5}, o.fusion.p_qdot = {0.25, 0.25}, o.dt = 0.01;
  Graph g;
  g.input("meas.q", 2), g.input("meas.qdot", 2), g.input("estimate", mechanics::StateVector(m).size()),
      g.input("accelerations", control::accelerations_width(m));
  g.add(std::make_unique<control::UpdateExtrapolation>(m, o));
  g.finalize();
  g.reset();
  Signals& s = g.signals();
  const mechanics::StateVector sv(m);
  // Cycle 1: built from the measurement alone, then extrapolated (accelerations zero).
  s[s.id("meas.q")][0] = 0.3, s[s.id("meas.q")][1] = -kPi / 2;
  s[s.id("meas.qdot")][0] = 1.0, s[s.id("meas.qdot")][1] = 2.0;
  g.cycle();
  model::State e(m);
  sv.unpack(s[s.id("extrapolated")], e);
  EXPECT_NEAR(e.s[0], 0.3 + 0.01 * 1.0, 1e-15);
  EXPECT_NEAR(e.sdot[0], 1.0, 1e-15);
  // Cycle 2, by hand: estimate x^ = 0.2, xdot^ = 0.8; measured 0.3, 1.0; predicted sddot = 5:
  //   xdot (fused) = 0.8 + 0.25 (1.0 - 0.8) = 0.85; x = 0.2 + 0.5 (0.3 - 0.2) + 0.01 * 0.85 = 0.2585
  //   xdot (extrapolated) = 0.85 + 0.01 * 5 = 0.9; the pole: phi^ = -pi/2 + 0.1, measured -pi/2.
  const model::State est = cartpole_state(m, 0.2, -kPi / 2 + 0.1, 0.8, 1.5);
  sv.pack(est, s[s.id("estimate")]);
  auto acc = s[s.id("accelerations")];
  std::fill(acc.begin(), acc.end(), 0.0);
  acc[6 * m.num_bodies() + x] = 5.0;
  acc[6 * m.num_bodies() + phi] = -3.0;
  acc[3 * m.num_bodies() + 3 * 1 + 0] = 7.0;  // Xddot of the pole (body 2), component x
  g.cycle();
  sv.unpack(s[s.id("extrapolated")], e);
  EXPECT_NEAR(e.s[0], 0.2585, 1e-14);
  EXPECT_NEAR(e.sdot[0], 0.9, 1e-14);
  const double theta = 1.5 + 0.25 * (2.0 - 1.5);  // 1.625
  const double phi_e = -kPi / 2 + 0.1 + 0.5 * (0.0 - 0.1) + 0.01 * theta;
  EXPECT_NEAR(2 * std::atan2(e.link_spinor[0].b[2], e.link_spinor[0].a), phi_e, 1e-5);  // (3.47) is second order
  EXPECT_NEAR(e.theta[0], theta + 0.01 * -3.0, 1e-14);
  // Bodies are not measured (p = 0): X += dt Xdot, Xdot += dt Xddot.
  EXPECT_NEAR(e.X[2][0], est.X[2][0] + 0.01 * est.Xdot[2][0], 1e-14);
  EXPECT_NEAR(e.Xdot[2][0], est.Xdot[2][0] + 0.01 * 7.0, 1e-14);
}

TEST(ConstraintFits, AdjustTheBodiesAndKeepTheMeasuredCoordinates) {
  const model::Model m = cartpole();
  const mechanics::StateVector sv(m);
  model::State s = cartpole_state(m, 0.4, 0.3, 0.5, -1.0);
  const model::State exact = s;
  s.X[2][0] += 0.02, s.X[2][1] -= 0.01;  // the pole's tip off its hinge
  s.Xdot[2][0] += 0.3;                    // and its velocity inconsistent
  Graph g;
  g.input("extrapolated", sv.size());
  g.add(std::make_unique<control::ConstraintFit>(m, mechanics::TaskKind::position, control::ConstraintFitOptions{}));
  g.add(std::make_unique<control::ConstraintFit>(m, mechanics::TaskKind::velocity, control::ConstraintFitOptions{}));
  g.finalize();
  sv.pack(s, g.signals()[g.signals().id("extrapolated")]);
  g.cycle();
  model::State f(m);
  sv.unpack(g.signals()[g.signals().id("estimate")], f);
  // Measured coordinates (D0 = 1) move by ~1e-8 of the error; the bodies (D0 = 1e-8) take it all.
  EXPECT_NEAR(f.s[0], 0.4, 1e-7);
  EXPECT_NEAR(2 * std::atan2(f.link_spinor[0].b[2], f.link_spinor[0].a), 0.3, 1e-7);
  EXPECT_NEAR(f.X[2][0], exact.X[2][0], 1e-6);  // one Gauss-Newton step of a 2 cm error
  EXPECT_NEAR(f.X[2][1], exact.X[2][1], 1e-6);
  EXPECT_NEAR(f.Xdot[2][0], exact.Xdot[2][0], 1e-6);
  EXPECT_NEAR(f.Xdot[2][1], exact.Xdot[2][1], 1e-6);
  EXPECT_NEAR(f.sdot[0], 0.5, 1e-7);
}

TEST(DynamicalConstraints, DemandedCartAccelerationOfAHangingPoleAtRestNeedsTotalMassTimesIt) {
  // Hand: pole hanging at rest, demanded cart acceleration a with the pole free to swing: the pole's
  // tip has no horizontal force at that instant (the rod is vertical), so u = m1 a = 1 kg * 2 m/s^2.
  const model::Model m = cartpole();
  const mechanics::StateVector sv(m);
  control::DynamicalConstraintsOptions o;
  o.demands = {{"ddX:cart.x", "a", "w"}};
  o.d0 = {{"u:u1", 1e-10}};
  Graph g;
  g.input("estimate", sv.size()), g.input("a", 1), g.input("w", 1);
  g.add(std::make_unique<control::DynamicalConstraints>(m, o));
  g.finalize();
  Signals& s = g.signals();
  sv.pack(cartpole_state(m, 0, -kPi / 2, 0, 0), s[s.id("estimate")]);
  s.scalar(s.id("a")) = 2.0, s.scalar(s.id("w")) = 1e-2;
  g.cycle();
  EXPECT_NEAR(s[s.id("u")][0], 2.0, 1e-5);
  const auto acc = s[s.id("accelerations")];
  EXPECT_NEAR(acc[6 * m.num_bodies() + dof(m, "x")], 2.0, 1e-5);
  // The pole (l = 1) starts to swing back: thetadot' = -a / l about e3 (tip lags behind).
  EXPECT_NEAR(acc[6 * m.num_bodies() + dof(m, "phi")], -2.0, 1e-5);
  EXPECT_NEAR(s[s.id("constraint forces")][dof(m, "x")], 0.0, 1e-6);
  // Hinge forces (planar: tau_z, f_x, f_y per hinge; hinge 1 = the pivot, exerted by the cart on
  // the pole): the rod holds the hanging pole up against gravity, f_y = m2 g, and at this instant
  // transmits no horizontal force, f_x = 0.
  const auto hf = s[s.id("hinge forces")];
  ASSERT_EQ(hf.size(), 6u);
  EXPECT_NEAR(hf[4], 0.0, 1e-5);
  EXPECT_NEAR(hf[5], 0.1 * 9.81, 1e-5);
}

TEST(BoundaryTest, ActivatesBeyondTheStopAndReleasesWhenTheForcePulls) {
  const model::Model m = cartpole();
  const mechanics::StateVector sv(m);
  const int x = dof(m, "x");
  control::BoundaryTestOptions o;
  o.dofs = {x}, o.k = 100;
  Graph g;
  g.input("estimate", sv.size()), g.input("accelerations", control::accelerations_width(m)),
      g.input("constraint forces", static_cast<int>(m.dofs.size()));
  g.add(std::make_unique<control::BoundaryTest>(m, o));
  g.finalize();
  g.reset();
  Signals& s = g.signals();
  const SignalId w = s.id("boundary weight"), d = s.id("boundary demand"), f = s.id("constraint forces");
  // Inside the track: stays free.
  sv.pack(cartpole_state(m, 4.9, -kPi / 2, 0.5, 0), s[s.id("estimate")]);
  g.cycle();
  EXPECT_EQ(s[w][0], 0.0);
  // Beyond +5 m moving out (demand -100 * 0.5 < predicted 0): active, demand -50 (6.16).
  sv.pack(cartpole_state(m, 5.001, -kPi / 2, 0.5, 0), s[s.id("estimate")]);
  g.cycle();
  EXPECT_EQ(s[w][0], 1.0);
  EXPECT_DOUBLE_EQ(s[d][0], -50.0);
  // Held, force pushing back (negative at the upper stop): stays; pulling (f > 0): released.
  s[f][x] = -3.0;
  g.cycle();
  EXPECT_EQ(s[w][0], 1.0);
  s[f][x] = +0.1;
  g.cycle();
  EXPECT_EQ(s[w][0], 0.0);
}

// ---- the cart-pole controller in closed loop

struct Outcome {
  double up = 1e9, max_abs_x = 0;
  sim::SwingUpRecorder::Metrics m;
};

Outcome run_case(const std::string& file, const std::string& plant = "native") {
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/cartpole/cases/" + file);
  auto p = sim::make_plant(plant, sc);
  auto c = sim::make_controller(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::SwingUpRecorder rec(sc.model);
  sim::run(*p, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &rec);
  const auto mt = rec.metrics();
  return {mt.time_to_upright, mt.max_abs_x, mt};
}

TEST(CartpoleController, SwingsUpFromStartsAAndBWithinTwoSeconds) {
  // The thesis shows the pole up within a few seconds (Figs. 6.6-6.12); ours is tuned for < 2 s.
  for (const char* f : {"nominal.yaml", "case4.yaml"}) {
    const Outcome o = run_case(f);
    EXPECT_LT(o.up, 2.0) << f;
    EXPECT_LT(o.max_abs_x, 4.0) << f;
  }
}

TEST(CartpoleController, ToleratesTheThesisParameterErrorsAndSlowSampling) {
  for (const char* f : {"case5.yaml", "case6.yaml", "case9.yaml", "case10.yaml"}) {
    const Outcome o = run_case(f);
    EXPECT_LT(o.up, 4.0) << f;
    EXPECT_LT(o.max_abs_x, 5.0) << f;
  }
}

// Cases 1-3, 7 and 8 of section 6.1.3 in closed loop, against what docs/cartpole.md reports.
TEST(CartpoleController, TheThesisCasesOneToThreeAsReported) {
  // Slower gains: up after 11.5 s in the 6th try, 10 falls (thesis: the 3rd try).
  const Outcome c1 = run_case("case1.yaml");
  EXPECT_NEAR(c1.up, 11.52, 0.5);
  EXPECT_NEAR(c1.m.swings, 6, 1);
  EXPECT_NEAR(c1.m.falls, 10, 2);
  // No force limit, in the plant and (without a controller_model) in what the controller believes:
  // up and staying from 4.9 s, with demands to about 1660 N (thesis: the 1st try, about 100 N).
  const Outcome c2 = run_case("case2.yaml");
  EXPECT_NEAR(c2.up, 4.90, 0.3);
  EXPECT_NEAR(c2.m.max_abs_u_demanded, 1663.0, 50.0);
  // Up after 14.5 s, 8 falls, 1083 N demanded (thesis: one more fall, about 200 N).
  const Outcome c3 = run_case("case3.yaml");
  EXPECT_NEAR(c3.up, 14.51, 0.5);
  EXPECT_NEAR(c3.m.falls, 8, 1);
  EXPECT_NEAR(c3.m.max_abs_u_demanded, 1083.0, 50.0);
}

TEST(CartpoleController, TheNoisyCasesSevenAndEightAsReported) {
  // Case 7 (sigma 0.1 pi on every measurement, p = 1): balanced, 93 % of the last 5 s inside
  // +-10 deg, rms 5 deg (thesis: stabilised).
  const Outcome c7 = run_case("case7.yaml");
  EXPECT_NEAR(c7.m.in_band_last, 0.93, 0.02);
  EXPECT_NEAR(c7.m.rms_deg_last, 5.06, 0.3);
  // Case 8 (p = 0.4), seed 1: the fused rates lose the pole again and again, 52 % in the band
  // (thesis: much closer to the noise-free case).
  const Outcome c8 = run_case("case8.yaml");
  EXPECT_NEAR(c8.m.in_band_last, 0.52, 0.05);
}

// The documented robustness threshold (docs/cartpole.md, README: 0.75 model error), as `dyadic
// report cartpole` measures it (src/dyadic/report/cartpole_report.cpp, "Robustness sweeps"): the nominal scenario
// (start A) with the controller's model m1 (1 - e), m2 (1 + e), l (1 + e) for e = 0, 0.05, ...;
// a run succeeds if the pole is within +-10 deg from some time on to the end, at least the last
// 5 s; the threshold is the largest e up to which every run succeeds. So every e up to 0.75 must
// succeed and 0.80 must fail (the report's test runs only the quick sweep to 0.45).
TEST(CartpoleController, TheModelErrorSweepSucceedsUpToTheDocumented075AndFailsAt080) {
  const sim::Scenario base = control::load_scenario_file(kExamples + "/cartpole/cases/nominal.yaml");
  const auto succeeds = [&](double e) {
    sim::Scenario sc = base;
    sc.controller_model_override = sim::cartpole_with_error(base.model, e);
    auto p = sim::make_plant("native", sc);
    auto c = sim::make_controller(sc);
    sim::Sensors sensors(sc.model, sc.measurement);
    sim::SwingUpRecorder rec(sc.model);
    sim::run(*p, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &rec);
    const auto m = rec.metrics(sim::kUprightTolerance, 5.0);
    return std::isfinite(m.time_to_upright) && m.time_to_upright + 5.0 <= m.t_end;
  };
  for (int k = 0; k <= 15; ++k) EXPECT_TRUE(succeeds(0.05 * k)) << "model error " << 0.05 * k;
  EXPECT_FALSE(succeeds(0.05 * 16)) << "model error 0.80 succeeds: the documented threshold 0.75 is out of date";
}

// The cart-pole's end stops in closed loop: case 1 (slower gains, no noise) drives the cart into
// both stops again and again before the pole comes up. The plant locates each hit ("lower / upper
// bound reached" on x) and holds the cart there; the cart never passes a stop. The controller's
// boundary test (Table 6.2), which sees only the measurements, flags the stop active within one
// cycle of the first sample that finds the cart held: in that cycle or the next, or one cycle
// before, since the controller works on the state extrapolated to t + T (delay: 1) and so sees a
// fast cart at the stop a period early. When the flag is on, the cart is at the stop (to 1 mm)
// at that sample or the next. The same run is clipped: the demands exceed the +-20 N limit, the
// applied force never does, and it is the demand of the previous sample clipped to it, exactly.
TEST(CartpoleController, Case1ReachesTheEndStopsAndItsBoundaryTestFlagsThem) {
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/cartpole/cases/case1.yaml");
  const int x = dof(sc.model, "x");
  ASSERT_EQ(sc.controller.delay, 1);
  ASSERT_EQ(sc.u_lower, (std::vector<double>{-20.0}));
  ASSERT_EQ(sc.u_upper, (std::vector<double>{20.0}));
  auto p = sim::make_plant("native", sc);
  auto c = sim::make_controller(sc);
  auto* gc = dynamic_cast<control::GraphController*>(c.get());
  ASSERT_NE(gc, nullptr);
  const control::Signals& sig = gc->graph().signals();
  const SignalId active = sig.id("boundary active");
  ASSERT_EQ(active.width, 1);  // x is the cart-pole's only bounded dof
  struct Row {
    long long k;
    double t, x, u_demanded, u_applied, active;
    bool held;
  };
  struct Trace final : sim::RunObserver {
    const control::Signals* sig = nullptr;
    SignalId active;
    int x = -1;
    std::vector<Row> rows;
    std::vector<sim::PlantEvent> events;
    void on_sample(const sim::Sample& s) override {  // after the controller's cycle of sample k
      rows.push_back({s.k, s.t, s.q[x], s.u_demanded[0], s.u_applied[0], (*sig)[active][0], s.held[x] != 0});
    }
    void on_event(const sim::PlantEvent& e) override { events.push_back(e); }
  } trace;
  trace.sig = &sig, trace.active = active, trace.x = x;
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::run(*p, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &trace);
  const auto& rows = trace.rows;
  ASSERT_EQ(rows.size(), static_cast<size_t>(sc.periods + 1));

  // The plant: located hits of both stops, the cart held at +-5 m, never beyond.
  int lower_hits = 0, upper_hits = 0;
  for (const auto& e : trace.events) {
    if (e.dof != x) continue;
    lower_hits += e.what == "lower bound reached";
    upper_hits += e.what == "upper bound reached";
  }
  EXPECT_GE(lower_hits, 2);
  EXPECT_GE(upper_hits, 2);
  double max_abs_x = 0.0;
  for (const Row& r : rows) {
    max_abs_x = std::max(max_abs_x, std::abs(r.x));
    EXPECT_LE(std::abs(r.x), 5.0 + 1e-9) << "the cart passed a stop at t = " << r.t;
    if (r.held) {
      EXPECT_NEAR(std::abs(r.x), 5.0, 1e-9) << "held away from the stop at t = " << r.t;
    }
  }
  EXPECT_NEAR(max_abs_x, 5.0, 1e-9);
  // The controller: each held episode (from its first held sample k0) is flagged at k0 - 1, k0 or k0 + 1.
  int episodes = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    if (!rows[k].held || (k > 0 && rows[k - 1].held)) continue;
    ++episodes;
    bool flagged = false;
    for (size_t j = k > 0 ? k - 1 : 0; j <= std::min(k + 1, rows.size() - 1); ++j) flagged = flagged || rows[j].active == 1.0;
    EXPECT_TRUE(flagged) << "held from t = " << rows[k].t << " but the boundary test stayed free";
  }
  EXPECT_GE(episodes, 4);
  // ... and only at a stop: while the flag is on, the cart is there now or at the next sample.
  int active_samples = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_TRUE(rows[k].active == 0.0 || rows[k].active == 1.0) << rows[k].active;
    if (rows[k].active != 1.0) continue;
    ++active_samples;
    const double reach = std::max(std::abs(rows[k].x), std::abs(rows[std::min(k + 1, rows.size() - 1)].x));
    EXPECT_GT(reach, 4.999) << "boundary active at x = " << rows[k].x << ", t = " << rows[k].t;
  }
  EXPECT_GE(active_samples, episodes);

  // Clipping: the demand exceeds +-20 N, the applied force is the previous demand clipped to it.
  double max_demand = 0.0;
  int over = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    max_demand = std::max(max_demand, std::abs(rows[k].u_demanded));
    over += std::abs(rows[k].u_demanded) > 20.0;
    EXPECT_LE(std::abs(rows[k].u_applied), 20.0) << "t = " << rows[k].t;
    const double due = k == 0 ? 0.0 : std::clamp(rows[k - 1].u_demanded, -20.0, 20.0);
    EXPECT_EQ(rows[k].u_applied, due) << "t = " << rows[k].t;
  }
  EXPECT_GT(max_demand, 100.0);  // docs/cartpole.md: peak demand 252 N
  EXPECT_GE(over, 10);
}

TEST(CartpoleController, SwingsUpOnTheMuJoCoPlant) {
  if (!sim::plant_available("mujoco")) GTEST_SKIP() << "no MuJoCo plant in this build";
  for (const char* f : {"nominal.yaml", "case4.yaml"}) EXPECT_LT(run_case(f, "mujoco").up, 2.5) << f;
}

// (6.10) as printed, (1 + p13 X22) Xddot_d21, against the text's p13 X22 Xddot_d21: released 0.2
// rad from upright at rest, without force limit, the text's law balances the pole and the
// printed one lets it fall (its linearisation has an eigenvalue in the right half-plane).
TEST(CartpoleController, TheTextsReadingOf610BalancesAndThePrintedOneDoesNot) {
  const model::Model m = cartpole();
  for (const bool printed : {false, true}) {
    sim::Scenario sc = control::load_scenario_file(kExamples + "/cartpole/cases/case4.yaml");
    sc.initial_q[dof(m, "phi")] = kPi / 2 + 0.2;
    sc.u_lower.assign(1, -model::kInf), sc.u_upper.assign(1, model::kInf);
    auto& o = std::any_cast<control::CartpoleControllerOptions&>(sc.controller.external);
    o.laws.coupling_as_printed = printed;
    auto p = sim::make_plant("native", sc);
    auto c = sim::make_controller(sc);
    sim::Sensors sensors(sc.model, sc.measurement);
    sim::SwingUpRecorder rec(sc.model);
    sim::run(*p, *c, sensors, sim::initial_state(sc), sim::run_setup(sc), &rec);
    double worst = 0.0;
    for (double phi : rec.phi) worst = std::max(worst, std::abs(sim::angle_from_upright(phi)));
    if (printed) EXPECT_GT(worst, kPi / 2) << "the printed (6.10) kept the pole up";
    else EXPECT_LT(worst, 0.35) << "the text's (6.10) let the pole fall";
  }
}

TEST(CartpoleController, ShowsItsGraphWithTaskSizes) {
  const sim::Scenario sc = control::load_scenario_file(kExamples + "/cartpole/cases/nominal.yaml");
  const auto g = control::make_graph(sc);
  ASSERT_TRUE(g);
  const std::string d = g->describe();
  // The thesis' sizes of the cart-pole tasks: n = 8 / 8 / 15 (section 6.1.2, (6.8), (6.9), (6.15)).
  EXPECT_NE(d.find("positional constraints  (implicit: n = 8"), std::string::npos) << d;
  EXPECT_NE(d.find("velocity constraints  (implicit: n = 8"), std::string::npos) << d;
  EXPECT_NE(d.find("dynamical constraints  (implicit: n = 15"), std::string::npos) << d;
  EXPECT_NE(d.find("boundary weight [1] from boundary test (previous cycle)"), std::string::npos) << d;
}

// ---- scenario files

std::string error_of(const std::string& controller) {
  const std::string yaml = "name: t\nversion: 1\nmodel: cartpole/cartpole.yaml\nduration: 1\nsampling_period: 0.01\n"
                           "measurement: {dofs: [x, phi]}\ncontroller:\n" + controller;
  try {
    control::load_scenario_string(yaml, "t.yaml", kExamples);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioControllers, BadControllerOptionsGetFileLineAndField) {
  EXPECT_EQ(error_of("  type: cartpole_hierarchical\n  lawz: {p11: 1}\n"),
            "t.yaml:9: controller.lawz: unknown key (did you mean 'laws'?); a cartpole_hierarchical controller has: type, "
            "delay, cart_dof, pole_dof, laws, fusion, weights, u_weight, passive_weight, constraint_weight, boundary_test, "
            "predict_with_limits");
  EXPECT_NE(error_of("  type: cartpole_hierarchical\n  fusion: 1.5\n").find("t.yaml:9: controller.fusion: p of (6.6) must lie in [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of("  type: cartpole_hierarchical\n  cart_dof: phi\n").find("the cart dof must be a slide"), std::string::npos);
  EXPECT_NE(error_of("  type: astrom_furuta\n  tuning: brave\n").find("t.yaml:9: controller.tuning: unknown tuning 'brave'"),
            std::string::npos);
  EXPECT_NE(error_of("  type: cartpol\n").find("unknown controller type 'cartpol' (did you mean"), std::string::npos)
      << error_of("  type: cartpol\n");
  EXPECT_NE(error_of("  type: zero\n  delay: -1\n").find("controller.delay"), std::string::npos);
}

}  // namespace
