// The case files of a benchmark report (examples/<benchmark>/cases): loading one with the
// controller types of dyadic::control, changing its sampling period or its duration, the report
// list checked to be the benchmark's, and one progress line per run on stderr.
#pragma once

#include <string>

#include "dyadic/report/run_list.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::report {

/// The case file DIR/FILE.yaml (dyadic::control's controller types).
sim::Scenario load_case(const std::string& dir, const std::string& file);
/// The sampling period T (and K for the same duration).
void set_period(sim::Scenario& sc, double T);
/// The duration (and K for the same period).
void set_duration(sim::Scenario& sc, double duration);
/// The report list `file` (load_report_list), checked to be the list of `benchmark`; throws
/// std::invalid_argument otherwise.
ReportList load_benchmark_list(const std::string& file, const std::string& benchmark);
/// One progress line on stderr: "[ i/n] name plant text".
void progress(int i, int n, const std::string& name, const std::string& plant, const std::string& text);

}  // namespace dyadic::report
