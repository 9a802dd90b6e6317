#include "dyadic/control/signal_trace.hpp"

#include <stdexcept>

#include <fmt/core.h>

namespace dyadic::control {

SignalTrace::SignalTrace(const Graph& graph, const std::vector<std::string>& names) : graph_(graph) {
  const Signals& s = graph.signals();
  std::vector<std::string> chosen;
  if (names.size() == 1 && names[0] == "all")
    for (const SignalInfo& i : s.all()) chosen.push_back(i.name);
  else
    chosen = names;
  if (chosen.empty()) throw std::invalid_argument("trace: no signal named");
  for (const std::string& name : chosen) {
    if (!s.has(name)) {
      std::string known;
      for (const SignalInfo& i : s.all()) known += (known.empty() ? "" : ", ") + i.name;
      throw std::invalid_argument(fmt::format("trace: the controller has no signal '{}' (it has: {})", name, known));
    }
    ids_.push_back(s.id(name));
  }
  names_ = std::move(chosen);
}

void SignalTrace::start(std::ostream& out) {
  out_ = &out;
  out << "t";
  for (size_t j = 0; j < ids_.size(); ++j)
    for (int i = 0; i < ids_[j].width; ++i)
      out << ',' << (ids_[j].width == 1 ? names_[j] : fmt::format("{}[{}]", names_[j], i));
  out << '\n';
}

void SignalTrace::on_sample(const sim::Sample& sample) {
  if (!out_) return;
  const Signals& s = graph_.signals();
  *out_ << fmt::format("{:.17g}", sample.t);
  for (const SignalId& id : ids_)
    for (double v : s[id]) *out_ << fmt::format(",{:.17g}", v);
  *out_ << '\n';
}

std::vector<std::string> split_signal_list(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string name = list.substr(start, end - start);
    const size_t a = name.find_first_not_of(' '), b = name.find_last_not_of(' ');
    if (a != std::string::npos) out.push_back(name.substr(a, b - a + 1));
    start = end + 1;
  }
  return out;
}

}  // namespace dyadic::control
