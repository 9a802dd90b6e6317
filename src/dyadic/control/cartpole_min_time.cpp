// Minimum-time bang-bang swing-up of the cart-pole by switching-time optimisation (cartpole_min_time.hpp).
#include "dyadic/control/cartpole_min_time.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/core.h>

#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Target = CartPoleMinTimeOptions::Target;

// The actuator driving the cart and its drive coefficient: u = sign U / coefficient on it.
struct CartDrive {
  int actuator = -1;
  double coefficient = 1.0;
  double limit = 0.0;  ///< U [N]: the force it can exert on the cart, +inf if unlimited
};
CartDrive cart_drive(const model::Model& m, int x_dof) {
  const auto [a, c] = m.drive_of(x_dof);
  if (a < 0) throw std::invalid_argument("cartpole_min_time: no actuator drives the cart");
  return {a, c, std::min(-m.actuators[a].lower, m.actuators[a].upper) * std::abs(c)};
}

// Runs bang-bang sequences from hanging at rest: the plant and the start built once, each run a
// reset (the solve makes thousands of runs).
class Runner {
 public:
  Runner(const model::Model& m, double x0, double rk4_step)
      : m_(m), d_(sim::find_cartpole_dofs(m)), drive_(cart_drive(m, d_.x)), plant_(m, options(rk4_step)),
        start_(sim::initial_state(hanging_at_rest(m, x0))), u_(m.actuators.size(), 0.0) {}
  BangBangEnd run(const BangBang& seq, double band, double sample);

 private:
  static sim::NativePlantOptions options(double rk4_step) {
    sim::NativePlantOptions po;
    po.method = sim::NativePlantOptions::Method::rk4;
    po.rk4_step = rk4_step;
    return po;
  }
  const model::Model& m_;
  sim::CartPoleDofs d_;
  CartDrive drive_;
  sim::NativePlant plant_;
  model::State start_;
  std::vector<double> u_;
};

BangBang from_arcs(const Vec& arcs, double U, int sign) {
  BangBang s{U, sign, {}, 0.0};
  double t = 0.0;
  for (int i = 0; i < arcs.size(); ++i) {
    t += arcs[i];
    if (i + 1 < arcs.size()) s.switch_times.push_back(t);
  }
  s.final_time = t;
  return s;
}

// Drops empty arcs and merges the neighbours they separate (same sign): the switches that remain.
BangBang canonical(const Vec& arcs, double U, int sign, double empty) {
  std::vector<std::pair<int, double>> kept;  // (sign, duration)
  for (int i = 0, s = sign; i < arcs.size(); ++i, s = -s) {
    if (arcs[i] <= empty) continue;
    if (!kept.empty() && kept.back().first == s) kept.back().second += arcs[i];
    else kept.push_back({s, arcs[i]});
  }
  Vec v(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) v[static_cast<Eigen::Index>(i)] = kept[i].second;
  return from_arcs(v, U, kept.empty() ? sign : kept.front().first);
}

struct Problem {
  Runner& runner;
  const CartPoleMinTimeOptions& o;
  double U;
  int sign;
  int sims = 0;

  int rows() const { return o.target == Target::band ? 1 : 3; }
  Vec c(const Vec& arcs) {
    ++sims;
    const BangBangEnd e = runner.run(from_arcs(arcs.cwiseMax(0.0), U, sign), o.band, 0.0);
    Vec r(rows());
    if (o.target == Target::band) r[0] = std::abs(e.theta) - o.band;
    else r << e.theta, e.phidot, e.xdot;
    return r;
  }
  // Forward differences on the free arcs (c is smooth: fixed-step RK4); a fixed arc's column stays 0.
  Mat jacobian(const Vec& arcs, const Vec& c0, const std::vector<char>& fixed) {
    const double h = 1e-7;
    Mat J = Mat::Zero(rows(), arcs.size());
    for (int i = 0; i < arcs.size(); ++i) {
      if (fixed[i]) continue;
      Vec a = arcs;
      a[i] += h;
      J.col(i) = (c(a) - c0) / h;
    }
    return J;
  }
};

struct Local {
  bool ok = false;
  Vec arcs;
};

