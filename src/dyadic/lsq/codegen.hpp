// Code generation: straight-line C++ for one Plan (the thesis' generated Fortran, Fig. 5.6).
// The emitted function takes the problem's values in original order and returns min J (4.29):
//
//   double NAME(const double* a,   // nnz values of A in pattern (CSR) order
//               const double* b,   // m
//               const double* d1,  // m weights
//               const double* zd,  // n
//               const double* d0,  // n weights
//               double* z);        // n, out
//
// It performs the plan's steps with every index resolved at generation time. Entries known to be
// structural zeros at a step are not loaded: a fill entry of (4.37) is written as -b_rp b_pj and
// one of (4.38) as k_r b~_rj, so the generated code needs no zero initialisation and does fewer
// additions than Table 4.1 counts (GeneratedCode::flops says how many exactly).
#pragma once

#include <string>

#include "dyadic/lsq/flops.hpp"
#include "dyadic/lsq/plan.hpp"

namespace dyadic::lsq {

struct CodegenOptions {
  std::string function_name = "dyadic_solve";
  std::string name_space;            ///< empty = global namespace
  int statements_per_function = 3000;  ///< long programs are split into static helper functions
};

struct GeneratedCode {
  std::string source;  ///< a self-contained .cpp translation unit
  FlopCount flops;     ///< exact operations executed by the generated function (reduction + back substitution)
};

GeneratedCode generate_cpp(const Plan& plan, const CodegenOptions& options = {});

}  // namespace dyadic::lsq
