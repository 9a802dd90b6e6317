# The Åström–Furuta baseline for the cart-pole (src/dyadic/control/astrom_furuta.*): LQR and
# linearisation checks, energy, swing-ups on the native plant. Test names carry the prefix "baseline.".
# The measurement sweeps of docs/baseline.md are build/apps/baseline_measurements.
add_executable(baseline_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/astrom_furuta_test.cpp)
target_link_libraries(baseline_tests PRIVATE dyadic::control_baseline dyadic::sim dyadic::sim_native GTest::gtest_main)
target_compile_definitions(baseline_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(baseline_tests TEST_PREFIX "baseline." DISCOVERY_TIMEOUT 60)
