// The baseline controller of the cart-pole benchmark (thesis section 6.1): energy-based swing-up
// after Åström & Furuta, "Swinging up a pendulum by energy control" (Automatica 36, 2000), with a
// discrete-time LQR catch about upright. Law, tuning and measured performance: docs/baseline.md.
//
// The dofs it needs (sim::CartPoleDofs) and the run's scoring (time to upright, SwingUpRecorder)
// are in sim/swing_up_metrics.hpp.
//
// Conventions (examples/cartpole/cartpole.yaml): x = cart position along e1, phi = pole angle about
// e3 with phi = 0 along +e1, hanging at -pi/2, upright at +pi/2 (mod 2 pi); theta = phi - pi/2
// wrapped to (-pi, pi] is the angle from upright.
//
// Eigen is used at construction only (linearisation, discretisation, Riccati); step() does a few
// scalar operations and allocates nothing.
#pragma once

#include <Eigen/Dense>

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "dyadic/model/model.hpp"
#include "dyadic/sim/controller.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::control {

/// The physical parameters of a cart-pole as a controller's model states them.
struct CartPoleParams {
  double m1 = 1.0;       ///< cart mass [kg] (the slide's beta body)
  double m2 = 0.1;       ///< pole mass [kg]
  double l = 1.0;        ///< pivot to the pole's centre of mass [m]
  double inertia = 0.0;  ///< pole's moment of inertia about its centre of mass [kg m^2]
  double g = 9.81;       ///< |gravity| [m/s^2]

  double J() const { return m2 * l * l + inertia; }  ///< pole's inertia about the pivot

  /// Pole energy relative to upright at rest, in the cart's frame: 1/2 J phidot^2 + m2 g l (sin phi - 1) [J].
  double pole_energy(double phi, double phidot) const;
  /// The nonlinear ODE: cart and pole accelerations (xddot, phiddot) under the cart force u.
  Eigen::Vector2d accelerations(double phi, double phidot, double u) const;
  /// The cart force that gives the cart acceleration `a` at (phi, phidot): the inverse of the
  /// first row of `accelerations` (exact feedback linearisation of the cart).
  double force_for_cart_acceleration(double phi, double phidot, double a) const;
};

/// Reads CartPoleParams from `model`: cart = beta body of the slide's hinge, pole = beta body of the
/// pin's hinge, l = |offset of the pin hinge's links on the pole's side|, g = |gravity|. Throws
/// std::invalid_argument unless the model is a planar cart-pole of this shape (slide along e1 from
/// the ground, pin about e3 from the cart, gravity along -e2).
CartPoleParams cartpole_params(const model::Model& model, const sim::CartPoleDofs& dofs);

/// Linearisation about upright at rest, state z = (x, theta, xdot, thetadot), input u [N]:
/// zdot = A z + B u.
struct LinearModel {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
};
LinearModel linearise_upright(const CartPoleParams& p);
/// Exact zero-order-hold discretisation for the period T: z+ = Ad z + Bd u.
LinearModel discretise(const LinearModel& c, double T);

/// Discrete-time LQR: u = -K z minimising sum z'Qz + R u^2 for z+ = Ad z + Bd u.
struct Dlqr {
  Eigen::RowVector4d K;
  Eigen::Matrix4d P;      ///< the stabilising solution of the discrete algebraic Riccati equation
  int iterations = 0;     ///< of the Riccati recursion
  double residual = 0.0;  ///< riccati_residual(...) / max(1, |P|) at the solution
};
/// Iterates the Riccati difference equation from P = Q to convergence. Throws std::runtime_error if
/// it does not converge.
Dlqr dlqr(const LinearModel& d, const Eigen::Matrix4d& Q, double R);
/// max-abs entry of Ad'P Ad - P - Ad'P Bd (R + Bd'P Bd)^-1 Bd'P Ad + Q.
double riccati_residual(const LinearModel& d, const Eigen::Matrix4d& Q, double R, const Eigen::Matrix4d& P);

struct AstromFurutaParams {
  // Swing-up: a = sat_{a_max}(k_energy (e_target - e) s) - k_x x - k_v xdot with
  // e = E / (m2 g l) and s = sign(phidot sin phi) (see docs/baseline.md).
  double k_energy = 50.0;  ///< [m/s^2 per unit normalised energy]
  double e_target = 0.0;   ///< e_0: the normalised energy pumped to (0 = upright at rest)
  double a_max = 18.0;     ///< [m/s^2] bound of the energy term
  double k_x = 0.0;        ///< [1/s^2] track keeping: toward x_ref
  double k_v = 0.0;        ///< [1/s]
  // Catch: LQR on (x - x_ref clipped to +-x_error_limit, theta, xdot, thetadot).
  double catch_angle = 0.35;    ///< [rad] |theta| below which (with |e| < catch_energy) the LQR takes over
  double catch_energy = 0.5;    ///< |e| bound for the switch to the LQR
  double release_angle = 0.7;   ///< [rad] |theta| above which the swing-up takes over again (hysteresis)
  double x_error_limit = 1.0;   ///< [m] so a far cart does not saturate the catch
  Eigen::Vector4d q_weights{1.0, 1.0, 1.0, 1.0};  ///< diag(Q) on (x, theta, xdot, thetadot)
  double r_weight = 1.0;        ///< R on u [1/N^2]
  double x_ref = 0.0;           ///< [m] where the cart is brought

  /// Fast: ±10° of upright in ~1.3 s from rest hanging (near the 1.12 s bang-bang minimum).
  static AstromFurutaParams fragile();
  /// Slower (~1.9 s) but succeeds with ±20 % errors in the controller's m1, m2, l.
  static AstromFurutaParams robust();
};

/// The swing-up and catch as a sim::Controller for the model it is built for (the controller's
/// model: its m1, m2, l, g may differ from the plant's).
class AstromFurutaController final : public sim::Controller {
 public:
  /// `measured` = SensorOptions::dofs (the order of Measurement::q); x and phi must be measured.
  /// The cart force goes to the actuator that drives x (the model must have one). T = sampling
  /// period of the loop, for the discrete LQR. Throws std::invalid_argument on a bad model or setup.
  AstromFurutaController(const model::Model& model, const std::vector<int>& measured, double T,
                         const AstromFurutaParams& params, sim::CartPoleDofs dofs = {});
  void step(double t, const sim::Measurement& y, std::span<double> u) override;

  const CartPoleParams& plant_params() const { return p_; }
  const Dlqr& lqr() const { return lqr_; }
  const LinearModel& discrete_model() const { return d_; }
  /// Pole energy the controller computes from a measurement of (phi, phidot) [J].
  double energy(double phi, double phidot) const { return p_.pole_energy(phi, phidot); }
  bool catching() const { return catching_; }
  /// Time of the last switch into the catch, NaN if none.
  double catch_time() const { return catch_time_; }
  /// Switches between swing-up and catch so far (both ways): 1 for a clean swing-up.
  int mode_switches() const { return switches_; }
  /// Back to swing-up mode (e.g. before reusing the controller for a new run).
  void reset();

 private:
  AstromFurutaParams prm_;
  CartPoleParams p_;
  LinearModel d_;
  Dlqr lqr_;
  std::size_t ix_ = 0, iphi_ = 0;  ///< indices into Measurement::q
  std::size_t actuator_ = 0;       ///< Model::actuators index driving x
  double drive_ = 1.0;             ///< its coefficient on x
  double phase_ = 0.0;             ///< angle of the pole's offset in the pin frame
  bool catching_ = false;
  int switches_ = 0;
  double catch_time_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace dyadic::control
