// The sampled-data loop, its CSV recorder and the assembly of a run from a scenario (run.hpp).
#include "dyadic/sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dyadic/sim/basic_controllers.hpp"
#ifdef DYADIC_HAVE_NATIVE_PLANT
#include "dyadic/sim/native_plant.hpp"
#endif
#ifdef DYADIC_HAVE_MUJOCO_PLANT
#include "dyadic/sim/mujoco_plant.hpp"
#endif

namespace dyadic::sim {

RunSummary run(Plant& plant, Controller& controller, Sensors& sensors, const model::State& initial,
               const RunSetup& setup, RunObserver* observer) {
  const model::Model& m = plant.model();
  const std::size_t n_act = m.actuators.size();
  if (!(setup.period > 0.0) || setup.periods < 0) throw std::invalid_argument("run: needs a period > 0 and K >= 0");
  const auto limit = [&](const std::vector<double>& v, const char* what) {
    if (!v.empty() && v.size() != n_act)
      throw std::invalid_argument(fmt::format("run: {} has {} entries, the model {} actuators", what, v.size(), n_act));
  };
  limit(setup.u_lower, "u_lower");
  limit(setup.u_upper, "u_upper");

  // The disturbances as actions in time order: impulses, and the start and end of each force.
  struct Action {
    double t;
    std::size_t index;
    enum { impulse, force_on, force_off } what;
  };
  std::vector<Action> actions;
  const std::vector<Disturbance>& dist = setup.disturbances;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    const Disturbance& d = dist[i];
    const bool finite = std::isfinite(d.value.x) && std::isfinite(d.value.y) && std::isfinite(d.value.z);
    if (d.body < 1 || d.body > m.num_bodies() || !(d.t >= 0.0) || !std::isfinite(d.t) || !finite ||
        (d.kind == Disturbance::Kind::force && !(d.duration > 0.0 && std::isfinite(d.duration))))
      throw std::invalid_argument(fmt::format("run: disturbance {} is not valid (body, t >= 0, finite values, a force's duration > 0)", i));
    if (d.kind == Disturbance::Kind::impulse) {
      actions.push_back({d.t, i, Action::impulse});
    } else {
      actions.push_back({d.t, i, Action::force_on});
      actions.push_back({d.t + d.duration, i, Action::force_off});
    }
  }
  std::stable_sort(actions.begin(), actions.end(), [](const Action& a, const Action& b) { return a.t < b.t; });
  std::vector<char> force_active(dist.size(), 0);
  std::size_t next_action = 0;

  const auto start = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.plant = plant.name();
  sum.disturbances.reserve(dist.size());
  // One action on the plant; a body's force is the sum of the forces active on it.
  const auto act = [&](const Action& a) {
    const Disturbance& d = dist[a.index];
    if (a.what != Action::force_off) sum.disturbances.push_back(d);
    if (a.what == Action::impulse) {
      plant.apply_impulse(d.body, d.value);
      return;
    }
    force_active[a.index] = a.what == Action::force_on;
    ga::Vec3 f;
    for (std::size_t j = 0; j < dist.size(); ++j)
      if (force_active[j] && dist[j].body == d.body) f += dist[j].value;
    plant.set_external_force(d.body, f);
  };
  std::vector<double> u_demanded(n_act), u_applied(n_act);
  if (setup.delay < 0) throw std::invalid_argument("run: delay must be >= 0");
  // Inputs computed but not yet in effect: a ring of `delay` vectors, zero at the start.
  std::vector<std::vector<double>> pending(setup.delay, std::vector<double>(n_act, 0.0));
  std::vector<double> u_effective(n_act);

  plant.reset(initial, 0.0);
  sensors.reset(plant.state(), setup.q_hint);
  const auto pass_events = [&] {
    for (const PlantEvent& e : plant.take_events()) {
      ++sum.events;
      if (observer) observer->on_event(e);
    }
  };
  pass_events();

