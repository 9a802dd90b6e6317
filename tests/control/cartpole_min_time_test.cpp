// The minimum-time bang-bang swing-up (control/cartpole_min_time.*): the sequences it finds,
// re-run on the native plant with its default Kutta-Merson (not the solver's RK4), reach their
// targets at the reported time; shorter final times, and fewer switches, do not.
#include "dyadic/control/cartpole_min_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Dense>

#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {
namespace {

using Target = CartPoleMinTimeOptions::Target;

const model::Model& cartpole() {
  static const model::Model m = model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cartpole.yaml");
  return m;
}

// Each target solved once, on first use, for all the tests (one ctest runs the whole binary).
const CartPoleMinTime& solved(Target target) {
  static const auto solve = [](Target t) {
    const CartPoleMinTime r = cartpole_min_time(cartpole(), {.target = t});
    std::printf("  %s: %s (%d runs); by switches from 1:", t == Target::band ? "band" : "upright at rest", describe(r.best).c_str(),
                r.simulations);
    for (double v : r.time_by_switches) std::printf(" %.4f", v);
    std::printf("\n");
    return r;
  };
  if (target == Target::band) {
    static const CartPoleMinTime band = solve(Target::band);
    return band;
  }
  static const CartPoleMinTime rest = solve(Target::upright_at_rest);
  return rest;
}

// An independent run: the native plant with default options, u held per arc, sampled every 1 ms.
struct End {
  double theta, phidot, xdot, max_abs_x;
  double first_entry = INFINITY;  // first sample within the band
  bool hit_stop = false;
  double stop_time = INFINITY;    // first end stop reached
};
End replay(const BangBang& seq, double t_f, double x0 = 0.0) {
  const model::Model& m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  const sim::Scenario sc = control::hanging_at_rest(m, x0);
  sim::NativePlant plant(m);
  plant.reset(sim::initial_state(sc));
  End e{0, 0, 0, std::abs(x0)};
  std::vector<double> times;  // arc ends and the 1 ms grid, in order
  for (double t = 1e-3; t < t_f - 1e-12; t += 1e-3) times.push_back(t);
  times.push_back(t_f);
  std::size_t k = 0;
  int sign = seq.first_sign;
  for (double t : times) {
    while (k < seq.switch_times.size() && seq.switch_times[k] <= t) {
      if (seq.switch_times[k] > plant.time()) plant.set_input(std::vector<double>{sign * seq.u_max}), plant.advance(seq.switch_times[k]);
      sign = -sign, ++k;
    }
    plant.set_input(std::vector<double>{sign * seq.u_max});
    plant.advance(t);
    for (const sim::PlantEvent& ev : plant.take_events())
      if (ev.dof == d.x && !e.hit_stop) e.hit_stop = true, e.stop_time = ev.t;
    const model::State& s = plant.state();
    e.max_abs_x = std::max(e.max_abs_x, std::abs(sim::dof_coordinate(m, s, d.x)));
    if (std::abs(sim::angle_from_upright(sim::dof_coordinate(m, s, d.phi))) <= sim::kUprightTolerance && !std::isfinite(e.first_entry))
      e.first_entry = t;
  }
  const model::State& s = plant.state();
  e.theta = sim::angle_from_upright(sim::dof_coordinate(m, s, d.phi));
  e.phidot = sim::dof_rate(m, s, d.phi);
  e.xdot = sim::dof_rate(m, s, d.x);
  return e;
}

TEST(CartPoleMinTime, UprightAtRestIsReachedAtTheReportedTime) {
  const CartPoleMinTime& r = solved(Target::upright_at_rest);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.residuals.size(), 3u);
  for (double v : r.residuals) EXPECT_LT(std::abs(v), 1e-9);
  const End e = replay(r.best, r.best.final_time);
  EXPECT_LT(std::abs(e.theta), 1e-6);
  EXPECT_LT(std::abs(e.phidot), 1e-6);
  EXPECT_LT(std::abs(e.xdot), 1e-6);
  // The value the report used as a constant until issue 11 (1.12 s, to two digits).
  EXPECT_NEAR(r.best.final_time, 1.12, 0.005);
  EXPECT_EQ(r.best.switch_times.size(), 2u);
}

TEST(CartPoleMinTime, BandIsFirstEnteredAtTheReportedTime) {
  const CartPoleMinTime& r = solved(Target::band);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.residuals.size(), 1u);
  EXPECT_LT(std::abs(r.residuals[0]), 1e-9);
  const End e = replay(r.best, r.best.final_time);
  EXPECT_NEAR(std::abs(e.theta), sim::kUprightTolerance, 1e-7);
  EXPECT_GE(e.first_entry, r.best.final_time - 1e-9);  // not inside the band at any earlier sample
  // Entering the band needs less than coming to rest upright.
  EXPECT_LT(r.best.final_time, solved(Target::upright_at_rest).best.final_time - 0.2);
}

