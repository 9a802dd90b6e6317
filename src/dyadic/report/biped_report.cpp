#include "dyadic/report/biped_report.hpp"

#include <algorithm>
#include <any>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#include "dyadic/control/biped_controller.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/report/biped_compare.hpp"
#include "dyadic/report/cases.hpp"
#include "dyadic/report/rows.hpp"
#include "dyadic/report/run_list.hpp"
#include "dyadic/report/scenario_run.hpp"

namespace dyadic::report::biped {

namespace fs = std::filesystem;

void set_velocity(sim::Scenario& sc, double v) {
  auto o = std::any_cast<control::BipedControllerOptions>(sc.controller.external);
  o.velocity = {{0.0, v}};
  sc.controller.external = o;
}

void set_joint_noise(sim::Scenario& sc, double sigma) {
  const std::size_t n = sc.measurement.dofs.size();
  sc.measurement.sigma_q.assign(n, sigma);
  sc.measurement.sigma_qdot.assign(n, 10.0 * sigma);
}

namespace {

std::string fmt_opt(const std::optional<double>& v, const char* f) {
  return v ? fmt::format(fmt::runtime(f), *v) : std::string("—");
}

}  // namespace

std::string statement(const sim::WalkMetrics& w, const sim::RunSummary& r, double scheduled) {
  std::string s;
  if (w.fell) {
    s = fmt::format("fell at t = {:.2f} s ({}) after {} step{}", *w.t_fall, w.fall_cause, w.steps, w.steps == 1 ? "" : "s");
  } else if (!r.completed()) {
    s = fmt::format("did not fall, but the run ended at t = {:.2f} s", r.ended_t);  // not stopped: no fall
  } else if (w.steps == 0) {
    s = fmt::format("stood {:.3g} s without a step, torso moved {:.2f} m", r.t_end, w.distance);
  } else {
    s = fmt::format("up for {:.3g} s: {} step{}, torso moved {:.2f} m, mean velocity after 5 s {} m/s", r.t_end,
                    w.steps, w.steps == 1 ? "" : "s", w.distance, fmt_opt(w.mean_velocity, "{:.2f}"));
  }
  if (r.stopped()) s += fmt::format("; the run stopped at t = {:.2f} s of {:.3g} s", r.ended_t, scheduled);
  else if (r.plant_failed()) s += fmt::format("; the plant failed at t = {:.2f} s of {:.3g} s", r.ended_t, scheduled);
  return s;
}

Ending ending(const sim::WalkMetrics& w, const sim::RunSummary& r, double demanded) {
  const bool failed = w.fell || r.plant_failed();
  return {.succeeded = !failed && w.mean_velocity && *w.mean_velocity >= 0.5 * demanded, .failed = failed};
}

namespace {

/// Per actuator the peak |u| (demanded, applied) and per contact switch the time it was on and how
/// often it changed, over the run and up to a time (the fall: what the robot does after it is no
/// gait, and the plant's inputs may blow up before it fails). A switch's value at t_k counts for
/// [t_k, t_k+1). Also the torso's x up to that time. (The strikes are the walk metrics', which end
/// at the fall and ignore bounces.)
class BipedTrace final : public sim::RunObserver {
 public:
  explicit BipedTrace(const model::Model& m) : m_(m), dofs_(m.contact_dofs()) {}
  void on_sample(const sim::Sample& s) override {
    t_.push_back(s.t);
    x_.push_back(s.state->X[1].x);
    ud_.insert(ud_.end(), s.u_demanded.begin(), s.u_demanded.end());
    ua_.insert(ua_.end(), s.u_applied.begin(), s.u_applied.end());
    c_.insert(c_.end(), s.y->contact.begin(), s.y->contact.end());
  }
  /// Up to and including the last sample at or before `until`.
  json summary(double until) const {
    const std::size_t na = m_.actuators.size(), nc = dofs_.size();
    std::size_t n = 0;
    while (n < t_.size() && t_[n] <= until + 1e-12) ++n;
    json peaks = json::object();
    for (std::size_t p = 0; p < na; ++p) {
      double d = 0, a = 0;
      for (std::size_t k = 0; k < n; ++k) d = std::max(d, std::abs(ud_[k * na + p])), a = std::max(a, std::abs(ua_[k * na + p]));
      peaks[m_.actuators[p].name] = {{"demanded", d}, {"applied", a}};
    }
    json contacts = json::object();
    const double span = n ? t_[n - 1] - t_[0] : 0.0;
    for (std::size_t i = 0; i < nc; ++i) {
      double on = 0;
      long long sw = 0;
      for (std::size_t k = 1; k < n; ++k) {
        on += c_[(k - 1) * nc + i] ? t_[k] - t_[k - 1] : 0.0;
        sw += (c_[k * nc + i] != 0) != (c_[(k - 1) * nc + i] != 0);
      }
      const model::Dof& d = m_.dofs[dofs_[i]];
      contacts[d.name] = {{"hinge", m_.hinges[d.hinge].name}, {"on", on}, {"off", std::max(span - on, 0.0)}, {"switches", sw}};
    }
    return {{"t", n ? t_[n - 1] : 0.0}, {"distance", n ? x_[n - 1] - x_[0] : 0.0}, {"max_abs_u", peaks},
            {"contacts", contacts}};
  }

