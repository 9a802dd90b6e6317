// `dyadic simulate SCENARIO --plant mujoco` on a scenario MuJoCo cannot integrate (a pendulum on a
// spring far too stiff for its 10 ms Euler step): the plant's failure ends the run, which is an
// outcome (exit 0) with one line on stderr naming the time and the dof, the files written up to
// the failure and summary.json saying so, instead of MuJoCo's silent reset; and no MUJOCO_LOG.TXT in
// the working directory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "dyadic_process.hpp"

namespace {

using dyadic::testing::lines_of;

class SimulateMujoco : public dyadic::testing::DyadicProcessTest {
 protected:
  void write_scenario(const std::string& mujoco, const std::string& plant_keys = "") {
    write("stiff.yaml",
          "name: stiff\nspace: planar\nbodies:\n  - {name: rod, mass: 1.0, inertia: 1/12}\nhinges:\n"
          "  - name: pivot\n    alpha: ground\n    beta: rod\n    links:\n      - offset: [0, -0.5]\n"
          "      - {rotation: pin, dof: {name: swing, spring: {stiffness: 1e6}}}\n");
    write("stiff_run.yaml",
          "model: stiff.yaml\nduration: 1\nsampling_period: 0.01\ninitial: {swing: 0.1}\n"
          "measurement: {dofs: [swing]}\ncontroller: {type: zero}\nplant: {" + plant_keys + "mujoco: " + mujoco + "}\n");
  }
};

TEST_F(SimulateMujoco, InstabilityEndsTheRunWithOneLineTheTimeAndTheDof) {
  write_scenario("{timestep: 0.01, integrator: Euler}");
  const auto r = run("simulate stiff_run.yaml --out out --plant mujoco --quiet");
  if (r.err.find("not part of this build") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("simulate: the run ended at t = ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(": MuJoCo plant stopped at t = "), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("unstable"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("dof 'swing'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("\"completed\": false"), std::string::npos) << lines[0];
  const auto j = nlohmann::json::parse(dyadic::testing::read_text(dir_ / "out" / "summary.json"));
  EXPECT_EQ(j["completed"], false);
  EXPECT_NE(j["ended"]["reason"].get<std::string>().find("dof 'swing'"), std::string::npos) << j["ended"];
  const double t = j["ended"]["t"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
  EXPECT_LE(j["duration"].get<double>(), t);  // the last sample, at or before the failure
  EXPECT_EQ(j["samples"].get<long long>(), std::llround(j["duration"].get<double>() / 0.01) + 1);
  const auto rows = lines_of(dyadic::testing::read_text(dir_ / "out" / "timeseries.csv"));
  EXPECT_EQ(static_cast<long long>(rows.size()), j["samples"].get<long long>() + 1);  // the header and every sample
  EXPECT_FALSE(std::filesystem::exists(dir_ / "MUJOCO_LOG.TXT"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "MUJOCO_LOG.TXT"));
  EXPECT_GE(j["plant_warnings"]["bad_qacc"].get<long>() + j["plant_warnings"]["bad_qvel"].get<long>() +
                j["plant_warnings"]["bad_qpos"].get<long>(), 1) << j["plant_warnings"];
}

// on_warning: count lets MuJoCo go on as it does (it resets the state) and counts what it warned.
TEST_F(SimulateMujoco, CountedWarningsRunThroughAndAreInTheSummary) {
  write_scenario("{timestep: 0.01, integrator: Euler, on_warning: count}");
  const auto r = run("simulate stiff_run.yaml --out out --plant mujoco --quiet");
  if (r.err.find("not part of this build") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(dyadic::testing::read_text(dir_ / "out" / "summary.json"));
  EXPECT_EQ(j["completed"], true);
  long n = 0;
  for (const auto& [k, v] : j["plant_warnings"].items()) n += v.get<long>();
  EXPECT_GE(n, 1) << j["plant_warnings"];
  write_scenario("{on_warning: maybe}");
  const auto bad = run("simulate stiff_run.yaml --out out2 --plant mujoco --quiet");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("stiff_run.yaml:7: plant.mujoco.on_warning:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("expected stop or count"), std::string::npos) << bad.err;
}

TEST_F(SimulateMujoco, AStableStepRunsThrough) {
  write_scenario("{timestep: 1e-4, integrator: RK4}");  // omega dt = 0.17
  const auto r = run("simulate stiff_run.yaml --out out --plant mujoco --quiet");
  if (r.err.find("not part of this build") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "MUJOCO_LOG.TXT"));
}

// A scenario that names its plant (plant.backend) runs there without --plant; --plant overrides
// it, with one line on stderr (also with --quiet), and summary.json says which plant ran.
TEST_F(SimulateMujoco, TheScenariosBackendIsThePlantUnlessPlantOverridesIt) {
  write_scenario("{timestep: 1e-4, integrator: RK4}", "backend: mujoco, ");
  const auto r = run("simulate stiff_run.yaml --out out --quiet");
  if (r.err.find("not part of this build") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(nlohmann::json::parse(dyadic::testing::read_text(dir_ / "out" / "summary.json"))["plant"], "mujoco");
  const auto n = run("simulate stiff_run.yaml --out out2 --plant native --quiet");
  EXPECT_EQ(n.exit_code, 0) << n.err;
  EXPECT_EQ(n.err, "simulate: --plant native instead of the scenario's plant.backend mujoco\n");
  EXPECT_EQ(nlohmann::json::parse(dyadic::testing::read_text(dir_ / "out2" / "summary.json"))["plant"], "native");
  const auto same = run("simulate stiff_run.yaml --out out3 --plant mujoco --quiet");
  EXPECT_EQ(same.err, "");
}

}  // namespace
