// `dyadic controller show`, `dyadic report cartpole` and `dyadic report biped` as a user runs them
// (subprocess).
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../cli/dyadic_process.hpp"

namespace {

using dyadic::testing::read_text;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

class ControlCli : public dyadic::testing::DyadicProcessTest {
 protected:
  // A result file's "build" (apps/build_info.cpp): the version of CMakeLists.txt, a commit of 40 hex
  // digits, "-dirty" if the work tree differed from it (or "unknown" outside git), the build type this test binary was configured with, and
  // the same three that `dyadic --version` prints.
  void expect_build_recorded(const nlohmann::json& j, const std::string& what) {
    ASSERT_TRUE(j.contains("build")) << what;
    const auto& b = j["build"];
    EXPECT_EQ(b["version"], "0.1.0") << what;
    EXPECT_EQ(b["build_type"], DYADIC_TEST_BUILD_TYPE) << what;
    const std::string commit = b["commit"];
    const std::string hash = commit.substr(0, 40), rest = commit.size() > 40 ? commit.substr(40) : "";
    EXPECT_TRUE(commit == "unknown" ||
                (hash.size() == 40 && hash.find_first_not_of("0123456789abcdef") == std::string::npos && (rest.empty() || rest == "-dirty")))
        << what << ": " << commit;
    const auto v = run("--version");
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_EQ(v.out, "dyadic 0.1.0 (commit " + commit + ", " + DYADIC_TEST_BUILD_TYPE + ")\n") << what;
  }
};

TEST_F(ControlCli, ControllerShowPrintsTheLevelsAndWritesDot) {
  const auto r = run("controller show '" + kExamples + "/cartpole/cases/nominal.yaml' --dot sub/g.dot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"level 1: information processing", "level 2: coordination", "level 3: execution",
                        "dynamical constraints  (implicit: n = 15, m = 14", "flops per cycle in implicit nodes: ", "wrote sub/g.dot"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const std::string dot = read_text(dir_ / "sub" / "g.dot");  // the directory is made
  EXPECT_EQ(dot.rfind("digraph", 0), 0u);
  EXPECT_NE(dot.find("\"boundary test\" -> \"dynamical constraints\" [label=\"boundary active\\nboundary weight\\nboundary demand\\nboundary sliding\", style=dashed"), std::string::npos) << dot;
}

TEST_F(ControlCli, ControllerShowOfANonGraphControllerIsAClearError) {
  const auto r = run("controller show '" + kExamples + "/scenarios/cartpole_end_stop.yaml'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not a controller graph"), std::string::npos) << r.err;
}

TEST_F(ControlCli, SimulateTracesTheControllersSignalsPerCycle) {
  const std::string scenario = "'" + kExamples + "/cartpole/cases/nominal.yaml'";
  const auto r = run("simulate " + scenario + " --out run --quiet --trace 'u, boundary active'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  };
  const auto trace = lines(read_text(dir_ / "run" / "controller.csv"));
  const auto series = lines(read_text(dir_ / "run" / "timeseries.csv"));
  ASSERT_GE(trace.size(), 100u);
  EXPECT_EQ(trace[0], "t,u,boundary active");
  EXPECT_EQ(trace.size(), series.size());  // a row per cycle, as the time series
  // The traced u is the u the time series records as demanded, cycle by cycle.
  const auto field = [](const std::string& row, int k) {
    std::istringstream in(row);
    std::string f;
    for (int i = 0; i <= k; ++i) std::getline(in, f, ',');
    return std::stod(f);
  };
  std::istringstream head(series[0]);
  int u_col = -1, i = 0;
  for (std::string f; std::getline(head, f, ','); ++i)
    if (f == "u.u1") u_col = i;
  ASSERT_GE(u_col, 0) << series[0];
  for (size_t k = 1; k < trace.size(); k += 97) {
    EXPECT_DOUBLE_EQ(field(trace[k], 0), field(series[k], 0)) << k;
    EXPECT_NEAR(field(trace[k], 1), field(series[k], u_col), 1e-9 * (1 + std::abs(field(trace[k], 1)))) << k;
  }
  const auto bad = run("simulate " + scenario + " --out run2 --quiet --trace 'u,no such signal'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("no signal 'no such signal'"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run2"));  // checked before any output is written
  const auto not_graph = run("simulate '" + kExamples + "/scenarios/cartpole_end_stop.yaml' --out run3 --quiet --trace u");
  EXPECT_EQ(not_graph.exit_code, 1);
  EXPECT_NE(not_graph.err.find("not a controller graph"), std::string::npos) << not_graph.err;
}

TEST_F(ControlCli, ReportCartpoleWritesEveryCaseAndTheSweeps) {
  const auto r = run("report cartpole --out rep --no-plots --quick");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir_ / "rep" / "report.json"));
  // report.json records its build as every summary.json does, and the cases' summaries the same one.
  expect_build_recorded(j, "report.json");
  const auto nominal_summary = nlohmann::json::parse(read_text(dir_ / "rep" / "cases" / "nominal" / "summary.json"));
  EXPECT_EQ(nominal_summary["build"], j["build"]);
  ASSERT_GE(j["cases"].size(), 17u);
  std::map<std::string, nlohmann::json> by;
  for (const auto& c : j["cases"]) by[c["name"]] = c;
  for (const char* n : {"nominal", "case4", "case5", "case6", "case9", "case10", "af_fragile_A", "af_robust_B"}) {
    ASSERT_TRUE(by.count(n)) << n;
    EXPECT_TRUE(by[n]["success"].get<bool>()) << n;
    EXPECT_TRUE(std::filesystem::exists(dir_ / "rep" / "cases" / n / "timeseries.csv")) << n;
  }
  EXPECT_LT(by["nominal"]["time_to_upright"].get<double>(), 2.0);
  // "agrees" compares the thesis' numbers: case 1 comes up, but in the 6th try, not the 3rd.
  EXPECT_TRUE(by["nominal"]["agrees"].get<bool>());
  EXPECT_TRUE(by["case1"]["success"].get<bool>());
  EXPECT_FALSE(by["case1"]["agrees"].get<bool>());
  ASSERT_EQ(by["case1"]["comparison"].size(), 1u);
  EXPECT_EQ(by["case1"]["comparison"][0]["quantity"], "tries");
  EXPECT_EQ(by["case1"]["comparison"][0]["thesis"].get<double>(), 3.0);
  EXPECT_EQ(by["case2"]["comparison"].size(), 2u);
  EXPECT_NE(by["case2"]["note"].get<std::string>().find("peak demanded force"), std::string::npos);
  EXPECT_LT(by["case4"]["time_to_upright"].get<double>(), 2.0);
  // --quick sweeps the error only to 0.45 (all must succeed; the full sweep reaches the documented
  // 0.75, docs/cartpole.md); the period sweep is the full one: 0.14 s as documented (the thesis: < 0.07 s).
  EXPECT_NEAR(j["thresholds"]["hierarchical"]["max_parameter_error"].get<double>(), 0.45, 1e-9);
  EXPECT_NEAR(j["thresholds"]["hierarchical"]["max_period"].get<double>(), 0.14, 1e-9);
  EXPECT_NE(r.err.find("sweeps hierarchical"), std::string::npos);
  // The minimum time is solved per run (control/cartpole_min_time), not a constant; the ratios use it.
  EXPECT_NEAR(j["min_time"].get<double>(), 1.12, 0.01);
  EXPECT_EQ(j["min_time_method"]["upright_at_rest"]["switch_times"].size(), 2u);
  EXPECT_LT(j["min_time_method"]["band"]["time"].get<double>(), j["min_time"].get<double>());
  EXPECT_NEAR(by["nominal"]["ratio_to_min_time"].get<double>(),
              by["nominal"]["time_to_upright"].get<double>() / j["min_time"].get<double>(), 1e-12);
}

