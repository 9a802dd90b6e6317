include(GoogleTest)
add_executable(lsq_tests
  lsq/worked_examples_test.cpp
)
target_link_libraries(lsq_tests PRIVATE dyadic::lsq GTest::gtest_main Eigen3::Eigen)
gtest_discover_tests(lsq_tests DISCOVERY_TIMEOUT 60)
