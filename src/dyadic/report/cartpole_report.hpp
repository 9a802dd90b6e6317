// `dyadic report cartpole`: the cart-pole benchmark of the thesis (section 6.1.3) end to end — the
// runs of examples/cartpole/report.yaml (the case files nominal and 1-10 of examples/cartpole/cases,
// the Åström–Furuta baseline in two tunings from starts A and B, cases nominal and 4 on the MuJoCo
// plant), each scored against the thesis' numbers of its case file's `report:` block (agreement.hpp),
// the robustness sweeps (parameter error, sampling period) of every controller from start A, and,
// except with `quick`, the out-of-sample robustness table (cartpole_robustness.hpp, report set) and
// case 8's fusion experiment (cartpole_fusion.hpp); also the minimum-time swing-up the ratios use
// (control/cartpole_min_time.hpp), our demand weights and the controller cycle's timing.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dyadic/report/cartpole_robustness.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::report::cartpole {

/// The report's success criterion: the pole within +-10 deg of upright from time_to_upright on,
/// and held for the run's last kHold seconds (the end stops are not part of it: hit_stop is shown
/// beside it).
inline constexpr double kHold = 5.0;

struct Score {
  sim::SwingUpRecorder::Metrics m;  ///< at the +-10 deg band, the last kHold seconds
  bool success = false;             ///< up, and held for the run's last kHold seconds
};
/// A recorded run's score.
Score score(const sim::SwingUpRecorder& rec);
/// Our result in words: "up in the 2nd try after 3.10 s (1 fall), peak demand 61 N" or "not up
/// within the run (peak demand 20 N)".
std::string statement(const Score& s, const sim::RunSummary& r);

/// The case-7 noise (6.17) of cases_dir/case7.yaml and the run length (20 s) of every robustness run.
Setup robustness_setup(const std::string& cases_dir, int jobs);

/// Indicative timing of the hierarchical controller's cycle: the measurements of the first 2 s of
/// cases_dir/nominal.yaml's swing-up replayed, each node's evaluate timed with steady_clock, the
/// fastest of 50 rounds (bench_control is the Google Benchmark of it, docs/benchmarks.md).
json cycle_timing(const std::string& cases_dir);

struct ReportOptions {
  std::string out;        ///< the report directory: the runs' files go to out/cases/<name>/
  std::string cases_dir;  ///< the case files (examples/cartpole/cases)
  std::string list_file;  ///< the report list (examples/cartpole/report.yaml)
  json build;             ///< what built the program: report.json's and every summary.json's "build"
  bool quick = false;     ///< a shorter parameter-error sweep (0..0.45), no robustness table, no fusion
  bool full = false;      ///< the fusion experiment's two extra variants
  int jobs = 2;           ///< threads of the robustness table and the fusion experiment
};

/// Runs the report into o.out/cases/ and returns report.json's content (the caller writes it).
/// Progress on stderr. Throws on a bad case file or list.
json run_report(const ReportOptions& o);

}  // namespace dyadic::report::cartpole