// 1 % less time with the same switches leaves each target unmet.
TEST(CartPoleMinTime, OnePercentLessTimeMissesTheTarget) {
  const CartPoleMinTime& rest = solved(Target::upright_at_rest);
  const End e = replay(rest.best, 0.99 * rest.best.final_time);
  EXPECT_GT(std::hypot(e.theta, e.phidot, e.xdot), 1e-2);
  const CartPoleMinTime& band = solved(Target::band);
  EXPECT_FALSE(std::isfinite(replay(band.best, 0.99 * band.best.final_time).first_entry));
}

// Nor can other switch times make up for the 1 %: at t_f = 0.99 t_min, Gauss-Newton over the switch
// times (from the optimum's) leaves a finite residual of upright at rest.
TEST(CartPoleMinTime, NoSwitchTimesReachUprightAtRestOnePercentSooner) {
  const CartPoleMinTime& rest = solved(Target::upright_at_rest);
  const double t_f = 0.99 * rest.best.final_time;
  BangBang seq = rest.best;
  const auto residual = [&](const BangBang& s) {
    const BangBangEnd e = run_bang_bang(cartpole(), s, 0.0, sim::kUprightTolerance);
    return Eigen::Vector3d(e.theta, e.phidot, e.xdot);
  };
  seq.final_time = t_f;
  const int n = static_cast<int>(seq.switch_times.size());
  double best = residual(seq).norm();
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d r0 = residual(seq);
    Eigen::MatrixXd J(3, n);
    for (int i = 0; i < n; ++i) {
      BangBang a = seq;
      a.switch_times[i] += 1e-6;
      J.col(i) = (residual(a) - r0) / 1e-6;
    }
    const Eigen::VectorXd dt = J.colPivHouseholderQr().solve(-r0);
    for (double lam = 1.0; lam > 1e-4; lam *= 0.5) {
      BangBang b = seq;
      for (int i = 0; i < n; ++i) b.switch_times[i] = std::clamp(seq.switch_times[i] + lam * dt[i], 0.0, t_f);
      if (residual(b).norm() < r0.norm()) {
        seq = b;
        break;
      }
    }
    best = std::min(best, residual(seq).norm());
  }
  EXPECT_GT(best, 1e-3);
}

// Fewer switches: for upright at rest none of the counts below the optimum's reaches the target;
// for the band, no constant push (0 switches) enters it before the cart hits an end stop (the
// impact there can throw the pole up: the track's end, not the input, would do it).
TEST(CartPoleMinTime, FewerSwitchesDoNotReachTheTargets) {
  const CartPoleMinTime& rest = solved(Target::upright_at_rest);
  const CartPoleMinTimeOptions o;
  for (int k = o.min_switches; k < static_cast<int>(rest.best.switch_times.size()); ++k)
    EXPECT_FALSE(std::isfinite(rest.time_by_switches[k - o.min_switches])) << k;
  for (std::size_t k = 0; k < rest.time_by_switches.size(); ++k)
    EXPECT_GE(rest.time_by_switches[k], rest.best.final_time - 1e-9) << k;
  const CartPoleMinTime& band = solved(Target::band);
  for (int sign : {1, -1}) {
    const BangBang push{band.best.u_max, sign, {}, 3.0};
    const End e = replay(push, 3.0);
    EXPECT_TRUE(e.hit_stop) << sign;
    EXPECT_GT(e.first_entry, e.stop_time) << sign;
  }
  for (std::size_t k = 0; k < band.time_by_switches.size(); ++k)
    EXPECT_GE(band.time_by_switches[k], band.best.final_time - 1e-9) << k;
}

// The optima stay clear of the ±5 m end stops from both starts of the benchmark (x0 = 0 and 1 m).
TEST(CartPoleMinTime, OptimaStayOnTheTrack) {
  for (Target t : {Target::band, Target::upright_at_rest}) {
    const CartPoleMinTime& r = solved(t);
    EXPECT_FALSE(r.hits_stop);
    for (double x0 : {0.0, 1.0}) {
      const End e = replay(r.best, r.best.final_time, x0);
      EXPECT_FALSE(e.hit_stop) << x0;
      EXPECT_LT(e.max_abs_x, r.x_limit) << x0;
    }
  }
}

}  // namespace
}  // namespace dyadic::control
