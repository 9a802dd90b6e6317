// The Matrix Market / plain-text reader and writer: accepted dialects, exact round trips, and the
// file:line of every error.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "dyadic/io/matrix_market.hpp"

namespace dyadic::io {
namespace {

CoordinateMatrix matrix(const std::string& text) {
  std::istringstream in(text);
  return read_matrix(in, "A.mtx");
}

Vector vector(const std::string& text) {
  std::istringstream in(text);
  return read_vector(in, "v.txt");
}

// The FormatError a read throws; fails the test if none is thrown.
template <class F>
FormatError error_of(F&& read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e;
  }
  ADD_FAILURE() << "no FormatError thrown";
  return FormatError("", 0, "");
}

TEST(MatrixMarketRead, CoordinateRealWithComments) {
  const auto a = matrix(
      "%%MatrixMarket matrix coordinate real general\n"
      "% comment\n"
      "%\n"
      "3 2 4\n"
      "1 1 1.5\n"
      "3 2 -2e-3\n"
      "2 1 0\n"
      "1 2 +7\n");
  EXPECT_EQ(a.rows, 3);
  EXPECT_EQ(a.cols, 2);
  EXPECT_EQ(a.row, (std::vector<int>{0, 2, 1, 0}));
  EXPECT_EQ(a.col, (std::vector<int>{0, 1, 0, 1}));
  EXPECT_EQ(a.value, (std::vector<double>{1.5, -2e-3, 0.0, 7.0}));  // the explicit 0 is kept
  EXPECT_EQ(a.line, (std::vector<int>{5, 6, 7, 8}));
}

TEST(MatrixMarketRead, IntegerPatternCaseAndCrlf) {
  const auto a = matrix("%%MatrixMarket MATRIX Coordinate Integer GENERAL\r\n2 2 2\r\n1 1 -3\r\n2 2 4\r\n");
  EXPECT_EQ(a.value, (std::vector<double>{-3.0, 4.0}));
  const auto p = matrix("%%MatrixMarket matrix coordinate pattern general\n2 3 2\n1 3\n2 1\n\n");
  EXPECT_EQ(p.value, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(p.col, (std::vector<int>{2, 0}));
}

TEST(MatrixMarketRead, DuplicatesAreKeptInFileOrder) {
  const auto a = matrix("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n1 1 2\n");
  EXPECT_EQ(a.row.size(), 2u);
  EXPECT_EQ(a.value, (std::vector<double>{1.0, 2.0}));
}

TEST(MatrixMarketRead, EmptyMatrix) {
  const auto a = matrix("%%MatrixMarket matrix coordinate real general\n0 0 0\n");
  EXPECT_EQ(a.rows, 0);
  EXPECT_TRUE(a.row.empty());
}

struct BadMatrix {
  const char* text;
  int line;
  const char* message;
  friend void PrintTo(const BadMatrix& c, std::ostream* os) { *os << c.message; }
};

class MatrixMarketErrors : public ::testing::TestWithParam<BadMatrix> {};

TEST_P(MatrixMarketErrors, NameFileLineAndProblem) {
  const BadMatrix& c = GetParam();
  const FormatError e = error_of([&] { matrix(c.text); });
  EXPECT_EQ(e.file(), "A.mtx");
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.message(), c.message);
  EXPECT_EQ(std::string(e.what()), "A.mtx:" + std::to_string(c.line) + ": " + c.message);
}

constexpr const char* kHead = "%%MatrixMarket matrix coordinate real general\n";

INSTANTIATE_TEST_SUITE_P(
    Reader, MatrixMarketErrors,
    ::testing::Values(
        BadMatrix{"", 1, "empty file: not a Matrix Market file (missing %%MatrixMarket header)"},
        BadMatrix{"3 3 1\n1 1 1\n", 1, "not a Matrix Market file (missing %%MatrixMarket header)"},
        BadMatrix{"%%MatrixMarket matrix coordinate real\n", 1,
                  "malformed %%MatrixMarket header: expected '%%MatrixMarket matrix <format> <field> <symmetry>'"},
        BadMatrix{"%%MatrixMarket vector coordinate real general\n", 1, "unsupported object 'vector' (expected 'matrix')"},
        BadMatrix{"%%MatrixMarket matrix coordinate complex general\n", 1,
                  "unsupported field 'complex' (expected real, integer or pattern)"},
        BadMatrix{"%%MatrixMarket matrix coordinate real symmetric\n", 1,
                  "unsupported symmetry 'symmetric' (only 'general' is read)"},
        BadMatrix{"%%MatrixMarket matrix array real general\n2 1\n1\n2\n", 1,
                  "expected a sparse matrix (Matrix Market 'coordinate' format), found format 'array'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n% only comments\n", 2,
                  "missing size line 'rows columns entries'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n3 3\n", 2,
                  "size line must be 'rows columns entries', found '3 3'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n3 -3 1\n", 2, "negative size: '-3'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n3 x 1\n", 2, "not an integer: 'x'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n10 10 2\n1 1 1\n12 3 1\n", 4,
                  "entry (12, 3) outside the 10 x 10 matrix"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n10 10 1\n0 3 1\n", 3,
                  "entry (0, 3) outside the 10 x 10 matrix"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1\n2 2 1\n", 4,
                  "expected 3 entries, found 2"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1\n2 2 1\n", 4,
                  "expected 1 entries, found more"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1\n", 3,
                  "expected 'row column value', found '1 1'"},
        BadMatrix{"%%MatrixMarket matrix coordinate pattern general\n2 2 1\n1 1 5\n", 3,
                  "expected 'row column', found '1 1 5'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 abc\n", 3, "not a number: 'abc'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1.5x\n", 3, "not a number: '1.5x'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 nan\n", 3, "value is not finite: 'nan'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 -inf\n", 3, "value is not finite: '-inf'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1e999\n", 3,
                  "number out of range: '1e999'"},
        BadMatrix{"%%MatrixMarket matrix coordinate integer general\n2 2 1\n1 1 1.5\n", 3, "not an integer: '1.5'"},
        BadMatrix{"%%MatrixMarket matrix coordinate real general\n2 2 1\n1.0 1 1\n", 3, "not an integer: '1.0'"}),
    [](const ::testing::TestParamInfo<BadMatrix>& info) {
      return "line" + std::to_string(info.param.line) + "_case" + std::to_string(info.index);
    });

TEST(MatrixMarketRead, HeaderOnlyLineOne) {
  const FormatError e = error_of([] { matrix(std::string(kHead)); });
  EXPECT_EQ(e.line(), 1);
}

TEST(VectorRead, PlainTextSkipsBlankAndCommentLines) {
  const auto v = vector("# header\n1.5\n\n  % note\n-2\n   3e2  \n");
  EXPECT_EQ(v.value, (std::vector<double>{1.5, -2.0, 300.0}));
  EXPECT_EQ(v.line, (std::vector<int>{2, 5, 6}));
  EXPECT_TRUE(vector("").value.empty());
}

TEST(VectorRead, MatrixMarketArray) {
  const auto v = vector("%%MatrixMarket matrix array real general\n% c\n3 1\n1\n0\n-0.25\n");
  EXPECT_EQ(v.value, (std::vector<double>{1.0, 0.0, -0.25}));
  EXPECT_EQ(v.line, (std::vector<int>{4, 5, 6}));
  const auto i = vector("%%MatrixMarket matrix array integer general\n2 1\n4\n-5\n");
  EXPECT_EQ(i.value, (std::vector<double>{4.0, -5.0}));
}

TEST(VectorRead, Errors) {
  auto check = [](const std::string& text, int line, const std::string& message) {
    const FormatError e = error_of([&] { vector(text); });
    EXPECT_EQ(e.file(), "v.txt");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.message(), message);
  };
  check("1\n2\nabc\n", 3, "not a number: 'abc'");
  check("1\n2 3\n", 2, "expected one number per line, found '2 3'");
  check("1\nNaN\n", 2, "value is not finite: 'NaN'");
  check("inf\n", 1, "value is not finite: 'inf'");
  check("%%MatrixMarket matrix array real general\n3 2\n", 2, "expected an m x 1 array, found 3 x 2");
  check("%%MatrixMarket matrix array real general\n3 1\n1\n2\n", 4, "expected 3 entries, found 2");
  check("%%MatrixMarket matrix array real general\n1 1\n1\n2\n", 4, "expected 1 entries, found more");
  check("%%MatrixMarket matrix coordinate real general\n3 1 0\n", 1,
        "expected a vector (Matrix Market 'array' format), found format 'coordinate'");
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() /
             ("dyadic_mm_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(MatrixMarketFiles, RoundTripIsExact) {
  const auto dir = temp_dir();
  std::mt19937_64 rng(7);
  CoordinateMatrix a;
  a.rows = 5, a.cols = 4;
  std::vector<double> x;
  for (int k = 0; k < 40; ++k) {
    double v;
    do v = std::bit_cast<double>(rng()); while (!std::isfinite(v));
    if (k < 20) {
      a.row.push_back(k % 5), a.col.push_back(k % 4), a.value.push_back(v);
    } else {
      x.push_back(v);
    }
  }
  a.value[0] = 0.1, a.value[1] = -0.0, a.value[2] = 4.9406564584124654e-324, a.value[3] = 1.7976931348623157e308;
  write_matrix((dir / "A.mtx").string(), a);
  write_vector((dir / "x.mtx").string(), x);
  const auto b = read_matrix((dir / "A.mtx").string());
  const auto y = read_vector((dir / "x.mtx").string());
  EXPECT_EQ(b.rows, a.rows);
  EXPECT_EQ(b.cols, a.cols);
  EXPECT_EQ(b.row, a.row);
  EXPECT_EQ(b.col, a.col);
  ASSERT_EQ(b.value.size(), a.value.size());
  for (size_t k = 0; k < a.value.size(); ++k)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.value[k]), std::bit_cast<std::uint64_t>(a.value[k])) << k;
  ASSERT_EQ(y.value.size(), x.size());
  for (size_t k = 0; k < x.size(); ++k) EXPECT_EQ(y.value[k], x[k]) << k;
  std::filesystem::remove_all(dir);
}

