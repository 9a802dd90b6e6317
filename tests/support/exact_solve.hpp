// Exact reference for the accuracy report: the normal equations
//   (D0 + A^T D1 A) z = D0 z_d - A^T D1 b
// formed in rational arithmetic (GMP) from the double inputs, which are exact dyadic rationals,
// and solved by rational Gaussian elimination. Slow (seconds for n ~ 100) and exact.
#pragma once

#include <gmpxx.h>
#include <span>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::testing {

/// Exact minimizer of J for these values. Requires D0 + A^T D1 A non-singular (throws otherwise).
std::vector<mpq_class> exact_solve(const lsq::Pattern& pattern, const lsq::ProblemValues& v);

/// Normwise relative error ||z - z_exact||_2 / ||z_exact||_2 evaluated exactly up to the final
/// rounding of the two norms to double.
double relative_error(std::span<const double> z, const std::vector<mpq_class>& z_exact);

}  // namespace dyadic::testing
