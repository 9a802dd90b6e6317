// Tests of the sampled-data loop (src/dyadic/sim/run.cpp), the measurement model (sensors.cpp) and
// the basic controllers, against a fake plant that records what it is given; and, where this build
// has the native plant, `dyadic simulate` end to end.
#include "dyadic/sim/run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/basic_controllers.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::sim {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// A fake plant: every dof a unit mass (or inertia) of its own, qddot_d = sum of the drives on it
// (coefficient * u_p), integrated in fixed sub-steps (semi-implicit Euler); pins write their link
// spinors, bodies follow along the spanning tree. A slide crossing its upper bound stops there and
// is held ("bound reached" event). It records every input it integrated with and the times of the
// calls it got.

class FakePlant final : public Plant {
 public:
  FakePlant(const model::Model& m, double substep)
      : m_(m), h_(substep), tree_(mechanics::spanning_tree(m)), kin_(m), st_(m), q_(m.dofs.size()),
        qdot_(m.dofs.size()), u_(m.actuators.size()), f_(m.dofs.size()), held_(m.dofs.size()) {}

  struct Use {
    double t0, t1;          ///< the sub-step
    std::vector<double> u;  ///< the input integrated over it
  };
  std::vector<Use> uses;                  ///< every sub-step
  std::vector<double> set_input_times;    ///< time() at every set_input
  std::vector<double> advance_targets;    ///< t_end of every advance
  std::vector<char> force_held;           ///< per dof, or empty: reported held regardless
  double fail_at = std::numeric_limits<double>::infinity();  ///< advance throws once it would pass this time
  struct Push {
    double t;
    int body;
    bool impulse;  ///< else set_external_force
    ga::Vec3 value;
  };
  std::vector<Push> pushes;               ///< every apply_impulse / set_external_force

  const model::Model& model() const override { return m_; }
  const char* name() const override { return "fake"; }
  void reset(const model::State& state, double t) override {
    t_ = t;
    for (std::size_t d = 0; d < m_.dofs.size(); ++d) {
      q_[d] = dof_coordinate(m_, state, static_cast<int>(d));
      qdot_[d] = dof_rate(m_, state, static_cast<int>(d));
    }
    std::fill(held_.begin(), held_.end(), 0);
    write_state();
  }
  void set_input(std::span<const double> u) override {
    u_.assign(u.begin(), u.end());
    set_input_times.push_back(t_);
    update_forces();
  }
  void advance(double t_end) override {
    advance_targets.push_back(t_end);
    while (t_ < t_end) {
      if (t_ >= fail_at) {
        events_.push_back({t_, 0, "last event", 0.0});
        throw std::runtime_error("fake plant: integration failed at t = " + std::to_string(t_));
      }
      const double h = std::min(h_, t_end - t_);
      uses.push_back({t_, t_ + h, u_});
      for (std::size_t d = 0; d < m_.dofs.size(); ++d) {
        if (held_[d]) continue;
        qdot_[d] += h * f_[d];
        q_[d] += h * qdot_[d];
        const model::Dof& dof = m_.dofs[d];
        if (dof.kind == model::DofKind::translation && q_[d] >= dof.upper) {
          q_[d] = dof.upper, qdot_[d] = 0.0, held_[d] = 1;
          events_.push_back({t_ + h, static_cast<int>(d), "bound reached", 0.0});
        }
      }
      t_ = t_ + h >= t_end ? t_end : t_ + h;
    }
    write_state();
  }
  void set_external_force(int body, const ga::Vec3& f) override { pushes.push_back({t_, body, false, f}); }
  void apply_impulse(int body, const ga::Vec3& p) override { pushes.push_back({t_, body, true, p}); }
  double time() const override { return t_; }
  const model::State& state() const override { return st_; }
  std::span<const double> dof_forces() const override { return f_; }
  std::span<const char> dof_held() const override { return force_held.empty() ? held_ : force_held; }
  std::vector<PlantEvent> take_events() override { return std::exchange(events_, {}); }
  double energy() const override {
    double e = 0.0;
    for (double v : qdot_) e += 0.5 * v * v;
    return e;
  }
  double internal_q(int d) const { return q_[d]; }

 private:
  void update_forces() {
    std::fill(f_.begin(), f_.end(), 0.0);
    for (std::size_t p = 0; p < m_.actuators.size(); ++p)
      for (const auto& drive : m_.actuators[p].drives) f_[drive.dof] += drive.coefficient * u_[p];
  }
  void write_state() {
    for (std::size_t d = 0; d < m_.dofs.size(); ++d) {
      const model::Dof& dof = m_.dofs[d];
      if (dof.kind == model::DofKind::translation) {
        st_.s[dof.index_in_kind] = q_[d];
        st_.sdot[dof.index_in_kind] = qdot_[d];
      } else {
        st_.link_spinor[m_.hinges[dof.hinge].links[dof.link].spinor] = ga::from_axis_angle(dof.axis, q_[d]);
        st_.theta[dof.index_in_kind] = qdot_[d];
      }
    }
    mechanics::complete_state(m_, tree_, st_, kin_);
  }

  const model::Model& m_;
  double h_, t_ = 0.0;
  std::vector<mechanics::TreeHinge> tree_;
  mechanics::Kinematics kin_;
  model::State st_;
  std::vector<double> q_, qdot_, u_, f_;
  std::vector<char> held_;
  std::vector<PlantEvent> events_;
};

/// Keeps every sample (copies) for the checks.
struct Keep final : RunObserver {
  struct Row {
    long long k;
    double t, y_t;
    std::vector<double> q, y_q, u_demanded, u_applied;
  };
  std::vector<Row> rows;
  std::vector<PlantEvent> events;
  void on_sample(const Sample& s) override {
    rows.push_back({s.k, s.t, s.y->t, {s.q.begin(), s.q.end()}, s.y->q, {s.u_demanded.begin(), s.u_demanded.end()},
                    {s.u_applied.begin(), s.u_applied.end()}});
  }
  void on_event(const PlantEvent& e) override { events.push_back(e); }
};

/// A controller given as a function of (t, y).
struct FunctionController final : Controller {
  std::function<double(double, const Measurement&)> f;
  std::vector<double> outputs;
  void step(double t, const Measurement& y, std::span<double> u) override {
    for (double& v : u) v = f(t, y);
    outputs.push_back(u.empty() ? 0.0 : u[0]);
  }
};

Scenario scenario(const std::string& yaml) { return load_scenario_string(yaml, "t.yaml", kExamples); }

