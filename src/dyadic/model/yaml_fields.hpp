// What the YAML loaders share (the model file loader, load_model.cpp, and the simulator's scenario
// loader, sim/scenario.cpp): a document node with its path and line, maps whose keys are checked,
// typed readers (strings, names, numbers with small expressions such as -pi/72, booleans, lists,
// [lower, upper] limits), and reading and parsing one YAML document. Every problem is thrown as
// ModelError("FILE", LINE, "FIELD", "what is wrong") (load_model.hpp).
//
// Internal to the loaders (it exposes yaml-cpp types); users call load_model_file or load_scenario.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dyadic::model::yaml {

/// A node of the document with its path ("hinges[2].links[0]") and the 1-based line to report.
struct Field {
  YAML::Node node;
  std::string path;
  int line = 1;
};

/// The 1-based line of a node, or `fallback` if yaml-cpp has none.
int line_of(const YAML::Node& n, int fallback);
/// The 1-based line of a mark (1 if it has none).
int mark_line(const YAML::Mark& m);

/// A user-written string for a message: quoted, control characters escaped, long text cut.
std::string quote(std::string_view s);
/// "a, b, c".
std::string join(const std::vector<std::string>& items);
/// " (did you mean 'x'?)" for a candidate that `word` begins (3+ characters) or, else, the closest
/// one within edit distance 2 (1 for words of up to 3 characters); "" if there is none.
std::string suggestion(std::string_view word, const std::vector<std::string>& candidates);
/// "a list", "a map", "a scalar" or "nothing".
const char* type_name(const YAML::Node& n);

/// [lower, upper] as written; a null side is "no bound".
struct Limits {
  std::optional<double> lower, upper;
};

/// Typed readers of one file. `document` names the whole document in messages ("model",
/// "scenario"): it is the FIELD of errors at the top level.
class Reader {
 public:
  explicit Reader(std::string file, std::string document = "model")
      : file_(std::move(file)), document_(std::move(document)) {}

  const std::string& file() const { return file_; }
  const std::string& document() const { return document_; }

  [[noreturn]] void fail(int line, const std::string& field, const std::string& message) const;
  /// At f's line, FIELD f's path (or the document's name at the top level).
  [[noreturn]] void fail(const Field& f, const std::string& message) const;

  /// A scalar as written.
  std::string text(const Field& f) const;
  /// A name: starts with a letter or '_', then letters, digits, '_', '-', '.'.
  std::string name(const Field& f) const;
  /// A finite number: a decimal, or an expression of numbers and `pi` with + - * / ( ).
  /// Quoted strings, .inf/.nan and values out of the range of double are errors.
  double number(const Field& f) const;
  double nonnegative(const Field& f) const;
  double positive(const Field& f) const;
  /// A number in [0, 1]; `what` says what it is a fraction of (in the message, e.g. "a share of
  /// the foot's load").
  double fraction(const Field& f, const std::string& what) const;
  /// true/True/TRUE or false/False/FALSE (unquoted).
  bool boolean(const Field& f) const;
  /// The items of a list, with paths "path[i]".
  std::vector<Field> list(const Field& f) const;
  /// [lower, upper], either may be null (~); lower <= upper.
  Limits limits(const Field& f) const;

 private:
  std::string file_, document_;
};

/// The keys of one YAML map, checked against the keys it may have: an unknown key (with a
/// suggestion), a duplicate key, a key that is not a scalar and a key without a value are errors.
class Map {
 public:
  /// `what` names the map in messages ("a body"); `key_kind` what its keys are ("key"; "dof" for a
  /// map keyed by dof names): "unknown dof (did you mean 'phi'?); the model has: x, phi".
  Map(const Reader& reader, const Field& f, const std::string& what, const std::vector<std::string>& allowed,
      const std::string& key_kind = "key");

  std::optional<Field> optional(const std::string& key) const;
  /// The value of `key`; missing: an error at the map's line, FIELD "path.key".
  Field required(const std::string& key) const;
  const Field& field() const { return f_; }
  /// The keys in file order.
  std::vector<std::string> keys() const;

 private:
  struct Entry {
    std::string key;
    Field value;
  };
  const Reader& reader_;
  Field f_;
  std::vector<Entry> entries_;
};

/// Parses `text` as exactly one YAML document (syntax errors: FIELD "yaml"; several documents:
/// FIELD `document`, "a <document> file holds one YAML document, found more"). An empty text gives
/// a null node.
YAML::Node parse_document(const std::string& text, const std::string& filename, const std::string& document);

/// The contents of the file at `path` (FIELD "file": "no such file", "not a regular file", ...).
std::string read_file(const std::string& path);

/// Runs `read()` (which builds the result from the parsed document) with the loaders' error
/// policy: ModelError and std::bad_alloc pass, a yaml-cpp exception becomes FIELD "yaml" at its
/// line, anything else "internal error" at line 1, FIELD `document`.
///
/// rethrow_as_model_error does the mapping for the exception being handled (call it in a catch).
[[noreturn]] void rethrow_as_model_error(const std::string& filename, const std::string& document);

template <class Read>
auto with_errors(const std::string& filename, const std::string& document, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (...) {
    rethrow_as_model_error(filename, document);
  }
}

}  // namespace dyadic::model::yaml
