# libFuzzer harnesses, one per input reader (docs/reliability.md; run them with scripts/fuzz.sh).
# Built only with -DDYADIC_FUZZ=ON, where every library is instrumented (top-level CMakeLists.txt).
# `cmake --build BUILD --target fuzz` builds just these and what they link.
add_custom_target(fuzz)

function(dyadic_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz ${name})
endfunction()

dyadic_fuzzer(fuzz_model_yaml dyadic::model)
dyadic_fuzzer(fuzz_scenario_yaml dyadic::control)
# The scenario's model paths resolve here, so the seeds' `model: ../cartpole.yaml` loads the
# cart-pole and the fuzzer gets past the model into the rest of the file.
target_compile_definitions(fuzz_scenario_yaml PRIVATE
  DYADIC_FUZZ_SCENARIO_BASE="${PROJECT_SOURCE_DIR}/examples/cartpole/cases")
dyadic_fuzzer(fuzz_matrix_market dyadic::io)
dyadic_fuzzer(fuzz_vector dyadic::io)