/// The CSV texts of a scenario run on the fake plant.
struct Texts {
  std::string timeseries, events;
  RunSummary summary;
};
Texts run_fake(const Scenario& sc, double substep = 1e-3) {
  FakePlant plant(sc.model, substep);
  Sensors sensors(sc.model, sc.measurement);
  const auto controller = make_controller(sc);
  std::ostringstream ts, ev;
  CsvRecorder rec(sc.model, sensors, &ts, &ev, sc.csv_every, sc.periods);
  Texts out;
  out.summary = run(plant, *controller, sensors, initial_state(sc), run_setup(sc), &rec);
  out.timeseries = ts.str();
  out.events = ev.str();
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s)
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Measurement model

// Noise statistics over 20 000 samples: mean and sigma within bounds that fail with probability
// far below 1e-6 for a correct N(0, sigma^2) (5 standard errors), and q/qdot noise uncorrelated.
TEST(Sensors, NoiseMeanAndSigma) {
  const model::Model m = model::load_model_file(kExamples + "/cartpole/cartpole.yaml");  // dofs phi, x
  SensorOptions o;
  o.dofs = {1, 0};  // x, phi
  o.sigma_q = {0.1, 0.1 * kPi};
  o.sigma_qdot = {0.3, 0.0};
  o.seed = 7;
  Sensors sensors(m, o);
  model::State st(m);
  st.s[0] = 1.0;        // x = 1 m
  st.sdot[0] = -0.5;    // xdot
  st.link_spinor[0] = ga::from_axis_angle(ga::unit(2), 0.3);
  st.theta[0] = 2.0;
  sensors.reset(st);
  constexpr int N = 20000;
  const double truth_q[2] = {1.0, 0.3}, truth_qdot[2] = {-0.5, 2.0};
  double sum[2][2] = {}, sum2[2][2] = {}, cross = 0.0;
  for (int i = 0; i < N; ++i) {
    const Measurement& y = sensors.measure(0.01 * i, st, {});
    for (int j = 0; j < 2; ++j) {
      const double eq = y.q[j] - truth_q[j], ev = y.qdot[j] - truth_qdot[j];
      sum[j][0] += eq, sum2[j][0] += eq * eq;
      sum[j][1] += ev, sum2[j][1] += ev * ev;
    }
    cross += (y.q[0] - truth_q[0]) * (y.qdot[0] - truth_qdot[0]);
  }
  const double sigma[2][2] = {{0.1, 0.3}, {0.1 * kPi, 0.0}};
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 2; ++c) {
      SCOPED_TRACE(testing::Message() << "dof " << j << (c ? " qdot" : " q"));
      const double mean = sum[j][c] / N;
      const double sd = std::sqrt(sum2[j][c] / N - mean * mean);
      const double s = sigma[j][c];
      if (s == 0.0) {
        EXPECT_EQ(sum2[j][c], 0.0);  // exactly noise-free
        continue;
      }
      EXPECT_LT(std::abs(mean), 5.0 * s / std::sqrt(N));
      EXPECT_LT(std::abs(sd - s), 5.0 * s / std::sqrt(2.0 * N));
    }
  EXPECT_LT(std::abs(cross / N) / (0.1 * 0.3), 5.0 / std::sqrt(N));
  // A reset sensor repeats its noise exactly.
  sensors.reset(st);
  const double first = sensors.measure(0.0, st, {}).q[0];
  sensors.reset(st);
  EXPECT_EQ(sensors.measure(0.0, st, {}).q[0], first);
}

// Pin angles are unwrapped across +-pi, over many turns both ways, and the spinor's sign (R and -R
// are the same rotation) does not matter.
TEST(Sensors, PinAnglesUnwrapAcrossPi) {
  const model::Model m = model::load_model_file(kExamples + "/pendulum.yaml");
  model::State st(m);
  DofTracker tracker(m);
  tracker.reset(st);
  EXPECT_EQ(tracker.q()[0], 0.0);
  std::vector<double> path;
  for (double phi = 0.0; phi < 30.0; phi += 0.4) path.push_back(phi);    // up, ~4.8 turns
  for (double phi = 30.0; phi > -25.0; phi -= 0.7) path.push_back(phi);  // down past zero
  bool flip = false;
  for (double phi : path) {
    const ga::Spinor S = ga::from_axis_angle(ga::unit(2), phi);
    st.link_spinor[0] = flip ? -S : S;
    flip = !flip;
    tracker.update(st);
    ASSERT_NEAR(tracker.q()[0], phi, 1e-9) << "phi " << phi;
  }
  // Without unwrapping the raw angle would have jumped: the test could fail.
  EXPECT_GT(std::abs(dof_coordinate(m, st, 0) - path.back()), 1.0);

  // A hint starts the angle on its branch (4 rad is not read as 4 - 2 pi).
  st.link_spinor[0] = ga::from_axis_angle(ga::unit(2), 4.0);
  const std::vector<double> hint = {4.0};
  tracker.reset(st, hint);
  EXPECT_NEAR(tracker.q()[0], 4.0, 1e-12);
  tracker.reset(st);
  EXPECT_NEAR(tracker.q()[0], 4.0 - 2 * kPi, 1e-12);
}

// The contact switches (6.19): one per contact normal dof, 1 at or below the surface (within the
// tolerance) or when the plant reports the dof held, else 0.
TEST(Sensors, ContactSwitches) {
  const model::Model m = model::load_model_file(kExamples + "/biped/biped.yaml");
  SensorOptions o;
  o.dofs = {0};
  o.contact_tolerance = 1e-9;
  Sensors sensors(m, o);
  ASSERT_EQ(sensors.contact_dofs().size(), 4u);  // ball and heel of both feet
  for (int d : sensors.contact_dofs()) {
    EXPECT_TRUE(m.dofs[d].contact_normal);
    EXPECT_EQ(m.dofs[d].name.substr(m.dofs[d].name.size() - 2), "t2");
  }
  EXPECT_TRUE(std::is_sorted(sensors.contact_dofs().begin(), sensors.contact_dofs().end()));
  model::State st(m);
  const auto s_of = [&](int c) -> double& { return st.s[m.dofs[sensors.contact_dofs()[c]].index_in_kind]; };
  s_of(0) = 0.0;      // on the surface
  s_of(1) = 5e-10;    // within the tolerance
  s_of(2) = 1e-3;     // lifted
  s_of(3) = -1e-4;    // below (penetrating)
  sensors.reset(st);
  std::vector<char> held(m.dofs.size(), 0);
  EXPECT_EQ(sensors.measure(0, st, held).contact, (std::vector<char>{1, 1, 0, 1}));
  held[sensors.contact_dofs()[2]] = 1;  // lifted by its coordinate, but the plant holds it
  EXPECT_EQ(sensors.measure(0, st, held).contact, (std::vector<char>{1, 1, 1, 1}));
  s_of(1) = 2e-9;  // just outside the tolerance
  held.assign(m.dofs.size(), 0);
  EXPECT_EQ(sensors.measure(0, st, held).contact, (std::vector<char>{1, 0, 0, 1}));
  EXPECT_EQ(sensors.measure(0, st, {}).contact, (std::vector<char>{1, 0, 0, 1}));  // no held flags given
}

