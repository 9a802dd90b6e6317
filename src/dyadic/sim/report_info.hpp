// The `report:` block of a scenario file (docs/scenario-format.md, "report"): what `dyadic report`
// says about a case — its title and table, the thesis' statement, numbers and tolerances, where
// ours differs. The scenario loader reads it into Scenario::report; `dyadic simulate` ignores it;
// the report lists (dyadic/report/run_list.hpp) use the same block. Errors as the loader's:
// model::ModelError "FILE:LINE: FIELD: what is wrong".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dyadic/model/yaml_fields.hpp"

namespace dyadic::sim {

/// `report:`, as written (absent keys: empty, thesis_succeeds true).
struct ReportInfo {
  std::string title;
  std::string group;                ///< the report's table / figure group ("tuning", "baseline", ...)
  std::vector<std::string> groups;  ///< further groups whose tables also show the run
  std::string start;                ///< the start's label (the cart-pole's A, B); may be empty
  std::string thesis;               ///< the thesis' statement, verbatim; empty: not a thesis case
  bool thesis_succeeds = true;      ///< `thesis_outcome`: success (default) or failure
  std::string figures;              ///< the thesis' figures of the case
  /// The numbers the thesis states (`thesis_numbers`), quantity (kReportQuantities) and value, in
  /// file order; `tolerance`: per quantity the relative tolerance |ours / thesis - 1| (exact if absent).
  std::vector<std::pair<std::string, double>> thesis_numbers, tolerance;
  std::string note;                 ///< where and why ours differs, when it does
};

/// The quantities `report.thesis_numbers` may name: "tries" (the cart-pole's try in which the pole
/// comes up), "peak_force" (the peak demanded force [N]).
extern const std::vector<std::string> kReportQuantities;

/// Reads a `report:` block at f with reader's messages (FIELD f's path and below).
ReportInfo read_report_info(const model::yaml::Reader& reader, const model::yaml::Field& f);

}  // namespace dyadic::sim
