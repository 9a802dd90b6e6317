#include "dyadic/control/biped_velocity_demand.hpp"

#include <cmath>
#include <stdexcept>

namespace dyadic::control {

VelocityDemand::VelocityDemand(const BipedParts& parts, std::shared_ptr<const EstimateKinematics> estimate,
                               VelocityDemandOptions o, std::string name)
    : Node(std::move(name), Level::coordination), torso_(parts.torso), est_(std::move(estimate)), o_(std::move(o)), demand_(o_.velocity) {
  inputs_ = {{o_.time, 1, "t [s]"}};
  if (!(o_.backward_tau > 0) || !(o_.backward_below <= 0))
    throw std::invalid_argument(this->name() + ": backward_tau must be > 0 and backward_below <= 0");
  outputs_ = {{o_.output, 1, "Xdot_d1_1 [m/s]"},
              {o_.backwards, 1, "1: walking backwards (v_d < 0, or the torso's mean velocity below backward_below)"}};
}

void VelocityDemand::bind(const Signals& s) {
  time_ = s.id(o_.time), out_ = s.id(o_.output), backwards_ = s.id(o_.backwards);
}

void VelocityDemand::evaluate(Signals& sig) {
  const double vd = demand_(sig.scalar(time_));
  if (o_.mean_gain > 0) {
    mean_ += o_.period / o_.mean_tau * (est_->state().Xdot[torso_].x - mean_);
    // One-sided: the correction only lowers the demand's magnitude (the bias is one-sided, and
    // from a standing start the lagging mean would wind it up).
    const double bound = o_.max_fraction * vd;
    const double c = correction_ + o_.period * o_.mean_gain * (vd - mean_);
    correction_ = vd >= 0 ? limit(-bound, 0.0, c) : limit(0.0, -bound, c);
  }
  sig.scalar(out_) = vd + correction_;
  moving_ += o_.period / o_.backward_tau * (est_->state().Xdot[torso_].x - moving_);
  sig.scalar(backwards_) = vd < 0.0 || moving_ < o_.backward_below ? 1.0 : 0.0;
}

}  // namespace dyadic::control
