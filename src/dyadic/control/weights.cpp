#include "dyadic/control/weights.hpp"

#include <cmath>
#include <stdexcept>

namespace dyadic::control {

Interp::Interp(std::initializer_list<std::pair<double, double>> points) : Interp(std::vector(points)) {}

Interp::Interp(std::vector<std::pair<double, double>> points) : p_(std::move(points)) {
  if (p_.empty()) throw std::invalid_argument("interp: needs at least one point");
  for (size_t i = 0; i < p_.size(); ++i) {
    if (!std::isfinite(p_[i].first) || !std::isfinite(p_[i].second)) throw std::invalid_argument("interp: points must be finite");
    if (i > 0 && !(p_[i - 1].first < p_[i].first)) throw std::invalid_argument("interp: abscissae must increase strictly");
  }
}

double Interp::operator()(double x) const {
  if (x < p_.front().first) return p_.front().second;  // (6.21): b_1 if x < a_1
  for (size_t i = 0; i + 1 < p_.size(); ++i)
    if (x < p_[i + 1].first) {
      const auto [a0, b0] = p_[i];
      const auto [a1, b1] = p_[i + 1];
      return b0 + (b1 - b0) / (a1 - a0) * (x - a0);
    }
  return p_.back().second;  // b_n if x >= a_n
}

}  // namespace dyadic::control