TEST(MatrixMarketFiles, WrittenFormat) {
  std::ostringstream out;
  write_matrix(out, CoordinateMatrix{2, 3, {1}, {2}, {0.1}, {}});
  EXPECT_EQ(out.str(), "%%MatrixMarket matrix coordinate real general\n2 3 1\n2 3 0.10000000000000001\n");
  std::ostringstream vout;
  const std::vector<double> x{1.0, -2.5};
  write_vector(vout, x);
  EXPECT_EQ(vout.str(), "%%MatrixMarket matrix array real general\n2 1\n1\n-2.5\n");
}

TEST(MatrixMarketFiles, CannotOpen) {
  const auto dir = temp_dir();
  const std::string missing = (dir / "missing.mtx").string();
  FormatError e = error_of([&] { read_matrix(missing); });
  EXPECT_EQ(std::string(e.what()), missing + ": cannot open file");
  EXPECT_EQ(e.line(), 0);
  e = error_of([&] { read_vector(missing); });
  EXPECT_EQ(std::string(e.what()), missing + ": cannot open file");
  e = error_of([&] { read_matrix(dir.string()); });
  EXPECT_EQ(e.message(), "is a directory, not a file");
  e = error_of([&] { write_vector((dir / "no" / "such" / "x.mtx").string(), std::vector<double>{1.0}); });
  EXPECT_EQ(e.message(), "cannot open file for writing");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dyadic::io
