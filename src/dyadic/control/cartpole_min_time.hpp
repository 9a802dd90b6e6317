// The minimum-time bang-bang swing-up of the cart-pole (the yardstick of `dyadic report cartpole`):
// from hanging at rest, u(t) in {+U, -U} (U the model's actuator limit) with a few switches, the
// least time to reach
//   * Target::band:            the pole within the band (±10°) of upright, the first entry;
//   * Target::upright_at_rest: the pole upright with zero pole rate and zero cart velocity; the
//                              cart position is free (the report scores the pole, not the cart).
// A switching-time optimisation on the native plant (the model's own dynamics, sim::NativePlant):
// the unknowns are the arc durations (switch times and final time), the problem
//   min t_f  s.t.  c(arcs) = 0,  arcs >= 0
// is solved by SQP (KKT steps with a BFGS Hessian of the Lagrangian, forward finite-difference
// Jacobians of c, an l1 merit line search) from several initial guesses per number of switches.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "dyadic/model/model.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::control {

struct CartPoleMinTimeOptions {
  enum class Target { band, upright_at_rest } target = Target::upright_at_rest;
  double band = sim::kUprightTolerance;  ///< [rad] Target::band
  double x0 = 0.0;                       ///< [m] start of the cart (only the end stops care)
  int min_switches = 1, max_switches = 5;
  int guesses = 3;                       ///< initial guesses per number of switches and first sign
  int max_iterations = 30;               ///< SQP iterations per guess (converging ones take 4-15)
  double t_max = 3.0;                    ///< [s] longer candidates are discarded
  double tolerance = 1e-10;              ///< terminal residuals (rad, rad/s, m/s)
  double rk4_step = 2e-3;                ///< [s] fixed-step RK4: c(arcs) smooth for the differences
};

/// One bang-bang sequence: u = first_sign U on [0, t_1), -first_sign U on [t_1, t_2), ...
struct BangBang {
  double u_max = 0.0;                  ///< U [N]
  int first_sign = 1;
  std::vector<double> switch_times;    ///< [s] increasing
  double final_time = 0.0;             ///< [s]
};

struct CartPoleMinTime {
  bool found = false;
  BangBang best;                       ///< the fastest sequence (fewest switches among equal times)
  std::vector<double> residuals;       ///< at final_time: band: |theta| - band; else theta, phidot, xdot
  double max_abs_x = 0.0;              ///< [m] track used along the way (from x0)
  double x_limit = std::numeric_limits<double>::infinity();  ///< the track's end stops [m]
  bool hits_stop = false;              ///< the cart reached an end stop (the optimum then is not free)
  /// Per number of switches tried (min_switches ..): the best time found with exactly that many
  /// non-empty arcs minus one, +inf if none reached the target.
  std::vector<double> time_by_switches;
  int simulations = 0;                 ///< plant runs spent
};

/// Throws std::invalid_argument if the model is not a cart-pole (sim::find_cartpole_dofs) or its
/// actuator has no finite limit.
CartPoleMinTime cartpole_min_time(const model::Model& model, const CartPoleMinTimeOptions& options = {});

/// The cart-pole `model` hanging at rest with the cart at x0 (the start of the swing-up).
sim::Scenario hanging_at_rest(const model::Model& model, double x0);

/// The terminal state of `seq` run from hanging at rest at x0 on the native plant (RK4 of `rk4_step`).
struct BangBangEnd {
  double theta = 0.0, phidot = 0.0, x = 0.0, xdot = 0.0;  ///< theta: angle from upright
  double max_abs_x = 0.0;
  bool hit_stop = false;
  double first_entry = std::numeric_limits<double>::infinity();  ///< first |theta| <= band, 1 ms grid
};
BangBangEnd run_bang_bang(const model::Model& model, const BangBang& seq, double x0, double band, double rk4_step = 2e-3,
                          double sample = 0.0);

/// "+20 N, switches at 0.370, 0.932 s, t_f = 1.123 s" style.
std::string describe(const BangBang& seq);

}  // namespace dyadic::control
