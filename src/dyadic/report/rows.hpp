// The JSON of the reports' per-run rows that both benchmarks write (report.json's "cases"): the
// fields every run records, a run's table groups, nulls for what was not measured.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>

#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::report {

using json = nlohmann::ordered_json;

/// The fields of a run every report's case has: completed, ended {t, reason}, t_end, wall_time,
/// max_abs_u_demanded, max_abs_u_applied.
json run_fields(const sim::RunSummary& r);
/// null for an empty optional.
json optional_number(const std::optional<double>& v);
/// The groups whose tables show a run: [group, groups...]; null when it is in its group only.
json groups(const sim::ReportInfo& info);

}  // namespace dyadic::report