// contact_debounce n: a switch follows its contact only after n consecutive samples read the other
// way; a one-sample chatter never reaches the controller, a real change arrives n - 1 samples late.
// The biped's four contact switches with the given debounce, the right foot down and the left up.
struct BipedSwitches {
  BipedSwitches(int on, int off) : sensors(m, options(on, off)), st(m) {
    s_of(0) = s_of(1) = 0.0, s_of(2) = s_of(3) = 1e-3;
    sensors.reset(st);
  }
  static SensorOptions options(int on, int off) {
    SensorOptions o;
    o.dofs = {0};
    o.contact_debounce_on = on, o.contact_debounce_off = off;
    return o;
  }
  double& s_of(int c) { return st.s[m.dofs[sensors.contact_dofs()[c]].index_in_kind]; }  ///< contact c's normal coordinate
  std::vector<char> read() { return sensors.measure(0, st, {}).contact; }

  const model::Model m = model::load_model_file(kExamples + "/biped/biped.yaml");
  Sensors sensors;
  model::State st;
};

TEST(Sensors, DebouncedContactSwitches) {
  BipedSwitches b(2, 2);
  const auto s_of = [&](int c) -> double& { return b.s_of(c); };
  const auto read = [&] { return b.read(); };
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));  // the first sample as read
  s_of(0) = 2e-6;                                       // the ball chatters off for one sample
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
  s_of(0) = 0.0;
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
  s_of(2) = 0.0;                                        // the left ball lands: late by one sample
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(1) = 1e-3;                                       // the right heel lifts, with a bounce back
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(1) = 0.0;
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(1) = 1e-3;
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  EXPECT_EQ(read(), (std::vector<char>{1, 0, 1, 0}));
  b.sensors.reset(b.st);                                // a reset starts from the reading again
  s_of(1) = 0.0;
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  EXPECT_THROW(Sensors(b.m, BipedSwitches::options(0, 1)), std::invalid_argument);
  EXPECT_THROW(Sensors(b.m, BipedSwitches::options(1, 0)), std::invalid_argument);
}

// contact_debounce {on: 1, off: 2}: a touch reaches the controller at once, even a one-sample
// touch of a bouncing ball; a release only when it has lasted two samples.
TEST(Sensors, ATouchAtOnceAReleaseDebounced) {
  BipedSwitches b(1, 2);
  const auto s_of = [&](int c) -> double& { return b.s_of(c); };
  const auto read = [&] { return b.read(); };
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
  s_of(2) = 0.0;                                        // the left ball touches: on at once
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(2) = 1e-3;                                       // and bounces off: still on
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(2) = 0.0;                                        // back down before the release counts
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  s_of(2) = 1e-3;                                       // a real lift-off: off one sample late
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 1, 0}));
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
  s_of(3) = 0.0;                                        // a one-sample touch of the left heel
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 1}));
  s_of(3) = 1e-3;
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 1}));
  EXPECT_EQ(read(), (std::vector<char>{1, 1, 0, 0}));
}

TEST(Sensors, SlidesAndRatesMeasuredAsTheyAre) {
  const model::Model m = model::load_model_file(kExamples + "/cartpole/cartpole.yaml");
  SensorOptions o;
  o.dofs = {1, 0};
  Sensors sensors(m, o);
  model::State st(m);
  st.s[0] = -2.5, st.sdot[0] = 0.25, st.theta[0] = -1.5;
  st.link_spinor[0] = ga::from_axis_angle(ga::unit(2), -kPi / 2);
  sensors.reset(st);
  const Measurement& y = sensors.measure(0.5, st, {});
  EXPECT_EQ(y.t, 0.5);
  EXPECT_EQ(y.q[0], -2.5);
  EXPECT_EQ(y.qdot[0], 0.25);
  EXPECT_NEAR(y.q[1], -kPi / 2, 1e-15);
  EXPECT_EQ(y.qdot[1], -1.5);
  EXPECT_TRUE(y.contact.empty());
}

// ---------------------------------------------------------------------------------------------
// Controllers

TEST(Controllers, JointPdLaw) {
  const model::Model m = model::load_model_file(kExamples + "/double_pendulum.yaml");  // phi1, phi2; tau1, tau2
  JointPdController pd(m, {1}, {{1, 1, 10.0, 2.0, 0.5}});  // tau2 on phi2, measured as y.q[0]
  Measurement y;
  y.q = {0.2};
  y.qdot = {-1.0};
  std::vector<double> u = {7.0, 7.0};
  pd.step(0.0, y, u);
  EXPECT_EQ(u[0], 0.0);                          // no law: zero
  EXPECT_EQ(u[1], 10.0 * (0.5 - 0.2) + 2.0);     // kp (q_ref - q) - kd qdot
  EXPECT_THROW(JointPdController(m, {1}, {{0, 0, 1.0, 0.0, 0.0}}), std::invalid_argument);  // phi1 not measured
  EXPECT_THROW(JointPdController(m, {0, 1}, {{1, 1, 1, 0, 0}, {1, 1, 1, 0, 0}}), std::invalid_argument);
  ConstantController c({1.0, -2.0});
  c.step(0.0, y, u);
  EXPECT_EQ(u, (std::vector<double>{1.0, -2.0}));
  ZeroController z;
  z.step(0.0, y, u);
  EXPECT_EQ(u, (std::vector<double>{0.0, 0.0}));
}

// ---------------------------------------------------------------------------------------------
// The loop

const std::string kCartPole = R"(model: cartpole/cartpole.yaml
duration: 2
sampling_period: 0.01
initial: {x: 1, phi: -pi/2}
measurement:
  dofs: [x, phi]
  noise: {x: {q: 0.05, qdot: 0.05}, phi: {q: 0.02, qdot: 0.02}}
  seed: SEED
controller:
  type: pd
  gains: [{actuator: u1, kp: 40, kd: 8, q_ref: 0}]
)";

std::string with_seed(const std::string& seed) {
  std::string s = kCartPole;
  return s.replace(s.find("SEED"), 4, seed);
}

