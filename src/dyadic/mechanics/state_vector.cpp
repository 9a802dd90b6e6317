#include "dyadic/mechanics/state_vector.hpp"

#include <algorithm>

namespace dyadic::mechanics {

StateVector::StateVector(const model::Model& m)
    : bodies_(m.num_bodies()), spinors_(m.num_link_spinors), nr_(m.num_rotation_dofs), nt_(m.num_translation_dofs()) {
  oR_ = 0, oX_ = oR_ + 4 * bodies_, oS_ = oX_ + 3 * bodies_, os_ = oS_ + 4 * spinors_;
  ow_ = os_ + nt_, oV_ = ow_ + 3 * bodies_, oth_ = oV_ + 3 * bodies_, osd_ = oth_ + nr_, size_ = osd_ + nt_;
}

void StateVector::pack(const model::State& s, std::span<double> y) const {
  for (int b = 1; b <= bodies_; ++b) {
    const int i = b - 1;
    y[oR_ + 4 * i] = s.R[b].a;
    for (int k = 0; k < 3; ++k) {
      y[oR_ + 4 * i + 1 + k] = s.R[b].b[k], y[oX_ + 3 * i + k] = s.X[b][k];
      y[ow_ + 3 * i + k] = s.omega[b][k], y[oV_ + 3 * i + k] = s.Xdot[b][k];
    }
  }
  for (int l = 0; l < spinors_; ++l) {
    y[oS_ + 4 * l] = s.link_spinor[l].a;
    for (int k = 0; k < 3; ++k) y[oS_ + 4 * l + 1 + k] = s.link_spinor[l].b[k];
  }
  std::copy(s.s.begin(), s.s.end(), y.begin() + os_);
  std::copy(s.theta.begin(), s.theta.end(), y.begin() + oth_);
  std::copy(s.sdot.begin(), s.sdot.end(), y.begin() + osd_);
}

void StateVector::unpack(std::span<const double> v, model::State& s) const {
  for (int b = 1; b <= bodies_; ++b) {
    const int i = b - 1;
    s.R[b] = {v[oR_ + 4 * i], {v[oR_ + 4 * i + 1], v[oR_ + 4 * i + 2], v[oR_ + 4 * i + 3]}};
    s.X[b] = {v[oX_ + 3 * i], v[oX_ + 3 * i + 1], v[oX_ + 3 * i + 2]};
    s.omega[b] = {v[ow_ + 3 * i], v[ow_ + 3 * i + 1], v[ow_ + 3 * i + 2]};
    s.Xdot[b] = {v[oV_ + 3 * i], v[oV_ + 3 * i + 1], v[oV_ + 3 * i + 2]};
  }
  for (int l = 0; l < spinors_; ++l) s.link_spinor[l] = {v[oS_ + 4 * l], {v[oS_ + 4 * l + 1], v[oS_ + 4 * l + 2], v[oS_ + 4 * l + 3]}};
  std::copy(v.begin() + os_, v.begin() + os_ + nt_, s.s.begin());
  std::copy(v.begin() + oth_, v.begin() + oth_ + nr_, s.theta.begin());
  std::copy(v.begin() + osd_, v.begin() + osd_ + nt_, s.sdot.begin());
}

}  // namespace dyadic::mechanics
