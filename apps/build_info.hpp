// What built this program: the dyadic version, the git commit and the build type, recorded in
// every result file (summary.json, report.json) and printed by `dyadic --version`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace dyadic::app {

const char* build_commit();  ///< generated (cmake/build_commit.cmake)
/// {"version", "commit", "build_type"}; build_type is CMAKE_BUILD_TYPE, "+sanitize" with ASan/UBSan.
nlohmann::ordered_json build_info();
std::string version_line();  ///< "dyadic 0.1.0 (commit ..., Release)"

}  // namespace dyadic::app
