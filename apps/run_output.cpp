#include "run_output.hpp"

#include <unistd.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#ifndef DYADIC_PYTHON_DIR
#define DYADIC_PYTHON_DIR "python"
#endif

namespace dyadic::app {

namespace fs = std::filesystem;
constexpr const char* kPython = "/usr/bin/python3";

void run_python(const std::string& name, const std::string& dir, const std::string& what) {
  const std::string script = std::string(DYADIC_PYTHON_DIR) + "/" + name;
  if (::access(kPython, X_OK) != 0)
    throw std::runtime_error(fmt::format("{} needs {} with numpy and matplotlib, which is not installed; the "
                                         "CSV files are in {}", what, kPython, dir));
  if (!fs::exists(script)) throw std::runtime_error(fmt::format("{}: the script {} is missing", what, script));
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(what + ": cannot start python3 (fork failed)");
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(kPython), const_cast<char*>(script.c_str()),
                               const_cast<char*>(dir.c_str()), nullptr};
    ::execv(kPython, argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) throw std::runtime_error(what + ": lost python3 (waitpid failed)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("{}: {} failed (exit status {}); the CSV files are in {}", what, script,
                                         WIFEXITED(status) ? WEXITSTATUS(status) : -1, dir));
}

void print_or_write_json(const nlohmann::json& j, const std::string& out) {
  if (out.empty()) {
    fmt::print("{}\n", j.dump(1));
    return;
  }
  std::ofstream f = open_for_writing(out);
  f << j.dump(1) << "\n";
  close_written(f, out);
}

}  // namespace dyadic::app
