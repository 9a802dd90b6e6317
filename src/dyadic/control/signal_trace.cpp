#include "dyadic/control/signal_trace.hpp"

#include <stdexcept>

#include <fmt/core.h>

namespace dyadic::control {

SignalTrace::SignalTrace(const Graph& graph, const std::vector<std::string>& names, std::ostream& out)
    : graph_(graph), out_(out) {
  const Signals& s = graph.signals();
  std::vector<std::string> chosen;
  if (names.size() == 1 && names[0] == "all")
    for (const SignalInfo& i : s.all()) chosen.push_back(i.name);
  else
    chosen = names;
  if (chosen.empty()) throw std::invalid_argument("trace: no signal named");
  out_ << "t";
  for (const std::string& name : chosen) {
    if (!s.has(name)) {
      std::string known;
      for (const SignalInfo& i : s.all()) known += (known.empty() ? "" : ", ") + i.name;
      throw std::invalid_argument(fmt::format("trace: the controller has no signal '{}' (it has: {})", name, known));
    }
    const SignalId id = s.id(name);
    ids_.push_back(id);
    for (int i = 0; i < id.width; ++i) out_ << ',' << (id.width == 1 ? name : fmt::format("{}[{}]", name, i));
  }
  out_ << '\n';
}

void SignalTrace::on_sample(const sim::Sample& sample) {
  const Signals& s = graph_.signals();
  out_ << fmt::format("{:.17g}", sample.t);
  for (const SignalId& id : ids_)
    for (double v : s[id]) out_ << fmt::format(",{:.17g}", v);
  out_ << '\n';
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