  const long long K = setup.periods;
  // The state at the last sample: what a run the plant ends reports as its final state (a failed
  // advance may leave the plant anywhere). Assigned in place, so no allocation after the first.
  model::State at_sample = plant.state();
  long long k_last = 0;
  for (long long k = 0;; ++k) {
    k_last = k;
    const double t = static_cast<double>(k) * setup.period;
    const Measurement& y = sensors.measure(t, plant.state(), plant.dof_held());
    std::fill(u_demanded.begin(), u_demanded.end(), 0.0);
    controller.step(t, y, u_demanded);
    for (std::size_t p = 0; p < n_act; ++p)
      if (!std::isfinite(u_demanded[p]))
        throw std::runtime_error(fmt::format("the controller returned {} = {} at t = {} s", m.actuators[p].name, u_demanded[p], t));
    if (setup.delay > 0) {
      std::vector<double>& slot = pending[static_cast<std::size_t>(k % setup.delay)];
      u_effective.swap(slot);  // the input computed `delay` samples ago takes effect now
      slot = u_demanded;
    } else {
      u_effective = u_demanded;
    }
    bool clipped = false;
    for (std::size_t p = 0; p < n_act; ++p) {
      const double u = u_effective[p];
      const double lo = setup.u_lower.empty() ? -model::kInf : setup.u_lower[p];
      const double hi = setup.u_upper.empty() ? model::kInf : setup.u_upper[p];
      u_applied[p] = std::clamp(u, lo, hi);
      clipped = clipped || u_applied[p] != u;
      sum.max_abs_u_demanded = std::max(sum.max_abs_u_demanded, std::abs(u_demanded[p]));
      sum.max_abs_u_applied = std::max(sum.max_abs_u_applied, std::abs(u_applied[p]));
    }
    sum.clipped_samples += clipped;
    plant.set_input(u_applied);

    const double energy = plant.energy();
    if (k == 0) sum.energy_start = energy;
    sum.energy_end = energy;
    sum.energy_max_drift = std::max(sum.energy_max_drift, std::abs(energy - sum.energy_start));
    if (observer) {
      Sample s;
      s.k = k;
      s.t = t;
      s.state = &plant.state();
      s.q = sensors.truth().q();
      s.qdot = sensors.truth().qdot();
      s.y = &y;
      s.u_demanded = u_demanded;
      s.u_applied = u_applied;
      s.dof_forces = plant.dof_forces();
      s.held = plant.dof_held();
      s.energy = energy;
      observer->on_sample(s);
    }
    if (setup.progress) setup.progress(k, K);
    if (k == K) break;
    if (setup.stop) {
      std::string why = setup.stop(t);
      if (!why.empty()) {
        sum.ending = RunEnding::stopped, sum.ended_reason = std::move(why);
        break;
      }
    }

    const double t_next = static_cast<double>(k + 1) * setup.period;
    at_sample = plant.state();
    try {
      for (; next_action < actions.size() && actions[next_action].t < t_next; ++next_action) {
        if (actions[next_action].t > plant.time()) plant.advance(actions[next_action].t);
        act(actions[next_action]);
      }
      plant.advance(t_next);
      if (plant.time() != t_next)
        throw std::runtime_error(fmt::format("the {} plant stopped at t = {} s instead of the sampling instant {} s",
                                             plant.name(), plant.time(), t_next));
    } catch (const std::runtime_error& e) {
      if (!setup.stop_at_plant_failure) throw;
      sum.ending = RunEnding::plant_failed;
      sum.ended_reason = e.what();
      const double tp = plant.time();
      sum.ended_t = std::isfinite(tp) && tp >= t && tp <= t_next ? tp : t;
      pass_events();  // what the plant located before it failed
      break;
    }
    pass_events();
  }

  sum.t_end = static_cast<double>(k_last) * setup.period;
  sum.samples = k_last + 1;
  if (!sum.plant_failed()) sum.ended_t = sum.t_end;
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.real_time_factor = sum.wall_seconds > 0.0 ? sum.t_end / sum.wall_seconds : 0.0;
  if (!sum.plant_failed())
    sum.final_state = plant.state();
  else
    sum.final_state = std::move(at_sample);
  sum.final_q.assign(sensors.truth().q().begin(), sensors.truth().q().end());
  sum.final_qdot.assign(sensors.truth().qdot().begin(), sensors.truth().qdot().end());
  return sum;
}

