// Matrix Market files (https://math.nist.gov/MatrixMarket/formats.html) and plain-text vectors: the
// file formats of the `dyadic` command line at the edge of the library. Nothing in dyadic::lsq
// uses this; it only turns files into the arrays lsq::Pattern::from_coordinates and
// lsq::ProblemData take, and back.
//
// Read:
//   * a matrix: `%%MatrixMarket matrix coordinate {real|integer|pattern} general`, `%` comment
//     lines, a size line `rows columns entries`, then one entry `i j [value]` per line (1-based).
//     Pattern entries have the value 1. Every entry listed is kept, also an explicit 0 and also a
//     repeated (i, j) (in file order; the caller decides what duplicates mean).
//   * a vector: either `%%MatrixMarket matrix array {real|integer} general` of size m x 1 (one value
//     per line), or plain text: one number per line, blank lines and lines whose first non-blank
//     character is `#` or `%` ignored.
// Numbers are parsed by std::from_chars; NaN and infinite values are rejected.
// Write: coordinate real general matrices and array real general vectors, 17 significant digits
// (enough to read back every double exactly).
//
// Every error is a FormatError naming the file and, where there is one, the line:
//   `A.mtx:7: entry (12, 3) outside the 10 x 10 matrix`.
#pragma once

#include <iosfwd>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dyadic::io {

/// A malformed, unreadable or unwritable file. what() is `file:line: message`, or `file: message`
/// when the problem is not on one line (line() == 0).
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string file, int line, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 = the file as a whole
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// A sparse matrix as coordinate lists. Indices are 0-based; row, col, value and line have one
/// element per entry, in file order.
struct CoordinateMatrix {
  int rows = 0, cols = 0;
  std::vector<int> row, col;
  std::vector<double> value;
  std::vector<int> line;  ///< line of the file each entry was read from (empty when not read from a file)
};

/// A dense vector; line[k] is the line value[k] was read from.
struct Vector {
  std::vector<double> value;
  std::vector<int> line;
};

/// Reads a coordinate Matrix Market file. `name` is the file name used in error messages.
CoordinateMatrix read_matrix(const std::string& path);
CoordinateMatrix read_matrix(std::istream& in, const std::string& name);

/// Reads a vector: Matrix Market array (m x 1) if the first line is a %%MatrixMarket header, else
/// plain text, one number per line.
Vector read_vector(const std::string& path);
Vector read_vector(std::istream& in, const std::string& name);

/// Writes `%%MatrixMarket matrix coordinate real general` with 1-based indices. Entries are written
/// in the order given. Throws FormatError if the file cannot be written.
void write_matrix(const std::string& path, const CoordinateMatrix& a);
void write_matrix(std::ostream& out, const CoordinateMatrix& a);

/// Writes `%%MatrixMarket matrix array real general` of size x.size() x 1.
void write_vector(const std::string& path, std::span<const double> x);
void write_vector(std::ostream& out, std::span<const double> x);

}  // namespace dyadic::io
