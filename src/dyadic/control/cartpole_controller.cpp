#include "dyadic/control/cartpole_controller.hpp"

#include <algorithm>
#include <stdexcept>

#include "dyadic/control/boundary_test.hpp"
#include "dyadic/control/constraint_fits.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/update_extrapolation.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

CartpoleLaws CartpoleControllerOptions::default_laws() {
  CartpoleLaws p;
  // Weights of the demanded accelerations over the tip's height h / l (-1 hanging, 1 upright),
  // found by random searches over this shape (docs/cartpole.md): the rotation (6.11) leads the
  // swing-up and is nearly switched off at the horizontal, where the pole cannot be turned by the
  // cart (Example 5.5); the vertical tip demand (6.13) pumps while the pole is low; the cart law
  // (6.10), which balances, grows towards upright.
  p.w_cart = {1.0, {{-1.0, 1.2e-4}, {0.5, 1.2e-4}, {1.0, 2.2e-4}}};
  p.w_rotation = {1.0, {{-1.0, 8.2e-2}, {-0.2, 8.2e-2}, {0.0, 2.0e-3}, {0.2, 8.2e-2}, {1.0, 8.2e-2}}};
  p.w_tip_x = {1.0, {{0.0, 6.2e-6}}};
  p.w_tip_y = {1.0, {{-1.0, 7.2e-3}, {0.0, 7.2e-3}, {0.5, 2.1e-3}, {1.0, 2.1e-3}}};
  return p;
}

namespace {
int dof_index(const model::Model& m, const std::string& name) {
  const int d = m.dof_index(name);
  if (d < 0) throw std::invalid_argument("cart-pole controller: the model has no dof '" + name + "'");
  return d;
}
}  // namespace

std::unique_ptr<Graph> build_cartpole_controller(const model::Model& m, const std::vector<int>& measured,
                                                 const CartpoleControllerOptions& o) {
  const int cart_dof = dof_index(m, o.cart_dof), pole_dof = dof_index(m, o.pole_dof);
  for (int d : {cart_dof, pole_dof})
    if (std::find(measured.begin(), measured.end(), d) == measured.end())
      throw std::invalid_argument("cart-pole controller: dof '" + m.dofs[d].name + "' must be measured");
  auto g = std::make_unique<Graph>();
  const int nm = static_cast<int>(measured.size());
  g->input("meas.q", nm, "measured coordinates");
  g->input("meas.qdot", nm, "measured rates");

  // Information processing.
  UpdateExtrapolationOptions ue;
  ue.measured = measured, ue.fusion = o.fusion, ue.dt = o.period;
  g->add(std::make_unique<UpdateExtrapolation>(m, ue));
  auto coordination = std::make_unique<CartpoleCoordination>(m, cart_dof, pole_dof, o.laws);
  const std::string cart = m.bodies[coordination->cart_body()].name, pole = m.bodies[coordination->pole_body()].name;
  ConstraintFitOptions pos;  // (6.7): the cart's rotation and height are known, the bodies adjust
  pos.d0 = {{"drot:" + cart + ".z", 1.0}, {"dX:" + cart + ".y", 1.0}};
  g->add(std::make_unique<ConstraintFit>(m, mechanics::TaskKind::position, pos));
  ConstraintFitOptions vel;
  vel.d0 = {{"rot:" + cart + ".z", 1.0}, {"X:" + cart + ".y", 1.0}};
  g->add(std::make_unique<ConstraintFit>(m, mechanics::TaskKind::velocity, vel));

  // Coordination.
  g->add(std::move(coordination));

  // Execution.
  DynamicalConstraintsOptions dyn;
  const mechanics::Task task(m, mechanics::TaskKind::dynamics);
  const mechanics::Layout& L = task.layout();
  const std::vector<std::string> demanded{"ddX:" + cart + ".x", "ddrot:" + pole + ".z", "ddX:" + pole + ".x", "ddX:" + pole + ".y"};
  for (size_t i = 0; i < demanded.size(); ++i)
    dyn.demands.push_back({demanded[i], CartpoleCoordination::demand_signals()[i], CartpoleCoordination::weight_signals()[i]});
  dyn.d0["ddrot:" + cart + ".z"] = o.constraint_weight;
  dyn.d0["ddX:" + cart + ".y"] = o.constraint_weight;
  for (size_t p = 0; p < m.actuators.size(); ++p) dyn.d0[task.column_name(L.col_u(static_cast<int>(p)))] = o.u_weight;
  for (int a = 0; a < m.num_hinges(); ++a) {
    for (int k = 0; k < L.nr; ++k) dyn.d0[task.column_name(L.col_torque(a, k))] = o.passive_weight;
    for (int k = 0; k < L.nt; ++k) dyn.d0[task.column_name(L.col_force(a, k))] = o.passive_weight;
  }
  dyn.d0[task.column_name(L.col_dof(m, pole_dof))] = o.passive_weight;
  if (o.boundary_test) dyn.bounded = {cart_dof};
  dyn.predict_with_limits = o.predict_with_limits;
  g->add(std::make_unique<DynamicalConstraints>(m, dyn));
  if (o.boundary_test) {
    BoundaryTestOptions bt;
    bt.dofs = {cart_dof};
    bt.k = 1.0 / o.period;  // (6.16): -100 sdot' at 100 Hz
    g->add(std::make_unique<BoundaryTest>(m, bt));
  }
  g->finalize();
  return g;
}

}  // namespace dyadic::control
