// Problem generators shared by tests, benchmarks and the code-generation fixtures: patterns with
// the structure of multi-body tasks (chains) and random ones, and random values for them.
#pragma once

#include <cstdint>
#include <string>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::testing {

/// Planar serial chain of `bodies` bodies, shaped like a dynamics task (5.30): per body the
/// unknowns x'', y'', w' (body acceleration), f_x, f_y, tau (hinge force and torque towards the
/// parent) and phi'' (hinge acceleration); per body the rows: Newton-Euler (3), hinge acceleration
/// constraint (2 translational + 1 rotational). n = 7 bodies, m = 6 bodies.
lsq::Pattern chain_pattern(int bodies);

/// Chain-like (banded) pattern of given size: row i couples 2..5 unknowns in a window around
/// i * n / m of half-width `band`. b and z_d are non-zero where `seed` says. Deterministic.
lsq::Pattern banded_pattern(int n, int m, int band, std::uint64_t seed);

/// Random pattern, each entry present with probability `density` (at least one per row).
lsq::Pattern random_pattern(int n, int m, double density, std::uint64_t seed);

struct ValueOptions {
  double d0_min = 1e-2, d0_max = 1e2;  ///< weights drawn log-uniform in [min, max]
  double d1_min = 1e-1, d1_max = 1e1;
  double zero_d0_fraction = 0.0;       ///< fraction of D0 entries set to exactly 0 (singular D0)
  double stiff_d1_fraction = 0.0;      ///< fraction of D1 entries set to stiff_d1
  double stiff_d1 = 1e8;
};

/// Random values for a pattern: entries of A, b, z_d uniform in [-1, 1], weights as given.
lsq::ProblemData random_values(const lsq::Pattern& pattern, std::uint64_t seed, const ValueOptions& options = {});

}  // namespace dyadic::testing
