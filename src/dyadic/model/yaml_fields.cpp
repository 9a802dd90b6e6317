// The YAML helpers shared by the model and scenario loaders (yaml_fields.hpp).
#include "dyadic/model/yaml_fields.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <numbers>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "dyadic/model/load_model.hpp"

namespace dyadic::model::yaml {

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// parent.key, with a key that is not a short plain word quoted (keys may be any YAML scalar).
std::string key_path(const std::string& parent, const std::string& key) {
  const bool plain = !key.empty() && key.size() <= 40 && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  const std::string k = plain ? key : quote(key);
  return parent.empty() ? k : parent + "." + k;
}

// ---------------------------------------------------------------------------------------------
// Numbers: a YAML plain scalar holding a finite decimal number or a small arithmetic expression
// of numbers and `pi` (+ - * / and parentheses), e.g. -pi/72 or 0.5*1.2.

struct BadNumber {
  bool out_of_range = false;
};

class Expression {
 public:
  explicit Expression(std::string_view s) : s_(s) {}

  double evaluate() {
    const double v = sum();
    skip();
    if (i_ != s_.size()) throw BadNumber{};
    return v;
  }

 private:
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  double sum() {
    double v = product();
    for (;;) {
      if (eat('+'))
        v += product();
      else if (eat('-'))
        v -= product();
      else
        return v;
    }
  }
  double product() {
    double v = unary();
    for (;;) {
      if (eat('*'))
        v *= unary();
      else if (eat('/'))
        v /= unary();
      else
        return v;
    }
  }
  double unary() {
    if (++depth_ > 64) throw BadNumber{};
    double v;
    if (eat('-'))
      v = -unary();
    else if (eat('+'))
      v = unary();
    else
      v = primary();
    --depth_;
    return v;
  }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }
  static bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
  double primary() {
    skip();
    if (eat('(')) {
      const double v = sum();
      if (!eat(')')) throw BadNumber{};
      return v;
    }
    if (i_ < s_.size() && is_alpha(s_[i_])) {
      const std::size_t start = i_;
      while (i_ < s_.size() && (is_alpha(s_[i_]) || is_digit(s_[i_]))) ++i_;
      if (s_.substr(start, i_ - start) == "pi") return std::numbers::pi;
      throw BadNumber{};
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && (is_digit(s_[i_]) || s_[i_] == '.')) ++i_;
    if (i_ == start) throw BadNumber{};
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      std::size_t j = i_ + 1;
      if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
      if (j < s_.size() && is_digit(s_[j])) {
        while (j < s_.size() && is_digit(s_[j])) ++j;
        i_ = j;
      }
    }
    double v = 0.0;
    const char* first = s_.data() + start;
    const char* last = s_.data() + i_;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range) throw BadNumber{true};
    if (ec != std::errc() || ptr != last) throw BadNumber{};
    return v;
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

bool is_non_finite_word(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  return s == ".inf" || s == ".nan" || s == "inf" || s == "nan" || s == "infinity";
}

/// Counts the documents of a YAML stream without building them, and finds where yaml-cpp 0.7's
/// parser gets stuck: on a token no rule consumes (e.g. a ',' outside a flow collection) it
/// reports an endless series of null documents at the same place (fixed upstream in yaml-cpp
/// PR #1319; YAML::LoadAll would allocate until the process dies).
class DocumentScan : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark first;      ///< mark of the document's first event
    bool lone_null = true; ///< the document is a single null
    int events = 0;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark&) override { documents.push_back({}); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { event(m, true); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { event(m, false); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    event(m, false);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    event(m, false);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    event(m, false);
  }
  void OnMapEnd() override {}

 private:
  void event(const YAML::Mark& m, bool null) {
    if (documents.empty()) documents.push_back({});
    Document& d = documents.back();
    if (d.events++ == 0) d.first = m;
    if (!null || d.events > 1) d.lone_null = false;
  }
};

}  // namespace

int line_of(const YAML::Node& n, int fallback) {
  const YAML::Mark m = n.Mark();
  return m.is_null() || m.line < 0 ? fallback : m.line + 1;
}