// Same seed: bit-identical time series; another seed: a different one (the noise reaches the
// trajectory through the PD law).
TEST(Run, SeedsReproduceRunsExactly) {
  const Texts a = run_fake(scenario(with_seed("11")));
  const Texts b = run_fake(scenario(with_seed("11")));
  const Texts c = run_fake(scenario(with_seed("12")));
  EXPECT_EQ(a.timeseries, b.timeseries);
  EXPECT_EQ(a.events, b.events);
  EXPECT_NE(a.timeseries, c.timeseries);
  // Not only the measurement columns differ: the state does too.
  const auto last_a = split(split(a.timeseries, '\n').at(201), ','), last_c = split(split(c.timeseries, '\n').at(201), ',');
  const auto header = split(split(a.timeseries, '\n').at(0), ',');
  const auto col = std::find(header.begin(), header.end(), "q.x") - header.begin();
  ASSERT_LT(col, static_cast<long>(header.size()));
  EXPECT_NE(last_a.at(col), last_c.at(col));
}

// Zero-order hold: the plant integrates each period with the input computed at its start, and
// the input changes only at the sampling instants.
TEST(Run, ZeroOrderHold) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 0.5\nsampling_period: 0.05\n");
  FakePlant plant(sc.model, 0.007);  // sub-steps that do not divide the period
  Sensors sensors(sc.model, sc.measurement);
  FunctionController ctrl;
  ctrl.f = [](double t, const Measurement&) { return std::sin(10.0 * t) + t; };
  run(plant, ctrl, sensors, initial_state(sc), run_setup(sc));
  ASSERT_EQ(ctrl.outputs.size(), 11u);
  ASSERT_EQ(plant.set_input_times.size(), 11u);
  for (std::size_t k = 0; k < plant.set_input_times.size(); ++k) EXPECT_EQ(plant.set_input_times[k], k * 0.05);
  ASSERT_GT(plant.uses.size(), 10u * 7);
  for (const auto& use : plant.uses) {
    const auto k = static_cast<std::size_t>(std::floor(use.t0 / 0.05 + 1e-9));
    ASSERT_LT(k, 10u);
    EXPECT_EQ(use.u.at(0), ctrl.outputs[k]) << "sub-step at " << use.t0;
    EXPECT_LE(use.t1, (k + 1) * 0.05 + 1e-15);  // no sub-step crosses a sampling instant
  }
  // The input did change between periods (else the test could not fail).
  EXPECT_NE(ctrl.outputs[1], ctrl.outputs[2]);
}

// Disturbances split the advance at their times, which need not be sampling instants: forces are
// switched at their start and end (overlapping ones on a body summed), impulses applied once, one
// on a sampling instant after that instant's sample; summary.json lists those the run reached.
TEST(Run, DisturbancesSplitTheAdvanceAtTheirTimes) {
  const std::string text = "model: cartpole/cartpole.yaml\nduration: 1\nsampling_period: 0.25\n"
                           "disturbances:\n"
                           "  - {t: 0.375, body: pole, impulse: [1, 2]}\n"
                           "  - {t: 0.125, body: cart, force: [3, 0], duration: 0.5}\n"
                           "  - {t: 0.25, body: cart, force: [1, 1], duration: 0.25}\n"
                           "  - {t: 0.75, body: pole, impulse: [-1, 0]}\n";
  const Scenario sc = scenario(text);
  FakePlant plant(sc.model, 1e-3);
  Sensors sensors(sc.model, sc.measurement);
  ZeroController ctrl;
  const RunSummary r = run(plant, ctrl, sensors, initial_state(sc), run_setup(sc));
  EXPECT_EQ(plant.advance_targets, (std::vector<double>{0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 1.0}));
  struct Want {
    double t;
    int body;
    bool impulse;
    ga::Vec3 v;
  };
  const Want want[] = {{0.125, 1, false, {3, 0, 0}}, {0.25, 1, false, {4, 1, 0}}, {0.375, 2, true, {1, 2, 0}},
                       {0.5, 1, false, {3, 0, 0}},   {0.625, 1, false, {0, 0, 0}}, {0.75, 2, true, {-1, 0, 0}}};
  ASSERT_EQ(plant.pushes.size(), std::size(want));
  for (std::size_t i = 0; i < std::size(want); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(plant.pushes[i].t, want[i].t);
    EXPECT_EQ(plant.pushes[i].body, want[i].body);
    EXPECT_EQ(plant.pushes[i].impulse, want[i].impulse);
    EXPECT_EQ(plant.pushes[i].value, want[i].v);
  }
  // The inputs still change only at the sampling instants.
  EXPECT_EQ(plant.set_input_times, (std::vector<double>{0, 0.25, 0.5, 0.75, 1.0}));
  ASSERT_EQ(r.disturbances.size(), 4u);  // in time order
  const auto j = nlohmann::json::parse(summary_json(sc, r));
  ASSERT_EQ(j["disturbances"].size(), 4u);
  EXPECT_EQ(j["disturbances"][0], nlohmann::json::parse(R"({"t": 0.125, "body": "cart", "force": [3, 0], "duration": 0.5})"));
  EXPECT_EQ(j["disturbances"][2], nlohmann::json::parse(R"({"t": 0.375, "body": "pole", "impulse": [1, 2]})"));

  // A run the plant ends early lists only the disturbances it reached.
  FakePlant failing(sc.model, 1e-3);
  failing.fail_at = 0.3;
  const RunSummary f = run(failing, ctrl, sensors, initial_state(sc), run_setup(sc));
  EXPECT_FALSE(f.completed());
  EXPECT_EQ(f.disturbances.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(summary_json(sc, f))["disturbances"].size(), 2u);
  // Without disturbances: an empty list.
  const Scenario quiet = scenario(text.substr(0, text.find("disturbances")));
  FakePlant calm(quiet.model, 1e-3);
  const RunSummary q = run(calm, ctrl, sensors, initial_state(quiet), run_setup(quiet));
  EXPECT_TRUE(calm.pushes.empty());
  EXPECT_EQ(nlohmann::json::parse(summary_json(quiet, q))["disturbances"], nlohmann::json::array());

  // A disturbance the plant's model does not have is refused before the run starts.
  RunSetup bad = run_setup(sc);
  bad.disturbances[0].body = 3;
  FakePlant unused(sc.model, 1e-3);
  EXPECT_THROW(run(unused, ctrl, sensors, initial_state(sc), bad), std::invalid_argument);
}

