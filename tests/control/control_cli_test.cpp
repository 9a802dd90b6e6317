// `dyadic controller show` and `dyadic report cartpole` as a user runs them (subprocess).
#include <map>

#include <nlohmann/json.hpp>

#include "../cli/dyadic_process.hpp"

namespace {

using dyadic::testing::read_text;
const std::string kExamples = DYADIC_EXAMPLES_DIR;

class ControlCli : public dyadic::testing::DyadicProcessTest {};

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

TEST_F(ControlCli, ReportCartpoleWritesEveryCaseAndTheSweeps) {
  const auto r = run("report cartpole --out rep --no-plots --quick");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir_ / "rep" / "report.json"));
  ASSERT_GE(j["cases"].size(), 17u);
  std::map<std::string, nlohmann::json> by;
  for (const auto& c : j["cases"]) by[c["name"]] = c;
  for (const char* n : {"nominal", "case4", "case5", "case6", "case9", "case10", "af_fragile_A", "af_robust_B"}) {
    ASSERT_TRUE(by.count(n)) << n;
    EXPECT_TRUE(by[n]["success"].get<bool>()) << n;
    EXPECT_TRUE(std::filesystem::exists(dir_ / "rep" / "cases" / n / "timeseries.csv")) << n;
  }
  EXPECT_LT(by["nominal"]["time_to_upright"].get<double>(), 2.0);
  EXPECT_LT(by["case4"]["time_to_upright"].get<double>(), 2.0);
  // --quick sweeps the error only to 0.45 (all must succeed; the full sweep reaches the documented
  // 0.75, docs/cartpole.md); the period sweep is the full one: 0.14 s as documented (the thesis: < 0.07 s).
  EXPECT_NEAR(j["thresholds"]["hierarchical"]["max_parameter_error"].get<double>(), 0.45, 1e-9);
  EXPECT_NEAR(j["thresholds"]["hierarchical"]["max_period"].get<double>(), 0.14, 1e-9);
  EXPECT_NE(r.err.find("sweeps hierarchical"), std::string::npos);
}

}  // namespace