// SQP on min sum(arcs) s.t. c(arcs) = 0, arcs >= 0. An arc driven to 0 stays fixed there (a
// sequence with fewer switches, which the smaller counts cover).
Local sqp(Problem& p, Vec x) {
  const int n = static_cast<int>(x.size()), m = p.rows();
  std::vector<char> fixed(n, 0);
  Mat B = Mat::Identity(n, n);
  Vec cx = p.c(x);
  Mat J = p.jacobian(x, cx, fixed);
  double mu = 1.0;
  for (int it = 0; it < p.o.max_iterations; ++it) {
    std::vector<int> free;
    for (int i = 0; i < n; ++i)
      if (!fixed[i]) free.push_back(i);
    const int nf = static_cast<int>(free.size());
    if (nf < m) return {};
    Mat K = Mat::Zero(nf + m, nf + m);
    Vec rhs(nf + m);
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) K(a, b) = B(free[a], free[b]);
      for (int r = 0; r < m; ++r) K(nf + r, a) = K(a, nf + r) = J(r, free[a]);
      rhs[a] = -1.0;
    }
    rhs.tail(m) = -cx;
    Eigen::FullPivLU<Mat> lu(K);
    if (lu.rank() < nf + m) return {};
    const Vec sol = lu.solve(rhs);
    Vec step = Vec::Zero(n);
    for (int a = 0; a < nf; ++a) step[free[a]] = sol[a];
    const Vec lambda_new = sol.tail(m);
    // Converged: feasible and the KKT step is negligible.
    if (cx.lpNorm<Eigen::Infinity>() < p.o.tolerance && step.lpNorm<Eigen::Infinity>() < 1e-9) return {true, x};
    // Longest step keeping the arcs >= 0; an arc reaching 0 is fixed there.
    double alpha_max = 1.0;
    int hits = -1;
    for (int i : free)
      if (step[i] < 0 && x[i] + step[i] < 0) {
        const double a = -x[i] / step[i];
        if (a < alpha_max) alpha_max = a, hits = i;
      }
    mu = std::max(mu, 2.0 * lambda_new.lpNorm<Eigen::Infinity>());
    const auto merit = [&](const Vec& xx, const Vec& cc) { return xx.sum() + mu * cc.lpNorm<1>(); };
    const double phi0 = merit(x, cx), slope = step.sum() - mu * cx.lpNorm<1>();
    double alpha = alpha_max;
    Vec xn, cn;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      xn = (x + alpha * step).cwiseMax(0.0);
      if (alpha == alpha_max && hits >= 0) xn[hits] = 0.0;
      if (xn.sum() > p.o.t_max) continue;
      cn = p.c(xn);
      // Armijo on the merit, or a step that cuts the residual a thousandfold (far from feasible the
      // merit's slope misleads).
      if (merit(xn, cn) <= phi0 + 1e-4 * alpha * std::min(slope, 0.0) || cn.lpNorm<Eigen::Infinity>() < 1e-3 * cx.lpNorm<Eigen::Infinity>()) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return {};
    if (alpha == alpha_max && hits >= 0) fixed[hits] = 1;
    const Mat Jn = p.jacobian(xn, cn, fixed);
    // Damped BFGS (Powell) on the Lagrangian's gradient 1 + J^T lambda.
    const Vec s = xn - x, y = Jn.transpose() * lambda_new - J.transpose() * lambda_new;
    const double sBs = s.dot(B * s), sy = s.dot(y);
    if (sBs > 1e-16) {
      const double theta = sy >= 0.2 * sBs ? 1.0 : 0.8 * sBs / (sBs - sy);
      const Vec r = theta * y + (1 - theta) * (B * s);
      B += r * r.transpose() / s.dot(r) - (B * s) * (B * s).transpose() / sBs;
    }
    x = xn, cx = cn, J = Jn;
  }
  return {};
}

}  // namespace

sim::Scenario hanging_at_rest(const model::Model& m, double x0) {
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(m);
  sim::Scenario sc;
  sc.model = m;
  sc.initial_q.assign(m.dofs.size(), 0.0);
  sc.initial_qdot.assign(m.dofs.size(), 0.0);
  sc.initial_q[d.x] = x0;
  sc.initial_q[d.phi] = -0.5 * std::numbers::pi;  // hanging
  return sc;
}

