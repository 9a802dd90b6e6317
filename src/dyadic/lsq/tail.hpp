// The tail of a reduction (docs/solver.md "Re-solving the tail"): the steps that depend on rows of
// B a re-solve may change. Symbolic: steps and flags only, no values.
#pragma once

#include <vector>

#include "dyadic/lsq/reduction_structure.hpp"

namespace dyadic::lsq {

/// Per step of `steps` (p rows 0..n-1, r rows of A): whether it is in the tail, i.e. on a row of
/// B marked in `changes` (n + m flags: the p rows, then the r rows) or on a row a tail step was on
/// before it. The other steps see the same values whatever the marked rows hold.
std::vector<char> tail_steps(int n, const std::vector<Step>& steps, std::vector<char> changes);

/// The same steps, the head (not in the tail) first, then the tail, each in parallel-stage order
/// (in_stage_order). A head step follows no tail step on its rows (that row would be in the tail),
/// so every row's steps keep their order and the reduction is the same bit for bit.
std::vector<Step> head_then_tail(int n, const std::vector<Step>& steps, const std::vector<char>& tail);

}  // namespace dyadic::lsq
