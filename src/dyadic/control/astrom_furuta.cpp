// Åström–Furuta swing-up with LQR catch for the cart-pole (astrom_furuta.hpp, docs/baseline.md).
#include "dyadic/control/astrom_furuta.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dyadic::control {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("AstromFurutaController: " + what); }

std::size_t measurement_index(const std::vector<int>& measured, int dof, const std::string& name) {
  const auto it = std::find(measured.begin(), measured.end(), dof);
  if (it == measured.end()) bad("dof " + name + " is not measured");
  return static_cast<std::size_t>(it - measured.begin());
}

}  // namespace

// ---- the cart-pole equations -------------------------------------------------------------------
//
// Lagrangian with the pole's centre of mass at (x + l cos phi, l sin phi):
//   (m1 + m2) xddot - m2 l sin(phi) phiddot - m2 l cos(phi) phidot^2 = u
//   J phiddot - m2 l sin(phi) xddot + m2 g l cos(phi)                 = 0,   J = m2 l^2 + I.

double CartPoleParams::pole_energy(double phi, double phidot) const {
  return 0.5 * J() * phidot * phidot + m2 * g * l * (std::sin(phi) - 1.0);
}

Eigen::Vector2d CartPoleParams::accelerations(double phi, double phidot, double u) const {
  const double s = std::sin(phi), c = std::cos(phi);
  Eigen::Matrix2d M;
  M << m1 + m2, -m2 * l * s, -m2 * l * s, J();
  const Eigen::Vector2d rhs(u + m2 * l * c * phidot * phidot, -m2 * g * l * c);
  return M.partialPivLu().solve(rhs);
}

double CartPoleParams::force_for_cart_acceleration(double phi, double phidot, double a) const {
  const double s = std::sin(phi), c = std::cos(phi);
  const double phiddot = m2 * l * (s * a - g * c) / J();  // the pole's equation with xddot = a
  return (m1 + m2) * a - m2 * l * s * phiddot - m2 * l * c * phidot * phidot;
}

CartPoleParams cartpole_params(const model::Model& m, const sim::CartPoleDofs& dofs) {
  const int nd = static_cast<int>(m.dofs.size());
  if (dofs.x < 0 || dofs.x >= nd || dofs.phi < 0 || dofs.phi >= nd) bad("dof index out of range");
  if (m.space != model::Space::planar) bad("the model is not planar");
  const model::Dof& dx = m.dofs[dofs.x];
  const model::Dof& dp = m.dofs[dofs.phi];
  if (dx.kind != model::DofKind::translation) bad("dof " + dx.name + " is not a slide");
  if (dp.kind != model::DofKind::rotation) bad("dof " + dp.name + " is not a pin");
  const model::Hinge& track = m.hinges[dx.hinge];
  const model::Hinge& pivot = m.hinges[dp.hinge];
  // The equations above hold for a cart sliding along e1 of the ground and a pole pinned about e3
  // at the cart, under gravity along -e2.
  if (track.alpha != 0 || std::abs(dx.axis.x - 1.0) > 1e-12) bad("the slide must move the cart along e1 of the ground");
  if (pivot.alpha != track.beta) bad("the pole must hang from the cart");
  if (std::abs(m.gravity.x) > 1e-12 * ga::norm(m.gravity) || m.gravity.y >= 0.0) bad("gravity must point along -e2");

  CartPoleParams p;
  p.m1 = m.bodies[track.beta].mass;
  p.m2 = m.bodies[pivot.beta].mass;
  p.inertia = m.bodies[pivot.beta].inertia.z;
  p.g = ga::norm(m.gravity);
  // Links before the pin (links[0 .. dp.link)) act on the pole's side: their offsets place its
  // centre of mass relative to the pivot.
  ga::Vec3 offset;
  for (int j = 0; j < dp.link; ++j) offset += pivot.links[j].offset;
  p.l = ga::norm(offset);
  if (!(p.m1 > 0.0 && p.m2 > 0.0 && p.l > 0.0 && p.g > 0.0)) bad("masses, pole length and gravity must be > 0");
  return p;
}

// ---- linearisation, discretisation, LQR ------------------------------------------------------

