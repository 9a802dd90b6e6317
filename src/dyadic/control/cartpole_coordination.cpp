#include "dyadic/control/cartpole_coordination.hpp"

#include <cmath>
#include <stdexcept>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"

namespace dyadic::control {

const std::vector<std::string>& CartpoleCoordination::demand_signals() {
  static const std::vector<std::string> s{"demand cart Xddot1", "demand pole omegadot", "demand tip Xddot1", "demand tip Xddot2"};
  return s;
}
const std::vector<std::string>& CartpoleCoordination::weight_signals() {
  static const std::vector<std::string> s{"weight cart Xddot1", "weight pole omegadot", "weight tip Xddot1", "weight tip Xddot2"};
  return s;
}

CartpoleCoordination::CartpoleCoordination(const model::Model& model, int cart_dof, int pole_dof, CartpoleLaws laws,
                                           std::string state, std::string name)
    : Node(std::move(name), Level::coordination),
      p_(std::move(laws)),
      state_name_(std::move(state)),
      sv_(model),
      s_(model),
      w_cart_(p_.w_cart.points),
      w_rot_(p_.w_rotation.points),
      w_tx_(p_.w_tip_x.points),
      w_ty_(p_.w_tip_y.points) {
  const int nd = static_cast<int>(model.dofs.size());
  if (model.space != model::Space::planar) throw std::invalid_argument(this->name() + ": the cart-pole laws need a planar model");
  if (cart_dof < 0 || cart_dof >= nd || model.dofs[cart_dof].kind != model::DofKind::translation)
    throw std::invalid_argument(this->name() + ": the cart dof must be a slide");
  if (pole_dof < 0 || pole_dof >= nd || model.dofs[pole_dof].kind != model::DofKind::rotation)
    throw std::invalid_argument(this->name() + ": the pole dof must be a pin");
  cart_ = model.hinges[model.dofs[cart_dof].hinge].beta;
  pole_ = model.hinges[model.dofs[pole_dof].hinge].beta;
  if (model.hinges[model.dofs[pole_dof].hinge].alpha != cart_)
    throw std::invalid_argument(this->name() + ": the pole's pin must hang from the cart");
  // Geometry at the reference state (all hinge coordinates zero): the pole's length and the
  // rotation that stands it upright (against gravity).
  model::State ref(model);
  mechanics::Kinematics kin(model);
  mechanics::complete_state(model, mechanics::spanning_tree(model), ref, kin);
  const ga::Vec3 r = ref.X[pole_] - ref.X[cart_];
  l_ = std::sqrt(ga::dot(r, r));
  if (!(l_ > 0)) throw std::invalid_argument(this->name() + ": the pole's centre of mass lies on the pivot");
  const ga::Vec3 up = -(1.0 / std::sqrt(ga::dot(model.gravity, model.gravity))) * model.gravity;
  const double gamma = std::atan2(r[0] * up[1] - r[1] * up[0], r[0] * up[0] + r[1] * up[1]);  // from r to up, about e3
  upright_ = ga::Spinor{std::cos(0.5 * gamma), {0, 0, std::sin(0.5 * gamma)}} * ref.R[pole_];
  inputs_ = {{state_name_, sv_.size(), "estimate"}};
  for (const auto& n : demand_signals()) outputs_.push_back({n, 1, "(6.10)-(6.13)"});
  for (const auto& n : weight_signals()) outputs_.push_back({n, 1, "D0 of the demand"});
}

void CartpoleCoordination::bind(const Signals& s) {
  state_ = s.id(state_name_);
  out_.clear();
  for (const auto& n : demand_signals()) out_.push_back(s.id(n));
  for (const auto& n : weight_signals()) out_.push_back(s.id(n));
}

void CartpoleCoordination::evaluate(Signals& sig) {
  sv_.unpack(sig[state_], s_);
  const ga::Vec3& X1 = s_.X[cart_];
  const ga::Vec3& X2 = s_.X[pole_];
  const ga::Vec3& V1 = s_.Xdot[cart_];
  const ga::Vec3& V2 = s_.Xdot[pole_];
  const ga::Spinor rel = s_.R[pole_] * ga::reverse(upright_);  // rotation from upright
  const double psi = 2.0 * std::atan2(rel.a >= 0 ? rel.b[2] : -rel.b[2], std::abs(rel.a));  // (6.11): 2 atan(b_23 / a_2)
  const double h = X2[1] - X1[1];
  const double tip_x = p_.p31 * (p_.x_target - X2[0]) + p_.p32 * (0.0 - V2[0]);            // (6.12)
  const double coupling = p_.coupling_as_printed ? 1.0 + p_.p13 * h : p_.p13 * h;  // (6.10), read as the text (header)
  const double cart = p_.p11 * (X2[0] - X1[0]) + p_.p12 * (V2[0] - V1[0]) + coupling * tip_x;
  const double rot = p_.p21 * (0.0 - psi) + p_.p22 * (0.0 - s_.omega[pole_][2]);           // (6.11)
  const double tip_y = p_.p41 * (l_ - h) + p_.p42 * (0.0 - V2[1]);                          // (6.13)
  const double x = h / l_;
  sig.scalar(out_[0]) = cart, sig.scalar(out_[1]) = rot, sig.scalar(out_[2]) = tip_x, sig.scalar(out_[3]) = tip_y;
  sig.scalar(out_[4]) = p_.w_cart.scale * w_cart_(x);
  sig.scalar(out_[5]) = p_.w_rotation.scale * w_rot_(x);
  sig.scalar(out_[6]) = p_.w_tip_x.scale * w_tx_(x);
  sig.scalar(out_[7]) = p_.w_tip_y.scale * w_ty_(x);
}

}  // namespace dyadic::control
