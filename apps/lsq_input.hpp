// Loading a least-squares problem (A, b, w1, zd, w0) from files: the one place where the `dyadic`
// commands turn file names into an lsq::Pattern and lsq::ProblemData, and where every error
// message is tied to the file (and line) it comes from.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "dyadic/lsq/problem.hpp"

namespace dyadic::app {

/// Input file names; empty = not given (the documented default is used).
struct InputFiles {
  std::string a;   ///< A: Matrix Market coordinate, m x n (required)
  std::string b;   ///< b: m entries (default 0)
  std::string w1;  ///< diagonal of D1: m entries >= 0 (default 1)
  std::string zd;  ///< z_d: n entries (default 0)
  std::string w0;  ///< diagonal of D0: n entries >= 0 (default 0)
};

/// Which of the optional vectors a command takes.
struct InputOptions {
  bool weights = true;  ///< --w1 and --w0
};

/// Registers --A, --b, --zd and (if options.weights) --w1, --w0 on a subcommand.
void add_input_options(CLI::App& cmd, InputFiles& files, InputOptions options = {});

/// A problem read from files. Structure of b and z_d: entries exactly 0 are structural zeros;
/// every entry listed in A's file is in the pattern (repeated entries are summed).
struct LoadedProblem {
  lsq::Pattern pattern;
  lsq::ProblemData data;  ///< a in pattern (CSR) order, b and w1 (m), zd and w0 (n)
};

/// A problem with the input that names the file (and line) at fault; what() is the whole message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates the problem. Throws io::FormatError (malformed or unreadable file) or
/// InputError (sizes that do not fit A, negative weights, non-finite values).
LoadedProblem load_problem(const InputFiles& files);

}  // namespace dyadic::app