LinearModel linearise_upright(const CartPoleParams& p) {
  // At theta = phi - pi/2 = 0: sin phi ~ 1, cos phi ~ -theta, phidot^2 is of second order, so
  // M0 (xddot, thetaddot) = (u, m2 g l theta) with M0 = [m1 + m2, -m2 l; -m2 l, J].
  Eigen::Matrix2d M0;
  M0 << p.m1 + p.m2, -p.m2 * p.l, -p.m2 * p.l, p.J();
  const Eigen::Matrix2d Mi = M0.inverse();
  LinearModel c;
  c.A.setZero();
  c.A(0, 2) = c.A(1, 3) = 1.0;
  c.A.block<2, 1>(2, 1) = Mi * Eigen::Vector2d(0.0, p.m2 * p.g * p.l);
  c.B.setZero();
  c.B.segment<2>(2) = Mi.col(0);
  return c;
}

LinearModel discretise(const LinearModel& c, double T) {
  // exp([A B; 0 0] T) = [Ad Bd; 0 1].
  Eigen::Matrix<double, 5, 5> H = Eigen::Matrix<double, 5, 5>::Zero();
  H.topLeftCorner<4, 4>() = c.A * T;
  H.topRightCorner<4, 1>() = c.B * T;
  const Eigen::Matrix<double, 5, 5> E = H.exp();
  return {E.topLeftCorner<4, 4>(), E.topRightCorner<4, 1>()};
}

double riccati_residual(const LinearModel& d, const Eigen::Matrix4d& Q, double R, const Eigen::Matrix4d& P) {
  const Eigen::RowVector4d BtPA = d.B.transpose() * P * d.A;
  const double S = R + d.B.dot(P * d.B);
  const Eigen::Matrix4d res = d.A.transpose() * P * d.A - P - BtPA.transpose() * BtPA / S + Q;
  return res.cwiseAbs().maxCoeff();
}

Dlqr dlqr(const LinearModel& d, const Eigen::Matrix4d& Q, double R) {
  if (!(R > 0.0)) throw std::invalid_argument("dlqr: R must be > 0");
  Dlqr out;
  Eigen::Matrix4d P = Q;
  for (int it = 1; it <= 1000000; ++it) {
    const Eigen::RowVector4d BtPA = d.B.transpose() * P * d.A;
    const double S = R + d.B.dot(P * d.B);
    Eigen::Matrix4d Pn = Q + d.A.transpose() * P * d.A - BtPA.transpose() * BtPA / S;
    Pn = 0.5 * (Pn + Pn.transpose());  // keep it symmetric against rounding
    const double change = (Pn - P).cwiseAbs().maxCoeff();
    P = Pn;
    if (change <= 1e-15 * std::max(1.0, P.cwiseAbs().maxCoeff())) {
      out.iterations = it;
      out.P = P;
      out.K = (d.B.transpose() * P * d.A) / (R + d.B.dot(P * d.B));
      out.residual = riccati_residual(d, Q, R, P) / std::max(1.0, P.cwiseAbs().maxCoeff());
      return out;
    }
  }
  throw std::runtime_error("dlqr: the Riccati recursion did not converge");
}

// ---- presets ------------------------------------------------------------------------------------

// Both found by random search over these fields (tools/baseline_measurements.cpp, `search`),
// then rounded and re-checked; docs/baseline.md.

// One swing: e_0 ~ 1 keeps the energy term saturated (bang-bang on sign(phidot sin phi)) through
// the pole's passage over horizontal, so the cart is braked while the pole is above it and the
// braking still pumps energy; the overshoot is the catch's to absorb. Relies on the model's l:
// the pole arrives with little margin in energy and angle.
AstromFurutaParams AstromFurutaParams::fragile() {
  AstromFurutaParams p;
  p.k_energy = 60.0;
  p.e_target = 1.05;
  p.a_max = 25.0;
  p.k_x = 0.65;
  p.k_v = 2.75;
  p.catch_angle = 0.48;
  p.release_angle = 1.2;
  p.catch_energy = 0.75;
  p.x_error_limit = 0.75;
  p.q_weights = {4.0, 3.3, 8.0, 9.4};
  p.r_weight = 0.02;
  return p;
}

