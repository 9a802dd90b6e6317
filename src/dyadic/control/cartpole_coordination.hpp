// The coordination level of the cart-pole controller (section 6.1.2): explicit PD-type laws in
// Cartesian space for the demanded accelerations (6.10)-(6.13), the damping terms on velocities
// (not the OCR's accelerations: docs/cartpole.md),
//   Xddot_d1  = p11 (X21 - X11) + p12 (Xdot21 - Xdot11) + p13 h Xddot_d21                   (6.10)
//   omegadot_d = p21 (0 - 2 atan(b_23 / a_2)) + p22 (0 - omega_23)                          (6.11)
//   Xddot_d21 = p31 (x_d - X21) + p32 (0 - Xdot21)                                          (6.12)
//   Xddot_d22 = p41 (l - h)     + p42 (0 - Xdot22)                                          (6.13)
// (X1 the cart, X2 the pole's tip = its centre of mass, h = X22 - X12 the tip's height above the
// pivot, 2 atan(b/a) the pole's angle from upright), and the weights of these demands as
// functions of the state (Fig. 6.5 is missing from the thesis; ours are documented in
// docs/cartpole.md): every weight is  scale * interp{...}(h / l)  (6.21).
//
// (6.10) as printed has the factor (1 + p13 X22) on Xddot_d21. The text explains the term as
// "p13 X22 Xddot_d21": with p13 = -0.1 the cart is *decelerated* first when the pole is up
// (X22 = 1) and accelerated when it hangs (X22 = -1) — the printed factor (0.9 and 1.1) does
// neither. Linearised at upright, the printed law is unstable for every mix of the weights (an
// eigenvalue at +0.7 .. +2.9 1/s), the text's is stable (docs/cartpole.md): we use the text's.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/control/weights.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct CartpoleLaws {
  // Table 6.3 (p32 = 10 sqrt(10): over-critical damping of the horizontal pole motion).
  double p11 = 30, p12 = 2 * 5.477225575051661, p13 = -0.5;
  double p21 = 20, p22 = 2 * 4.47213595499958;
  double p31 = 10, p32 = 10 * 3.1622776601683795;
  double p41 = 20, p42 = 2 * 4.47213595499958;
  double x_target = 0.0;  ///< [m] where the tip should come to rest (the track's origin)
  /// (6.10) with the printed factor (1 + p13 X22) instead of the text's p13 X22 — only to show
  /// that the printed law does not balance (tests/control).
  bool coupling_as_printed = false;
  /// Weights: scale and interp points over h / l in [-1, 1] (-1 hanging, 0 horizontal, 1 upright).
  struct Weight {
    double scale = 1.0;
    std::vector<std::pair<double, double>> points{{0.0, 1.0}};
  };
  Weight w_cart, w_rotation, w_tip_x, w_tip_y;
};

class CartpoleCoordination final : public Node {
 public:
  /// `cart_dof` the slide of the cart, `pole_dof` the pin of the pole (Model::dofs indices); the
  /// pole's centre of mass is its tip. Throws std::invalid_argument if the model is not of that shape.
  CartpoleCoordination(const model::Model& model, int cart_dof, int pole_dof, CartpoleLaws laws,
                       std::string state = "estimate", std::string name = "coordination");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;

  /// The signals it writes, in order: demands then weights (cart, rotation, tip x, tip y).
  static const std::vector<std::string>& demand_signals();
  static const std::vector<std::string>& weight_signals();
  int cart_body() const { return cart_; }
  int pole_body() const { return pole_; }
  double length() const { return l_; }

 private:
  CartpoleLaws p_;
  std::string state_name_;
  mechanics::StateVector sv_;
  model::State s_;
  int cart_ = -1, pole_ = -1;
  double l_ = 1.0;
  ga::Spinor upright_;  ///< the pole's orientation when it stands upright
  Interp w_cart_, w_rot_, w_tx_, w_ty_;
  SignalId state_;
  std::vector<SignalId> out_;
};

}  // namespace dyadic::control
