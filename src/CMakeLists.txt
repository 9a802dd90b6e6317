# dyadic::lsq — weighted least squares by dyadic reduction (stands alone: no model, no ga).
add_library(dyadic_lsq
  dyadic/lsq/problem.cpp
  dyadic/lsq/dense_reduction.cpp
  dyadic/lsq/reduction_structure.cpp
  dyadic/lsq/step_sequence.cpp
  dyadic/lsq/column_order.cpp
  dyadic/lsq/plan.cpp
  dyadic/lsq/sparse_solve.cpp
  dyadic/lsq/codegen.cpp
)
add_library(dyadic::lsq ALIAS dyadic_lsq)
target_include_directories(dyadic_lsq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_lsq PRIVATE SuiteSparse::colamd SuiteSparse::amd SuiteSparse::suitesparseconfig)

# dyadic::io — file formats at the edges (Matrix Market). Uses lsq types, nothing in lsq uses it.
add_library(dyadic_io dyadic/io/matrix_market.cpp)
add_library(dyadic::io ALIAS dyadic_io)
target_include_directories(dyadic_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_io PUBLIC dyadic::lsq)
