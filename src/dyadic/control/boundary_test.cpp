#include "dyadic/control/boundary_test.hpp"

#include <cmath>
#include <stdexcept>

#include "dyadic/control/model_signals.hpp"
#include "dyadic/mechanics/bounds.hpp"

namespace dyadic::control {

BoundaryTest::BoundaryTest(const model::Model& model, BoundaryTestOptions o, std::string name)
    : Node(std::move(name), Level::execution), m_(model), o_(std::move(o)), sv_(model), s_(model) {
  for (int d : o_.dofs) {
    if (d < 0 || d >= static_cast<int>(model.dofs.size())) throw std::invalid_argument(this->name() + ": dof out of range");
    const model::Dof& dof = model.dofs[d];
    if (!std::isfinite(dof.lower) && !std::isfinite(dof.upper))
      throw std::invalid_argument(this->name() + ": dof '" + dof.name + "' has no finite bound");
  }
  const std::vector<int> pin = pin_spinors(model);
  for (int d : o_.dofs)
    if (model.dofs[d].kind == model::DofKind::rotation && pin[d] < 0)
      throw std::invalid_argument(this->name() + ": dof '" + model.dofs[d].name + "' is part of a ball joint");
  const int nb = static_cast<int>(o_.dofs.size());
  side_.assign(nb, 0);
  inputs_ = {{o_.state, sv_.size(), "estimate"},
             {o_.accelerations, accelerations_width(model), "predicted accelerations"},
             {o_.constraint_forces, static_cast<int>(model.dofs.size()), "constraint forces"},
             {o_.weight, nb, "own output of the previous cycle"}};
  outputs_ = {{o_.weight, nb, "Table 6.2: 1 = bound active"}, {o_.demand, nb, "(6.16): -k qdot"}};
}

void BoundaryTest::bind(const Signals& s) {
  state_ = s.id(o_.state), acc_ = s.id(o_.accelerations), cf_ = s.id(o_.constraint_forces), w_ = s.id(o_.weight), dem_ = s.id(o_.demand);
}

void BoundaryTest::reset() { std::fill(side_.begin(), side_.end(), 0); }

void BoundaryTest::evaluate(Signals& sig) {
  sv_.unpack(sig[state_], s_);
  const auto acc = sig[acc_], cf = sig[cf_];
  auto w = sig[w_], dem = sig[dem_];
  const int N = m_.num_bodies();
  for (size_t i = 0; i < o_.dofs.size(); ++i) {
    const int d = o_.dofs[i];
    const model::Dof& dof = m_.dofs[d];
    const double q = mechanics::bound_coordinate(m_, s_, d);
    const double demand = -o_.k * mechanics::dof_rate(m_, s_, d);  // (6.16)
    const double d_min = dof.lower - q, d_max = dof.upper - q, d_acc = demand - acc[6 * N + d];
    const double f = cf[d];
    int& side = side_[i];
    if (side == 0) {
      if (std::isfinite(dof.lower) && d_min > 0 && d_acc > 0) side = -1;
      else if (std::isfinite(dof.upper) && d_max < 0 && d_acc < 0) side = +1;
    } else if (side < 0) {
      if (d_min <= 0 || d_acc <= -o_.eps || f < 0) side = 0;
    } else {
      if (d_max >= 0 || d_acc >= o_.eps || f > 0) side = 0;
    }
    w[i] = side != 0 ? 1.0 : 0.0;
    dem[i] = demand;
  }
}

}  // namespace dyadic::control
