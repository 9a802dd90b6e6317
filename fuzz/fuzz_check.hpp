// What the harnesses check of an error the readers throw: the readers promise a clear message
// (file, line, what is wrong), so an error that says less is a bug as much as a crash is.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dyadic/io/matrix_market.hpp"
#include "dyadic/model/load_model.hpp"

namespace dyadic::fuzz {

/// Reports a broken promise and aborts, which libFuzzer records as a crash with its input.
[[noreturn]] inline void bug(std::string_view what, const std::exception& e) {
  std::fprintf(stderr, "==fuzz== %.*s: %s\n", static_cast<int>(what.size()), what.data(), e.what());
  std::abort();
}

/// A ModelError (model and scenario files): FILE:LINE: FIELD: MESSAGE on one line. An "internal
/// error" is how the loaders wrap an unexpected std::exception (yaml_fields.cpp): a bug.
inline void check(const model::ModelError& e) {
  const std::string_view what = e.what();
  if (e.file().empty() || e.line() < 1 || e.field().empty() || e.message().empty()) bug("incomplete error", e);
  if (what.find('\n') != std::string_view::npos) bug("error of more than one line", e);
  if (e.message().starts_with("internal error")) bug("unexpected exception inside the loader", e);
}

/// A FormatError (Matrix Market and vector files): the file named, a message. Line 0 is allowed
/// only for errors of the stream as a whole.
inline void check(const io::FormatError& e, const std::string& file) {
  if (e.file() != file || e.line() < 0 || e.message().empty()) bug("incomplete error", e);
}

}  // namespace dyadic::fuzz
