include(GoogleTest)

# Problem generators shared with bench/ and the codegen fixtures.
add_library(dyadic_testsupport STATIC support/problems.cpp support/fixtures.cpp)
target_include_directories(dyadic_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(dyadic_testsupport PUBLIC dyadic::lsq)

add_executable(lsq_tests
  lsq/worked_examples_test.cpp
  lsq/sparse_solve_test.cpp
)
target_link_libraries(lsq_tests PRIVATE dyadic::lsq dyadic_testsupport GTest::gtest_main Eigen3::Eigen)
gtest_discover_tests(lsq_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(cli)
