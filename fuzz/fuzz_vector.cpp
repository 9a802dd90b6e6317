// libFuzzer harness of the vector reader (io::read_vector on a stream: Matrix Market array or
// plain text). A FormatError naming the file is the expected outcome of bad input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const std::string file = "fuzz.txt";
  try {
    const dyadic::io::Vector v = dyadic::io::read_vector(in, file);
    // The reader promises finite values, each with the line it came from.
    if (v.line.size() != v.value.size()) __builtin_trap();
    for (double x : v.value)
      if (!std::isfinite(x)) __builtin_trap();
  } catch (const dyadic::io::FormatError& e) {
    dyadic::fuzz::check(e, file);
  }
  return 0;
}
