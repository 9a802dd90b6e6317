// The model file loader (format: docs/model-format.md).
//
// A YAML model file is read, validated and compiled into the frozen Model of model.hpp: ground as
// bodies[0], rotational dofs before translational ones in (hinge, link, k) order, pin limits as
// sin(phi/2) bounds, link spinors numbered over pin and ball links. Every problem (YAML syntax,
// unknown or missing keys, wrong types, non-finite numbers, bad physics, bad structure) is a
// ModelError whose what() is one line "FILE:LINE: FIELD: what is wrong".
#pragma once

#include <stdexcept>
#include <string>

#include "dyadic/model/model.hpp"

namespace dyadic::model {

/// A model file is invalid. what() = "FILE:LINE: FIELD: MESSAGE" (one line, LINE 1-based;
/// FIELD a path into the file such as "hinges[2].links[0].rotation", or "yaml" for syntax errors,
/// "file" for unreadable files, "model" for the document as a whole).
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, int line, std::string field, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

/// Reads and compiles the model file at `path`; `path` is the FILE of error messages.
Model load_model_file(const std::string& path);

/// Compiles a model given as YAML text; `filename` is the FILE of error messages.
Model load_model_string(const std::string& yaml, const std::string& filename = "<string>");

}  // namespace dyadic::model