int mark_line(const YAML::Mark& m) { return m.is_null() || m.line < 0 ? 1 : m.line + 1; }

std::string quote(std::string_view s) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(s.size(), 60);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", static_cast<unsigned>(c));
    else
      out += static_cast<char>(c);
  }
  if (s.size() > n) out += "...";
  return out + "'";
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string suggestion(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return "";
  const std::string* best = nullptr;
  std::size_t best_d = word.size() <= 3 ? 2 : 3;
  for (const auto& c : candidates) {
    if (word.size() >= 3 && c.size() > word.size() && std::string_view(c).substr(0, word.size()) == word) {
      best = &c;
      break;
    }
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = &c;
  }
  return best ? fmt::format(" (did you mean '{}'?)", *best) : "";
}

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar: return "a scalar";
    default: return "nothing";
  }
}

// ---------------------------------------------------------------------------------------------
// Reader

void Reader::fail(int line, const std::string& field, const std::string& message) const {
  throw ModelError(file_, line, field, message);
}

void Reader::fail(const Field& f, const std::string& message) const {
  fail(f.line, f.path.empty() ? document_ : f.path, message);
}

std::string Reader::text(const Field& f) const {
  if (!f.node.IsScalar()) fail(f, fmt::format("expected a string, got {}", type_name(f.node)));
  return f.node.Scalar();
}

std::string Reader::name(const Field& f) const {
  const std::string s = text(f);
  const auto ok_first = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto ok = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  };
  if (s.empty()) fail(f, "a name must not be empty");
  if (!ok_first(s[0]) || !std::all_of(s.begin(), s.end(), ok))
    fail(f, fmt::format("bad name {}: names start with a letter or '_' and contain only letters, "
                        "digits, '_', '-' and '.'", quote(s)));
  return s;
}

double Reader::number(const Field& f) const {
  if (!f.node.IsScalar()) fail(f, fmt::format("expected a number, got {}", type_name(f.node)));
  const std::string& s = f.node.Scalar();
  const std::string& tag = f.node.Tag();
  if (tag == "!" || tag == "tag:yaml.org,2002:str")
    fail(f, fmt::format("expected a number, got the string {} (remove the quotes)", quote(s)));
  if (is_non_finite_word(s)) fail(f, fmt::format("{} is not a finite number", quote(s)));
  double v = 0.0;
  try {
    v = Expression(s).evaluate();
  } catch (const BadNumber& e) {
    if (e.out_of_range) fail(f, fmt::format("{} is out of the range of double", quote(s)));
    fail(f, fmt::format("expected a number, got {}", quote(s)));
  }
  if (!std::isfinite(v)) fail(f, fmt::format("{} is not a finite number", quote(s)));
  return v;
}

double Reader::nonnegative(const Field& f) const {
  const double v = number(f);
  if (v < 0) fail(f, fmt::format("must be >= 0, got {}", v));
  return v;
}

double Reader::positive(const Field& f) const {
  const double v = number(f);
  if (!(v > 0)) fail(f, fmt::format("must be > 0, got {}", v));
  return v;
}

double Reader::fraction(const Field& f, const std::string& what) const {
  const double v = number(f);
  if (!(v >= 0 && v <= 1)) fail(f, fmt::format("must be in [0, 1] ({}), got {}", what, v));
  return v;
}

