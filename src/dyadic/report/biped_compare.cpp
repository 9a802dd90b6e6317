#include "dyadic/report/biped_compare.hpp"

#include <any>
#include <cmath>
#include <future>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "dyadic/control/biped_controller.hpp"
#include "dyadic/control/simbicon.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/report/biped_report.hpp"
#include "dyadic/report/cases.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/scenario_run.hpp"
#include "dyadic/report/threshold.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::report::biped {
namespace {

constexpr double kWalkDuration = 30.0;  // s: a threshold run
constexpr int kMinSteps = 5;            // strikes for a run that walks (not standing in place)
constexpr double kPushAt = 5.0, kPushFor = 0.1, kPushAfter = 5.0;  // s
constexpr double kFusionSigmaA = 10.0;  // rad/s^2: the fusion's prediction error (docs/biped.md)

struct Column {
  std::string name, scenario;
  bool simbicon = false;
  std::string terrain_prefix;  ///< the terrain cases are <prefix>step_up_3cm.yaml, ...
};

sim::WalkMetrics walk_of(const sim::Scenario& sc) {
  const ScenarioRun r = run_scenario(sc, "native", nullptr);
  if (!r.walk) throw std::invalid_argument("report biped --compare: " + sc.file + " has no contacts to score");
  return *r.walk;
}

bool walks(const sim::WalkMetrics& w) { return !w.fell && w.steps >= kMinSteps; }

int torso_of(const model::Model& m) {
  const int b = m.body_index("torso");
  if (b < 0) throw std::invalid_argument("report biped --compare: the model has no body 'torso'");
  return b;
}

/// A threshold row: the search, each trial logged on stderr, the bracket and what the last run
/// that walked measured.
template <class Vary>
json threshold_row(const Column& c, const sim::Scenario& base, const std::string& what, const std::string& unit,
                   const ThresholdSearch& s, Vary vary, bool push = false) {
  json last_walk = nullptr;
  const auto passes = [&](double x) {
    sim::Scenario sc = base;
    vary(sc, x);
    const sim::WalkMetrics w = walk_of(sc);
    const bool ok = push ? !w.fell : walks(w);
    fmt::print(stderr, "compare {:<9} {:<22} {:>9.4g} {:<5} {}\n", c.name, what, x, unit,
               ok ? fmt::format("walks ({} strikes)", w.steps) : fmt::format("fails ({})", w.fell ? w.fall_cause : "too few strikes"));
    // The search's passing trials move away from the nominal value, so the last one is the farthest.
    if (ok) last_walk = {{"value", x}, {"mean_velocity", optional_number(w.mean_velocity)}, {"steps", w.steps}};
    return ok;
  };
  json j = to_json(find_threshold(s, passes));
  j["what"] = what, j["unit"] = unit, j["nominal"] = s.nominal, j["tol"] = s.tol, j["limit"] = s.limit;
  j["farthest_walk"] = last_walk;
  return j;
}

json column(const Column& c, const std::string& dir, bool quick) {
  sim::Scenario base = load_case(dir, c.scenario);
  set_duration(base, quick ? 3.0 : kWalkDuration);
  const double T = base.sampling_period, tol_scale = quick ? 4.0 : 1.0;
  json col;
  col["name"] = c.name, col["scenario"] = base.file, col["sampling_period"] = T;
  const sim::WalkMetrics nominal = walk_of(base);
  col["nominal"] = {{"walks", walks(nominal)}, {"steps", nominal.steps},
                    {"mean_velocity", optional_number(nominal.mean_velocity)},
                    {"cost_of_transport", optional_number(nominal.cost_of_transport)},
                    {"step_frequency", optional_number(nominal.step_frequency)}};
  json rows = json::array();
  if (!c.simbicon) {
    const double v0 = std::any_cast<const control::BipedControllerOptions&>(base.controller.external).velocity.front().second;
    rows.push_back(threshold_row(c, base, "demanded velocity up", "m/s", {v0, 0.1, 2.0, 0.025 * tol_scale}, set_velocity));
    rows.push_back(threshold_row(c, base, "demanded velocity down", "m/s", {v0, -0.1, -0.5, 0.025 * tol_scale}, set_velocity));
  } else {
    // SIMBICON has no velocity demand: its speed follows the torso's lean (ramped in over 2 s).
    const auto set_lean = [](sim::Scenario& sc, double lean) {
      auto o = std::any_cast<control::SimbiconOptions>(sc.controller.external);
      o.torso_lean = lean, o.lean_ramp = 2.0;
      sc.controller.external = o;
    };
    const double l0 = std::any_cast<const control::SimbiconOptions&>(base.controller.external).torso_lean;
    rows.push_back(threshold_row(c, base, "torso lean up", "rad", {l0, 0.05, 0.5, 0.01 * tol_scale}, set_lean));
    rows.push_back(threshold_row(c, base, "torso lean down", "rad", {l0, -0.05, -0.5, 0.01 * tol_scale}, set_lean));
  }
  const int torso = torso_of(base.model);
  const auto push = [&](sim::Scenario& sc, double impulse) {
    set_duration(sc, kPushAt + kPushAfter);
    sim::Disturbance d;
    d.t = kPushAt, d.body = torso, d.kind = sim::Disturbance::Kind::force, d.duration = kPushFor;
    d.value = ga::Vec3{impulse / kPushFor, 0.0, 0.0};
    sc.disturbances = {d};
  };
  rows.push_back(threshold_row(c, base, "push backward", "N s", {0.0, -10.0, -400.0, 2.5 * tol_scale}, push, true));
  rows.push_back(threshold_row(c, base, "push forward", "N s", {0.0, 10.0, 400.0, 2.5 * tol_scale}, push, true));
  rows.push_back(threshold_row(c, base, "sampling period", "s", {T, T, 0.05, 0.1 * T * tol_scale},
                               set_period));
  const model::Model nominal_model = base.model;
  const auto mass = [&](sim::Scenario& sc, double e) {
    sc.controller_model_override = nominal_model;  // the controller keeps the nominal model
    for (auto& b : sc.model.bodies) b.mass *= 1.0 + e, b.inertia = (1.0 + e) * b.inertia;
  };
  rows.push_back(threshold_row(c, base, "robot's masses up", "e", {0.0, 0.05, 0.9, 0.01 * tol_scale}, mass));
  rows.push_back(threshold_row(c, base, "robot's masses down", "e", {0.0, -0.05, -0.6, 0.01 * tol_scale}, mass));
  rows.push_back(threshold_row(c, base, "joint noise", "rad", {0.0, 0.001, 0.1, 0.0005 * tol_scale}, set_joint_noise));
  if (!c.simbicon) {
    // Ours with its `fusion:` option: the steady-state gain of the noise the sensors have, with the
    // prediction's sigma_a = 10 of docs/biped.md (chosen on walk_0.5 at sigma 0.01, seeds 1-40).
    const auto fused = [](sim::Scenario& sc, double sigma) {
      set_joint_noise(sc, sigma);
      auto& o = std::any_cast<control::BipedControllerOptions&>(sc.controller.external);
      o.fusion = {};
      if (sigma > 0)
        o.fusion = control::steady_state_gains(sc.sampling_period, sc.measurement.sigma_q, sc.measurement.sigma_qdot,
                                               std::vector<double>(sc.measurement.sigma_q.size(), kFusionSigmaA));
    };
    rows.push_back(threshold_row(c, base, "joint noise, with the fusion", "rad", {0.0, 0.001, 0.1, 0.0005 * tol_scale}, fused));
  }
  col["thresholds"] = rows;
  // The terrain cases (the ground profile from x = 2 m; the controller is told nothing).
  json terrain = json::object();
  for (const char* t : {"step_up_3cm", "step_down_3cm", "slope_up_5pct", "slope_down_5pct"}) {
    sim::Scenario sc = load_case(dir, c.terrain_prefix + t);
    if (quick) set_duration(sc, 3.0);
    const sim::WalkMetrics w = walk_of(sc);
    fmt::print(stderr, "compare {:<9} {:<22} {}\n", c.name, t,
               w.fell ? fmt::format("fell at {:.2f} s", w.t_fall.value_or(-1.0)) : fmt::format("no fall, {} strikes", w.steps));
    terrain[t] = {{"scenario", sc.file}, {"duration", sc.duration}, {"fell", w.fell}, {"t_fall", optional_number(w.t_fall)},
                  {"steps", w.steps}, {"distance", w.distance}};
  }
  col["terrain"] = terrain;
  // To 1000 strikes at the nominal step frequency (with 10 % and 5 s to spare).
  const double f = nominal.step_frequency.value_or(0.0);
  if (f > 0 && !quick) {
    sim::Scenario sc = base;
    set_duration(sc, std::ceil(1000.0 / f * 1.1 + 5.0));
    const sim::WalkMetrics w = walk_of(sc);
    fmt::print(stderr, "compare {:<9} 1000 strikes: {} strikes in {:.0f} s{}\n", c.name, w.steps, sc.duration,
               w.fell ? fmt::format(", fell at {:.2f} s", w.t_fall.value_or(-1.0)) : "");
    col["long_run"] = {{"duration", sc.duration}, {"steps", w.steps}, {"fell", w.fell},
                       {"t_fall", optional_number(w.t_fall)},
                       {"mean_velocity", optional_number(w.mean_velocity)}};
  } else {
    col["long_run"] = nullptr;
  }
  return col;
}

}  // namespace

json compare_controllers(const CompareOptions& o) {
  const std::string& dir = o.cases_dir;
  const bool quick = o.quick;
  const Column hier{"ours", "walk_0.5", false, ""}, simb{"simbicon", "simbicon", true, "simbicon_"};
  auto other = std::async(std::launch::async, [&] { return column(simb, dir, quick); });
  json ours = column(hier, dir, quick);
  json j;
  j["walks"] = fmt::format("no fall in {} s and at least {} strikes", kWalkDuration, kMinSteps);
  j["push"] = fmt::format("a horizontal force on the torso for {} s from t = {} s; survived = no fall {} s later", kPushFor, kPushAt,
                          kPushAfter);
  j["model_error"] = "the plant's masses and inertias times (1 + e); the controller keeps the nominal model";
  j["noise"] = "sigma on every measured joint angle [rad], 10 sigma on its rate [rad/s]";
  j["columns"] = {ours, other.get()};
  return j;
}

}  // namespace dyadic::report::biped