// The scenario's `controller: {delay: N}`: the input demanded at sample k takes effect at sample
// k + N exactly (zero before the first one arrives), and the plant integrates period k with the
// demand of sample k - N. The controller's output is its sample index + 1, so a delay off by one,
// a ring read in the wrong order or a nonzero start shows as a wrong number. With a limit, the
// clip acts on the delayed input, not on this sample's demand.
TEST(Run, DelayKeyAppliesEachInputExactlyNSamplesLater) {
  for (const int n : {0, 1, 3}) {
    for (const bool limited : {false, true}) {
      SCOPED_TRACE("delay " + std::to_string(n) + (limited ? ", limit 5" : ""));
      const Scenario sc = scenario("model: pendulum.yaml\nduration: 0.2\nsampling_period: 0.01\n"
                                   "controller: {type: zero, delay: " + std::to_string(n) + "}\n" +
                                   (limited ? "actuator_limits: {tau: [~, 5]}\n" : ""));
      ASSERT_EQ(sc.controller.delay, n);
      ASSERT_EQ(run_setup(sc).delay, n);
      FakePlant plant(sc.model, 0.003);  // sub-steps that do not divide the period
      Sensors sensors(sc.model, sc.measurement);
      FunctionController ctrl;
      ctrl.f = [](double t, const Measurement&) { return 1.0 + std::round(t / 0.01); };
      Keep keep;
      const RunSummary r = run(plant, ctrl, sensors, initial_state(sc), run_setup(sc), &keep);
      const auto expected = [&](long long k) {  // the input in effect from sample k on
        const double u = k >= n ? static_cast<double>(k - n + 1) : 0.0;
        return limited ? std::min(u, 5.0) : u;
      };
      ASSERT_EQ(keep.rows.size(), 21u);
      for (const auto& row : keep.rows) {
        EXPECT_EQ(row.u_demanded.at(0), static_cast<double>(row.k + 1)) << "sample " << row.k;
        EXPECT_EQ(row.u_applied.at(0), expected(row.k)) << "sample " << row.k;
      }
      ASSERT_GT(plant.uses.size(), 60u);
      for (const auto& use : plant.uses) {
        const auto k = static_cast<long long>(std::floor(use.t0 / 0.01 + 1e-9));
        EXPECT_EQ(use.u.at(0), expected(k)) << "sub-step at " << use.t0;
      }
      EXPECT_EQ(r.max_abs_u_demanded, 21.0);
      EXPECT_EQ(r.max_abs_u_applied, limited ? 5.0 : 21.0 - n);
    }
  }
}

// Clipping to the actuator limits: demanded and applied both recorded; a scenario override lifts
// the model's limit.
TEST(Run, ClipsToActuatorLimits) {
  const std::string base = "model: cartpole/cartpole.yaml\nduration: 0.1\nsampling_period: 0.01\n"
                           "controller: {type: constant, u: [50]}\n";
  {
    const Scenario sc = scenario(base);
    FakePlant plant(sc.model, 1e-3);
    Sensors sensors(sc.model, sc.measurement);
    auto ctrl = make_controller(sc);
    Keep keep;
    const RunSummary r = run(plant, *ctrl, sensors, initial_state(sc), run_setup(sc), &keep);
    ASSERT_EQ(keep.rows.size(), 11u);
    for (const auto& row : keep.rows) {
      EXPECT_EQ(row.u_demanded, (std::vector<double>{50.0}));
      EXPECT_EQ(row.u_applied, (std::vector<double>{20.0}));  // the model's +-20 N
    }
    for (const auto& use : plant.uses) EXPECT_EQ(use.u[0], 20.0);
    EXPECT_EQ(r.max_abs_u_demanded, 50.0);
    EXPECT_EQ(r.max_abs_u_applied, 20.0);
    EXPECT_EQ(r.clipped_samples, 11);
  }
  {
    const Scenario sc = scenario(base + "actuator_limits: {u1: [~, 30]}\n");
    FakePlant plant(sc.model, 1e-3);
    Sensors sensors(sc.model, sc.measurement);
    auto ctrl = make_controller(sc);
    const RunSummary r = run(plant, *ctrl, sensors, initial_state(sc), run_setup(sc));
    EXPECT_EQ(r.max_abs_u_applied, 30.0);
    for (const auto& use : plant.uses) EXPECT_EQ(use.u[0], 30.0);
  }
  {
    const Scenario sc = scenario("model: cartpole/cartpole.yaml\nduration: 0.1\nsampling_period: 0.01\n"
                                 "controller: {type: constant, u: [-50]}\nactuator_limits: {u1: [~, ~]}\n");
    FakePlant plant(sc.model, 1e-3);
    Sensors sensors(sc.model, sc.measurement);
    auto ctrl = make_controller(sc);
    const RunSummary r = run(plant, *ctrl, sensors, initial_state(sc), run_setup(sc));
    EXPECT_EQ(r.max_abs_u_applied, 50.0);
    EXPECT_EQ(r.clipped_samples, 0);
  }
}

// The sampling instants are k T exactly, not sums of T (which drift: 0.01 is not a binary number).
TEST(Run, SamplingInstantsExact) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 10\nsampling_period: 0.01\n");
  ASSERT_EQ(sc.periods, 1000);
  FakePlant plant(sc.model, 0.01);
  Sensors sensors(sc.model, sc.measurement);
  ZeroController ctrl;
  Keep keep;
  const RunSummary r = run(plant, ctrl, sensors, initial_state(sc), run_setup(sc), &keep);
  ASSERT_EQ(keep.rows.size(), 1001u);
  ASSERT_EQ(plant.advance_targets.size(), 1000u);
  double sum = 0.0;
  int accumulated_differs = 0;
  for (std::size_t k = 0; k <= 1000; ++k) {
    EXPECT_EQ(keep.rows[k].k, static_cast<long long>(k));
    EXPECT_EQ(keep.rows[k].t, static_cast<double>(k) * 0.01);
    EXPECT_EQ(keep.rows[k].y_t, static_cast<double>(k) * 0.01);
    if (k < 1000) {
      EXPECT_EQ(plant.advance_targets[k], static_cast<double>(k + 1) * 0.01);
    }
    accumulated_differs += sum != static_cast<double>(k) * 0.01;
    sum += 0.01;
  }
  EXPECT_GT(accumulated_differs, 100);  // accumulation would have been caught
  EXPECT_EQ(r.t_end, 1000 * 0.01);
  EXPECT_EQ(r.samples, 1001);
}

// Through the loop: a pendulum spun by a constant torque turns many times; the recorded angle is
// continuous and equals the plant's own.
TEST(Run, RecordedPinAngleIsUnwrapped) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 3\nsampling_period: 0.01\n"
                               "initial: {phi: {position: 3, rate: 0}}\ncontroller: {type: constant, u: [8]}\n");
  FakePlant plant(sc.model, 1e-3);
  Sensors sensors(sc.model, sc.measurement);
  auto ctrl = make_controller(sc);
  Keep keep;
  const RunSummary r = run(plant, *ctrl, sensors, initial_state(sc), run_setup(sc), &keep);
  EXPECT_NEAR(keep.rows.front().q[0], 3.0, 1e-12);  // the initial angle's branch, not 3 - 2 pi
  for (std::size_t k = 1; k < keep.rows.size(); ++k) ASSERT_GE(keep.rows[k].q[0], keep.rows[k - 1].q[0]);
  EXPECT_GT(r.final_q[0], 3.0 + 4 * kPi);  // 8 * 3^2 / 2 = 36 rad: several turns
  EXPECT_NEAR(r.final_q[0], plant.internal_q(0), 1e-9);
  EXPECT_EQ(keep.rows.back().y_q[0], keep.rows.back().q[0]);  // no noise: measured = true
}

