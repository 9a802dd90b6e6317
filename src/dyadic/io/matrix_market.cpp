#include "dyadic/io/matrix_market.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>
#include <system_error>

namespace dyadic::io {

namespace {

std::string location_message(const std::string& file, int line, const std::string& message) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(message);
  return out;
}

}  // namespace

FormatError::FormatError(std::string file, int line, std::string message)
    : std::runtime_error(location_message(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

namespace {

constexpr std::string_view kBanner = "%%MatrixMarket";

// Whitespace-separated fields of a line.
std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (true) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i == s.size()) return out;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A line is skipped if blank or if its first non-blank character is one of `comment`.
bool skippable(std::string_view line, std::string_view comment) {
  auto it = std::find_if(line.begin(), line.end(), [](char c) { return !std::isspace(static_cast<unsigned char>(c)); });
  return it == line.end() || comment.find(*it) != std::string_view::npos;
}

// Reads lines, counting them, without the '\r' of CRLF files.
class LineReader {
 public:
  LineReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}
  bool next(std::string& line) {
    if (!std::getline(in_, line)) {
      if (in_.bad()) fail(0, "read error");
      return false;
    }
    ++line_no_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  /// Next line that is neither blank nor starts with one of `comment`.
  bool next_content(std::string& line, std::string_view comment) {
    while (next(line))
      if (!skippable(line, comment)) return true;
    return false;
  }
  int line_no() const { return line_no_; }
  [[noreturn]] void fail(int line, const std::string& message) const { throw FormatError(name_, line, message); }
  [[noreturn]] void fail(const std::string& message) const { fail(line_no_, message); }

 private:
  std::istream& in_;
  std::string name_;
  int line_no_ = 0;
};

std::string in_quotes(std::string_view s) {
  std::string out;  // appended piecewise: "'" + s + "'" trips GCC 12's false -Wrestrict (PR 105329)
  out.reserve(s.size() + 2);
  out.append(1, '\'').append(s).append(1, '\'');
  return out;
}

// Non-negative integer (sizes) or any integer (entry indices, integer values).
long long parse_integer(const LineReader& r, std::string_view tok) {
  std::string_view t = tok;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  long long v = 0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) r.fail("integer out of range: " + in_quotes(tok));
  if (ec != std::errc() || ptr != t.data() + t.size()) r.fail("not an integer: " + in_quotes(tok));
  return v;
}

double parse_real(const LineReader& r, std::string_view tok) {
  std::string_view t = tok;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // from_chars takes no '+'
  double v = 0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) r.fail("number out of range: " + in_quotes(tok));
  if (ec != std::errc() || ptr != t.data() + t.size()) r.fail("not a number: " + in_quotes(tok));
  if (!std::isfinite(v)) r.fail("value is not finite: " + in_quotes(tok));
  return v;
}

double parse_value(const LineReader& r, std::string_view tok, bool integer) {
  return integer ? static_cast<double>(parse_integer(r, tok)) : parse_real(r, tok);
}

int parse_size(const LineReader& r, std::string_view tok) {
  const long long v = parse_integer(r, tok);
  if (v < 0) r.fail("negative size: " + in_quotes(tok));
  if (v > 2147483647LL) r.fail("size too large: " + in_quotes(tok));
  return static_cast<int>(v);
}

struct Header {
  std::string format, field;
};

// Checks the banner line `%%MatrixMarket matrix <format> <field> general`.
Header read_header(LineReader& r, const std::string& first_line) {
  auto tok = split(first_line);
  if (tok.empty() || tok[0] != kBanner)
    r.fail(1, "not a Matrix Market file (missing %%MatrixMarket header)");
  if (tok.size() != 5)
    r.fail(1, "malformed %%MatrixMarket header: expected '%%MatrixMarket matrix <format> <field> <symmetry>'");
  if (lower(tok[1]) != "matrix") r.fail(1, "unsupported object " + in_quotes(tok[1]) + " (expected 'matrix')");
  Header h{lower(tok[2]), lower(tok[3])};
  if (h.format != "coordinate" && h.format != "array")
    r.fail(1, "unknown format " + in_quotes(tok[2]) + " (expected 'coordinate' or 'array')");
  if (h.field != "real" && h.field != "integer" && h.field != "pattern")
    r.fail(1, "unsupported field " + in_quotes(tok[3]) + " (expected real, integer or pattern)");
  if (lower(tok[4]) != "general")
    r.fail(1, "unsupported symmetry " + in_quotes(tok[4]) + " (only 'general' is read)");
  return h;
}

std::ifstream open_for_reading(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FormatError(path, 0, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path, 0, "cannot open file");
  return in;
}

Vector read_array_body(LineReader& r, const Header& h) {
  if (h.format != "array") r.fail(1, "expected a vector (Matrix Market 'array' format), found format " + in_quotes(h.format));
  if (h.field == "pattern") r.fail(1, "a 'pattern' array has no values");
  std::string line;
  if (!r.next_content(line, "%")) r.fail("missing size line 'rows columns'");
  auto tok = split(line);
  if (tok.size() != 2) r.fail("size line must be 'rows columns', found " + in_quotes(line));
  const int m = parse_size(r, tok[0]), n = parse_size(r, tok[1]);
  if (n != 1) r.fail("expected an m x 1 array, found " + std::to_string(m) + " x " + std::to_string(n));
  Vector v;
  v.value.reserve(std::min(m, 1 << 20));
  v.line.reserve(std::min(m, 1 << 20));
  const bool integer = h.field == "integer";
  while (r.next_content(line, "%")) {
    tok = split(line);
    if (static_cast<int>(v.value.size()) == m) r.fail("expected " + std::to_string(m) + " entries, found more");
    if (tok.size() != 1) r.fail("expected one value per line, found " + in_quotes(line));
    v.value.push_back(parse_value(r, tok[0], integer));
    v.line.push_back(r.line_no());
  }
  if (static_cast<int>(v.value.size()) != m)
    r.fail("expected " + std::to_string(m) + " entries, found " + std::to_string(v.value.size()));
  return v;
}

