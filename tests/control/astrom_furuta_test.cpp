// Tests of the Åström–Furuta baseline (src/dyadic/control/astrom_furuta.*): the model-derived
// parameters, the cart-pole equations, the linearisation and discretisation against independent
// numerics, the discrete LQR, the energy against the plant's, and swing-ups on the native plant
// from the benchmark's starts A and B, nominal and with model errors. The DISABLED_ tests are the
// measurements of docs/baseline.md (run with --gtest_also_run_disabled_tests).
#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dyadic/model/load_model.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;
constexpr double kMinimumTime = 1.12;  // bang-bang swing-up to upright at rest under ±20 N [s]

model::Model cartpole() { return model::load_model_file(kExamples + "/cartpole/cartpole.yaml"); }

/// The cart-pole with the cart mass, pole mass and pole length scaled (a controller's wrong model).
model::Model scaled(model::Model m, double f_m1, double f_m2, double f_l) {
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  const model::Hinge& track = m.hinges[m.dofs[d.x].hinge];
  model::Hinge& pivot = m.hinges[m.dofs[d.phi].hinge];
  m.bodies[track.beta].mass *= f_m1;
  m.bodies[pivot.beta].mass *= f_m2;
  for (int j = 0; j < m.dofs[d.phi].link; ++j) pivot.links[j].offset *= f_l;
  return m;
}
/// The thesis' "worst direction" with uniform error e: m1 (1 - e), m2 (1 + e), l (1 + e).
model::Model uniform_error(double e) { return scaled(cartpole(), 1.0 - e, 1.0 + e, 1.0 + e); }

struct Start {
  const char* name;
  double x;
};
constexpr Start kA{"A", 1.0}, kB{"B", 0.0};

struct Outcome {
  sim::SwingUpRecorder::Metrics metrics;
  double catch_time = 0.0;
  int switches = 0;
};

/// One run of `duration` on the native plant (plant model = the example), sampled with T, the
/// controller built for `controller_model`. Starts at rest, hanging, at x = start.x.
Outcome swing_up(const AstromFurutaParams& prm, const Start& start, const model::Model& controller_model,
                 double T = 0.01, double duration = 10.0, sim::SwingUpRecorder* keep = nullptr) {
  sim::Scenario sc;
  sc.model = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(sc.model);
  sc.initial_q.assign(sc.model.dofs.size(), 0.0);
  sc.initial_qdot.assign(sc.model.dofs.size(), 0.0);
  sc.initial_q[d.x] = start.x;
  sc.initial_q[d.phi] = -0.5 * kPi;
  const model::State initial = sim::initial_state(sc);

  sim::NativePlant plant(sc.model);
  sim::SensorOptions so;
  so.dofs = {d.x, d.phi};
  sim::Sensors sensors(sc.model, so);
  AstromFurutaController controller(controller_model, so.dofs, T, prm);
  sim::RunSetup setup;
  setup.period = T;
  setup.periods = std::llround(duration / T);
  setup.u_lower = {-20.0};
  setup.u_upper = {20.0};
  setup.q_hint = sc.initial_q;
  sim::SwingUpRecorder rec(sc.model);
  sim::run(plant, controller, sensors, initial, setup, &rec);
  if (keep) *keep = rec;
  return {rec.metrics(), controller.catch_time(), controller.mode_switches()};
}
Outcome swing_up(const AstromFurutaParams& prm, const Start& start, double T = 0.01) {
  return swing_up(prm, start, cartpole(), T);
}

// ---- the controller's model ------------------------------------------------------------------

TEST(CartPoleParams, ComeFromTheModel) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  EXPECT_EQ(m.dofs[d.x].name, "x");
  EXPECT_EQ(m.dofs[d.phi].name, "phi");
  const CartPoleParams p = cartpole_params(m, d);
  EXPECT_DOUBLE_EQ(p.m1, 1.0);
  EXPECT_DOUBLE_EQ(p.m2, 0.1);
  EXPECT_DOUBLE_EQ(p.l, 1.0);
  EXPECT_DOUBLE_EQ(p.inertia, 0.0);
  EXPECT_DOUBLE_EQ(p.g, 9.81);
  const CartPoleParams q = cartpole_params(scaled(m, 0.8, 1.2, 1.2), d);
  EXPECT_DOUBLE_EQ(q.m1, 0.8);
  EXPECT_DOUBLE_EQ(q.m2, 0.12);
  EXPECT_DOUBLE_EQ(q.l, 1.2);
  EXPECT_THROW(sim::find_cartpole_dofs(m, "y"), std::invalid_argument);
  EXPECT_THROW(AstromFurutaController(m, {d.x}, 0.01, AstromFurutaParams::fragile()), std::invalid_argument);
}