// The biped report in its quick mode (every run cut to 1.5 s): every case with its keys, its files
// and its thesis statement; the unactuated reference falls and is reported as a fall, not an error.
// What the walking cases do is the controller's business and not asserted here.
TEST_F(ControlCli, ReportBipedQuickHasEveryCaseAndReportsTheFall) {
  const auto r = run("report biped --out rep --no-plots --quick");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report: rep/report.json"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_text(dir_ / "rep" / "report.json"));
  EXPECT_EQ(j["quick"], true);
  expect_build_recorded(j, "report.json (biped)");
  std::map<std::string, nlohmann::json> by;
  for (const auto& c : j["cases"]) by[c["name"]] = c;
  const bool mujoco = by.count("mujoco_walk_0.5") > 0;
  EXPECT_EQ(j["cases"].size(), mujoco ? 13u : 11u);
  if (mujoco) {  // the MuJoCo runs: one named by the list, one by its case file's plant.backend
    EXPECT_EQ(by["mujoco_walk_0.5"]["plant"], "mujoco");
    ASSERT_TRUE(by.count("walk_back_0.4_mujoco"));
    EXPECT_EQ(by["walk_back_0.4_mujoco"]["plant"], "mujoco");
  }
  EXPECT_EQ(by["turn_back"]["plant"], "native");
  for (const char* n : {"stand", "walk_0.1", "walk_0.5", "walk_1.0", "walk_1.2", "schedule", "walk_back_0.4", "turn_back",
                        "passive", "simbicon", "simbicon_100hz"}) {
    ASSERT_TRUE(by.count(n)) << n;
    const auto& c = by[n];
    for (const char* key : {"title", "plant", "thesis", "completed", "ended", "t_end", "walk", "max_abs_u", "contacts",
                            "before_fall", "ours", "agrees", "demanded_velocity"})
      EXPECT_TRUE(c.contains(key)) << n << ": " << key;
    for (const char* key : {"fell", "t_fall", "fall_cause", "steps", "distance", "mean_velocity", "step_length",
                            "step_frequency", "cost_of_transport", "max_penetration"})
      EXPECT_TRUE(c["walk"].contains(key)) << n << ": walk." << key;
    EXPECT_LE(c["t_end"].get<double>(), 1.5 + 1e-9) << n;
    EXPECT_EQ(c["max_abs_u"].size(), 10u) << n;  // u1 .. u10
    EXPECT_EQ(c["contacts"].size(), 4u) << n;    // the heels and balls
    for (const auto& [dof, v] : c["contacts"].items())
      EXPECT_NEAR(v["on"].get<double>() + v["off"].get<double>(), c["t_end"].get<double>(), 1e-9) << n << " " << dof;
    for (const char* f : {"timeseries.csv", "events.csv", "summary.json"})
      EXPECT_TRUE(std::filesystem::exists(dir_ / "rep" / "cases" / n / f)) << n << "/" << f;
    const auto summary = nlohmann::json::parse(read_text(dir_ / "rep" / "cases" / n / "summary.json"));
    EXPECT_EQ(summary["completed"], c["completed"]) << n;
    EXPECT_EQ(summary["walk"]["fell"], c["walk"]["fell"]) << n;
  }
  EXPECT_EQ(by["walk_0.5"]["thesis"], "tuned case, steady state after the second step");
  // The SIMBICON baseline is in the report (not a thesis case): at 1 kHz it is up at 1.5 s; at the
  // thesis' 100 Hz it falls before (measured: 0.41 s).
  EXPECT_EQ(by["simbicon"]["controller"], "simbicon");
  EXPECT_TRUE(by["simbicon"]["agrees"].is_null());
  EXPECT_FALSE(by["simbicon"]["walk"]["fell"].get<bool>());
  EXPECT_TRUE(by["simbicon_100hz"]["walk"]["fell"].get<bool>());
  EXPECT_EQ(by["walk_1.2"]["thesis"], "fails");
  EXPECT_EQ(by["walk_0.1"]["thesis"], "stabilised");
  EXPECT_EQ(by["stand"]["thesis"], "");
  EXPECT_TRUE(by["stand"]["agrees"].is_null());
  EXPECT_EQ(by["walk_0.5"]["demanded_velocity"], nlohmann::json::parse("[[0.0, 0.5]]"));
  EXPECT_EQ(by["schedule"]["demanded_velocity"].size(), 7u);

  // Without torques the biped collapses: a fall with its time and cause; the case file's
  // stop_after_fall ends the run 0.5 s later, a stop and no failure.
  const auto& p = by["passive"];
  EXPECT_EQ(p["walk"]["fell"], true);
  ASSERT_TRUE(p["walk"]["t_fall"].is_number());
  EXPECT_GT(p["walk"]["t_fall"].get<double>(), 0.1);
  EXPECT_LT(p["walk"]["t_fall"].get<double>(), 1.0);
  EXPECT_FALSE(p["walk"]["fall_cause"].get<std::string>().empty());
  EXPECT_EQ(p["completed"], false);
  EXPECT_EQ(p["stopped"], true);
  EXPECT_NEAR(p["ended"]["t"].get<double>(), p["walk"]["t_fall"].get<double>() + 0.5, 1e-9);
  EXPECT_EQ(p["before_fall"]["t"], p["walk"]["t_fall"]);
  EXPECT_EQ(p["ours"].get<std::string>().rfind("fell at t = ", 0), 0u) << p["ours"];
  EXPECT_EQ(p["max_abs_u"]["u1"]["applied"], 0.0);
  EXPECT_NE(r.err.find("passive"), std::string::npos) << r.err;  // one progress line per case
  EXPECT_NE(r.err.find("fell at t = "), std::string::npos) << r.err;

  // The stick figures' skeleton: every body, joints in the body frame (the hip 0.32 below the torso centre).
  ASSERT_EQ(j["skeleton"]["bodies"].size(), 11u);
  EXPECT_EQ(j["skeleton"]["bodies"][0]["name"], "torso");
  EXPECT_NEAR(j["skeleton"]["bodies"][0]["points"][0][1].get<double>(), -0.32, 1e-12);
}

