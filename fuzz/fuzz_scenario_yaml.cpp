// libFuzzer harness of the scenario loader with the controller types of dyadic::control (as
// `dyadic simulate` loads it). Model paths resolve against examples/cartpole/cases, so a scenario
// naming ../cartpole.yaml (the seeds do) is read past its model into the rest of the file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dyadic/control/scenario_controllers.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dyadic::sim::Scenario s = dyadic::control::load_scenario_string(text, "fuzz_scenario.yaml", DYADIC_FUZZ_SCENARIO_BASE);
    dyadic::fuzz::check(s.model);
    dyadic::fuzz::check(s.controller_model());
  } catch (const dyadic::model::ModelError& e) {
    dyadic::fuzz::check(e);
  }
  return 0;
}
