// Floating-point operation counts by kind, counted as Table 4.1 counts them.
#pragma once

#include <cstdint>

namespace dyadic::lsq {

struct FlopCount {
  std::int64_t add = 0, sub = 0, mul = 0, div = 0;
  std::int64_t total() const { return add + sub + mul + div; }
  FlopCount& operator+=(const FlopCount& o) {
    add += o.add, sub += o.sub, mul += o.mul, div += o.div;
    return *this;
  }
  friend FlopCount operator+(FlopCount a, const FlopCount& b) { return a += b; }
  friend bool operator==(const FlopCount&, const FlopCount&) = default;
};

/// Cost of one reduction step (p, r), Table 4.1: v_p = non-zeros of the p row right of p before the
/// step, vr_after = non-zeros of the r row right of p after it.
///   +: 1 + vr_after   -: v_p   x: 3 + vr_after + v_p   /: 2
inline FlopCount step_cost(std::int64_t v_p, std::int64_t vr_after) {
  return {1 + vr_after, v_p, 3 + vr_after + v_p, 2};
}

/// Gaussian elimination as the thesis counts it in Tables 6.17/6.18: n^3 additions and n^3
/// multiplications.
inline FlopCount gauss_cost(std::int64_t n) { return {n * n * n, 0, n * n * n, 0}; }

/// Dyadic reduction with the structure ignored (Remark 4.4): every step (p, r) for all p, r, with
/// (4.37) and (4.38) evaluated over all n + 1 - p columns right of p (1-based p), plus the dense
/// back substitution (one x and one - per entry of U above the diagonal).
FlopCount dense_reduction_cost(std::int64_t n, std::int64_t m);

}  // namespace dyadic::lsq
