// The agreement rule (agreement.hpp).
#include "dyadic/report/agreement.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace dyadic::report {

namespace {

std::optional<double> lookup(const std::vector<std::pair<std::string, double>>& v, const std::string& key) {
  for (const auto& [k, x] : v)
    if (k == key) return x;
  return std::nullopt;
}

}  // namespace

bool within(double thesis, double ours, const std::optional<double>& tolerance, bool valid) {
  if (!valid) return false;
  return tolerance ? std::abs(ours / thesis - 1.0) <= *tolerance : ours == thesis;
}

Agreement agreement(const sim::ReportInfo& info, const Ending& ending, const std::vector<Measured>& measured) {
  for (const auto& [quantity, value] : info.thesis_numbers) {
    bool known = false;
    for (const Measured& m : measured) known = known || m.quantity == quantity;
    if (!known) throw std::invalid_argument(fmt::format("report: the thesis states {} = {:g}, which this benchmark does not measure",
                                                        quantity, value));
  }
  Agreement a;
  for (const Measured& m : measured) {
    const std::optional<double> thesis = lookup(info.thesis_numbers, m.quantity);
    if (!thesis) continue;
    const std::optional<double> tol = lookup(info.tolerance, m.quantity);
    const bool ok = within(*thesis, m.value, tol, m.valid);
    a.comparison.push_back({{"quantity", m.label}, {"thesis", *thesis}, {"ours", m.value},
                            {"tolerance", tol ? fmt::format("within {:.0f} %", 100.0 * *tol) : std::string("exact")},
                            {"agrees", ok}});
    if (!ok) a.differs += fmt::format("{}{} (thesis {:g}, ours {:g})", a.differs.empty() ? "" : ", ", m.label, *thesis, m.value);
  }
  const bool ends_as_thesis = info.thesis_succeeds ? ending.succeeded : ending.failed;
  a.agrees = info.thesis.empty() ? json(nullptr) : json(ends_as_thesis && a.differs.empty());
  return a;
}

std::string agreement_note(const sim::ReportInfo& info, const Agreement& a) {
  if (a.differs.empty()) return info.note;
  return "differs in " + a.differs + (info.note.empty() ? "" : "; " + info.note);
}

}  // namespace dyadic::report
