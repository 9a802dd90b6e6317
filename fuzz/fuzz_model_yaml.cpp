// libFuzzer harness of the model file loader (model::load_model_string, the body of
// load_model_file). A ModelError with a complete message is the expected outcome of bad input; a
// model that loads must keep the promises of model.hpp.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    dyadic::fuzz::check(dyadic::model::load_model_string(text, "fuzz.yaml"));
  } catch (const dyadic::model::ModelError& e) {
    dyadic::fuzz::check(e);
  }
  return 0;
}