// --compare in the quick mode (3 s runs, too short for the 5 strikes a walk needs, no 1000-strike
// runs): both columns with every threshold row, each search starting at its nominal value. The
// bisection itself is tested on known thresholds (tests/report/threshold_test.cpp).
TEST_F(ControlCli, ReportBipedCompareHasBothControllersAndEveryThreshold) {
  const auto r = run("report biped --out rep --no-plots --quick --compare");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir_ / "rep" / "report.json"));
  ASSERT_TRUE(j.contains("comparison"));
  const auto& cols = j["comparison"]["columns"];
  ASSERT_EQ(cols.size(), 2u);
  EXPECT_EQ(cols[0]["name"], "ours");
  EXPECT_EQ(cols[1]["name"], "simbicon");
  EXPECT_EQ(cols[0]["sampling_period"], 0.01);
  EXPECT_EQ(cols[1]["sampling_period"], 0.001);
  const std::vector<std::string> common = {"push backward", "push forward", "sampling period", "robot's masses up",
                                           "robot's masses down", "joint noise"};
  for (int c = 0; c < 2; ++c) {
    std::vector<std::string> whats;
    for (const auto& t : cols[c]["thresholds"]) {
      whats.push_back(t["what"]);
      ASSERT_FALSE(t["tried"].empty()) << t["what"];
      EXPECT_EQ(t["tried"][0][0], t["nominal"]) << t["what"];
      EXPECT_EQ(t["tried"][0][1], t["nominal_passes"]) << t["what"];
    }
    std::vector<std::string> want = c == 0 ? std::vector<std::string>{"demanded velocity up", "demanded velocity down"}
                                           : std::vector<std::string>{"torso lean up", "torso lean down"};
    want.insert(want.end(), common.begin(), common.end());
    if (c == 0) want.push_back("joint noise, with the fusion");  // ours' fusion option, its own row
    EXPECT_EQ(whats, want) << c;
    EXPECT_TRUE(cols[c]["long_run"].is_null());
    for (const char* t : {"step_up_3cm", "step_down_3cm", "slope_up_5pct", "slope_down_5pct"})
      EXPECT_TRUE(cols[c]["terrain"].contains(t)) << c << " " << t;
    EXPECT_NE(cols[c]["terrain"]["slope_up_5pct"]["scenario"].get<std::string>().find(c == 0 ? "/slope_up_5pct.yaml" : "/simbicon_slope_up_5pct.yaml"),
              std::string::npos);
  }
  EXPECT_NE(r.err.find("compare ours"), std::string::npos) << r.err;  // progress per trial
  EXPECT_NE(r.err.find("compare simbicon"), std::string::npos) << r.err;
}

