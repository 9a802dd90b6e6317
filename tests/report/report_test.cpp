// dyadic::report (src/dyadic/report/): the agreement rule on constructed cases, the report lists
// and their errors, and the examples' lists and case files (every run has its metadata).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/report/agreement.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/run_list.hpp"
#include "dyadic/report/scenario_run.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"

namespace {

using namespace dyadic;
using report::Agreement;
using report::Ending;
using report::Measured;

const std::string kExamples = DYADIC_EXAMPLES_DIR;

/// A thesis case as case 2's: up in the 1st try, about 100 N, the force within 50 %.
sim::ReportInfo case2_like() {
  sim::ReportInfo info;
  info.title = "Case 2";
  info.thesis = "up in the 1st try, peak force about 100 N";
  info.thesis_numbers = {{"tries", 1.0}, {"peak_force", 100.0}};
  info.tolerance = {{"peak_force", 0.5}};
  info.note = "our note";
  return info;
}

std::vector<Measured> ours(double tries, double force, bool up) {
  return {{"tries", "tries", tries, up}, {"peak_force", "peak demanded force [N]", force, true}};
}

TEST(ReportAgreement, WithinEveryToleranceAgrees) {
  const Agreement a = report::agreement(case2_like(), {.succeeded = true, .failed = false}, ours(1, 149, true));
  EXPECT_EQ(a.agrees, true);
  EXPECT_EQ(a.differs, "");
  ASSERT_EQ(a.comparison.size(), 2u);
  EXPECT_EQ(a.comparison[0]["quantity"], "tries");
  EXPECT_EQ(a.comparison[0]["tolerance"], "exact");
  EXPECT_EQ(a.comparison[1]["quantity"], "peak demanded force [N]");
  EXPECT_EQ(a.comparison[1]["tolerance"], "within 50 %");
  EXPECT_EQ(a.comparison[1]["agrees"], true);
  EXPECT_EQ(report::agreement_note(case2_like(), a), "our note");
  // The tolerance's edge is inside: 50 N and 150 N against 100 N.
  EXPECT_EQ(report::agreement(case2_like(), {true, false}, ours(1, 50, true)).agrees, true);
  EXPECT_EQ(report::agreement(case2_like(), {true, false}, ours(1, 150, true)).agrees, true);
}

TEST(ReportAgreement, OffByMoreThanItsToleranceDiffers) {
  const Agreement a = report::agreement(case2_like(), {true, false}, ours(1, 151, true));
  EXPECT_EQ(a.agrees, false);
  EXPECT_EQ(a.differs, "peak demanded force [N] (thesis 100, ours 151)");
  EXPECT_EQ(a.comparison[0]["agrees"], true);
  EXPECT_EQ(a.comparison[1]["agrees"], false);
  EXPECT_EQ(report::agreement_note(case2_like(), a), "differs in peak demanded force [N] (thesis 100, ours 151); our note");
  // An exact number (no tolerance) one off differs; both reasons are listed in order.
  const Agreement b = report::agreement(case2_like(), {true, false}, ours(2, 10, true));
  EXPECT_EQ(b.agrees, false);
  EXPECT_EQ(b.differs, "tries (thesis 1, ours 2), peak demanded force [N] (thesis 100, ours 10)");
}

TEST(ReportAgreement, AFailedRunWhereTheThesisSucceedsDiffers) {
  // No stated number: only the ending counts.
  sim::ReportInfo info;
  info.thesis = "stabilised";
  EXPECT_EQ(report::agreement(info, {.succeeded = true, .failed = false}, {}).agrees, true);
  const Agreement a = report::agreement(info, {.succeeded = false, .failed = true}, {});
  EXPECT_EQ(a.agrees, false);
  EXPECT_EQ(a.differs, "");  // the reason is the ending, which the benchmark words itself
  // With numbers: a pole that never came up has no tries to compare, even where the count matches.
  const Agreement b = report::agreement(case2_like(), {false, true}, ours(1, 100, false));
  EXPECT_EQ(b.agrees, false);
  EXPECT_EQ(b.comparison[0]["agrees"], false);
}

TEST(ReportAgreement, AThesisCaseThatFailsAgreesOnlyWithAFailure) {
  sim::ReportInfo info;
  info.thesis = "fails";
  info.thesis_succeeds = false;
  EXPECT_EQ(report::agreement(info, {.succeeded = false, .failed = true}, {}).agrees, true);
  EXPECT_EQ(report::agreement(info, {.succeeded = true, .failed = false}, {}).agrees, false);
  // Neither succeeded nor failed (the biped walking too slowly without a fall): not a failure.
  EXPECT_EQ(report::agreement(info, {.succeeded = false, .failed = false}, {}).agrees, false);
}

TEST(ReportAgreement, NoThesisStatementIsNull) {
  sim::ReportInfo info;
  EXPECT_TRUE(report::agreement(info, {true, false}, {}).agrees.is_null());
  EXPECT_TRUE(report::agreement(info, {false, true}, {}).agrees.is_null());
}

TEST(ReportAgreement, ANumberTheBenchmarkDoesNotMeasureIsAnError) {
  EXPECT_THROW(report::agreement(case2_like(), {true, false}, {{"tries", "tries", 1, true}}), std::invalid_argument);
}

TEST(ReportRows, Groups) {
  sim::ReportInfo info;
  info.group = "start";
  EXPECT_TRUE(report::groups(info).is_null());
  info.groups = {"noise", "sampling"};
  EXPECT_EQ(report::groups(info), report::json::parse(R"(["start", "noise", "sampling"])"));
}

// ---- report lists ---------------------------------------------------------------------------

std::string error_of(const std::string& text) {
  try {
    report::load_report_list_string(text, "r.yaml");
    return "(loaded)";
  } catch (const model::ModelError& e) {
    return e.what();
  }
}

TEST(ReportList, ReadsRunsWithDefaultsAndOwnBlocks) {
  const report::ReportList l = report::load_report_list_string(
      "benchmark: cartpole\n"
      "runs:\n"
      "  - {name: case1}\n"
      "  - {name: m, scenario: case4, plant: mujoco, controller: hierarchical,\n"
      "     report: {title: \"T\", group: mujoco, start: B, thesis: stabilised}}\n",
      "r.yaml");
  EXPECT_EQ(l.benchmark, "cartpole");
  ASSERT_EQ(l.runs.size(), 2u);
  EXPECT_EQ(l.runs[0].scenario, "case1");
  EXPECT_EQ(l.runs[0].plant, "");  // the case file's plant.backend, else native (Scenario::plant_backend)
  EXPECT_FALSE(l.runs[0].report);
  EXPECT_EQ(l.runs[1].scenario, "case4");
  EXPECT_EQ(l.runs[1].plant, "mujoco");
  ASSERT_TRUE(l.runs[1].report);
  EXPECT_EQ(l.runs[1].report->start, "B");
  EXPECT_EQ(l.runs[1].report->thesis, "stabilised");
}

TEST(ReportList, ARunsPlantIsItsOwnElseTheCaseFilesElseNative) {
  const report::ReportList l = report::load_report_list_string(
      "benchmark: biped\nruns:\n  - {name: a}\n  - {name: b, plant: native}\n  - {name: c, plant: mujoco}\n", "r.yaml");
  sim::Scenario named, unnamed;
  named.backend = "mujoco";
  EXPECT_EQ(unnamed.plant_backend(l.runs[0].plant), "native");
  EXPECT_EQ(named.plant_backend(l.runs[0].plant), "mujoco");
  EXPECT_EQ(named.plant_backend(l.runs[1].plant), "native");  // the list's plant wins
  EXPECT_EQ(unnamed.plant_backend(l.runs[2].plant), "mujoco");
  // The MuJoCo case file names its plant, so `dyadic simulate` runs it there without --plant.
  const sim::Scenario m = control::load_scenario_file(kExamples + "/biped/cases/walk_0.5_mujoco.yaml");
  EXPECT_EQ(m.plant_backend(), "mujoco");
}

// stop_after_fall ends a legged run that long after the walk metrics' fall, and changes none of
// them. walk_back_0.4_mujoco falls at 2.84 s; run on, the controller's torques on the robot lying
// through MuJoCo's ground grow to 4.7e10 N m and MuJoCo stops the run at 3.45 s on a bad control.
TEST(ScenarioRun, StopAfterFallEndsTheRunThatLongAfterTheFallAndKeepsTheWalksMetrics) {
  if (!sim::plant_available("mujoco")) GTEST_SKIP() << "the MuJoCo plant is not part of this build";
  sim::Scenario sc = control::load_scenario_file(kExamples + "/biped/cases/walk_back_0.4_mujoco.yaml");
  ASSERT_EQ(sc.stop_after_fall, 0.5);
  const report::ScenarioRun stopped = report::run_scenario(sc, sc.plant_backend(), nullptr);
  sc.stop_after_fall.reset();
  const report::ScenarioRun on = report::run_scenario(sc, sc.plant_backend(), nullptr);
  ASSERT_TRUE(stopped.walk && on.walk);
  ASSERT_TRUE(stopped.walk->fell);
  EXPECT_TRUE(stopped.summary.stopped());
  EXPECT_FALSE(stopped.summary.completed());
  EXPECT_NEAR(stopped.summary.t_end, *stopped.walk->t_fall + 0.5, 1e-9);
  EXPECT_LT(stopped.summary.max_abs_u_applied, 1e4);
  EXPECT_EQ(stopped.walk->t_fall, on.walk->t_fall);
  EXPECT_EQ(stopped.walk->fall_cause, on.walk->fall_cause);
  EXPECT_EQ(stopped.walk->steps, on.walk->steps);
  EXPECT_EQ(stopped.walk->distance, on.walk->distance);
  EXPECT_EQ(stopped.walk->cost_of_transport, on.walk->cost_of_transport);
  // Run on, the same case ends on MuJoCo's bad control instead (a plant failure, not a stop).
  EXPECT_FALSE(on.summary.stopped());
  EXPECT_FALSE(on.summary.completed());
  EXPECT_GT(on.summary.max_abs_u_applied, 1e6);
}

TEST(ReportList, Errors) {
  const struct {
    const char* text;
    const char* starts;
    const char* contains;
  } cases[] = {
      {"", "r.yaml:1: report list: ", "the file is empty"},
      {"runs: []\n", "r.yaml:1: benchmark: ", "required key is missing"},
      {"benchmark: x\nrun: []\n", "r.yaml:2: run: ", "unknown key (did you mean 'runs'?)"},
      {"benchmark: x\nruns: [{name: a, plnt: native}]\n", "r.yaml:2: runs[0].plnt: ", "unknown key (did you mean 'plant'?)"},
      {"benchmark: x\nruns: [{name: a, plant: gazebo}]\n", "r.yaml:2: runs[0].plant: ", "expected native or mujoco"},
      {"benchmark: x\nruns:\n  - {name: a}\n  - {name: a}\n", "r.yaml:4: runs[1].name: ", "duplicate run name (first given at line 3)"},
      {"benchmark: x\nruns: [{scenario: a}]\n", "r.yaml:2: runs[0].name: ", "required key is missing"},
      {"benchmark: x\nruns: [{name: a, report: {group: g}}]\n", "r.yaml:2: runs[0].report.title: ", "required key is missing"},
      {"benchmark: x\nruns: [{name: a, report: {title: t, thesis: [a]}}]\n", "r.yaml:2: runs[0].report.thesis: ",
       "expected a string, got a list"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string what = error_of(c.text);
    EXPECT_EQ(what.rfind(c.starts, 0), 0u) << what;
    EXPECT_NE(what.find(c.contains), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// Every run of the examples' lists has its metadata: a case file's run of its own its case file's
// block, a second run of a case file (a baseline, the MuJoCo plant) a block of its own.
TEST(ReportList, TheExamplesListsAndCaseFilesHaveEveryRunsMetadata) {
  for (const char* bench : {"cartpole", "biped"}) {
    SCOPED_TRACE(bench);
    const report::ReportList l = report::load_report_list(kExamples + "/" + bench + "/report.yaml");
    EXPECT_EQ(l.benchmark, bench);
    EXPECT_GE(l.runs.size(), 8u);
    for (const report::ReportRun& r : l.runs) {
      SCOPED_TRACE(r.name);
      const std::string file = kExamples + "/" + bench + "/cases/" + r.scenario + ".yaml";
      ASSERT_TRUE(std::filesystem::exists(file));
      const sim::Scenario sc = control::load_scenario_file(file);
      const sim::ReportInfo& info = report::report_info(l, r, sc);
      EXPECT_FALSE(info.title.empty());
      EXPECT_EQ(r.report.has_value(), !sc.report || r.name != r.scenario);  // a case file's own run uses its block
    }
  }
}

}  // namespace
