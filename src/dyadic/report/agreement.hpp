// The agreement rule of the benchmark reports (docs/cartpole.md, docs/biped-report.md): a case
// `agrees` with the thesis only if it ends as the thesis' case does (succeeds, or fails where the
// thesis' case fails: ReportInfo::thesis_succeeds) and every number the thesis states
// (ReportInfo::thesis_numbers) is within its tolerance; else it `differs`, with the reason. A run
// without a thesis statement neither agrees nor differs (null).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "dyadic/sim/scenario.hpp"

namespace dyadic::report {

using json = nlohmann::ordered_json;

/// One quantity the benchmark measures, compared where the thesis states it.
struct Measured {
  std::string quantity;  ///< the key of ReportInfo::thesis_numbers (sim::kReportQuantities)
  std::string label;     ///< in the report ("peak demanded force [N]")
  double value = 0.0;    ///< ours
  bool valid = true;     ///< false: ours is no measurement of it (the tries of a pole that never came up)
};

/// Our run's ending as the rule sees it: `succeeded` (as the benchmark scores it) and `failed`
/// (the cart-pole: not succeeded; the biped: fell or the run ended early, which a slow walk is not).
struct Ending {
  bool succeeded = false, failed = false;
};

struct Agreement {
  /// One row per stated number, in the order of the measured quantities: {quantity (the label),
  /// thesis, ours, tolerance ("exact", "within 50 %"), agrees}.
  json comparison = json::array();
  /// The numbers outside their tolerance: "label (thesis T, ours O), ..." ("" if none).
  std::string differs;
  /// true / false as the rule says; null without a thesis statement.
  json agrees;
};

/// Whether |ours / thesis - 1| <= tolerance (tolerance absent: ours == thesis), and `valid`.
bool within(double thesis, double ours, const std::optional<double>& tolerance, bool valid = true);

/// The rule for one run. Throws std::invalid_argument if the thesis states a number of a quantity
/// that is not in `measured` (the benchmark does not measure it).
Agreement agreement(const sim::ReportInfo& info, const Ending& ending, const std::vector<Measured>& measured);

/// The report's note of a run: "differs in <differs>" and the case's own note, "; "-joined.
std::string agreement_note(const sim::ReportInfo& info, const Agreement& a);

}  // namespace dyadic::report