BangBangEnd Runner::run(const BangBang& seq, double band, double sample) {
  plant_.reset(start_);
  BangBangEnd e;
  const auto look = [&] {
    const model::State& s = plant_.state();
    e.x = sim::dof_coordinate(m_, s, d_.x);
    e.max_abs_x = std::max(e.max_abs_x, std::abs(e.x));
    if (!std::isfinite(e.first_entry) && std::abs(sim::angle_from_upright(sim::dof_coordinate(m_, s, d_.phi))) <= band)
      e.first_entry = plant_.time();
  };
  look();
  int sign = seq.first_sign;
  double t = 0.0;
  for (std::size_t k = 0; k <= seq.switch_times.size(); ++k, sign = -sign) {
    const double t_end = k < seq.switch_times.size() ? std::min(seq.switch_times[k], seq.final_time) : seq.final_time;
    u_[drive_.actuator] = sign * seq.u_max / drive_.coefficient;
    plant_.set_input(u_);
    while (sample > 0 && t + sample < t_end - 1e-12) plant_.advance(t += sample), look();
    if (t_end > t) plant_.advance(t = t_end);
    look();
    for (const sim::PlantEvent& ev : plant_.take_events())
      if (ev.dof == d_.x && ev.what.find("bound reached") != std::string::npos) e.hit_stop = true;
  }
  const model::State& s = plant_.state();
  e.theta = sim::angle_from_upright(sim::dof_coordinate(m_, s, d_.phi));
  e.phidot = sim::dof_rate(m_, s, d_.phi);
  e.xdot = sim::dof_rate(m_, s, d_.x);
  return e;
}

BangBangEnd run_bang_bang(const model::Model& m, const BangBang& seq, double x0, double band, double rk4_step, double sample) {
  return Runner(m, x0, rk4_step).run(seq, band, sample);
}

CartPoleMinTime cartpole_min_time(const model::Model& model, const CartPoleMinTimeOptions& o) {
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(model);
  const double U = cart_drive(model, d.x).limit;
  if (!(std::isfinite(U) && U > 0)) throw std::invalid_argument("cartpole_min_time: the cart's actuator has no finite limit");
  Runner runner(model, o.x0, o.rk4_step);
  CartPoleMinTime r;
  r.x_limit = std::min(-model.dofs[d.x].lower, model.dofs[d.x].upper);
  r.time_by_switches.assign(std::max(0, o.max_switches - o.min_switches + 1), std::numeric_limits<double>::infinity());
  std::mt19937 rng(12345);  // fixed: the same guesses, the same answer, every run
  std::uniform_real_distribution<double> arc(0.1, 0.6);
  constexpr double kEmpty = 1e-9;
  for (int k = o.min_switches; k <= o.max_switches; ++k)
    for (int sign : {1, -1}) {
      Problem p{runner, o, U, sign};
      for (int g = 0; g < o.guesses; ++g) {
        Vec x(k + 1);
        for (int i = 0; i <= k; ++i) x[i] = g == 0 ? 1.2 / (k + 1) : arc(rng);  // g = 0: equal arcs
        const Local l = sqp(p, x);
        r.simulations += p.sims, p.sims = 0;
        if (!l.ok) continue;
        const BangBang seq = canonical(l.arcs, U, sign, kEmpty);
        if (seq.final_time > o.t_max) continue;
        // The band target counts the first entry only: an earlier one makes this a later crossing.
        if (o.target == Target::band) {
          const BangBangEnd e = runner.run(seq, o.band, 1e-3);
          ++r.simulations;
          if (e.first_entry < seq.final_time - 2e-3) continue;
        }
        const int ks = static_cast<int>(seq.switch_times.size());
        if (ks >= o.min_switches && ks <= o.max_switches) {
          double& best_k = r.time_by_switches[ks - o.min_switches];
          best_k = std::min(best_k, seq.final_time);
        }
        const bool better = !r.found || seq.final_time < r.best.final_time - 1e-9 ||
                            (seq.final_time < r.best.final_time + 1e-9 && ks < static_cast<int>(r.best.switch_times.size()));
        if (better) r.found = true, r.best = seq;
      }
    }
  if (!r.found) return r;
  // Residuals as solved; the track used on a 1 ms grid (a differently cut RK4 run, so not for residuals).
  const BangBangEnd e = runner.run(r.best, o.band, 0.0);
  const BangBangEnd path = runner.run(r.best, o.band, 1e-3);
  r.simulations += 2;
  r.residuals = o.target == Target::band ? std::vector<double>{std::abs(e.theta) - o.band}
                                         : std::vector<double>{e.theta, e.phidot, e.xdot};
  r.max_abs_x = path.max_abs_x;
  r.hits_stop = path.hit_stop;
  return r;
}

std::string describe(const BangBang& s) {
  std::string sw;
  for (double t : s.switch_times) sw += fmt::format("{}{:.4f}", sw.empty() ? "" : ", ", t);
  return fmt::format("first arc {:+g} N, switches at [{}] s, t_f = {:.4f} s", s.first_sign * s.u_max, sw, s.final_time);
}

}  // namespace dyadic::control
