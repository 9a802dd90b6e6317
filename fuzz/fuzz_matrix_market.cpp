// libFuzzer harness of the Matrix Market coordinate reader (io::read_matrix on a stream, the body
// of the file version). A FormatError naming the file is the expected outcome of bad input.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const std::string file = "fuzz.mtx";
  try {
    const dyadic::io::CoordinateMatrix a = dyadic::io::read_matrix(in, file);
    // What callers rely on: one row, column, value and line per entry, indices inside the size.
    const size_t n = a.row.size();
    if (a.col.size() != n || a.value.size() != n || a.line.size() != n) __builtin_trap();
    for (size_t k = 0; k < n; ++k)
      if (a.row[k] < 0 || a.row[k] >= a.rows || a.col[k] < 0 || a.col[k] >= a.cols) __builtin_trap();
  } catch (const dyadic::io::FormatError& e) {
    dyadic::fuzz::check(e, file);
  }
  return 0;
}
