# Tests of the `dyadic` program (run as a subprocess on files written to a temp dir) and of the
# Matrix Market reader/writer it uses. Test names carry the prefix "cli." (ctest -R cli).
add_executable(cli_tests
  cli_test.cpp
  matrix_market_test.cpp
  simulate_mujoco_cli_test.cpp
)
target_link_libraries(cli_tests PRIVATE dyadic::io GTest::gtest_main Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE DYADIC_EXE="$<TARGET_FILE:dyadic>")
add_dependencies(cli_tests dyadic)
gtest_discover_tests(cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

# The model subcommands (model check, analyze FILE, export-task, export-mjcf) on the examples.
add_executable(model_cli_tests model_cli_test.cpp)
target_link_libraries(model_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(model_cli_tests PRIVATE DYADIC_EXE="$<TARGET_FILE:dyadic>"
  DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(model_cli_tests dyadic)
gtest_discover_tests(model_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)