bool Reader::boolean(const Field& f) const {
  if (f.node.IsScalar() && f.node.Tag() == "?") {
    const std::string& s = f.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(f, fmt::format("expected true or false, got {}",
                      f.node.IsScalar() ? quote(f.node.Scalar()) : std::string(type_name(f.node))));
}

std::vector<Field> Reader::list(const Field& f) const {
  if (!f.node.IsSequence()) fail(f, fmt::format("expected a list, got {}", type_name(f.node)));
  std::vector<Field> out;
  for (std::size_t i = 0; i < f.node.size(); ++i) {
    const YAML::Node item = f.node[i];
    out.push_back({item, fmt::format("{}[{}]", f.path, i), line_of(item, f.line)});
  }
  return out;
}

Limits Reader::limits(const Field& f) const {
  if (!f.node.IsSequence()) fail(f, fmt::format("expected [lower, upper], got {}", type_name(f.node)));
  const auto items = list(f);
  if (items.size() != 2)
    fail(f, fmt::format("expected [lower, upper], got {} value{}", items.size(), items.size() == 1 ? "" : "s"));
  Limits l;
  if (!items[0].node.IsNull()) l.lower = number(items[0]);
  if (!items[1].node.IsNull()) l.upper = number(items[1]);
  if (l.lower && l.upper && *l.lower > *l.upper)
    fail(f, fmt::format("lower limit {} is above the upper limit {}", *l.lower, *l.upper));
  return l;
}

// ---------------------------------------------------------------------------------------------
// Map

Map::Map(const Reader& reader, const Field& f, const std::string& what, const std::vector<std::string>& allowed,
         const std::string& key_kind)
    : reader_(reader), f_(f) {
  const std::string& here = f.path.empty() ? reader.document() : f.path;
  if (!f.node.IsMap())
    reader.fail(f, fmt::format("expected {} (keys: {}), got {}", what, join(allowed), type_name(f.node)));
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const YAML::Node k = it->first;  // copies: the iterator's -> yields a temporary
    const YAML::Node v = it->second;
    const int kline = line_of(k, f.line);
    if (!k.IsScalar())
      reader.fail(kline, here,
                  k.IsNull() ? std::string("a key is empty") : fmt::format("{} as a key; keys are plain names", type_name(k)));
    const std::string key = k.Scalar();
    const std::string path = key_path(f.path, key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      reader.fail(kline, path,
                  fmt::format("unknown {}{}; {} has: {}", key_kind, suggestion(key, allowed), what, join(allowed)));
    for (const auto& e : entries_)
      if (e.key == key)
        reader.fail(kline, path, fmt::format("duplicate key (first given at line {})", e.value.line));
    Field value{v, path, kline};
    if (value.node.IsNull()) reader.fail(value, "no value given");
    entries_.push_back({key, value});
  }
}

std::optional<Field> Map::optional(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return e.value;
  return std::nullopt;
}

Field Map::required(const std::string& key) const {
  if (auto v = optional(key)) return *v;
  reader_.fail(f_.line, f_.path.empty() ? key : f_.path + "." + key, "required key is missing");
}

std::vector<std::string> Map::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.key);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Documents and files

YAML::Node parse_document(const std::string& text, const std::string& filename, const std::string& document) {
  try {
    // At most three documents are scanned: enough to tell one from several and to see the
    // parser stuck (two equal lone nulls in a row).
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentScan scan;
    for (int d = 0; d < 3 && parser.HandleNextDocument(scan); ++d) {
    }
    const auto& docs = scan.documents;
    for (std::size_t d = 1; d < docs.size(); ++d)
      if (docs[d].lone_null && docs[d - 1].lone_null && docs[d].first.pos == docs[d - 1].first.pos)
        throw ModelError(filename, mark_line(docs[d].first), "yaml", "unexpected character (not valid YAML here)");
    if (docs.size() > 1)
      throw ModelError(filename, mark_line(docs[1].first), document,
                       fmt::format("a {} file holds one YAML document, found more", document));
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ModelError(filename, mark_line(e.mark), "yaml", "lists and maps nested too deeply");
  } catch (const YAML::Exception& e) {
    throw ModelError(filename, mark_line(e.mark), "yaml", e.msg);
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ModelError(path, 1, "file", std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, 1, "file", "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelError(path, 1, "file", "read error");
  return text.str();
}

void rethrow_as_model_error(const std::string& filename, const std::string& document) {
  try {
    throw;
  } catch (const ModelError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ModelError(filename, mark_line(e.mark), "yaml", e.msg);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(filename, 1, document, fmt::format("internal error: {}", e.what()));
  }
}

}  // namespace dyadic::model::yaml