// Two swings with strong track keeping (the cart stays within ~1.5 m), a wide catch region in
// energy (|e| < 1.77) and a soft LQR (R = 0.9) whose demand stays near the force limit, so a
// wrong m1, m2, l shifts the arrival but not the outcome.
AstromFurutaParams AstromFurutaParams::robust() {
  AstromFurutaParams p;
  p.k_energy = 80.0;
  p.e_target = 0.77;
  p.a_max = 22.5;
  p.k_x = 4.9;
  p.k_v = 7.8;
  p.catch_angle = 0.56;
  p.release_angle = 1.16;
  p.catch_energy = 1.77;
  p.x_error_limit = 1.1;
  p.q_weights = {1.0, 400.0, 8.6, 2.6};
  p.r_weight = 0.9;
  return p;
}

// ---- the controller ----------------------------------------------------------------------------

AstromFurutaController::AstromFurutaController(const model::Model& model, const std::vector<int>& measured, double T,
                                               const AstromFurutaParams& params, sim::CartPoleDofs dofs)
    : prm_(params) {
  if (dofs.x < 0 && dofs.phi < 0) dofs = sim::find_cartpole_dofs(model);
  p_ = cartpole_params(model, dofs);
  if (!(T > 0.0)) bad("the sampling period must be > 0");
  ix_ = measurement_index(measured, dofs.x, model.dofs[dofs.x].name);
  iphi_ = measurement_index(measured, dofs.phi, model.dofs[dofs.phi].name);

  const auto [actuator, drive] = model.drive_of(dofs.x);
  if (actuator < 0) bad("no actuator drives dof " + model.dofs[dofs.x].name);
  actuator_ = static_cast<std::size_t>(actuator), drive_ = drive;

  const model::Dof& dp = model.dofs[dofs.phi];
  const model::Hinge& pivot = model.hinges[dp.hinge];
  ga::Vec3 offset;
  for (int j = 0; j < dp.link; ++j) offset += pivot.links[j].offset;
  // The equations take phi about +e3 with phi = 0 along +e1; an offset elsewhere shifts the angle.
  if (std::abs(dp.axis.z - 1.0) > 1e-12) bad("the pin must turn about +e3");
  phase_ = std::atan2(offset.y, offset.x);

  d_ = discretise(linearise_upright(p_), T);
  lqr_ = dlqr(d_, prm_.q_weights.asDiagonal().toDenseMatrix(), prm_.r_weight);
}

void AstromFurutaController::reset() {
  catching_ = false;
  switches_ = 0;
  catch_time_ = std::numeric_limits<double>::quiet_NaN();
}

void AstromFurutaController::step(double t, const sim::Measurement& y, std::span<double> u) {
  const double x = y.q[ix_], xdot = y.qdot[ix_];
  const double phi = y.q[iphi_] + phase_, phidot = y.qdot[iphi_];
  const double theta = sim::angle_from_upright(phi);
  const double e = p_.pole_energy(phi, phidot) / (p_.m2 * p_.g * p_.l);

  if (!catching_ && std::abs(theta) < prm_.catch_angle && std::abs(e) < prm_.catch_energy) {
    catching_ = true;
    catch_time_ = t;
    ++switches_;
  } else if (catching_ && std::abs(theta) > prm_.release_angle) {
    catching_ = false;
    ++switches_;
  }

  double force;
  if (catching_) {
    const double dx = std::clamp(x - prm_.x_ref, -prm_.x_error_limit, prm_.x_error_limit);
    const auto& K = lqr_.K;
    force = -(K(0) * dx + K(1) * theta + K(2) * xdot + K(3) * phidot);
  } else {
    // dE/dt = m2 l sin(phi) phidot xddot: push along sign(phidot sin phi) to pump energy in (or
    // against it to take it out). At rest that sign is 0: start toward x_ref, the track's middle.
    const double w = phidot * std::sin(phi);
    const double s = w > 0.0 ? 1.0 : (w < 0.0 ? -1.0 : (x > prm_.x_ref ? -1.0 : 1.0));
    const double a_energy = std::clamp(prm_.k_energy * (prm_.e_target - e) * s, -prm_.a_max, prm_.a_max);
    const double a = a_energy - prm_.k_x * (x - prm_.x_ref) - prm_.k_v * xdot;
    force = p_.force_for_cart_acceleration(phi, phidot, a);
  }
  for (double& v : u) v = 0.0;
  u[actuator_] = force / drive_;
}

}  // namespace dyadic::control
