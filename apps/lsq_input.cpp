#include "lsq_input.hpp"

#include <charconv>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "dyadic/io/matrix_market.hpp"

namespace dyadic::app {

void add_input_options(CLI::App& cmd, InputFiles& files, InputOptions options) {
  cmd.add_option("--A", files.a, "A (m x n): Matrix Market coordinate file (real, integer or pattern; general)")
      ->required()
      ->type_name("FILE");
  cmd.add_option("--b", files.b, "b (m): vector file; default 0. Entries exactly 0 are structural zeros")
      ->type_name("FILE");
  if (options.weights)
    cmd.add_option("--w1", files.w1, "diagonal of D1 (m), weights >= 0: vector file; default 1")->type_name("FILE");
  cmd.add_option("--zd", files.zd, "z_d (n): vector file; default 0. Entries exactly 0 are structural zeros")
      ->type_name("FILE");
  if (options.weights)
    cmd.add_option("--w0", files.w0, "diagonal of D0 (n), weights >= 0: vector file; default 0")->type_name("FILE");
}

namespace {

// One vector of the problem: its name in lsq::validate()'s messages, its file, and the file line of
// each entry (empty when the vector is the default).
struct VectorInput {
  std::string name, file;
  std::vector<double> value;
  std::vector<int> line;
};

VectorInput load_vector(const char* name, const std::string& file, int size, const char* dimension,
                        const std::string& a_file, double fallback) {
  VectorInput v{name, file, {}, {}};
  if (file.empty()) {
    v.value.assign(size, fallback);
    return v;
  }
  io::Vector x = io::read_vector(file);
  if (static_cast<int>(x.value.size()) != size)
    throw InputError(file + ": " + name + " has " + std::to_string(x.value.size()) + " entries, but A (" + a_file +
                     ") has " + std::to_string(size) + " " + dimension);
  v.value = std::move(x.value);
  v.line = std::move(x.line);
  return v;
}

std::vector<char> nonzero(const std::vector<double>& x) {
  std::vector<char> nz(x.size());
  for (size_t k = 0; k < x.size(); ++k) nz[k] = x[k] != 0.0;
  return nz;
}

// Turns a message of lsq::validate() ("<name> entry <k> is ...", or "<name> has ...") into one that
// names the file and, for an entry, its line.
std::string locate(const std::string& message, const std::vector<const VectorInput*>& inputs) {
  const std::string_view msg = message;
  const std::string_view name = msg.substr(0, msg.find(' '));
  for (const VectorInput* in : inputs) {
    if (in->name != name) continue;
    const std::string file = in->file.empty() ? "(default " + in->name + ")" : in->file;
    constexpr std::string_view kEntry = " entry ";
    if (msg.substr(name.size(), kEntry.size()) == kEntry) {
      const std::string_view rest = msg.substr(name.size() + kEntry.size());
      size_t k = 0;
      auto [ptr, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), k);
      (void)ptr;
      if (ec == std::errc() && k >= 1 && k <= in->line.size() && in->line[k - 1] > 0)
        return file + ":" + std::to_string(in->line[k - 1]) + ": " + message;
    }
    return file + ": " + message;
  }
  return message;
}

}  // namespace

LoadedProblem load_problem(const InputFiles& files) {
  const io::CoordinateMatrix a = io::read_matrix(files.a);
  const int m = a.rows, n = a.cols;
  VectorInput b = load_vector("b", files.b, m, "rows", files.a, 0.0);
  VectorInput w1 = load_vector("w1", files.w1, m, "rows", files.a, 1.0);
  VectorInput zd = load_vector("zd", files.zd, n, "columns", files.a, 0.0);
  VectorInput w0 = load_vector("w0", files.w0, n, "columns", files.a, 0.0);

  LoadedProblem p;
  try {
    p.pattern = lsq::Pattern::from_coordinates(m, n, a.row, a.col, nonzero(b.value), nonzero(zd.value));
  } catch (const std::invalid_argument& e) {
    throw InputError(files.a + ": " + e.what());
  }
  // Values of A in pattern order; a repeated (i, j) adds up. Remember a line for every entry.
  VectorInput av{"A", files.a, std::vector<double>(p.pattern.nnz(), 0.0), std::vector<int>(p.pattern.nnz(), 0)};
  for (size_t k = 0; k < a.row.size(); ++k) {
    const int e = p.pattern.find(a.row[k], a.col[k]);
    av.value[e] += a.value[k];
    if (av.line[e] == 0) av.line[e] = a.line.empty() ? 0 : a.line[k];
  }
  p.data.a = std::move(av.value);
  p.data.b = b.value;
  p.data.d1 = w1.value;
  p.data.zd = zd.value;
  p.data.d0 = w0.value;
  const std::string problem = lsq::validate(p.pattern, p.data.view());
  if (!problem.empty()) throw InputError(locate(problem, {&av, &b, &w1, &zd, &w0}));
  return p;
}

}  // namespace dyadic::app
