# Benchmarks (docs/benchmarks.md): the dyadic solvers against normal-equation and QR baselines.
# Same compile flags as the rest of the project for every method (Release: -O3 -DNDEBUG).

# Baselines shared by bench_lsq and bench_accuracy.
add_library(dyadic_bench_baselines STATIC baselines.cpp)
target_include_directories(dyadic_bench_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_bench_baselines PUBLIC dyadic::lsq Eigen3::Eigen
  SuiteSparse::spqr SuiteSparse::cholmod SuiteSparse::suitesparseconfig)

# Timing of one solve per fixture and method, with a summary table (and --summary_json=FILE).
add_executable(bench_lsq bench_lsq.cpp)
target_link_libraries(bench_lsq PRIVATE dyadic_bench_baselines dyadic_testsupport benchmark::benchmark
  fmt::fmt nlohmann_json::nlohmann_json)

# Correct digits under stiff weights against an exact rational (GMP) solve of the normal equations
# (dyadic_exact, tests/support/exact_solve.hpp).
add_executable(bench_accuracy bench_accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE dyadic_bench_baselines dyadic_testsupport dyadic_exact fmt::fmt)

# The generated straight-line solvers (target dyadic_generated_fixtures, made elsewhere in the
# tree) are optional: checked at the end of the top-level configure, so the order of
# add_subdirectory calls does not matter. Without them BM_generated_* is not registered.
function(dyadic_bench_use_generated_fixtures)
  if(TARGET dyadic_generated_fixtures)
    foreach(t bench_lsq bench_accuracy bench_soak)
      target_link_libraries(${t} PRIVATE dyadic_generated_fixtures)
      target_compile_definitions(${t} PRIVATE DYADIC_HAVE_GENERATED=1)
    endforeach()
    message(STATUS "bench: linking generated solvers (dyadic_generated_fixtures)")
  else()
    message(STATUS "bench: dyadic_generated_fixtures not defined, BM_generated_* disabled")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL dyadic_bench_use_generated_fixtures)

# Task fill and forward dynamics of the example models against MuJoCo's mj_forward.
add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE dyadic::mechanics dyadic::sim_mujoco benchmark::benchmark fmt::fmt)
target_compile_definitions(bench_dynamics PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# Real-time factor of closed-loop runs, native plant vs MuJoCo, with the accuracy of each.
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE dyadic_sim benchmark::benchmark fmt::fmt)
target_compile_definitions(bench_plant PRIVATE DYADIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The replay of a recorded closed-loop run through a controller graph, with the timing of the cycle
# and of each node and the allocation counter (it replaces operator new of the executable), shared
# by bench_control and bench_biped.
add_library(dyadic_bench_control_replay STATIC control_replay.cpp)
target_include_directories(dyadic_bench_control_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dyadic_bench_control_replay PUBLIC dyadic::control dyadic::sim dyadic::sim_native benchmark::benchmark)

# One control cycle of the cart-pole hierarchical controller and of each of its nodes, against the
# Åström–Furuta step and a dense LDLT of the dynamical task's normal equations.
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE dyadic_bench_control_replay dyadic::control_baseline Eigen3::Eigen)
target_compile_definitions(bench_control PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# One control cycle of the biped hierarchical controller (standing, the first step of walk_0.5) and
# of each of its nodes, against MuJoCo's mj_inverse and mj_forward at the same states.
add_executable(bench_biped bench_biped.cpp)
target_link_libraries(bench_biped PRIVATE dyadic_bench_control_replay dyadic::sim_mujoco)
target_compile_definitions(bench_biped PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# Soak and timing bound: 10^6 control cycles of each benchmark controller under sensor noise and
# 10^6 solves at n = 107 (interpreter, generated code): the cycle-time distribution, allocations and
# RSS (docs/reliability.md).
add_executable(bench_soak bench_soak.cpp)
target_link_libraries(bench_soak PRIVATE dyadic_bench_control_replay dyadic_testsupport CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json)
target_compile_definitions(bench_soak PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# A short soak in the test suite: fails on an allocation after the first cycle, a non-finite u or
# RSS growth (the timing is reported, not asserted).
add_test(NAME bench_soak_short COMMAND bench_soak --cycles 20000)