// ---------------------------------------------------------------------------------------------
// CSV

namespace {

/// The shortest text that reads back as the same double (bit-identical runs give identical files).
void put(std::string& row, double v) {
  row += ',';
  fmt::format_to(std::back_inserter(row), "{}", v);
}

/// A CSV field, quoted if it needs to be.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

bool planar(const model::Model& m) { return m.space == model::Space::planar; }

// Components of the body quantities as the columns write them: planar X, Xdot (x, y), R (a, b3),
// omega (z); spatial all.
std::vector<std::pair<const char*, int>> vector_components(bool two) {
  if (two) return {{"x", 0}, {"y", 1}};
  return {{"x", 0}, {"y", 1}, {"z", 2}};
}

}  // namespace

CsvRecorder::CsvRecorder(const model::Model& model, const Sensors& sensors, std::ostream* timeseries,
                         std::ostream* events, int every, long long last_k)
    : model_(model), ts_(timeseries), ev_(events), every_(std::max(every, 1)), last_k_(last_k) {
  const bool two = planar(model);
  if (ts_) {
    std::string h = "t";
    for (const auto& d : model.dofs) h += ",q." + d.name + ",qdot." + d.name;
    for (int b = 1; b <= model.num_bodies(); ++b) {
      const std::string& n = model.bodies[b].name;
      for (const auto& [c, i] : vector_components(two)) h += ",X." + n + "." + c;
      h += ",R." + n + ".a";
      if (two)
        h += ",R." + n + ".b3,omega." + n + ".z";
      else
        h += ",R." + n + ".b1,R." + n + ".b2,R." + n + ".b3,omega." + n + ".x,omega." + n + ".y,omega." + n + ".z";
      for (const auto& [c, i] : vector_components(two)) h += ",Xdot." + n + "." + c;
    }
    for (const auto& a : model.actuators) h += ",u." + a.name;
    for (const auto& a : model.actuators) h += ",u_applied." + a.name;
    for (const auto& d : model.dofs) h += ",f." + d.name;
    for (const auto& d : model.dofs) h += ",held." + d.name;
    for (int d : sensors.options().dofs) h += ",y.q." + model.dofs[d].name + ",y.qdot." + model.dofs[d].name;
    for (int d : sensors.contact_dofs()) h += ",contact." + model.dofs[d].name;
    h += ",energy\n";
    *ts_ << h;
  }
  if (ev_) *ev_ << "t,dof,what,value\n";
}

void CsvRecorder::on_sample(const Sample& s) {
  if (!ts_ || (s.k % every_ != 0 && s.k != last_k_)) return;
  const bool two = planar(model_);
  const model::State& st = *s.state;
  row_.clear();
  fmt::format_to(std::back_inserter(row_), "{}", s.t);
  for (std::size_t d = 0; d < model_.dofs.size(); ++d) put(row_, s.q[d]), put(row_, s.qdot[d]);
  for (int b = 1; b <= model_.num_bodies(); ++b) {
    for (const auto& [c, i] : vector_components(two)) put(row_, st.X[b][i]);
    put(row_, st.R[b].a);
    if (two) {
      put(row_, st.R[b].b.z);
      put(row_, st.omega[b].z);
    } else {
      for (int i = 0; i < 3; ++i) put(row_, st.R[b].b[i]);
      for (int i = 0; i < 3; ++i) put(row_, st.omega[b][i]);
    }
    for (const auto& [c, i] : vector_components(two)) put(row_, st.Xdot[b][i]);
  }
  for (double u : s.u_demanded) put(row_, u);
  for (double u : s.u_applied) put(row_, u);
  for (double f : s.dof_forces) put(row_, f);
  for (char h : s.held) row_ += h ? ",1" : ",0";
  for (std::size_t i = 0; i < s.y->q.size(); ++i) put(row_, s.y->q[i]), put(row_, s.y->qdot[i]);
  for (char c : s.y->contact) row_ += c ? ",1" : ",0";
  put(row_, s.energy);
  row_ += '\n';
  *ts_ << row_;
}

