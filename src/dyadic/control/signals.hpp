// Named signals of a controller graph (Fig. 4.1): every value a node reads or writes is a block of
// doubles with a name, declared once when the graph is built and stored in one flat array, so a
// control cycle only indexes (no lookups, no allocation). A signal keeps its value until its
// producer writes it again: a node that reads a signal produced later in the cycle sees the
// previous cycle's value — the internal feedback of the thesis (last command, predicted
// accelerations, estimates).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dyadic::control {

/// Handle of a declared signal: where its values sit in Signals::values().
struct SignalId {
  int offset = -1, width = 0;
  bool valid() const { return offset >= 0; }
};

struct SignalInfo {
  std::string name;
  SignalId id;
  std::string description;
  std::vector<double> initial;  ///< the value before the first cycle (and after reset)
};

class Signals {
 public:
  /// Declares a signal. Throws std::invalid_argument if the name exists or width < 1.
  SignalId declare(std::string name, int width, std::string description = {}, std::vector<double> initial = {});
  /// Throws std::invalid_argument naming the signal if it is not declared.
  SignalId id(std::string_view name) const;
  bool has(std::string_view name) const;
  const SignalInfo& info(std::string_view name) const;
  const std::vector<SignalInfo>& all() const { return info_; }

  std::span<double> operator[](SignalId s) { return {values_.data() + s.offset, static_cast<size_t>(s.width)}; }
  std::span<const double> operator[](SignalId s) const { return {values_.data() + s.offset, static_cast<size_t>(s.width)}; }
  double& scalar(SignalId s) { return values_[s.offset]; }
  double scalar(SignalId s) const { return values_[s.offset]; }

  /// Every signal back to its initial value.
  void reset();

 private:
  std::vector<SignalInfo> info_;
  std::vector<double> values_;
};

}  // namespace dyadic::control
