#include "build_info.hpp"

#include <fmt/core.h>

#ifndef DYADIC_VERSION
#define DYADIC_VERSION "unknown"
#endif
#ifndef DYADIC_BUILD_TYPE
#define DYADIC_BUILD_TYPE "unknown"
#endif

namespace dyadic::app {

nlohmann::ordered_json build_info() {
  return {{"version", DYADIC_VERSION}, {"commit", build_commit()}, {"build_type", DYADIC_BUILD_TYPE}};
}

std::string version_line() { return fmt::format("dyadic {} (commit {}, {})", DYADIC_VERSION, build_commit(), DYADIC_BUILD_TYPE); }

}  // namespace dyadic::app