 private:
  const model::Model& m_;
  std::vector<int> dofs_;
  std::vector<double> t_, x_, ud_, ua_;
  std::vector<char> c_;
};

/// The demanded torso velocity as (t, v) points, or an empty list for another controller.
json demanded_velocity(const sim::Scenario& sc) {
  json pts = json::array();
  if (sim::controller_name(sc.controller) != "biped_hierarchical") return pts;
  const auto& o = std::any_cast<const control::BipedControllerOptions&>(sc.controller.external);
  for (const auto& [t, v] : o.velocity) pts.push_back({t, v});
  return pts;
}

/// The bodies as the stick figures draw them: per body its joint points (the inner frame origins of
/// its hinges, mechanics::Kinematics) in its own frame, from the initial state; per foot also its
/// contact points. The figure joins a body's points in order, or, for a body with one point (the
/// forearms), that point and its mirror image through the centre.
json skeleton(const sim::Scenario& sc) {
  const model::Model& m = sc.model;
  const model::State st = sim::initial_state(sc);
  mechanics::Kinematics kin(m);
  kin.update(m, st);
  std::vector<json> points(m.num_bodies() + 1, json::array());
  for (int a = 0; a < m.num_hinges(); ++a) {
    const model::Hinge& h = m.hinges[a];
    if (h.links.size() < 2) continue;
    const ga::Vec3 p = kin.frame(a, 1).s;
    for (int b : {h.alpha, h.beta}) {
      if (b <= 0) continue;
      const ga::Vec3 local = ga::rotate_inverse(st.R[b], p - st.X[b]);
      points[b].push_back({local.x, local.y});
    }
  }
  json bodies = json::array();
  for (int b = 1; b <= m.num_bodies(); ++b) {
    // Order along the body: by the coordinate with the larger spread (legs and torso along e2, feet e1).
    std::vector<std::pair<double, double>> pts;
    for (const auto& p : points[b]) pts.emplace_back(p[0].get<double>(), p[1].get<double>());
    double sx = 0, sy = 0;
    for (const auto& [x, y] : pts) sx = std::max(sx, std::abs(x)), sy = std::max(sy, std::abs(y));
    std::sort(pts.begin(), pts.end(), [&](const auto& l, const auto& r) { return sx > sy ? l.first < r.first : l.second < r.second; });
    pts.erase(std::unique(pts.begin(), pts.end(), [](const auto& l, const auto& r) {
                return std::abs(l.first - r.first) < 1e-9 && std::abs(l.second - r.second) < 1e-9;
              }), pts.end());
    json jp = json::array();
    for (const auto& [x, y] : pts) jp.push_back({x, y});
    bodies.push_back({{"name", m.bodies[b].name}, {"points", jp}});
  }
  return {{"bodies", bodies}, {"note", "joint points in each body's frame (x along e1, y along e2), from the initial state"}};
}

json walk_json(const sim::WalkMetrics& w) {
  return {{"fell", w.fell},
          {"t_fall", optional_number(w.t_fall)},
          {"fall_cause", w.fell ? json(w.fall_cause) : json(nullptr)},
          {"steps", w.steps},
          {"distance", w.distance},
          {"mean_velocity", optional_number(w.mean_velocity)},
          {"step_length", optional_number(w.step_length)},
          {"step_frequency", optional_number(w.step_frequency)},
          {"work", w.work},
          {"cost_of_transport", optional_number(w.cost_of_transport)},
          {"max_penetration", w.max_penetration}};
}

struct Outcome {
  ScenarioRun run;
  json trace;  ///< peaks and contacts
  std::string statement(double scheduled) const { return biped::statement(*run.walk, run.summary, scheduled); }
};

Outcome run_biped(const sim::Scenario& sc, const std::string& plant, const RunFiles* files) {
  BipedTrace trace(sc.model);
  Outcome o;
  o.run = run_scenario(sc, plant, files, &trace);
  if (!o.run.walk) throw std::invalid_argument("report biped: the model of " + sc.file + " has no contacts to score");
  const json whole = trace.summary(o.run.summary.t_end);
  o.trace = {{"max_abs_u", whole["max_abs_u"]}, {"contacts", whole["contacts"]}};
  // Up to the fall: what the report's table shows for a robot that fell.
  o.trace["before_fall"] = o.run.walk->t_fall ? trace.summary(*o.run.walk->t_fall) : json(nullptr);
  return o;
}

/// A sweep of walk_0.5: per value the scenario `vary` makes, one run (no files); the short record.
template <class Vary>
json sweep(const sim::Scenario& base, const std::string& key, const std::vector<double>& values, Vary vary,
           const std::string& label) {
  json points = json::array();
  for (double v : values) {
    sim::Scenario sc = base;
    vary(sc, v);
    const Outcome o = run_biped(sc, "native", nullptr);
    const sim::WalkMetrics& w = *o.run.walk;
    const double scheduled = static_cast<double>(sc.periods) * sc.sampling_period;
    fmt::print(stderr, "sweep {:<10} {} = {:<6g} {}\n", label, key, v, o.statement(scheduled));
    json p = {{key, v}};
    p.update(run_fields(o.run.summary));
    p["walk"] = walk_json(w);
    p["ours"] = o.statement(scheduled);
    points.push_back(p);
  }
  return points;
}

}  // namespace

json run_report(const ReportOptions& o) {
  const std::string& dir = o.cases_dir;
  const fs::path out(o.out);
  fs::create_directories(out);
  json rep;
  rep["title"] = "Biped benchmark (thesis section 6.2.3)";
  rep["command"] = "dyadic report biped --out " + o.out + (o.full ? " --full" : "") + (o.quick ? " --quick" : "");
  rep["build"] = o.build;
  rep["quick"] = o.quick;
  rep["quick_duration"] = o.quick ? json(kQuickDuration) : json(nullptr);
  json jc = json::array();
  const ReportList list = load_benchmark_list(o.list_file, "biped");
  const auto& all = list.runs;
  std::optional<json> skel;
  int i = 0;
  for (const ReportRun& c : all) {
    ++i;
    sim::Scenario sc = load_case(dir, c.scenario);
    const std::string plant = sc.plant_backend(c.plant);
    if (plant == "mujoco" && !sim::plant_available("mujoco")) {
      progress(i, static_cast<int>(all.size()), c.name, plant, "skipped: the MuJoCo plant is not part of this build");
      continue;
    }
    const sim::ReportInfo& info = report_info(list, c, sc);
    if (o.quick && sc.duration > kQuickDuration) set_duration(sc, kQuickDuration);
    if (!skel) skel = skeleton(sc);
    const double scheduled = static_cast<double>(sc.periods) * sc.sampling_period;
    const RunFiles files{out / "cases" / c.name, o.build};
    json j;
    j["name"] = c.name, j["title"] = info.title, j["plant"] = plant, j["dir"] = "cases/" + c.name;
    j["scenario"] = sc.file, j["controller"] = sim::controller_name(sc.controller);
    j["thesis"] = info.thesis, j["thesis_figures"] = info.figures;
    j["duration"] = scheduled, j["sampling_period"] = sc.sampling_period;
    j["demanded_velocity"] = demanded_velocity(sc);
    try {
      const Outcome r = run_biped(sc, plant, &files);
      const sim::WalkMetrics& w = *r.run.walk;
      j.update(run_fields(r.run.summary));
      j["walk"] = walk_json(w);
      j.update(r.trace);
      j["ours"] = r.statement(scheduled);
      const json& dv = j["demanded_velocity"];
      j["agrees"] = agreement(info, ending(w, r.run.summary, dv.empty() ? 0.0 : dv.back()[1].get<double>()), {}).agrees;
      j["error"] = nullptr;
      progress(i, static_cast<int>(all.size()), c.name, plant,
               fmt::format("{} (wall {:.1f} s)", j["ours"].get<std::string>(), r.run.summary.wall_seconds));
    } catch (const std::runtime_error& e) {
      // The controller failed (e.g. a non-finite input): this case has no result, the others go on.
      j["completed"] = false, j["error"] = e.what();
      j["ours"] = std::string("no result: ") + e.what();
      j["agrees"] = nullptr;
      progress(i, static_cast<int>(all.size()), c.name, plant, j["ours"].get<std::string>());
    }
    jc.push_back(j);
  }
  rep["cases"] = jc;
  rep["skeleton"] = skel ? *skel : json(nullptr);

  if (o.full) {
    sim::Scenario base = load_case(dir, "walk_0.5");
    if (o.quick && base.duration > kQuickDuration) set_duration(base, kQuickDuration);
    json sw;
    std::vector<double> vs;
    for (int k = 1; k <= 15; ++k) vs.push_back(0.1 * k);
    sw["velocity"] = sweep(base, "velocity", vs, set_velocity, "velocity");
    // The controller believes every mass and inertia (1 + e) times the plant's.
    sw["mass_error"] = sweep(base, "error", {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3},
                             [](sim::Scenario& sc, double e) {
                               model::Model m = sc.model;
                               for (auto& b : m.bodies) b.mass *= 1.0 + e, b.inertia = (1.0 + e) * b.inertia;
                               sc.controller_model_override = m;
                             }, "mass");
    sw["sampling"] = sweep(base, "period", {0.005, 0.01, 0.02, 0.03, 0.04}, set_period, "sampling");
    // Every measured joint: sigma on q [rad], 10 sigma on qdot [rad/s].
    sw["noise"] = sweep(base, "sigma", {0.0, 0.001, 0.003, 0.01, 0.03}, set_joint_noise, "noise");
    rep["sweeps"] = sw;
  }
  if (o.compare) rep["comparison"] = compare_controllers({.cases_dir = dir, .quick = o.quick});
  return rep;
}

}  // namespace dyadic::report::biped
