# The `dyadic` command-line program: one file per subcommand, problem loading shared.
add_executable(dyadic
  main.cpp
  cmd_solve.cpp
  cmd_analyze.cpp
  cmd_model.cpp
  cmd_export.cpp
  cmd_simulate.cpp
  cmd_controller.cpp
  cmd_report.cpp
  cmd_fusion.cpp
  run_output.cpp
  lsq_input.cpp
  plan_report.cpp
  build_info.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
)
# The commit the program is built from (summary.json, report.json, --version), refreshed every build.
add_custom_target(dyadic_build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp
  COMMENT "dyadic: the git commit of this build")
add_dependencies(dyadic dyadic_build_commit)
target_link_libraries(dyadic PRIVATE dyadic::io dyadic::lsq dyadic::mechanics dyadic::model fmt::fmt nlohmann_json::nlohmann_json)
# `dyadic simulate` (cmd_simulate.cpp): the sampled-data loop; --plot runs python/plot_run.py.
target_link_libraries(dyadic PRIVATE dyadic::sim dyadic::control)
# `dyadic report`, `dyadic robustness` (cmd_report.cpp), `dyadic fusion`: the reports of dyadic::report;
# `dyadic simulate`: its run of a scenario with the run's files (dyadic/report/scenario_run.hpp).
target_link_libraries(dyadic PRIVATE dyadic::report)
target_compile_definitions(dyadic PRIVATE DYADIC_VERSION="${PROJECT_VERSION}" DYADIC_BUILD_TYPE="${CMAKE_BUILD_TYPE}$<$<BOOL:${DYADIC_SANITIZE}>:+sanitize>")
target_compile_definitions(dyadic PRIVATE DYADIC_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python" DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_link_libraries(dyadic PRIVATE dyadic::control_baseline)
if(TARGET CLI11::CLI11)
  target_link_libraries(dyadic PRIVATE CLI11::CLI11)
endif()

# The measurements of docs/baseline.md (the Åström–Furuta baseline's swing-ups, its tuning search).
if(TARGET CLI11::CLI11)
  add_executable(baseline_measurements ${PROJECT_SOURCE_DIR}/tools/baseline_measurements.cpp)
  target_link_libraries(baseline_measurements PRIVATE dyadic::control_baseline dyadic::model CLI11::CLI11 fmt::fmt)
  target_compile_definitions(baseline_measurements PRIVATE DYADIC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()
