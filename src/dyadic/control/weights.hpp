// The weight helpers of the coordination level: limit (6.20) and interp (6.21). Fuzzy state
// variables are plain signals in [0, 1] built with these (e.g. 1 - limit_[0,1](c_4 + c_5)).
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

namespace dyadic::control {

/// limit_[a,b](x) (6.20): x clamped to [a, b].
inline double limit(double a, double b, double x) { return x <= a ? a : (x >= b ? b : x); }

/// interp{(a_1, b_1), ..., (a_n, b_n)}(x) (6.21): b_1 left of a_1, b_n right of a_n, linear between.
class Interp {
 public:
  /// Throws std::invalid_argument unless n >= 1 and a_1 < a_2 < ... < a_n.
  Interp(std::initializer_list<std::pair<double, double>> points);
  explicit Interp(std::vector<std::pair<double, double>> points);
  double operator()(double x) const;
  const std::vector<std::pair<double, double>>& points() const { return p_; }

 private:
  std::vector<std::pair<double, double>> p_;
};

}  // namespace dyadic::control