TEST(Run, NonFiniteControllerOutputIsAnError) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 1\nsampling_period: 0.1\n");
  FakePlant plant(sc.model, 1e-3);
  Sensors sensors(sc.model, sc.measurement);
  FunctionController ctrl;
  ctrl.f = [](double t, const Measurement&) { return t > 0.25 ? std::nan("") : 0.0; };
  try {
    run(plant, ctrl, sensors, initial_state(sc), run_setup(sc));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the controller returned tau = nan at t = 0.30000000000000004 s");
  }
}

// A plant that fails between two samples ends the run at the last sample: the samples up to it
// stand, the summary says when and why, and the events located before the failure are passed on.
// With stop_at_plant_failure false the plant's error goes through.
TEST(Run, PlantFailureEndsTheRunAtTheLastSample) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 1\nsampling_period: 0.1\n");
  FakePlant plant(sc.model, 1e-3);
  plant.fail_at = 0.55;
  Sensors sensors(sc.model, sc.measurement);
  ZeroController ctrl;
  Keep keep;
  const RunSummary r = run(plant, ctrl, sensors, initial_state(sc), run_setup(sc), &keep);
  EXPECT_FALSE(r.completed());
  ASSERT_EQ(keep.rows.size(), 6u);  // t = 0, 0.1, ..., 0.5; the advance to 0.6 failed
  EXPECT_EQ(r.samples, 6);
  EXPECT_DOUBLE_EQ(r.t_end, 0.5);
  EXPECT_NEAR(r.ended_t, 0.55, 1e-3);  // where the plant was when it failed
  EXPECT_EQ(r.ended_reason.rfind("fake plant: integration failed at t = 0.55", 0), 0u) << r.ended_reason;
  ASSERT_EQ(keep.events.size(), 1u);
  EXPECT_EQ(keep.events[0].what, "last event");
  // The final state is the last sample's, not where the failed advance left the plant.
  EXPECT_EQ(r.final_q[0], keep.rows.back().q[0]);
  const auto j = nlohmann::ordered_json::parse(summary_json(sc, r));
  EXPECT_EQ(j["completed"], false);
  EXPECT_EQ(j["samples"], 6);
  EXPECT_EQ(j["duration"], 0.5);
  EXPECT_NEAR(j["ended"]["t"].get<double>(), 0.55, 1e-3);
  EXPECT_EQ(j["ended"]["reason"], r.ended_reason);
  EXPECT_EQ(j["final_state"]["t"], 0.5);

  FakePlant strict_plant(sc.model, 1e-3);
  strict_plant.fail_at = 0.55;
  RunSetup strict = run_setup(sc);
  strict.stop_at_plant_failure = false;
  EXPECT_THROW(run(strict_plant, ctrl, sensors, initial_state(sc), strict), std::runtime_error);

  FakePlant fine(sc.model, 1e-3);
  const RunSummary ok = run(fine, ctrl, sensors, initial_state(sc), run_setup(sc));
  EXPECT_TRUE(ok.completed());
  EXPECT_EQ(ok.ended_t, ok.t_end);
  const auto jo = nlohmann::ordered_json::parse(summary_json(sc, ok));
  EXPECT_EQ(jo["completed"], true);
  EXPECT_EQ(jo["ended"]["reason"], "duration reached");
  EXPECT_EQ(jo["ended"]["t"], 1.0);
}

// RunSetup::stop ends the run at the sample where it first answers: the samples up to it stand, the
// final state is that sample's, and the summary says stopped (not completed, no failure) and why.
TEST(Run, AStopAnswerEndsTheRunAtThatSample) {
  const Scenario sc = scenario("model: pendulum.yaml\nduration: 1\nsampling_period: 0.1\n");
  FakePlant plant(sc.model, 1e-3);
  Sensors sensors(sc.model, sc.measurement);
  ZeroController ctrl;
  Keep keep;
  RunSetup setup = run_setup(sc);
  std::vector<double> asked;
  setup.stop = [&](double t) -> std::string {
    asked.push_back(t);
    return t > 0.25 ? "enough" : "";
  };
  const RunSummary r = run(plant, ctrl, sensors, initial_state(sc), setup, &keep);
  EXPECT_FALSE(r.completed());
  EXPECT_TRUE(r.stopped());
  EXPECT_EQ(r.samples, 4);
  ASSERT_EQ(keep.rows.size(), 4u);  // t = 0 .. 0.3: the sample that stopped it is part of the run
  ASSERT_EQ(asked.size(), 4u);
  EXPECT_DOUBLE_EQ(r.t_end, asked.back());
  EXPECT_EQ(r.ended_t, r.t_end);
  EXPECT_EQ(r.ended_reason, "enough");
  EXPECT_EQ(r.final_q[0], keep.rows.back().q[0]);
  const auto j = nlohmann::ordered_json::parse(summary_json(sc, r));
  EXPECT_EQ(j["completed"], false);
  EXPECT_EQ(j["stopped"], true);
  EXPECT_EQ(j["ended"]["reason"], "enough");
  EXPECT_EQ(j["ended"]["t"], r.t_end);
  FakePlant fine(sc.model, 1e-3);
  EXPECT_EQ(nlohmann::ordered_json::parse(summary_json(sc, run(fine, ctrl, sensors, initial_state(sc), run_setup(sc))))["stopped"], false);
}