void CsvRecorder::on_event(const PlantEvent& e) {
  if (!ev_) return;
  const std::string dof = e.dof >= 0 && e.dof < static_cast<int>(model_.dofs.size()) ? model_.dofs[e.dof].name : "";
  *ev_ << fmt::format("{},{},{},{}\n", e.t, csv_field(dof), csv_field(e.what), e.value);
}

// ---------------------------------------------------------------------------------------------
// Assembly

std::unique_ptr<Controller> make_controller(const Scenario& sc) {
  switch (sc.controller.type) {
    case ControllerSpec::Type::zero: return std::make_unique<ZeroController>();
    case ControllerSpec::Type::constant: return std::make_unique<ConstantController>(sc.controller.u);
    case ControllerSpec::Type::pd:
      return std::make_unique<JointPdController>(sc.controller_model(), sc.measurement.dofs, sc.controller.gains);
    case ControllerSpec::Type::external:
      if (!sc.controller.build) throw std::invalid_argument("make_controller: controller type '" + sc.controller.external_type + "' has no builder");
      return sc.controller.build(sc);
  }
  throw std::invalid_argument("make_controller: unknown controller type");
}

bool plant_available(const std::string& backend) {
#ifdef DYADIC_HAVE_NATIVE_PLANT
  if (backend == "native") return true;
#endif
#ifdef DYADIC_HAVE_MUJOCO_PLANT
  if (backend == "mujoco") return true;
#endif
  (void)backend;
  return false;
}

std::unique_ptr<Plant> make_plant(const std::string& backend, const Scenario& sc) {
  if (backend == "native") {
#ifdef DYADIC_HAVE_NATIVE_PLANT
    NativePlantOptions o = sc.plant;
    o.ground = sc.ground;
    return std::make_unique<NativePlant>(sc.model, o);
#else
    throw std::runtime_error("the native plant is not part of this build (src/dyadic/sim/native_plant.cpp missing)");
#endif
  }
  if (backend == "mujoco") {
#ifdef DYADIC_HAVE_MUJOCO_PLANT
    MujocoPlantOptions o;
    if (sc.mujoco.timestep) o.timestep = *sc.mujoco.timestep;
    if (sc.mujoco.integrator) o.integrator = *sc.mujoco.integrator;
    if (!sc.mujoco.drop_hinges.empty()) o.drop_hinges = sc.mujoco.drop_hinges;
    if (sc.mujoco.contacts) o.contacts = *sc.mujoco.contacts;
    if (sc.mujoco.contact_timeconst) o.contact_timeconst = *sc.mujoco.contact_timeconst;
    o.ground = sc.ground;
    if (sc.mujoco.on_warning)
      o.on_warning = *sc.mujoco.on_warning == "count" ? MujocoPlantOptions::OnWarning::count : MujocoPlantOptions::OnWarning::stop;
    return std::make_unique<MujocoPlant>(sc.model, o);
#else
    throw std::runtime_error("the MuJoCo plant is not part of this build (src/dyadic/sim/mujoco_plant.cpp missing); "
                             "use --plant native");
#endif
  }
  (void)sc;
  throw std::invalid_argument(fmt::format("unknown plant '{}' (native or mujoco)", backend));
}

RunSetup run_setup(const Scenario& sc) {
  RunSetup s;
  s.period = sc.sampling_period;
  s.periods = sc.periods;
  s.u_lower = sc.u_lower;
  s.u_upper = sc.u_upper;
  s.q_hint = sc.initial_q;
  s.delay = sc.controller.delay;
  s.disturbances = sc.disturbances;
  return s;
}

void add_ending(const RunSummary& r, nlohmann::ordered_json& j) {
  j["completed"] = r.completed();
  j["stopped"] = r.stopped();
  j["ended"] = {{"t", r.completed() ? r.t_end : r.ended_t},
                {"reason", r.completed() ? std::string("duration reached") : r.ended_reason}};
}

