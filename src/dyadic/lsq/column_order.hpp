// Fill-reducing orders of the unknowns (columns of A) for dyadic reduction. U is the unit upper
// factor of D0 + A^T D1 A (docs/solver.md), so the orderings of sparse Cholesky/QR apply: COLAMD on A
// and AMD on the pattern of A^T A, both from SuiteSparse; CCOLAMD (COLAMD with constraint sets)
// where some columns must come last (a plan's tail, tail.hpp).
#pragma once

#include <string>
#include <vector>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::lsq {

enum class ColumnOrder { natural, colamd, amd, ccolamd };

const char* to_string(ColumnOrder o);

/// perm[k] = original unknown placed at column k. `last` (ccolamd only): unknowns placed after all
/// others, ordered among themselves by CCOLAMD too.
std::vector<int> column_order(const Pattern& pattern, ColumnOrder order, const std::vector<int>& last = {});

}  // namespace dyadic::lsq