Vector read_plain_body(LineReader& r, std::string line, bool have_line) {
  Vector v;
  while (have_line || r.next(line)) {
    have_line = false;
    if (skippable(line, "#%")) continue;
    auto tok = split(line);
    if (tok.size() != 1) r.fail("expected one number per line, found " + in_quotes(line));
    v.value.push_back(parse_real(r, tok[0]));
    v.line.push_back(r.line_no());
  }
  return v;
}

void check_written(std::ostream& out, const std::string& path) {
  out.flush();
  if (!out) throw FormatError(path, 0, "cannot write file");
}

// 17 significant digits, shortest of fixed/scientific (printf %.17g).
void put_real(std::ostream& out, double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  out.write(buf, res.ptr - buf);
}

}  // namespace

CoordinateMatrix read_matrix(std::istream& in, const std::string& name) {
  LineReader r(in, name);
  std::string line;
  if (!r.next(line)) r.fail(1, "empty file: not a Matrix Market file (missing %%MatrixMarket header)");
  const Header h = read_header(r, line);
  if (h.format != "coordinate")
    r.fail(1, "expected a sparse matrix (Matrix Market 'coordinate' format), found format " + in_quotes(h.format));
  if (!r.next_content(line, "%")) r.fail("missing size line 'rows columns entries'");
  auto tok = split(line);
  if (tok.size() != 3) r.fail("size line must be 'rows columns entries', found " + in_quotes(line));
  CoordinateMatrix a;
  a.rows = parse_size(r, tok[0]);
  a.cols = parse_size(r, tok[1]);
  const int nnz = parse_size(r, tok[2]);
  const size_t reserve = static_cast<size_t>(std::min(nnz, 1 << 20));
  a.row.reserve(reserve), a.col.reserve(reserve), a.value.reserve(reserve), a.line.reserve(reserve);
  const bool pattern = h.field == "pattern", integer = h.field == "integer";
  const size_t fields = pattern ? 2 : 3;
  while (r.next_content(line, "%")) {
    if (static_cast<int>(a.row.size()) == nnz) r.fail("expected " + std::to_string(nnz) + " entries, found more");
    tok = split(line);
    if (tok.size() != fields)
      r.fail(std::string(pattern ? "expected 'row column'" : "expected 'row column value'") + ", found " + in_quotes(line));
    const long long i = parse_integer(r, tok[0]), j = parse_integer(r, tok[1]);
    if (i < 1 || i > a.rows || j < 1 || j > a.cols)
      r.fail("entry (" + std::to_string(i) + ", " + std::to_string(j) + ") outside the " + std::to_string(a.rows) +
             " x " + std::to_string(a.cols) + " matrix");
    a.row.push_back(static_cast<int>(i - 1));
    a.col.push_back(static_cast<int>(j - 1));
    a.value.push_back(pattern ? 1.0 : parse_value(r, tok[2], integer));
    a.line.push_back(r.line_no());
  }
  if (static_cast<int>(a.row.size()) != nnz)
    r.fail("expected " + std::to_string(nnz) + " entries, found " + std::to_string(a.row.size()));
  return a;
}

CoordinateMatrix read_matrix(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_matrix(in, path);
}

Vector read_vector(std::istream& in, const std::string& name) {
  LineReader r(in, name);
  std::string line;
  if (!r.next(line)) return {};
  if (std::string_view(line).substr(0, kBanner.size()) == kBanner) return read_array_body(r, read_header(r, line));
  return read_plain_body(r, std::move(line), true);
}

Vector read_vector(const std::string& path) {
  std::ifstream in = open_for_reading(path);
  return read_vector(in, path);
}

void write_matrix(std::ostream& out, const CoordinateMatrix& a) {
  out << kBanner << " matrix coordinate real general\n";
  out << a.rows << ' ' << a.cols << ' ' << a.row.size() << '\n';
  for (size_t k = 0; k < a.row.size(); ++k) {
    out << a.row[k] + 1 << ' ' << a.col[k] + 1 << ' ';
    put_real(out, a.value[k]);
    out << '\n';
  }
}

void write_matrix(const std::string& path, const CoordinateMatrix& a) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FormatError(path, 0, "cannot open file for writing");
  write_matrix(out, a);
  check_written(out, path);
}

void write_vector(std::ostream& out, std::span<const double> x) {
  out << kBanner << " matrix array real general\n";
  out << x.size() << " 1\n";
  for (double v : x) {
    put_real(out, v);
    out << '\n';
  }
}

void write_vector(const std::string& path, std::span<const double> x) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FormatError(path, 0, "cannot open file for writing");
  write_vector(out, x);
  check_written(out, path);
}

}  // namespace dyadic::io