// ---- equations, linearisation, discretisation, LQR -------------------------------------------

// The force for a demanded cart acceleration is the exact inverse of the ODE's cart row.
TEST(CartPoleParams, ForceForAccelerationInvertsTheDynamics) {
  const CartPoleParams p{1.0, 0.1, 1.0, 0.02, 9.81};
  for (double phi : {-1.5, -0.3, 0.4, 1.2, 2.9})
    for (double phidot : {-4.0, 0.0, 2.5})
      for (double a : {-15.0, 0.0, 7.0}) {
        const double u = p.force_for_cart_acceleration(phi, phidot, a);
        const Eigen::Vector2d acc = p.accelerations(phi, phidot, u);
        EXPECT_NEAR(acc(0), a, 1e-12) << phi << " " << phidot;
        // and the pole's row: J phiddot = m2 l (sin phi xddot - g cos phi)
        EXPECT_NEAR(p.J() * acc(1), p.m2 * p.l * (std::sin(phi) * a - p.g * std::cos(phi)), 1e-12);
      }
}

// A, B against central differences of the nonlinear ODE about upright at rest.
TEST(Lqr, LinearisationMatchesFiniteDifferencesOfTheOde) {
  for (const CartPoleParams& p : {CartPoleParams{}, CartPoleParams{0.8, 0.12, 1.2, 0.0, 9.81}, CartPoleParams{1.2, 0.3, 0.7, 0.01, 9.81}}) {
    const LinearModel c = linearise_upright(p);
    // f(z, u) with z = (x, theta, xdot, thetadot), phi = theta + pi/2.
    auto f = [&](const Eigen::Vector4d& z, double u) {
      const Eigen::Vector2d acc = p.accelerations(z(1) + 0.5 * kPi, z(3), u);
      return Eigen::Vector4d(z(2), z(3), acc(0), acc(1));
    };
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d dz = Eigen::Vector4d::Zero();
      dz(j) = h;
      const Eigen::Vector4d col = (f(dz, 0.0) - f(-dz, 0.0)) / (2 * h);
      EXPECT_LT((col - c.A.col(j)).cwiseAbs().maxCoeff(), 1e-7) << j;
    }
    const Eigen::Vector4d b = (f(Eigen::Vector4d::Zero(), h) - f(Eigen::Vector4d::Zero(), -h)) / (2 * h);
    EXPECT_LT((b - c.B).cwiseAbs().maxCoeff(), 1e-7);
  }
}

// The zero-order-hold discretisation against RK4 integration of the linear ODE over one period.
TEST(Lqr, DiscretisationMatchesIntegration) {
  const LinearModel c = linearise_upright(CartPoleParams{});
  for (double T : {0.01, 0.06}) {
    const LinearModel d = discretise(c, T);
    const int n = 2000;
    const double h = T / n;
    auto rk4 = [&](Eigen::Vector4d z, double u) {
      auto f = [&](const Eigen::Vector4d& v) -> Eigen::Vector4d { return c.A * v + c.B * u; };
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
        z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      return z;
    };
    for (int j = 0; j < 4; ++j)
      EXPECT_LT((rk4(Eigen::Vector4d::Unit(j), 0.0) - d.A.col(j)).cwiseAbs().maxCoeff(), 1e-12) << T << " " << j;
    EXPECT_LT((rk4(Eigen::Vector4d::Zero(), 1.0) - d.B).cwiseAbs().maxCoeff(), 1e-12) << T;
  }
}