// End to end through the C++ API on the fake plant: the cart-pole pushed into its +5 m stop. The
// CSV has the documented columns, one row per csv_every samples and the last, the stop's event,
// and the summary names everything.
TEST(Run, EndToEndOnTheFakePlant) {
  Scenario sc = load_scenario_file(kExamples + "/scenarios/cartpole_end_stop.yaml");
  sc.csv_every = 7;
  const Texts out = run_fake(sc);
  const auto lines = split(out.timeseries, '\n');
  // 301 samples: k = 0, 7, ..., 294 (43 rows) and the last, k = 300; a final empty piece.
  ASSERT_EQ(lines.size(), 1u + 43 + 1 + 1);
  EXPECT_EQ(lines.back(), "");
  const auto header = split(lines[0], ',');
  std::vector<std::string> expected = {"t", "q.phi", "qdot.phi", "q.x", "qdot.x"};
  for (const char* b : {"cart", "pole"})
    for (const char* c : {"X.%.x", "X.%.y", "R.%.a", "R.%.b3", "omega.%.z", "Xdot.%.x", "Xdot.%.y"}) {
      std::string s = c;
      expected.push_back(s.replace(s.find('%'), 1, b));
    }
  for (const char* c : {"u.u1", "u_applied.u1", "f.phi", "f.x", "held.phi", "held.x", "y.q.x", "y.qdot.x", "y.q.phi",
                        "y.qdot.phi", "energy"})
    expected.push_back(c);
  EXPECT_EQ(header, expected);
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) EXPECT_EQ(split(lines[i], ',').size(), header.size()) << i;
  EXPECT_EQ(split(lines[lines.size() - 2], ',')[0], "3");  // the last sample, t = 300 * 0.01

  // The stop: the fake plant reaches x = 5 and holds it.
  const auto ev = split(out.events, '\n');
  ASSERT_GE(ev.size(), 3u);
  EXPECT_EQ(ev[0], "t,dof,what,value");
  const auto e1 = split(ev[1], ',');
  EXPECT_EQ(e1.at(1), "x");
  EXPECT_EQ(e1.at(2), "bound reached");
  EXPECT_NEAR(out.summary.final_q[1], 5.0, 1e-12);
  EXPECT_EQ(out.summary.events, 1);

  const auto j = nlohmann::json::parse(summary_json(sc, out.summary));
  for (const char* key : {"scenario", "name", "model", "controller_model", "controller", "plant", "duration",
                          "sampling_period", "samples", "seed", "wall_time", "real_time_factor", "energy", "events",
                          "max_abs_u", "clipped_samples", "final_state"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["plant"], "fake");
  EXPECT_EQ(j["samples"], 301);
  EXPECT_EQ(j["duration"], 3.0);
  EXPECT_EQ(j["events"], 1);
  EXPECT_EQ(j["max_abs_u"]["applied"], 10.0);
  EXPECT_TRUE(j["controller_model"].is_null());
  EXPECT_EQ(j["final_state"]["dofs"]["x"]["q"], 5.0);
  EXPECT_EQ(j["final_state"]["bodies"]["cart"]["X"].size(), 2u);
  EXPECT_EQ(j["energy"]["start"], 0.0);

  // Scores of other observers follow the run's own keys; anything but an object is refused.
  const nlohmann::ordered_json extra = {{"walk", {{"steps", 2}}}};
  const auto with = nlohmann::ordered_json::parse(summary_json(sc, out.summary, &extra));
  EXPECT_EQ(with.size(), j.size() + 1);
  EXPECT_EQ(with.back(), extra["walk"]);
  EXPECT_EQ(with["plant"], "fake");
  const nlohmann::ordered_json not_object = nlohmann::ordered_json::array({1});
  EXPECT_THROW(summary_json(sc, out.summary, &not_object), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The command line (tests/cli holds the other subcommands' tests)

struct Result {
  int code = -1;
  std::string out, err;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Output files named after the running test: ctest runs the tests of this binary in parallel
// processes, which must not share capture files.
Result run_cli(const std::string& args) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir = ::testing::TempDir(), tag = std::string(info->test_suite_name()) + "." + info->name();
  const std::string out = dir + "/sim_cli_stdout." + tag + ".txt", err = dir + "/sim_cli_stderr." + tag + ".txt";
  const std::string cmd = std::string("'") + DYADIC_EXE + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

TEST(SimulateCli, BadScenarioIsOneErrorLine) {
  const std::string dir = ::testing::TempDir() + "/sim_cli_bad";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/bad.yaml");
    f << "model: " << kExamples << "/pendulum.yaml\nduration: 1\nsampling_period: -0.1\n";
  }
  const Result r = run_cli("simulate '" + dir + "/bad.yaml' --out '" + dir + "/out' --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "error: " + dir + "/bad.yaml:3: sampling_period: must be > 0, got -0.1\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/timeseries.csv"));
  const Result u = run_cli("simulate '" + dir + "/bad.yaml' --out '" + dir + "/out' --plant bullet");
  EXPECT_EQ(u.code, 2);  // a usage error
  EXPECT_NE(u.err.find("--plant"), std::string::npos) << u.err;
}

TEST(SimulateCli, EndToEndWithTheNativePlant) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const std::string dir = ::testing::TempDir() + "/sim_cli_pendulum";
  std::filesystem::remove_all(dir);
  const Result r = run_cli("simulate " + kExamples + "/scenarios/pendulum_release.yaml --out '" + dir + "' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"timeseries.csv", "events.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::ifstream in(dir + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["plant"], "native");
  EXPECT_EQ(j["samples"], 501);
  // Energy is conserved by the passive pendulum; from horizontal it swings to about -pi/2.
  EXPECT_LT(j["energy"]["max_drift"].get<double>(), 1e-6);
  double min_q = 0.0;
  std::ifstream ts(dir + "/timeseries.csv");
  std::string line;
  std::getline(ts, line);
  const auto header = split(line, ',');
  const auto col = std::find(header.begin(), header.end(), "q.phi") - header.begin();
  while (std::getline(ts, line)) min_q = std::min(min_q, std::stod(split(line, ',').at(col)));
  EXPECT_NEAR(min_q, -kPi / 2, 0.02);
}

// The cart-pole pushed into its stop: one located event of x at about sqrt(2 * 5 m / 9.1 m/s^2),
// then x stays at 5 m, held; --plot writes the four plots (where python3 with matplotlib exists).
TEST(SimulateCli, CartPoleReachesItsStopAndPlots) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const std::string dir = ::testing::TempDir() + "/sim_cli_cartpole";
  std::filesystem::remove_all(dir);
  const bool python = std::system("/usr/bin/python3 -c 'import numpy, matplotlib' >/dev/null 2>&1") == 0;
  const Result r = run_cli("simulate " + kExamples + "/scenarios/cartpole_end_stop.yaml --out '" + dir + "' --quiet" +
                           (python ? " --plot" : ""));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream ev(dir + "/events.csv");
  std::string line;
  std::getline(ev, line);
  EXPECT_EQ(line, "t,dof,what,value");
  std::vector<std::vector<std::string>> events;
  while (std::getline(ev, line)) events.push_back(split(line, ','));
  ASSERT_GE(events.size(), 1u);
  EXPECT_EQ(events[0].at(1), "x");
  EXPECT_GT(std::stod(events[0].at(0)), 1.0);
  EXPECT_LT(std::stod(events[0].at(0)), 1.1);
  std::ifstream in(dir + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["final_state"]["dofs"]["x"]["q"].get<double>(), 5.0, 1e-6);
  EXPECT_EQ(j["dofs"][1]["name"], "x");
  EXPECT_EQ(j["dofs"][1]["kind"], "translation");
  EXPECT_EQ(j["actuators"][0]["upper"], 20.0);
  EXPECT_FALSE(j.contains("walk"));  // no contact normal dofs: not a legged run
  std::ifstream ts(dir + "/timeseries.csv");
  std::getline(ts, line);
  const auto header = split(line, ',');
  const auto held = std::find(header.begin(), header.end(), "held.x") - header.begin();
  std::string last;
  while (std::getline(ts, line)) last = line;
  EXPECT_EQ(split(last, ',').at(held), "1");
  if (python) {
    for (const char* png : {"dofs.png", "inputs.png", "forces.png", "energy.png"})
      EXPECT_GT(std::filesystem::file_size(dir + "/" + png), 1000u) << png;
  }
}

// Every summary.json records what produced it (version, commit, build type), `dyadic --version`
// says the same, and the same scenario run twice gives byte-identical files (the seeded noise too).
TEST(SimulateCli, ResultsRecordTheirBuildAndRepeatBitForBit) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const std::string a = ::testing::TempDir() + "/sim_cli_repeat_a", b = ::testing::TempDir() + "/sim_cli_repeat_b";
  for (const std::string& dir : {a, b}) {
    std::filesystem::remove_all(dir);
    const Result r = run_cli("simulate " + kExamples + "/cartpole/cases/case7.yaml --out '" + dir + "' --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  for (const char* f : {"/timeseries.csv", "/events.csv"}) {
    const std::string x = read_text(a + f);
    EXPECT_GT(x.size(), 100u) << f;  // events: the end-stop hits
    EXPECT_TRUE(x == read_text(b + f)) << f << " differs between two runs";
  }
  std::ifstream in(a + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("build")) << j.dump(2);
  EXPECT_EQ(j["build"]["version"], "0.1.0");
  const std::string commit = j["build"]["commit"];
  EXPECT_TRUE(commit == "unknown" || (commit.size() >= 40 && commit.find_first_not_of("0123456789abcdef") >= 40)) << commit;
  EXPECT_FALSE(j["build"]["build_type"].get<std::string>().empty());
  const Result v = run_cli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("dyadic 0.1.0 (commit " + commit), std::string::npos) << v.out;
}

// A legged run's summary.json has the walk scores (sim::WalkRecorder), and its time series the
// body poses they come from.
TEST(SimulateCli, BipedStandingSummaryHasTheWalkScores) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const std::string dir = ::testing::TempDir() + "/sim_cli_biped";
  std::filesystem::remove_all(dir);
  const Result r = run_cli("simulate " + kExamples + "/scenarios/biped_standing.yaml --out '" + dir + "' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir + "/summary.json");
  const auto j = nlohmann::ordered_json::parse(in);
  ASSERT_TRUE(j.contains("walk")) << j.dump(2);
  const auto& w = j["walk"];
  std::vector<std::string> keys;
  for (const auto& [k, v] : w.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"fell", "t_fall", "fall_cause", "steps", "distance", "mean_velocity",
                                            "step_length", "step_frequency", "cost_of_transport",
                                            "max_penetration"}));
  EXPECT_EQ(w["fell"], false);
  EXPECT_TRUE(w["t_fall"].is_null());
  EXPECT_EQ(w["steps"], 0);
  EXPECT_LT(std::abs(w["distance"].get<double>()), 0.01);
  EXPECT_TRUE(w["mean_velocity"].is_null());  // the run (2 s) ends before the gait is measured (5 s)
  EXPECT_TRUE(w["cost_of_transport"].is_null());
  EXPECT_LT(w["max_penetration"].get<double>(), 1e-6);
  std::ifstream ts(dir + "/timeseries.csv");
  std::string line;
  std::getline(ts, line);
  const auto header = split(line, ',');
  for (const char* c : {"X.torso.x", "X.torso.y", "R.torso.a", "R.torso.b3", "X.foot_r.y", "held.ball_r.2.t2"})
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
}

