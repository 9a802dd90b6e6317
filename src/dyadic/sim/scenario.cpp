// The scenario file loader (scenario.hpp, docs/scenario-format.md). One pass over the document in
// the order of the format's table; the model files are loaded first, so that every dof and
// actuator name can be checked (with a suggestion) where it is written.
#include "dyadic/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/model/yaml_fields.hpp"
#include "dyadic/sim/walk_metrics.hpp"

namespace dyadic::sim {

const char* to_string(ControllerSpec::Type type) {
  static constexpr const char* names[] = {"zero", "constant", "pd", "external"};  // in the order of the enum
  return names[static_cast<int>(type)];
}

const std::string& controller_name(const ControllerSpec& c) {
  static const std::string builtin[] = {to_string(ControllerSpec::Type::zero), to_string(ControllerSpec::Type::constant),
                                        to_string(ControllerSpec::Type::pd)};
  return c.type == ControllerSpec::Type::external ? c.external_type : builtin[static_cast<int>(c.type)];
}

std::string Scenario::plant_backend(const std::string& chosen) const {
  // By value: `chosen` may be a temporary.
  if (!chosen.empty()) return chosen;
  return backend ? *backend : "native";
}

namespace {

using model::Model;
using model::yaml::Field;
using model::yaml::join;
using model::yaml::Map;
using model::yaml::quote;

constexpr long long kMaxPeriods = 100'000'000;

const std::vector<std::string> kTopKeys = {"name",    "version",         "model",   "controller_model",
                                           "duration", "sampling_period", "initial", "plant",
                                           "actuator_limits", "measurement", "controller", "disturbances", "ground",
                                           "stop_after_fall", "output", "report"};
const std::vector<std::string> kInitialKeys = {"position", "rate"};
const std::vector<std::string> kPlantKeys = {"backend", "method",   "rtol",           "atol",  "max_step",
                                             "rk4_step", "projection_tol", "mujoco"};
const std::vector<std::string> kMujocoKeys = {"timestep", "integrator", "drop_hinges", "contacts", "contact_timeconst",
                                             "on_warning"};
const std::vector<std::string> kMeasurementKeys = {"dofs", "noise", "seed", "contact_tolerance", "contact_debounce"};
const std::vector<std::string> kDebounceKeys = {"on", "off"};
const std::vector<std::string> kNoiseKeys = {"q", "qdot"};
const std::vector<std::string> kControllerKeys = {"type", "delay", "u", "gains"};
const std::vector<std::string> kGainKeys = {"actuator", "dof", "kp", "kd", "q_ref"};
const std::vector<std::string> kOutputKeys = {"csv_every"};
const std::vector<std::string> kDisturbanceKeys = {"t", "body", "impulse", "force", "duration"};
const std::vector<std::string> kGroundKeys = {"profile"};

std::vector<std::string> dof_names(const Model& m) {
  std::vector<std::string> out;
  for (const auto& d : m.dofs) out.push_back(d.name);
  return out;
}

std::vector<std::string> actuator_names(const Model& m) {
  std::vector<std::string> out;
  for (const auto& a : m.actuators) out.push_back(a.name);
  return out;
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

class ScenarioLoader : public model::yaml::Reader {
 public:
  ScenarioLoader(std::string file, std::filesystem::path base, std::span<const ExternalControllerType> extra)
      : Reader(std::move(file), "scenario"), base_(std::move(base)), extra_(extra) {}

  Scenario load(const YAML::Node& root);

 private:
  unsigned long long whole(const Field& f) const;
  std::string model_path(const Field& f) const;
  /// The index of the dof (or actuator) named by f in the plant's model.
  int dof(const Field& f) const;
  int actuator(const Field& f) const;
  /// A map keyed by the names `names` of `what` (a dof-keyed map: "dof").
  Map named_map(const Field& f, const std::string& what, const std::vector<std::string>& names,
                const std::string& kind) const;

  void read_models(const Map& top);
  void read_timing(const Map& top);
  void read_initial(const Field& f);
  void read_plant(const Field& f);
  void read_limits(const Field& f);
  void read_measurement(const Field& f);
  void read_controller(const Field& f);
  void read_disturbances(const Field& f);
  void read_ground(const Field& f);
  ga::Vec3 world_vector(const Field& f) const;
  void read_output(const Field& f);

  std::filesystem::path base_;
  std::span<const ExternalControllerType> extra_;
  Scenario sc_;
};

unsigned long long ScenarioLoader::whole(const Field& f) const {
  const std::string s = text(f);
  unsigned long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec == std::errc::invalid_argument || ptr != s.data() + s.size() || f.node.Tag() == "!")
    fail(f, fmt::format("expected a whole number >= 0, got {}", quote(s)));
  if (ec == std::errc::result_out_of_range) fail(f, fmt::format("{} is too large", quote(s)));
  return v;
}

std::string ScenarioLoader::model_path(const Field& f) const {
  const std::filesystem::path given(text(f));
  if (given.empty()) fail(f, "the path of a model file must not be empty");
  const std::filesystem::path p = given.is_absolute() ? given : (base_ / given).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    fail(f, fmt::format("no such file {} (paths are relative to the scenario file's directory)", quote(p.string())));
  return p.string();
}

int ScenarioLoader::dof(const Field& f) const {
  const std::string n = name(f);
  const auto names = dof_names(sc_.model);
  const int d = index_of(names, n);
  if (d < 0)
    fail(f, fmt::format("unknown dof {}{}; model {} has: {}", quote(n), model::yaml::suggestion(n, names),
                        quote(sc_.model.name), join(names)));
  return d;
}

int ScenarioLoader::actuator(const Field& f) const {
  const std::string n = name(f);
  const auto names = actuator_names(sc_.model);
  const int p = index_of(names, n);
  if (p < 0)
    fail(f, names.empty() ? fmt::format("unknown actuator {}: model {} has no actuators", quote(n), quote(sc_.model.name))
                          : fmt::format("unknown actuator {}{}; model {} has: {}", quote(n),
                                        model::yaml::suggestion(n, names), quote(sc_.model.name), join(names)));
  return p;
}

Map ScenarioLoader::named_map(const Field& f, const std::string& what, const std::vector<std::string>& names,
                              const std::string& kind) const {
  return Map(*this, f, fmt::format("{} (model {})", what, quote(sc_.model.name)), names, kind);
}

Scenario ScenarioLoader::load(const YAML::Node& root) {
  const Field top_field{root, "", model::yaml::line_of(root, 1)};
  const Map top(*this, top_field, "a scenario", kTopKeys);
  if (auto v = top.optional("version"))
    if (number(*v) != 1.0) fail(*v, fmt::format("unsupported format version {} (this loader reads 1)", text(*v)));
  sc_.file = file();
  if (auto n = top.optional("name"))
    sc_.name = text(*n);
  else
    sc_.name = std::filesystem::path(file()).stem().string();

  read_models(top);
  read_timing(top);
  const std::size_t n_dofs = sc_.model.dofs.size(), n_act = sc_.model.actuators.size();
  sc_.initial_q.assign(n_dofs, 0.0);
  sc_.initial_qdot.assign(n_dofs, 0.0);
  if (auto f = top.optional("initial")) read_initial(*f);
  if (auto f = top.optional("plant")) read_plant(*f);
  for (const auto& a : sc_.model.actuators) {
    sc_.u_lower.push_back(a.lower);
    sc_.u_upper.push_back(a.upper);
  }
  if (auto f = top.optional("actuator_limits")) read_limits(*f);
  for (std::size_t d = 0; d < n_dofs; ++d) sc_.measurement.dofs.push_back(static_cast<int>(d));
  if (auto f = top.optional("measurement")) read_measurement(*f);
  sc_.measurement.sigma_q.resize(sc_.measurement.dofs.size(), 0.0);
  sc_.measurement.sigma_qdot.resize(sc_.measurement.dofs.size(), 0.0);
  sc_.controller.u.assign(n_act, 0.0);
  if (auto f = top.optional("controller")) read_controller(*f);
  if (auto f = top.optional("disturbances")) read_disturbances(*f);
  if (auto f = top.optional("ground")) read_ground(*f);
  sc_.measurement.ground = sc_.ground;  // the contact switches touch the real ground
  if (auto f = top.optional("stop_after_fall")) {
    if (!WalkRecorder::applies(sc_.model))
      fail(*f, "needs a legged model (contact normal dofs): the fall is that of the walk metrics");
    sc_.stop_after_fall = nonnegative(*f);
  }
  if (auto f = top.optional("output")) read_output(*f);
  if (auto f = top.optional("report")) sc_.report = read_report_info(*this, *f);
  return std::move(sc_);
}

void ScenarioLoader::read_models(const Map& top) {
  const Field mf = top.required("model");
  sc_.model_file = model_path(mf);
  sc_.model = model::load_model_file(sc_.model_file);
  const auto cf = top.optional("controller_model");
  if (!cf) return;
  sc_.controller_model_file = model_path(*cf);
  Model cm = model::load_model_file(sc_.controller_model_file);
  // The controller's model must describe the same dofs and actuators (parameters may differ).
  const auto same = [&](const std::vector<std::string>& plant, const std::vector<std::string>& ctrl, const char* what) {
    if (plant == ctrl) return;
    const std::size_t n = std::min(plant.size(), ctrl.size());
    std::size_t i = 0;
    while (i < n && plant[i] == ctrl[i]) ++i;
    const std::string detail =
        i < n ? fmt::format("{} {} is {} there, {} in the plant's model", what, i + 1, quote(ctrl[i]), quote(plant[i]))
              : fmt::format("it has {} {}s, the plant's model {}", ctrl.size(), what, plant.size());
    fail(*cf, fmt::format("the controller's model must have the plant model's {}s (same names, same order): {}",
                          what, detail));
  };
  same(dof_names(sc_.model), dof_names(cm), "dof");
  same(actuator_names(sc_.model), actuator_names(cm), "actuator");
  for (std::size_t d = 0; d < cm.dofs.size(); ++d)
    if (cm.dofs[d].kind != sc_.model.dofs[d].kind)
      fail(*cf, fmt::format("dof {} is a {} in the controller's model but a {} in the plant's", quote(cm.dofs[d].name),
                            cm.dofs[d].kind == model::DofKind::rotation ? "rotation" : "translation",
                            sc_.model.dofs[d].kind == model::DofKind::rotation ? "rotation" : "translation"));
  sc_.controller_model_override = std::move(cm);
}

void ScenarioLoader::read_timing(const Map& top) {
  const Field df = top.required("duration");
  const Field tf = top.required("sampling_period");
  sc_.duration = positive(df);
  sc_.sampling_period = positive(tf);
  if (sc_.sampling_period > sc_.duration)
    fail(tf, fmt::format("the sampling period {} s is longer than the duration {} s", sc_.sampling_period, sc_.duration));
  const double r = sc_.duration / sc_.sampling_period;
  if (!(r <= static_cast<double>(kMaxPeriods)))
    fail(tf, fmt::format("duration / sampling_period = {:.4g} sampling periods; at most {} are allowed", r, kMaxPeriods));
  sc_.periods = sampling_periods(sc_.duration, sc_.sampling_period);
}

void ScenarioLoader::read_initial(const Field& f) {
  const Map m = named_map(f, "the initial state", dof_names(sc_.model), "dof");
  for (const std::string& key : m.keys()) {
    const Field v = *m.optional(key);
    const int d = index_of(dof_names(sc_.model), key);
    if (v.node.IsScalar()) {
      sc_.initial_q[d] = number(v);
      continue;
    }
    const Map dm(*this, v, "an initial dof state (or a number: the position)", kInitialKeys);
    if (auto p = dm.optional("position")) sc_.initial_q[d] = number(*p);
    if (auto r = dm.optional("rate")) sc_.initial_qdot[d] = number(*r);
  }
}

void ScenarioLoader::read_plant(const Field& f) {
  const Map m(*this, f, "the plant options", kPlantKeys);
  NativePlantOptions& o = sc_.plant;
  if (auto v = m.optional("backend")) {
    sc_.backend = text(*v);
    if (*sc_.backend != "native" && *sc_.backend != "mujoco")
      fail(*v, fmt::format("expected native or mujoco, got {}", quote(*sc_.backend)));
  }
  if (auto v = m.optional("method")) {
    const std::string s = text(*v);
    if (s == "kutta_merson")
      o.method = NativePlantOptions::Method::kutta_merson;
    else if (s == "rk4")
      o.method = NativePlantOptions::Method::rk4;
    else
      fail(*v, fmt::format("expected kutta_merson or rk4, got {}", quote(s)));
  }
  if (auto v = m.optional("rtol")) o.rtol = positive(*v);
  if (auto v = m.optional("atol")) o.atol = positive(*v);
  if (auto v = m.optional("max_step")) o.max_step = positive(*v);
  if (auto v = m.optional("rk4_step")) o.rk4_step = positive(*v);
  if (auto v = m.optional("projection_tol")) o.projection_tol = positive(*v);
  if (auto mf = m.optional("mujoco")) {
    const Map mm(*this, *mf, "the MuJoCo options", kMujocoKeys);
    MujocoSpec& j = sc_.mujoco;
    if (auto v = mm.optional("timestep")) j.timestep = positive(*v);
    if (auto v = mm.optional("integrator")) {
      j.integrator = text(*v);
      if (*j.integrator != "Euler" && *j.integrator != "RK4" && *j.integrator != "implicit")
        fail(*v, fmt::format("expected Euler, RK4 or implicit, got {}", quote(*j.integrator)));
    }
    if (auto v = mm.optional("drop_hinges")) {
      std::vector<std::string> hinges;
      for (const auto& h : sc_.model.hinges) hinges.push_back(h.name);
      for (const Field& item : list(*v)) {
        const std::string n = name(item);
        if (index_of(hinges, n) < 0)
          fail(item, fmt::format("unknown hinge {}{}; model {} has: {}", quote(n), model::yaml::suggestion(n, hinges),
                                 quote(sc_.model.name), join(hinges)));
        j.drop_hinges.push_back(n);
      }
    }
    if (auto v = mm.optional("contacts")) j.contacts = boolean(*v);
    if (auto v = mm.optional("contact_timeconst")) j.contact_timeconst = positive(*v);
    if (auto v = mm.optional("on_warning")) {
      j.on_warning = text(*v);
      if (*j.on_warning != "stop" && *j.on_warning != "count")
        fail(*v, fmt::format("expected stop or count, got {}", quote(*j.on_warning)));
    }
  }
}

void ScenarioLoader::read_limits(const Field& f) {
  const Map m = named_map(f, "the actuator limits", actuator_names(sc_.model), "actuator");
  for (const std::string& key : m.keys()) {
    const int p = index_of(actuator_names(sc_.model), key);
    const model::yaml::Limits l = limits(*m.optional(key));
    sc_.u_lower[p] = l.lower.value_or(-model::kInf);
    sc_.u_upper[p] = l.upper.value_or(model::kInf);
    // The limit changes the physical actuator, so the plant's model; without a controller_model
    // the controller is built for that same model and so knows the change. A controller_model
    // keeps its own file's limits: the scenario then says that the controller believes otherwise.
    sc_.model.actuators[p].lower = sc_.u_lower[p];
    sc_.model.actuators[p].upper = sc_.u_upper[p];
  }
}

void ScenarioLoader::read_measurement(const Field& f) {
  const Map m(*this, f, "the measurement", kMeasurementKeys);
  SensorOptions& o = sc_.measurement;
  std::vector<Field> where;  // per measured dof: where it is listed
  if (auto df = m.optional("dofs")) {
    o.dofs.clear();
    for (const Field& item : list(*df)) {
      const int d = dof(item);
      const auto it = std::find(o.dofs.begin(), o.dofs.end(), d);
      if (it != o.dofs.end())
        fail(item, fmt::format("dof {} is listed twice (first at line {})", quote(sc_.model.dofs[d].name),
                               where[it - o.dofs.begin()].line));
      o.dofs.push_back(d);
      where.push_back(item);
    }
  }
  o.sigma_q.assign(o.dofs.size(), 0.0);
  o.sigma_qdot.assign(o.dofs.size(), 0.0);
  if (auto nf = m.optional("noise")) {
    const Map nm = named_map(*nf, "the noise", dof_names(sc_.model), "dof");
    for (const std::string& key : nm.keys()) {
      const Field v = *nm.optional(key);
      const int d = index_of(dof_names(sc_.model), key);
      const auto it = std::find(o.dofs.begin(), o.dofs.end(), d);
      if (it == o.dofs.end()) fail(v, fmt::format("dof {} is not measured (add it to measurement.dofs)", quote(key)));
      const Map sm(*this, v, "the noise of a dof (standard deviations)", kNoiseKeys);
      const std::size_t i = static_cast<std::size_t>(it - o.dofs.begin());
      if (auto s = sm.optional("q")) o.sigma_q[i] = nonnegative(*s);
      if (auto s = sm.optional("qdot")) o.sigma_qdot[i] = nonnegative(*s);
    }
  }
  if (auto s = m.optional("seed")) o.seed = whole(*s);
  if (auto c = m.optional("contact_tolerance")) o.contact_tolerance = nonnegative(*c);
  // contact_debounce: n (a touch and a release alike) or {on: n, off: n}.
  const auto samples = [&](const Field& c) {
    const unsigned long long n = whole(c);
    if (n < 1 || n > 100) fail(c, fmt::format("must be between 1 and 100 samples, got {}", n));
    return static_cast<int>(n);
  };
  if (auto c = m.optional("contact_debounce")) {
    if (c->node.IsMap()) {
      const Map dm(*this, *c, "the contact switches' debounce (samples)", kDebounceKeys);
      if (auto on = dm.optional("on")) o.contact_debounce_on = samples(*on);
      if (auto off = dm.optional("off")) o.contact_debounce_off = samples(*off);
    } else {
      o.contact_debounce_on = o.contact_debounce_off = samples(*c);
    }
  }
}

void ScenarioLoader::read_controller(const Field& f) {
  ControllerSpec& c = sc_.controller;
  const Model& cm = sc_.controller_model();
  const auto read_delay = [&](const Field& df) {
    const unsigned long long d = whole(df);
    if (d > 100) fail(df, fmt::format("must be between 0 and 100 samples, got {}", d));
    c.delay = static_cast<int>(d);
  };
  // Registered types first: their readers check the map's keys themselves.
  if (f.node.IsMap() && f.node["type"] && f.node["type"].IsScalar())
    for (const ExternalControllerType& x : extra_)
      if (x.name == f.node["type"].Scalar()) {
        if (const YAML::Node dn = f.node["delay"]) read_delay(Field{dn, f.path + ".delay", model::yaml::line_of(dn, f.line)});
        c.type = ControllerSpec::Type::external;
        c.external_type = x.name;
        c.external = x.read(*this, f, sc_);
        c.build = x.build;
        return;
      }
  const Map any(*this, f, "a controller", kControllerKeys);
  const Field tf = any.required("type");
  const std::string type = text(tf);
  if (auto df = any.optional("delay")) read_delay(*df);
  if (type == "zero") {
    const Map m(*this, f, "a zero controller", {"type", "delay"});
    c.type = ControllerSpec::Type::zero;
  } else if (type == "constant") {
    const Map m(*this, f, "a constant controller", {"type", "delay", "u"});
    c.type = ControllerSpec::Type::constant;
    const Field uf = m.required("u");
    if (uf.node.IsSequence()) {
      const auto items = list(uf);
      if (items.size() != c.u.size())
        fail(uf, fmt::format("expected {} value{} (one per actuator: {}), got {}", c.u.size(), c.u.size() == 1 ? "" : "s",
                             join(actuator_names(sc_.model)), items.size()));
      for (std::size_t p = 0; p < items.size(); ++p) c.u[p] = number(items[p]);
    } else {
      if (!uf.node.IsMap())
        fail(uf, fmt::format("expected a list (one value per actuator) or a map actuator: value, got {}",
                             model::yaml::type_name(uf.node)));
      const Map um = named_map(uf, "the inputs", actuator_names(sc_.model), "actuator");
      for (const std::string& key : um.keys()) c.u[index_of(actuator_names(sc_.model), key)] = number(*um.optional(key));
    }
  } else if (type == "pd") {
    const Map m(*this, f, "a pd controller", {"type", "delay", "gains"});
    c.type = ControllerSpec::Type::pd;
    const Field gf = m.required("gains");
    std::vector<int> lines(cm.actuators.size(), 0);
    for (const Field& item : list(gf)) {
      const Map g(*this, item, "a gain", kGainKeys);
      PdGain gain;
      const Field af = g.required("actuator");
      gain.actuator = actuator(af);
      if (lines[gain.actuator])
        fail(af, fmt::format("actuator {} has a gain already (line {})", quote(cm.actuators[gain.actuator].name),
                             lines[gain.actuator]));
      lines[gain.actuator] = af.line;
      const auto& drives = cm.actuators[gain.actuator].drives;
      if (auto df = g.optional("dof")) {
        gain.dof = dof(*df);
        if (std::none_of(drives.begin(), drives.end(), [&](const auto& dr) { return dr.dof == gain.dof; }))
          fail(*df, fmt::format("actuator {} does not drive dof {}", quote(cm.actuators[gain.actuator].name),
                                quote(cm.dofs[gain.dof].name)));
      } else {
        if (drives.size() != 1)
          fail(af, fmt::format("actuator {} drives {} dofs: name the one the law acts on with `dof`",
                               quote(cm.actuators[gain.actuator].name), drives.size()));
        gain.dof = drives[0].dof;
      }
      const auto& measured = sc_.measurement.dofs;
      if (std::find(measured.begin(), measured.end(), gain.dof) == measured.end())
        fail(item, fmt::format("the law needs dof {}, which is not measured (add it to measurement.dofs)",
                               quote(cm.dofs[gain.dof].name)));
      gain.kp = nonnegative(g.required("kp"));
      if (auto v = g.optional("kd")) gain.kd = nonnegative(*v);
      if (auto v = g.optional("q_ref")) gain.q_ref = number(*v);
      c.gains.push_back(gain);
    }
  } else {
    std::vector<std::string> types{"zero", "constant", "pd"};
    for (const ExternalControllerType& x : extra_) types.push_back(x.name);
    fail(tf, fmt::format("unknown controller type {}{}; the types are: {}", quote(type), model::yaml::suggestion(type, types), join(types)));
  }
}

// A world-frame vector: [x, y] for a planar model, [x, y, z] for a spatial one.
ga::Vec3 ScenarioLoader::world_vector(const Field& f) const {
  const bool planar = sc_.model.space == model::Space::planar;
  const std::size_t n = planar ? 2 : 3;
  if (!f.node.IsSequence()) fail(f, fmt::format("expected a list of {} numbers, got {}", n, model::yaml::type_name(f.node)));
  const auto items = list(f);
  if (items.size() != n)
    fail(f, fmt::format("expected {} components ({} model {}), got {}", n, planar ? "[x, y]: the planar" : "[x, y, z]: the spatial",
                        quote(sc_.model.name), items.size()));
  ga::Vec3 v;
  for (std::size_t k = 0; k < n; ++k) v[static_cast<int>(k)] = number(items[k]);
  return v;
}

// `ground: {profile: [[x0, h0], [x1, h1], ...]}`: x strictly increasing, at least 2 points.
void ScenarioLoader::read_ground(const Field& f) {
  const Map m(*this, f, "a ground", kGroundKeys);
  const Field pf = m.required("profile");
  if (!pf.node.IsSequence()) fail(pf, fmt::format("expected a list of points [x, h], got {}", model::yaml::type_name(pf.node)));
  const std::vector<Field> points = list(pf);
  model::GroundProfile g;
  for (const Field& p : points) {
    if (!p.node.IsSequence() || p.node.size() != 2)
      fail(p, fmt::format("expected a point [x, h] (2 numbers [m]), got {}",
                          p.node.IsSequence() ? fmt::format("{} number{}", p.node.size(), p.node.size() == 1 ? "" : "s")
                                              : std::string(model::yaml::type_name(p.node))));
    const std::vector<Field> xh = list(p);
    g.x.push_back(number(xh[0]));
    g.h.push_back(number(xh[1]));
  }
  int where = -1;
  const std::string problem = model::ground_profile_problem(g.x, g.h, where);
  if (!problem.empty()) fail(where < 0 ? pf : list(points[where])[0], problem);
  if (!g.flat()) {
    try {
      (void)model::ground_contacts(sc_.model);
    } catch (const std::invalid_argument& e) {
      fail(f, e.what());
    }
  }
  sc_.ground = std::move(g);
}

void ScenarioLoader::read_disturbances(const Field& f) {
  std::vector<std::string> bodies;  // without the ground
  for (std::size_t b = 1; b < sc_.model.bodies.size(); ++b) bodies.push_back(sc_.model.bodies[b].name);
  for (const Field& item : list(f)) {
    const Map m(*this, item, "a disturbance", kDisturbanceKeys);
    Disturbance d;
    const Field tf = m.required("t");
    d.t = nonnegative(tf);
    if (!(d.t < sc_.duration)) fail(tf, fmt::format("t = {} s is not before the end of the run (duration {} s)", d.t, sc_.duration));
    const Field bf = m.required("body");
    const std::string n = name(bf);
    const int b = index_of(bodies, n);
    if (b < 0)
      fail(bf, n == sc_.model.bodies[0].name
                   ? fmt::format("{} is the ground, which cannot be pushed; model {} has: {}", quote(n), quote(sc_.model.name), join(bodies))
                   : fmt::format("unknown body {}{}; model {} has: {}", quote(n), model::yaml::suggestion(n, bodies),
                                 quote(sc_.model.name), join(bodies)));
    d.body = b + 1;
    const auto imp = m.optional("impulse"), force = m.optional("force"), dur = m.optional("duration");
    if (imp && force) fail(*force, fmt::format("a disturbance is an impulse or a force, not both (impulse at line {})", imp->line));
    if (!imp && !force) fail(item, "a disturbance needs an impulse [N s] or a force [N] (with a duration [s])");
    if (imp) {
      if (dur) fail(*dur, "an impulse is instantaneous: it takes no duration (a force does)");
      d.kind = Disturbance::Kind::impulse, d.value = world_vector(*imp);
    } else {
      d.kind = Disturbance::Kind::force, d.value = world_vector(*force);
      d.duration = positive(m.required("duration"));
    }
    sc_.disturbances.push_back(d);
  }
}

void ScenarioLoader::read_output(const Field& f) {
  const Map m(*this, f, "the output options", kOutputKeys);
  if (auto v = m.optional("csv_every")) {
    const unsigned long long n = whole(*v);
    if (n < 1 || n > 1'000'000'000ULL) fail(*v, fmt::format("must be between 1 and 1000000000, got {}", n));
    sc_.csv_every = static_cast<int>(n);
  }
}

}  // namespace

long long sampling_periods(double duration, double period) {
  const double r = duration / period;
  const double nearest = std::round(r);
  return static_cast<long long>(std::abs(r - nearest) <= 1e-9 * nearest ? nearest : std::ceil(r));
}

Scenario load_scenario_string(const std::string& text, const std::string& filename, const std::string& base_dir,
                              std::span<const ExternalControllerType> extra) {
  const YAML::Node root = model::yaml::parse_document(text, filename, "scenario");
  if (root.IsNull())
    throw model::ModelError(filename, 1, "scenario", "the file is empty (expected a map with model, duration, sampling_period)");
  return model::yaml::with_errors(filename, "scenario", [&] { return ScenarioLoader(filename, base_dir, extra).load(root); });
}

Scenario load_scenario_file(const std::string& path, std::span<const ExternalControllerType> extra) {
  const std::string text = model::yaml::read_file(path);
  return load_scenario_string(text, path, std::filesystem::path(path).parent_path().string(), extra);
}

model::State initial_state(const Scenario& sc) {
  const Model& m = sc.model;
  model::State st(m);
  set_dof_values(m, sc.initial_q, sc.initial_qdot, st);
  mechanics::Kinematics kin(m);
  mechanics::complete_state(m, mechanics::spanning_tree(m), st, kin);
  return st;
}

std::vector<std::string> limit_differences(const Scenario& sc) {
  std::vector<std::string> out;
  if (!sc.controller_model_override) return out;
  const auto range = [](const model::Actuator& a) { return fmt::format("[{:g}, {:g}]", a.lower, a.upper); };
  for (std::size_t p = 0; p < sc.model.actuators.size(); ++p) {
    const model::Actuator &plant = sc.model.actuators[p], &ctrl = sc.controller_model_override->actuators[p];
    if (plant.lower != ctrl.lower || plant.upper != ctrl.upper)
      out.push_back(fmt::format("{}: the plant {}, the controller's model {}", plant.name, range(plant), range(ctrl)));
  }
  return out;
}

}  // namespace dyadic::sim
