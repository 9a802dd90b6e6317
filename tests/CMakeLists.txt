include(GoogleTest)

# Problem generators shared with bench/ and the codegen fixtures.
add_library(dyadic_testsupport STATIC support/problems.cpp support/fixtures.cpp)
target_include_directories(dyadic_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(dyadic_testsupport PUBLIC dyadic::lsq)

# Straight-line solvers generated at build time for the fixture patterns (tools/codegen_fixtures).
# The list must name every fixture of codegen_fixtures(); generated_code_test checks it does.
set(DYADIC_FIXTURES task_8x8 task_15x14 task_55x56 task_55x42 task_107x97
    chain_10 chain_30 chain_100 random_12x12 random_10x25 random_30x12)
add_executable(codegen_fixtures ${PROJECT_SOURCE_DIR}/tools/codegen_fixtures.cpp)
target_link_libraries(codegen_fixtures PRIVATE dyadic::lsq dyadic_testsupport)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources ${gen_dir}/fixtures.cpp)
add_custom_command(OUTPUT ${gen_dir}/fixtures.cpp ${gen_dir}/dyadic_generated/fixtures.hpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/dyadic_generated
  COMMAND codegen_fixtures --registry ${gen_dir}/fixtures.cpp ${gen_dir}/dyadic_generated/fixtures.hpp
  DEPENDS codegen_fixtures COMMENT "Generating solver registry")
foreach(f ${DYADIC_FIXTURES})
  # Each rule makes the directory itself: under Make with -j it may run before the registry rule.
  add_custom_command(OUTPUT ${gen_dir}/solve_${f}.cpp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND codegen_fixtures --fixture ${f} ${gen_dir}/solve_${f}.cpp
    DEPENDS codegen_fixtures COMMENT "Generating straight-line solver for ${f}")
  list(APPEND gen_sources ${gen_dir}/solve_${f}.cpp)
endforeach()
add_library(dyadic_generated_fixtures STATIC ${gen_sources})
target_include_directories(dyadic_generated_fixtures PUBLIC ${gen_dir})
# Straight-line code gains nothing from sanitizer instrumentation or debug info but compile time.
target_compile_options(dyadic_generated_fixtures PRIVATE -fno-sanitize=all -g0)