// The gain solves the discrete Riccati equation, P is symmetric positive definite, and the
// closed loop Ad - Bd K is stable, for both presets and the periods of the sweeps; the residual is
// recomputed here, not taken from the solver.
TEST(Lqr, GainSolvesTheDiscreteRiccatiEquationAndStabilises) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  for (const AstromFurutaParams& prm : {AstromFurutaParams::fragile(), AstromFurutaParams::robust()})
    for (double T : {0.01, 0.03, 0.06}) {
      const AstromFurutaController c(m, {d.x, d.phi}, T, prm);
      const LinearModel& dm = c.discrete_model();
      const Eigen::Matrix4d Q = prm.q_weights.asDiagonal();
      const Eigen::Matrix4d& P = c.lqr().P;
      const double scale = std::max(1.0, P.cwiseAbs().maxCoeff());
      EXPECT_LT(riccati_residual(dm, Q, prm.r_weight, P) / scale, 1e-9) << T;
      // K = (R + B'PB)^-1 B'PA
      const Eigen::RowVector4d K = dm.B.transpose() * P * dm.A / (prm.r_weight + dm.B.dot(P * dm.B));
      EXPECT_LT((K - c.lqr().K).cwiseAbs().maxCoeff(), 1e-9 * K.cwiseAbs().maxCoeff());
      EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * scale);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(P).eigenvalues().minCoeff(), 0.0);
      const Eigen::Matrix4d Acl = dm.A - dm.B * c.lqr().K;
      const double rho = Eigen::EigenSolver<Eigen::Matrix4d>(Acl).eigenvalues().cwiseAbs().maxCoeff();
      EXPECT_LT(rho, 1.0) << T;
      // The open loop is unstable (the inverted pole), so the stabilisation is the LQR's doing.
      EXPECT_GT(Eigen::EigenSolver<Eigen::Matrix4d>(dm.A).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    }
}

// ---- energy ------------------------------------------------------------------------------------

// The controller's pole energy (relative to upright at rest, cart frame) equals the plant's: with
// the cart at rest the plant's energy minus m2 g l; moving, minus the cart-frame terms as well.
TEST(Energy, ControllerEnergyEqualsThePlantsPoleEnergy) {
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  const AstromFurutaController c(m, {d.x, d.phi}, 0.01, AstromFurutaParams::fragile());
  const CartPoleParams p{};
  for (double xdot : {0.0, 1.3})
    for (double phi : {-0.5 * kPi, -0.2, 0.9, 2.0})
      for (double phidot : {0.0, -2.0, 3.5}) {
        sim::Scenario sc;
        sc.model = m;
        sc.initial_q.assign(m.dofs.size(), 0.0);
        sc.initial_qdot.assign(m.dofs.size(), 0.0);
        sc.initial_q[d.x] = 0.7;
        sc.initial_q[d.phi] = phi;
        sc.initial_qdot[d.x] = xdot;
        sc.initial_qdot[d.phi] = phidot;
        sim::NativePlant plant(m);
        plant.reset(sim::initial_state(sc));
        // Plant: 1/2 m1 xdot^2 + 1/2 m2 |v_pole|^2 + m2 g l sin phi, v_pole = (xdot - l sin phi phidot, l cos phi phidot).
        const double cart_terms = 0.5 * (p.m1 + p.m2) * xdot * xdot - p.m2 * p.l * std::sin(phi) * xdot * phidot;
        const double plant_pole = plant.energy() - cart_terms - p.m2 * p.g * p.l;
        EXPECT_NEAR(c.energy(phi, phidot), plant_pole, 1e-9) << phi << " " << phidot << " " << xdot;
      }
  // Hanging at rest: -2 m2 g l; upright at rest: 0.
  EXPECT_NEAR(c.energy(-0.5 * kPi, 0.0), -2 * 0.1 * 9.81, 1e-12);
  EXPECT_NEAR(c.energy(0.5 * kPi + 2 * kPi, 0.0), 0.0, 1e-12);
}

// ---- swing-ups on the native plant ----------------------------------------------------------

void expect_on_track(const Outcome& o, const std::string& what) {
  EXPECT_FALSE(o.metrics.hit_stop) << what;
  EXPECT_LT(o.metrics.max_abs_x, 5.0) << what;
  EXPECT_LE(o.metrics.max_abs_u_applied, 20.0 + 1e-12) << what;
}

void report(const std::string& what, const Outcome& o) {
  std::printf("  %-34s t_up %6.3f s  catch %6.3f s  max|x| %5.2f m  max|u| %6.1f/%4.1f N  switches %d%s\n", what.c_str(),
              o.metrics.time_to_upright, o.catch_time, o.metrics.max_abs_x, o.metrics.max_abs_u_demanded,
              o.metrics.max_abs_u_applied, o.switches, o.metrics.success() ? "" : "  FAILED");
}

