// z and J of one solve in a fresh workspace: for tests that compare solves bit for bit.
#pragma once

#include <vector>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"

namespace dyadic::testing {

struct Solved {
  std::vector<double> z;
  double J = 0.0;
};

inline Solved solve_fresh(const lsq::Plan& plan, const lsq::ProblemValues& v) {
  lsq::Workspace ws(plan);
  Solved s{std::vector<double>(plan.n), 0.0};
  s.J = lsq::solve(plan, v, ws, s.z);
  return s;
}

}  // namespace dyadic::testing
