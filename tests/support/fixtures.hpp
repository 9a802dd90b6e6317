// Named patterns for which the build generates straight-line solver code (tools/codegen_fixtures)
// and which the tests and benchmarks share: the thesis' task sizes (Tables 6.17/6.18) with
// chain-like patterns, serial chains of 10..1000 bodies, and small random patterns.
#pragma once

#include <string>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::testing {

struct NamedPattern {
  std::string name;  ///< C identifier-safe
  lsq::Pattern pattern;
};

/// The thesis task sizes (n, m): (8, 8), (15, 14), (55, 56), (55, 42), (107, 97) as banded patterns,
/// named task_<n>x<m>.
std::vector<NamedPattern> task_fixtures();
/// Serial chains chain_<bodies> for bodies in {10, 30, 100, 300, 1000}.
std::vector<NamedPattern> chain_fixtures();
/// Small random patterns (over-, under-, exactly determined) random_<n>x<m>.
std::vector<NamedPattern> random_fixtures();
/// The fixtures the build generates straight-line code for: all task and random fixtures and
/// the chains of up to 100 bodies (a 100-body chain is already ~50k statements, about a minute of
/// compile time; longer chains are benchmarked with the interpreter only).
std::vector<NamedPattern> codegen_fixtures();

}  // namespace dyadic::testing
