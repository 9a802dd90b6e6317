// Output helpers shared by the commands that write run results (simulate, report): files opened
// and checked, and the Python plot scripts run with Debian's /usr/bin/python3.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace dyadic::app {

std::ofstream open_for_writing(const std::filesystem::path& p);
void close_written(std::ofstream& out, const std::filesystem::path& p);
/// Runs python/<script> DIR with /usr/bin/python3 (no shell). `what` names the caller in errors
/// ("--plot"). Throws std::runtime_error if python3 or the script is missing or the script fails.
void run_python(const std::string& script, const std::string& dir, const std::string& what);

}  // namespace dyadic::app
