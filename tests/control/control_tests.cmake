# control/: the controller framework, the standard nodes, the cart-pole controller (control_test.cpp);
# a cycle allocates nothing (control_alloc_test.cpp, its own binary: it replaces operator new).
add_executable(control_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/control_test.cpp)
target_link_libraries(control_tests PRIVATE dyadic::control dyadic::control_baseline dyadic::sim GTest::gtest_main)
target_compile_definitions(control_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(control_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)

add_executable(control_alloc_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/control_alloc_test.cpp)
target_link_libraries(control_alloc_tests PRIVATE dyadic::control dyadic::sim GTest::gtest_main)
target_compile_definitions(control_alloc_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(control_alloc_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)

# The report script (python/report_cartpole.py) on synthetic results.
add_test(NAME control.report_cartpole_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_report_cartpole.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The cart-pole weight search (python/cartpole_search.py): the same seed gives the same output.
add_test(NAME control.cartpole_search_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_cartpole_search.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(control.cartpole_search_script PROPERTIES ENVIRONMENT "DYADIC_EXE=$<TARGET_FILE:dyadic>")

# The biped grid script (python/biped_grid.py): its random held-out conditions and interval.
add_test(NAME control.biped_grid_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_biped_grid.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The model-error and noise script (python/biped_model_error.py): the scaled robot and its scenario.
add_test(NAME control.biped_model_error_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_biped_model_error.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(control.biped_model_error_script PROPERTIES ENVIRONMENT "DYADIC_EXE=$<TARGET_FILE:dyadic>")

# The push script (python/biped_push.py): impulses and force pulses as the plant applies them.
add_test(NAME control.biped_push_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_biped_push.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(control.biped_push_script PROPERTIES ENVIRONMENT "DYADIC_EXE=$<TARGET_FILE:dyadic>")

# The biped report script (python/report_biped.py) on synthetic results.
add_test(NAME control.report_biped_script
         COMMAND /usr/bin/python3 -m unittest ${CMAKE_CURRENT_SOURCE_DIR}/python/test_report_biped.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# `dyadic controller show`, `dyadic report cartpole`, `dyadic report biped` (subprocess).
add_executable(control_cli_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/control_cli_test.cpp)
target_link_libraries(control_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(control_cli_tests PRIVATE DYADIC_EXE="$<TARGET_FILE:dyadic>"
  DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  DYADIC_TEST_BUILD_TYPE="${CMAKE_BUILD_TYPE}$<$<BOOL:${DYADIC_SANITIZE}>:+sanitize>")  # what report.json must record
add_dependencies(control_cli_tests dyadic)
gtest_discover_tests(control_cli_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)

# The biped controller of section 6.2.2 (biped_test.cpp).
add_executable(biped_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/biped_test.cpp)
target_link_libraries(biped_tests PRIVATE dyadic::control dyadic::sim GTest::gtest_main)
target_compile_definitions(biped_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(biped_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)

# The minimum-time bang-bang swing-up of the cart-pole (cartpole_min_time_test.cpp). One ctest for
# the whole binary: its tests share the two solves (about 11 s in Release), which per-test
# processes would repeat six times.
add_executable(cartpole_min_time_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/cartpole_min_time_test.cpp)
target_link_libraries(cartpole_min_time_tests PRIVATE dyadic::control dyadic::sim dyadic::sim_native Eigen3::Eigen GTest::gtest_main)
target_compile_definitions(cartpole_min_time_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_test(NAME control.CartPoleMinTime COMMAND cartpole_min_time_tests)

# The biped over steps and slopes (scenario `ground:`; terrain_test.cpp).
add_executable(terrain_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/terrain_test.cpp)
target_link_libraries(terrain_tests PRIVATE dyadic::control dyadic::sim GTest::gtest_main)
target_compile_definitions(terrain_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(terrain_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)

# The SIMBICON baseline for the biped (simbicon_test.cpp).
add_executable(simbicon_tests ${CMAKE_CURRENT_SOURCE_DIR}/control/simbicon_test.cpp)
target_link_libraries(simbicon_tests PRIVATE dyadic::control dyadic::sim GTest::gtest_main)
target_compile_definitions(simbicon_tests PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(simbicon_tests TEST_PREFIX "control." DISCOVERY_TIMEOUT 60)
