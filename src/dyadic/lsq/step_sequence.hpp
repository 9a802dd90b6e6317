// Step-sequence strategies for dyadic reduction (4.3.3): which (p, r) step to take next.
#pragma once

#include <span>
#include <vector>

#include "dyadic/lsq/reduction_structure.hpp"

namespace dyadic::lsq {

/// "normal" sequence of the thesis: columns p = 1..n in turn, within a column the r rows in
/// their order.
std::vector<Step> natural_sequence(const Pattern& pattern, std::span<const int> perm = {});

/// "optimized" sequence of the thesis: greedy, each time the admissible step (lead(r), r) with the
/// least cost index J(p, r) (4.55); ties go to the smaller p, then the smaller r.
std::vector<Step> cost_index_sequence(const Pattern& pattern, std::span<const int> perm = {});

/// Ours: columns in order as in the natural sequence, but within a column the r rows are taken
/// cheapest first (Table 4.1 cost of the step plus the p-row growth every later row in the column
/// inherits); ties go to the smaller r.
std::vector<Step> least_fill_sequence(const Pattern& pattern, std::span<const int> perm = {});

}  // namespace dyadic::lsq