TEST(SwingUp, FragileReachesUprightFastFromAAndB) {
  for (const Start& s : {kA, kB}) {
    const Outcome o = swing_up(AstromFurutaParams::fragile(), s);
    report(std::string("fragile from ") + s.name, o);
    EXPECT_TRUE(o.metrics.success()) << s.name;
    EXPECT_LT(o.metrics.time_to_upright, 1.6) << s.name;
    EXPECT_GT(o.metrics.time_to_upright, kMinimumTime - 0.1) << s.name;  // nothing beats bang-bang
    EXPECT_EQ(o.switches, 1) << s.name;  // one switch into the catch, no chatter
    expect_on_track(o, s.name);
  }
}

TEST(SwingUp, RobustReachesUprightFromAAndB) {
  for (const Start& s : {kA, kB}) {
    const Outcome o = swing_up(AstromFurutaParams::robust(), s);
    report(std::string("robust from ") + s.name, o);
    EXPECT_TRUE(o.metrics.success()) << s.name;
    EXPECT_LT(o.metrics.time_to_upright, 2.3) << s.name;
    EXPECT_GT(o.metrics.time_to_upright, kMinimumTime - 0.1) << s.name;
    EXPECT_EQ(o.switches, 1) << s.name;
    expect_on_track(o, s.name);
  }
}

// ±20 % in the controller's m1, m2, l: both worst directions (m1 low with m2, l high, and the
// reverse) and every other corner, from A and B.
TEST(SwingUp, RobustSucceedsWithTwentyPercentModelErrors) {
  for (double f1 : {0.8, 1.2})
    for (double f2 : {0.8, 1.2})
      for (double fl : {0.8, 1.2})
        for (const Start& s : {kA, kB}) {
          const Outcome o = swing_up(AstromFurutaParams::robust(), s, scaled(cartpole(), f1, f2, fl));
          char what[64];
          std::snprintf(what, sizeof what, "robust %s m1 x%.1f m2 x%.1f l x%.1f", s.name, f1, f2, fl);
          report(what, o);
          EXPECT_TRUE(o.metrics.success()) << what;
          expect_on_track(o, what);
        }
}

// The fragile tuning with uniform errors of 20 % (docs/baseline.md): e = +0.2 (the controller
// believes m1 = 0.8, m2 = 0.12, l = 1.2) fails from A and B; e = -0.2 swings up from both, later
// than nominal (1.83 s and 1.71 s measured) and with more track.
TEST(SwingUp, FragileFailsWithPlusTwentyPercentAndSucceedsWithMinusTwenty) {
  for (const Start& s : {kA, kB}) {
    const Outcome plus = swing_up(AstromFurutaParams::fragile(), s, uniform_error(0.2));
    report(std::string("fragile e = +0.2 from ") + s.name, plus);
    EXPECT_FALSE(plus.metrics.success()) << s.name;
    const Outcome minus = swing_up(AstromFurutaParams::fragile(), s, uniform_error(-0.2));
    report(std::string("fragile e = -0.2 from ") + s.name, minus);
    EXPECT_TRUE(minus.metrics.success()) << s.name;
    EXPECT_GT(minus.metrics.time_to_upright, 1.6) << s.name;
    EXPECT_LT(minus.metrics.time_to_upright, 2.0) << s.name;
    expect_on_track(minus, s.name);
  }
}

// ---- the measurements of docs/baseline.md ---------------------------------------------------

