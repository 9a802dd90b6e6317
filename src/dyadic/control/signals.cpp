#include "dyadic/control/signals.hpp"

#include <algorithm>
#include <stdexcept>

namespace dyadic::control {

SignalId Signals::declare(std::string name, int width, std::string description, std::vector<double> initial) {
  if (name.empty()) throw std::invalid_argument("signal: empty name");
  if (width < 1) throw std::invalid_argument("signal '" + name + "': width must be >= 1");
  if (has(name)) throw std::invalid_argument("signal '" + name + "' declared twice");
  if (!initial.empty() && static_cast<int>(initial.size()) != width)
    throw std::invalid_argument("signal '" + name + "': initial value has " + std::to_string(initial.size()) +
                                " entries, width is " + std::to_string(width));
  if (initial.empty()) initial.assign(width, 0.0);
  const SignalId id{static_cast<int>(values_.size()), width};
  values_.insert(values_.end(), initial.begin(), initial.end());
  info_.push_back({std::move(name), id, std::move(description), std::move(initial)});
  return id;
}

bool Signals::has(std::string_view name) const {
  return std::any_of(info_.begin(), info_.end(), [&](const SignalInfo& s) { return s.name == name; });
}

const SignalInfo& Signals::info(std::string_view name) const {
  for (const auto& s : info_)
    if (s.name == name) return s;
  throw std::invalid_argument("unknown signal '" + std::string(name) + "'");
}

SignalId Signals::id(std::string_view name) const { return info(name).id; }

void Signals::reset() {
  for (const auto& s : info_) std::copy(s.initial.begin(), s.initial.end(), values_.begin() + s.id.offset);
}

}  // namespace dyadic::control
