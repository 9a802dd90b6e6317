// A model::State as one flat vector of doubles and back — for integrators and for the signals of
// a controller graph. Layout (N moving bodies, L pin/ball link spinors):
//   [R_alpha (4) x N][X_alpha (3) x N][S'_aj (4) x L][s' per translational dof]
//   [omega_alpha (3) x N][Xdot_alpha (3) x N][theta' per rotational dof][sdot' per translational dof]
// i.e. the coordinates first (size position_size()), then the rates.
#pragma once

#include <span>

#include "dyadic/model/model.hpp"

namespace dyadic::mechanics {

class StateVector {
 public:
  explicit StateVector(const model::Model& model);
  int size() const { return size_; }
  int position_size() const { return ow_; }
  /// Writes `state` into v (size()). No allocation.
  void pack(const model::State& state, std::span<double> v) const;
  /// Reads v (size()) into `state`, which must be sized for the model. No allocation.
  void unpack(std::span<const double> v, model::State& state) const;

 private:
  int bodies_, spinors_, nr_, nt_;
  int oR_, oX_, oS_, os_, ow_, oV_, oth_, osd_, size_;
};

}  // namespace dyadic::mechanics