TEST(Measurements, DISABLED_Table) {
  std::printf("| tuning | start | t to ±10° [s] | / 1.12 s | peak |u| demanded [N] | peak |u| applied [N] | max |x| [m] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& [name, prm] : {std::pair{"fragile", AstromFurutaParams::fragile()}, std::pair{"robust", AstromFurutaParams::robust()}})
    for (const Start& s : {kA, kB}) {
      const Outcome o = swing_up(prm, s);
      std::printf("| %s | %s | %.2f | %.2f | %.1f | %.1f | %.2f |%s\n", name, s.name, o.metrics.time_to_upright,
                  o.metrics.time_to_upright / kMinimumTime, o.metrics.max_abs_u_demanded, o.metrics.max_abs_u_applied,
                  o.metrics.max_abs_x, o.metrics.success() ? "" : " FAILED");
    }
  const model::Model m = cartpole();
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  for (const auto& [name, prm] : {std::pair{"fragile", AstromFurutaParams::fragile()}, std::pair{"robust", AstromFurutaParams::robust()}}) {
    const AstromFurutaController c(m, {d.x, d.phi}, 0.01, prm);
    const LinearModel& dm = c.discrete_model();
    const double rho = Eigen::EigenSolver<Eigen::Matrix4d>(dm.A - dm.B * c.lqr().K).eigenvalues().cwiseAbs().maxCoeff();
    std::printf("%s, T = 0.01: K = [%.4g %.4g %.4g %.4g], %d Riccati iterations, residual %.2g, spectral radius %.5f\n", name,
                c.lqr().K(0), c.lqr().K(1), c.lqr().K(2), c.lqr().K(3), c.lqr().iterations, c.lqr().residual, rho);
  }
}

TEST(Measurements, DISABLED_Sweeps) {
  for (const auto& [name, prm] : {std::pair{"fragile", AstromFurutaParams::fragile()}, std::pair{"robust", AstromFurutaParams::robust()}}) {
    for (double sign : {1.0, -1.0}) {
      std::printf("%s, start A, uniform error e = %s5 %% steps:", name, sign > 0 ? "+" : "-");
      double largest = -1;
      for (int k = 0; k <= 19; ++k) {
        const double e = sign * 0.05 * k;
        const Outcome o = swing_up(prm, kA, uniform_error(e));
        std::printf(" %+.2f:%s", e, o.metrics.success() ? std::to_string(o.metrics.time_to_upright).substr(0, 4).c_str() : "fail");
        if (!o.metrics.success()) break;
        largest = std::abs(e);
      }
      std::printf("  -> largest |e| = %.2f\n", largest);
    }
    std::printf("%s, start A, sampling period:", name);
    double longest = 0;
    for (int k = 1; k <= 10; ++k) {
      const double T = 0.01 * k;
      const Outcome o = swing_up(prm, kA, cartpole(), T);
      std::printf(" %.2f:%s", T, o.metrics.success() ? std::to_string(o.metrics.time_to_upright).substr(0, 4).c_str() : "fail");
      if (o.metrics.success() && std::abs(longest - (T - 0.01)) < 1e-9) longest = T;
    }
    std::printf("  -> longest T with every shorter one succeeding = %.2f s\n", longest);
  }
}

// Tuning aid: the presets' fields overridden from the environment (AF_K_ENERGY, ...), run from A and
// B, nominal and with ±20 % errors.
TEST(Measurements, DISABLED_Tune) {
  AstromFurutaParams prm = std::getenv("AF_ROBUST") ? AstromFurutaParams::robust() : AstromFurutaParams::fragile();
  auto env = [](const char* n, double& v) {
    if (const char* s = std::getenv(n)) v = std::atof(s);
  };
  env("AF_K_ENERGY", prm.k_energy);
  env("AF_E_TARGET", prm.e_target);
  env("AF_A_MAX", prm.a_max);
  env("AF_K_X", prm.k_x);
  env("AF_K_V", prm.k_v);
  env("AF_CATCH_ANGLE", prm.catch_angle);
  env("AF_CATCH_ENERGY", prm.catch_energy);
  env("AF_RELEASE_ANGLE", prm.release_angle);
  env("AF_X_LIMIT", prm.x_error_limit);
  env("AF_Q0", prm.q_weights(0));
  env("AF_Q1", prm.q_weights(1));
  env("AF_Q2", prm.q_weights(2));
  env("AF_Q3", prm.q_weights(3));
  env("AF_R", prm.r_weight);
  double T = 0.01;
  env("AF_T", T);
  if (std::getenv("AF_DUMP")) {
    sim::SwingUpRecorder rec(cartpole());
    swing_up(prm, std::atof(std::getenv("AF_DUMP")) > 0 ? kA : kB, cartpole(), T, 10.0, &rec);
    for (std::size_t k = 0; k < rec.t.size(); k += 5)
      std::printf("%.2f x %6.2f th %7.3f u %6.1f %6.1f\n", rec.t[k], rec.x[k], sim::angle_from_upright(rec.phi[k]), rec.u_demanded[k], rec.u_applied[k]);
  }
  for (const Start& s : {kA, kB}) {
    report(std::string("nominal ") + s.name, swing_up(prm, s, cartpole(), T));
    for (double e : {0.2, -0.2}) report(std::string("e ") + std::to_string(e).substr(0, 5) + " " + s.name, swing_up(prm, s, uniform_error(e), T));
  }
  if (std::getenv("AF_CORNERS")) {
    int ok = 0;
    double worst = 0;
    for (double f1 : {0.8, 1.2})
      for (double f2 : {0.8, 1.2})
        for (double fl : {0.8, 1.2})
          for (const Start& s : {kA, kB}) {
            const Outcome o = swing_up(prm, s, scaled(cartpole(), f1, f2, fl), T);
            ok += o.metrics.success();
            worst = std::max(worst, o.metrics.success() ? o.metrics.time_to_upright : INFINITY);
          }
    std::printf("  corners: %d of 16 succeed, worst %.2f s\n", ok, worst);
    std::printf("  periods (A):");
    for (int k = 1; k <= 10; ++k) {
      const Outcome o = swing_up(prm, kA, cartpole(), 0.01 * k);
      std::printf(" %.2f:%s", 0.01 * k, o.metrics.success() ? std::to_string(o.metrics.time_to_upright).substr(0, 4).c_str() : "fail");
    }
    std::printf("\n  errors (A):");
    for (int k = -12; k <= 12; ++k) {
      const Outcome o = swing_up(prm, kA, uniform_error(0.05 * k), T);
      std::printf(" %+.2f:%s", 0.05 * k, o.metrics.success() ? std::to_string(o.metrics.time_to_upright).substr(0, 4).c_str() : "fail");
    }
    std::printf("\n");
  }
}

// How the presets were found: random search over the tuning parameters, scored by the worst time to
// upright over the runs (nominal from A and B; AF_SEARCH_ROBUST: also e = ±0.2 from A and B), every
// run required to succeed. Prints the best candidates.
TEST(Measurements, DISABLED_Search) {
  const bool robust = std::getenv("AF_SEARCH_ROBUST") != nullptr;
  const int n = std::getenv("AF_SEARCH_N") ? std::atoi(std::getenv("AF_SEARCH_N")) : 2000;
  std::mt19937_64 rng(std::getenv("AF_SEARCH_SEED") ? std::atoll(std::getenv("AF_SEARCH_SEED")) : 1);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto logu = [&](double a, double b) { return std::exp(uni(std::log(a), std::log(b))); };
  std::vector<model::Model> models{cartpole()};
  if (robust)
    for (double e : {0.2, -0.2}) models.push_back(uniform_error(e));
  double best = INFINITY;
  for (int i = 0; i < n; ++i) {
    AstromFurutaParams p;
    p.k_energy = logu(5, 300);
    p.e_target = uni(-0.3, 1.5);
    p.a_max = uni(4, 25);
    p.k_x = uni(0, 10);
    p.k_v = uni(0, 8);
    p.catch_angle = uni(0.2, 0.9);
    p.release_angle = p.catch_angle + uni(0.2, 0.8);
    p.catch_energy = uni(0.1, 2.5);
    p.x_error_limit = uni(0.3, 2.0);
    p.q_weights = {logu(0.3, 100), logu(3, 1000), logu(0.1, 30), logu(0.3, 100)};
    p.r_weight = logu(0.003, 1);
    double worst = 0;
    for (const model::Model& cm : models) {
      for (const Start& s : {kA, kB}) {
        const Outcome o = swing_up(p, s, cm);
        worst = std::max(worst, o.metrics.success() ? o.metrics.time_to_upright : INFINITY);
        if (worst >= best * 1.15) break;
      }
      if (worst >= best * 1.15) break;
    }
    if (worst < best * 1.15) {
      best = std::min(best, worst);
      std::printf("%.3f k_E %.2f e0 %.3f a %.2f kx %.3f kv %.3f ca %.3f ra %.3f ce %.3f xl %.2f Q %.3g %.3g %.3g %.3g R %.3g\n", worst,
                  p.k_energy, p.e_target, p.a_max, p.k_x, p.k_v, p.catch_angle, p.release_angle, p.catch_energy, p.x_error_limit,
                  p.q_weights(0), p.q_weights(1), p.q_weights(2), p.q_weights(3), p.r_weight);
    }
  }
}

}  // namespace
}  // namespace dyadic::control