std::string summary_json(const Scenario& sc, const RunSummary& r, const nlohmann::ordered_json* extra) {
  using json = nlohmann::ordered_json;
  const model::Model& m = sc.model;
  const bool two = planar(m);
  const auto vec = [&](const ga::Vec3& v) { return two ? json::array({v.x, v.y}) : json::array({v.x, v.y, v.z}); };
  json dofs = json::object();
  for (std::size_t d = 0; d < m.dofs.size(); ++d) dofs[m.dofs[d].name] = {{"q", r.final_q[d]}, {"qdot", r.final_qdot[d]}};
  json bodies = json::object();
  for (int b = 1; b <= m.num_bodies(); ++b) {
    const ga::Spinor& R = r.final_state.R[b];
    bodies[m.bodies[b].name] = {
        {"X", vec(r.final_state.X[b])},
        {"R", two ? json::array({R.a, R.b.z}) : json::array({R.a, R.b.x, R.b.y, R.b.z})},
        {"omega", two ? json(r.final_state.omega[b].z) : vec(r.final_state.omega[b])},
        {"Xdot", vec(r.final_state.Xdot[b])}};
  }
  json j;
  j["scenario"] = sc.file;
  j["name"] = sc.name;
  j["model"] = sc.model_file;
  j["controller_model"] = sc.controller_model_file.empty() ? json() : json(sc.controller_model_file);
  j["controller"] = controller_name(sc.controller);
  j["controller_delay"] = sc.controller.delay;
  j["plant"] = r.plant;
  j["duration"] = r.t_end;
  j["sampling_period"] = sc.sampling_period;
  j["samples"] = r.samples;
  add_ending(r, j);
  j["seed"] = sc.measurement.seed;
  j["wall_time"] = r.wall_seconds;
  j["real_time_factor"] = r.real_time_factor;
  j["energy"] = {{"start", r.energy_start}, {"end", r.energy_end}, {"max_drift", r.energy_max_drift}};
  j["events"] = r.events;
  j["max_abs_u"] = {{"demanded", r.max_abs_u_demanded}, {"applied", r.max_abs_u_applied}};
  j["clipped_samples"] = r.clipped_samples;
  j["final_state"] = {{"t", r.t_end}, {"dofs", dofs}, {"bodies", bodies}};
  json dof_list = json::array(), actuator_list = json::array();
  for (std::size_t d = 0; d < m.dofs.size(); ++d) {
    const auto& measured = sc.measurement.dofs;
    dof_list.push_back({{"name", m.dofs[d].name},
                        {"kind", m.dofs[d].kind == model::DofKind::rotation ? "rotation" : "translation"},
                        {"contact", m.dofs[d].contact_normal},
                        {"measured", std::find(measured.begin(), measured.end(), static_cast<int>(d)) != measured.end()}});
  }
  for (std::size_t p = 0; p < m.actuators.size(); ++p)
    actuator_list.push_back({{"name", m.actuators[p].name},
                             {"lower", std::isinf(sc.u_lower[p]) ? json() : json(sc.u_lower[p])},
                             {"upper", std::isinf(sc.u_upper[p]) ? json() : json(sc.u_upper[p])}});
  j["dofs"] = dof_list;
  j["actuators"] = actuator_list;
  json disturbances = json::array();  // those the run reached, as the scenario gives them
  for (const Disturbance& d : r.disturbances) {
    json e = {{"t", d.t}, {"body", m.bodies[d.body].name}};
    if (d.kind == Disturbance::Kind::impulse) e["impulse"] = vec(d.value);
    else e["force"] = vec(d.value), e["duration"] = d.duration;
    disturbances.push_back(std::move(e));
  }
  j["disturbances"] = disturbances;
  if (extra) {
    if (!extra->is_object()) throw std::invalid_argument("summary_json: the extra members must be a JSON object");
    for (const auto& [key, value] : extra->items()) j[key] = value;
  }
  return j.dump(2) + "\n";
}

}  // namespace dyadic::sim