# Exact rational reference (GMP) for accuracy tests and bench_accuracy.
find_path(GMPXX_INCLUDE_DIR gmpxx.h REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
add_library(dyadic_exact STATIC support/exact_solve.cpp)
target_include_directories(dyadic_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(dyadic_exact SYSTEM PUBLIC ${GMPXX_INCLUDE_DIR})
target_link_libraries(dyadic_exact PUBLIC dyadic::lsq ${GMPXX_LIBRARY} ${GMP_LIBRARY})

add_executable(lsq_tests
  lsq/worked_examples_test.cpp
  lsq/sparse_solve_test.cpp
  lsq/generated_code_test.cpp
  lsq/stiff_weights_test.cpp
  lsq/edge_cases_test.cpp
  lsq/stage_order_test.cpp
  lsq/resolve_tail_test.cpp
)
target_link_libraries(lsq_tests PRIVATE dyadic::lsq dyadic_testsupport dyadic_exact dyadic_generated_fixtures GTest::gtest_main Eigen3::Eigen)
gtest_discover_tests(lsq_tests DISCOVERY_TIMEOUT 60)

add_executable(ga_tests ga/ga_test.cpp)
target_link_libraries(ga_tests PRIVATE dyadic::ga GTest::gtest_main)
gtest_discover_tests(ga_tests DISCOVERY_TIMEOUT 60)

add_executable(model_tests model/load_model_test.cpp)
target_link_libraries(model_tests PRIVATE dyadic::model GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 60)

# MuJoCo as the independent engine: the exported MJCF and the reference dynamics.
add_library(dyadic_mujoco_reference STATIC support/mujoco_reference.cpp)
target_include_directories(dyadic_mujoco_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(dyadic_mujoco_reference PUBLIC dyadic::model dyadic::sim_mujoco)
add_executable(mjcf_tests model/mjcf_export_test.cpp)
target_link_libraries(mjcf_tests PRIVATE dyadic::model dyadic_mujoco_reference GTest::gtest_main)
target_compile_definitions(mjcf_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(mjcf_tests DISCOVERY_TIMEOUT 60)

add_executable(mechanics_tests mechanics/mechanics_support.cpp mechanics/kinematics_test.cpp mechanics/tasks_test.cpp
  mechanics/dynamics_test.cpp mechanics/mujoco_cross_check_test.cpp)
target_link_libraries(mechanics_tests PRIVATE dyadic::mechanics dyadic_mujoco_reference GTest::gtest_main Eigen3::Eigen)
target_compile_definitions(mechanics_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  DYADIC_TEST_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/mechanics/models")
gtest_discover_tests(mechanics_tests DISCOVERY_TIMEOUT 60)

add_executable(sim_integrator_tests sim/integrator_test.cpp)
target_link_libraries(sim_integrator_tests PRIVATE dyadic::sim_integrator GTest::gtest_main)
gtest_discover_tests(sim_integrator_tests DISCOVERY_TIMEOUT 60)

add_executable(native_plant_tests sim/native_plant_test.cpp)
target_link_libraries(native_plant_tests PRIVATE dyadic::sim_native GTest::gtest_main)
target_compile_definitions(native_plant_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  DYADIC_SIM_TEST_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/sim/models")
gtest_discover_tests(native_plant_tests DISCOVERY_TIMEOUT 120)

add_executable(mujoco_plant_tests sim/mujoco_plant_test.cpp)
target_link_libraries(mujoco_plant_tests PRIVATE dyadic::sim_mujoco dyadic::mechanics GTest::gtest_main)
target_compile_definitions(mujoco_plant_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(mujoco_plant_tests DISCOVERY_TIMEOUT 60)

# The sampled-data loop: scenario files, sensors, basic controllers, the loop on a fake plant, the
# scoring of runs, and `dyadic simulate` (end to end where the native plant is built). Test names
# carry the prefix "sim.".
add_executable(sim_tests sim/scenario_test.cpp sim/run_test.cpp sim/swing_up_metrics_test.cpp
  sim/walk_metrics_test.cpp)
target_link_libraries(sim_tests PRIVATE dyadic::sim GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(sim_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  DYADIC_SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/sim" DYADIC_EXE="$<TARGET_FILE:dyadic>")
add_dependencies(sim_tests dyadic)
gtest_discover_tests(sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)

add_subdirectory(cli)

# dyadic::report: the agreement rule on constructed cases, the report lists, the examples' lists, the
# reports' scores and statements of constructed runs.
add_executable(report_tests report/report_test.cpp report/threshold_test.cpp report/cartpole_robustness_test.cpp
               report/cartpole_fusion_test.cpp report/report_scores_test.cpp)
target_link_libraries(report_tests PRIVATE dyadic::report dyadic::control GTest::gtest_main)
target_compile_definitions(report_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(report_tests TEST_PREFIX "report." DISCOVERY_TIMEOUT 60)

# The ground profile (scenario `ground:`): h(x), the key, both plants on slopes and steps.
add_executable(ground_tests sim/ground_test.cpp)
target_link_libraries(ground_tests PRIVATE dyadic::sim GTest::gtest_main)
target_compile_definitions(ground_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(ground_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)

add_executable(native_vs_mujoco_tests sim/native_vs_mujoco_test.cpp)
target_link_libraries(native_vs_mujoco_tests PRIVATE dyadic::sim_native dyadic::sim_mujoco GTest::gtest_main)
target_compile_definitions(native_vs_mujoco_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(native_vs_mujoco_tests DISCOVERY_TIMEOUT 60)

# control/: the controller framework and the cart-pole controllers.
include(${CMAKE_CURRENT_SOURCE_DIR}/control/control_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/control/baseline_tests.cmake OPTIONAL)

# The repository stands on its own: relative links in README.md and docs/*.md resolve (file and
# heading), and no tracked file mentions the design brief or paths outside the checkout.
add_test(NAME repo.standalone COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/check_repo.py ${PROJECT_SOURCE_DIR})