TEST_F(ControlCli, ReportUsageErrors) {
  const auto r = run("report walker --out rep");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("walker"), std::string::npos) << r.err;
  const auto f = run("report cartpole --out rep --full --quick --no-plots");
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_EQ(f.err, "error: report cartpole: --full adds fusion variants to a part --quick leaves out\n");
  const auto j = run("report cartpole --out rep --jobs 0 --no-plots");
  EXPECT_EQ(j.exit_code, 2) << j.err;
  EXPECT_NE(j.err.find("--jobs"), std::string::npos) << j.err;
  const auto h = run("report --help");
  EXPECT_EQ(h.exit_code, 0);
  for (const char* s : {"cartpole | biped", "--full", "--compare", "--quick", "dyadic report biped --out DIR"})
    EXPECT_NE(h.out.find(s), std::string::npos) << s << "\n" << h.out;
}

TEST_F(ControlCli, FusionHelpAndBadInput) {
  // `dyadic fusion` (cmd_fusion.cpp): its help, a scenario without noise, wrong sizes.
  const auto h = run("fusion --help");
  EXPECT_EQ(h.exit_code, 0) << h.err;
  for (const char* s : {"--seeds", "--first", "--steady-state", "--tune-steady-state", "extrapolating with the true"})
    EXPECT_NE(h.out.find(s), std::string::npos) << s << "\n" << h.out;
  const auto quiet = run("fusion '" + kExamples + "/cartpole/cases/nominal.yaml' --seeds 1");
  EXPECT_EQ(quiet.exit_code, 1) << quiet.err;
  EXPECT_NE(quiet.err.find("has no measurement noise"), std::string::npos) << quiet.err;
  const auto sizes = run("fusion '" + kExamples + "/cartpole/cases/case8.yaml' --seeds 1 --steady-state 1");
  EXPECT_EQ(sizes.exit_code, 1) << sizes.err;
  EXPECT_NE(sizes.err.find("--steady-state needs 2 values"), std::string::npos) << sizes.err;
  const auto both = run("fusion '" + kExamples + "/cartpole/cases/case8.yaml' --steady-state 1,2 --tune-steady-state 1001");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  // One seed: JSON with every variant, the steady-state one with its gain.
  const auto one = run("fusion '" + kExamples + "/cartpole/cases/case8.yaml' --seeds 1 --first 2 --steady-state 0.44,4.3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (const char* s : {"\"p = 0.4, true acceleration\"", "\"steady state\"", "\"vv\"", "\"first_seed\": 2"})
    EXPECT_NE(one.out.find(s), std::string::npos) << s;
}

}  // namespace
