// The hierarchical controller of the cart-pole (section 6.1.2, Fig. 6.2) as a controller graph:
//   information processing: Update & Extrapolation (6.6), Positional Constraints (5.13),
//                           Velocity Constraints (5.18) with D0 of (6.7), D1 = 1;
//   coordination:           the laws (6.10)-(6.13) and the weights of their demands (ours, Fig.
//                           6.5 being missing: docs/cartpole.md);
//   execution:              Dynamical Constraints (5.29) -> u, Boundary Test of the track (Table
//                           6.2, (6.16)).
// The controller sees only the measured cart position and pole angle and their rates.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dyadic/control/cartpole_coordination.hpp"
#include "dyadic/control/graph.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct CartpoleControllerOptions {
  std::string cart_dof = "x", pole_dof = "phi";
  double period = 0.01;             ///< [s] sampling period = extrapolation horizon of (6.6)
  FusionGains fusion;               ///< sensor fusion of (6.6) per measured dof; empty: p = 1, (6.6) as printed
  CartpoleLaws laws = default_laws();
  double u_weight = 1.6e-6;         ///< D0 of u (z_d = 0): "too large a control force is avoided"
  double passive_weight = 1e-9;     ///< D0 of hinge forces, torques, thetadot' (z_d = 0): "as low as possible"
  double constraint_weight = 1.0;   ///< D0 of the cart's omegadot and vertical Xddot (z_d = 0): first priority
  bool boundary_test = true;        ///< Table 6.2 on the cart dof's bounds
  bool predict_with_limits = true;  ///< DynamicalConstraintsOptions::predict_with_limits

  /// Table 6.3 and our weights of the demands (docs/cartpole.md).
  static CartpoleLaws default_laws();
};

/// The graph for `model` (the controller's model) with measurement inputs "meas.q", "meas.qdot" of
/// the dofs `measured` (which must include the cart and pole dofs) and output "u".
/// Throws std::invalid_argument on a model of another shape or missing measurements.
std::unique_ptr<Graph> build_cartpole_controller(const model::Model& model, const std::vector<int>& measured,
                                                 const CartpoleControllerOptions& options);

}  // namespace dyadic::control
