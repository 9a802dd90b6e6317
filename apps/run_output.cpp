#include "run_output.hpp"

#include <unistd.h>
#include <sys/wait.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#ifndef DYADIC_PYTHON_DIR
#define DYADIC_PYTHON_DIR "python"
#endif

namespace dyadic::app {

namespace fs = std::filesystem;
constexpr const char* kPython = "/usr/bin/python3";

std::ofstream open_for_writing(const fs::path& p) {
  std::ofstream out(p, std::ios::binary);
  if (!out) throw std::runtime_error(p.string() + ": cannot open for writing");
  return out;
}

void close_written(std::ofstream& out, const fs::path& p) {
  out.flush();
  if (!out) throw std::runtime_error(p.string() + ": write failed");
}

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

}  // namespace dyadic::app