// The unactuated biped (examples/biped/cases/passive.yaml, 1 s) collapses: a fall is an outcome,
// exit 0, nothing on stderr; summary.json scores it (fell, t_fall, fall_cause) and says the run
// completed.
TEST(SimulateCli, AFallIsAnOutcomeInTheSummary) {
  if (!plant_available("native")) GTEST_SKIP() << "the native plant is not part of this build";
  const std::string dir = ::testing::TempDir() + "/sim_cli_biped_falls";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::string yaml = read_text(kExamples + "/biped/cases/passive.yaml");
    yaml.replace(yaml.find("model: ../biped.yaml"), 20, "model: " + kExamples + "/biped/biped.yaml");
    yaml.replace(yaml.find("duration: 3 "), 12, "duration: 0.8 ");
    std::ofstream(dir + "/passive.yaml") << yaml;
    // The same with the case file's stop_after_fall of 0.5 s at 0.1 s instead.
    yaml.replace(yaml.find("stop_after_fall: 0.5 "), 21, "stop_after_fall: 0.1 ");
    std::ofstream(dir + "/passive_stop.yaml") << yaml;
  }
  const Result r = run_cli("simulate '" + dir + "/passive.yaml' --out '" + dir + "/out' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::ifstream in(dir + "/out/summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["completed"], true);  // the fall + 0.5 s lies beyond the duration
  EXPECT_EQ(j["stopped"], false);
  EXPECT_EQ(j["ended"]["reason"], "duration reached");
  EXPECT_EQ(j["ended"]["t"], 0.8);
  EXPECT_EQ(j["walk"]["fell"], true);
  ASSERT_TRUE(j["walk"]["t_fall"].is_number());
  const double t_fall = j["walk"]["t_fall"].get<double>();  // measured 0.42 s
  EXPECT_GT(t_fall, 0.3);
  EXPECT_LT(t_fall, 0.6);
  EXPECT_FALSE(j["walk"]["fall_cause"].get<std::string>().empty());

  // Stopped 0.1 s after the fall: one line on stderr (also with --quiet), the same fall.
  const Result s = run_cli("simulate '" + dir + "/passive_stop.yaml' --out '" + dir + "/stop' --quiet");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(s.err.rfind("simulate: the run stopped at t = ", 0), 0u) << s.err;
  std::ifstream sin(dir + "/stop/summary.json");
  const auto js = nlohmann::json::parse(sin);
  EXPECT_EQ(js["completed"], false);
  EXPECT_EQ(js["stopped"], true);
  EXPECT_NEAR(js["ended"]["t"].get<double>(), t_fall + 0.1, 1e-9);
  EXPECT_EQ(js["ended"]["reason"].get<std::string>().rfind("stop_after_fall: 0.1 s after the fall at t = ", 0), 0u);
  EXPECT_EQ(js["walk"]["t_fall"], t_fall);
}

}  // namespace
}  // namespace dyadic::sim
