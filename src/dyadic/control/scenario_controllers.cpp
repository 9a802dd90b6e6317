#include "dyadic/control/scenario_controllers.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/control/biped_controller.hpp"
#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/simbicon.hpp"
#include "dyadic/sim/run.hpp"

namespace dyadic::control {

namespace {

using model::yaml::Field;
using model::yaml::Map;
using model::yaml::Reader;

/// A table [[x1, y1], [x2, y2], ...] for Interp (6.21): two numbers per point, x strictly
/// increasing, at least one point, y >= 0 if `y_nonnegative`; `x_name`, `y_name` name them in messages.
std::vector<std::pair<double, double>> read_points(const Reader& r, const Field& f, const char* x_name, const char* y_name,
                                                   bool y_nonnegative) {
  std::vector<std::pair<double, double>> points;
  for (const Field& item : r.list(f)) {
    const auto xy = r.list(item);
    if (xy.size() != 2) r.fail(item, fmt::format("expected [{}, {}], got {} values", x_name, y_name, xy.size()));
    points.emplace_back(r.number(xy[0]), y_nonnegative ? r.nonnegative(xy[1]) : r.number(xy[1]));
  }
  try {
    Interp check(points);
  } catch (const std::invalid_argument& e) {
    r.fail(f, fmt::format("the [{}, {}] points: {}", x_name, y_name, e.what()));
  }
  return points;
}

CartpoleLaws::Weight read_weight(const Reader& r, const Field& f, CartpoleLaws::Weight w) {
  const Map m(r, f, "a weight", {"scale", "points"});
  if (auto s = m.optional("scale")) w.scale = r.nonnegative(*s);
  if (auto pf = m.optional("points")) w.points = read_points(r, *pf, "h/l", "weight", true);
  return w;
}

// `fusion:` of a controller built on Update & Extrapolation (6.6): p, one number for every measured
// coordinate and rate, or {q: [...], qdot: [...]}, or {steady_state: {sigma_q, sigma_qdot,
// sigma_a}} (a steady-state Kalman gain per measured dof, steady_state_fusion.hpp).
FusionGains read_fusion(const Reader& r, const Field& ff, const sim::Scenario& sc) {
  FusionGains g;
  const size_t nm = sc.measurement.dofs.size();
  auto per_dof = [&](const Field& pf) {
    std::vector<double> p;
    if (pf.node.IsSequence()) {
      for (const Field& x : r.list(pf)) p.push_back(r.number(x));
      if (p.size() != nm) r.fail(pf, fmt::format("expected {} values (one per measured dof), got {}", nm, p.size()));
    } else {
      p.assign(nm, r.number(pf));
    }
    for (double x : p)
      if (!(x >= 0 && x <= 1)) r.fail(pf, fmt::format("p of (6.6) must lie in [0, 1], got {}", x));
    return p;
  };
  if (ff.node.IsMap()) {
    const Map fm(r, ff, "the sensor fusion", {"q", "qdot", "steady_state"});
    if (auto v = fm.optional("q")) g.p_q = per_dof(*v);
    if (auto v = fm.optional("qdot")) g.p_qdot = per_dof(*v);
    if (auto kf = fm.optional("steady_state")) {
      // A steady-state Kalman gain per measured dof (steady_state_fusion.hpp) instead of p.
      if (fm.optional("q") || fm.optional("qdot")) r.fail(*kf, "steady_state replaces q and qdot: give one or the other");
      const Map km(r, *kf, "the steady-state fusion", {"sigma_q", "sigma_qdot", "sigma_a"});
      auto values = [&](const char* key) {
        auto f = km.optional(key);
        if (!f) r.fail(*kf, fmt::format("steady_state needs {} (one value per measured dof, or one for all)", key));
        std::vector<double> v;
        if (f->node.IsSequence()) {
          for (const Field& x : r.list(*f)) v.push_back(r.nonnegative(x));
          if (v.size() != nm) r.fail(*f, fmt::format("expected {} values (one per measured dof), got {}", nm, v.size()));
        } else {
          v.assign(nm, r.nonnegative(*f));
        }
        return std::make_pair(*f, v);
      };
      const auto [fq, sq] = values("sigma_q");
      const auto [fv, sv] = values("sigma_qdot");
      const auto [fa, sa] = values("sigma_a");
      for (size_t i = 0; i < nm; ++i) {
        if (!(sq[i] > 0)) r.fail(fq, "sigma_q must be > 0 (a measurement without noise needs no fusion: p = 1)");
        if (!(sv[i] > 0)) r.fail(fv, "sigma_qdot must be > 0 (a measurement without noise needs no fusion: p = 1)");
        if (!(sa[i] > 0)) r.fail(fa, "sigma_a must be > 0 (the prediction's acceleration error; with none the gain decays to 0)");
      }
      g = steady_state_gains(sc.sampling_period, sq, sv, sa);
    }
  } else {
    g.p_q = g.p_qdot = per_dof(ff);
  }
  return g;
}

std::any read_cartpole(const Reader& r, const Field& f, const sim::Scenario& sc) {
  const Map m(r, f, "a cartpole_hierarchical controller",
              {"type", "delay", "cart_dof", "pole_dof", "laws", "fusion", "weights", "u_weight", "passive_weight",
               "constraint_weight", "boundary_test", "predict_with_limits"});
  CartpoleControllerOptions o;
  o.period = sc.sampling_period;
  if (auto v = m.optional("cart_dof")) o.cart_dof = r.name(*v);
  if (auto v = m.optional("pole_dof")) o.pole_dof = r.name(*v);
  if (auto lf = m.optional("laws")) {
    const Map lm(r, *lf, "the laws (6.10)-(6.13)", {"p11", "p12", "p13", "p21", "p22", "p31", "p32", "p41", "p42", "x_target"});
    const std::pair<const char*, double*> keys[] = {{"p11", &o.laws.p11}, {"p12", &o.laws.p12}, {"p13", &o.laws.p13},
                                                    {"p21", &o.laws.p21}, {"p22", &o.laws.p22}, {"p31", &o.laws.p31},
                                                    {"p32", &o.laws.p32}, {"p41", &o.laws.p41}, {"p42", &o.laws.p42},
                                                    {"x_target", &o.laws.x_target}};
    for (const auto& [k, dst] : keys)
      if (auto v = lm.optional(k)) *dst = r.number(*v);
  }
  if (auto ff = m.optional("fusion")) o.fusion = read_fusion(r, *ff, sc);
  if (auto wf = m.optional("weights")) {
    const Map wm(r, *wf, "the weights of the demands", {"cart", "rotation", "tip_x", "tip_y"});
    if (auto v = wm.optional("cart")) o.laws.w_cart = read_weight(r, *v, o.laws.w_cart);
    if (auto v = wm.optional("rotation")) o.laws.w_rotation = read_weight(r, *v, o.laws.w_rotation);
    if (auto v = wm.optional("tip_x")) o.laws.w_tip_x = read_weight(r, *v, o.laws.w_tip_x);
    if (auto v = wm.optional("tip_y")) o.laws.w_tip_y = read_weight(r, *v, o.laws.w_tip_y);
  }
  if (auto v = m.optional("u_weight")) o.u_weight = r.nonnegative(*v);
  if (auto v = m.optional("passive_weight")) o.passive_weight = r.nonnegative(*v);
  if (auto v = m.optional("constraint_weight")) o.constraint_weight = r.nonnegative(*v);
  if (auto v = m.optional("boundary_test")) o.boundary_test = r.boolean(*v);
  if (auto v = m.optional("predict_with_limits")) o.predict_with_limits = r.boolean(*v);
  // Build once here so that a model of the wrong shape is reported at the controller's line.
  try {
    build_cartpole_controller(sc.controller_model(), sc.measurement.dofs, o);
  } catch (const std::invalid_argument& e) {
    r.fail(f, e.what());
  }
  return o;
}

// The baseline (docs/baseline.md): `tuning: fragile | robust`.
std::any read_astrom_furuta(const Reader& r, const Field& f, const sim::Scenario& sc) {
  const Map m(r, f, "an astrom_furuta controller", {"type", "delay", "tuning"});
  AstromFurutaParams params = AstromFurutaParams::robust();
  if (auto v = m.optional("tuning")) {
    const std::string t = r.text(*v);
    if (t == "fragile") params = AstromFurutaParams::fragile();
    else if (t != "robust") r.fail(*v, fmt::format("unknown tuning '{}' (fragile or robust)", t));
  }
  try {
    AstromFurutaController check(sc.controller_model(), sc.measurement.dofs, sc.sampling_period, params);
  } catch (const std::invalid_argument& e) {
    r.fail(f, e.what());
  }
  return params;
}

// ---- biped_hierarchical: the biped controller of section 6.2.2 (biped_controller.hpp) ----------

std::any read_biped(const Reader& r, const Field& f, const sim::Scenario& sc) {
  const Map m(r, f, "a biped_hierarchical controller", {"type", "delay", "velocity", "height", "lead", "step_height", "contact_eps",
                                                            "dynamics_d1", "foot_level_k", "friction_margin", "static_speed", "knee_flex", "release_force", "is_hysteresis", "mean_gain", "mean_tau",
                                                            "balance_gain", "balance_one_sided", "hold_off_contacts", "ball_damping", "ball_weight", "heel_off_latch", "toe_off", "heel_roll", "is_mirrored",
                                                            "backward_heel_share", "backward_heel_weight", "backward_heel_down", "backward_start", "backward_end", "heel_down_forward",
                                                            "backward_lead", "backward_knee_bend", "backward_knee_width", "backward_motion", "fusion"});
  BipedControllerOptions o;
  o.period = sc.sampling_period;
  if (auto v = m.optional("velocity")) {
    // A number, or [[t0, v0], [t1, v1], ...] piecewise linear in t (strictly increasing t).
    if (v->node.IsSequence()) {
      o.velocity = read_points(r, *v, "t", "velocity", false);
    } else {
      o.velocity = {{0.0, r.number(*v)}};
    }
  }
  if (auto v = m.optional("fusion")) o.fusion = read_fusion(r, *v, sc);
  if (auto v = m.optional("height")) o.height = r.number(*v);
  if (auto v = m.optional("lead")) o.lead = r.nonnegative(*v);
  if (auto v = m.optional("step_height")) o.step_height = r.nonnegative(*v);
  if (auto v = m.optional("contact_eps")) o.contact_eps = r.nonnegative(*v);
  if (auto v = m.optional("dynamics_d1")) o.dynamics_d1 = r.positive(*v);
  if (auto v = m.optional("foot_level_k")) o.foot_level_k = r.positive(*v);
  if (auto v = m.optional("ball_damping")) o.ball_damping = r.nonnegative(*v);
  if (auto v = m.optional("ball_weight")) o.ball_weight = r.positive(*v);
  if (auto v = m.optional("friction_margin")) o.friction_margin = r.fraction(*v, "a fraction of the friction cone");
  if (auto v = m.optional("static_speed")) o.static_speed = r.positive(*v);
  if (auto v = m.optional("knee_flex")) o.knee_flex = r.nonnegative(*v);
  if (auto v = m.optional("release_force")) o.release_force = r.nonnegative(*v);
  if (auto v = m.optional("is_hysteresis")) o.is_hysteresis = r.nonnegative(*v);
  if (auto v = m.optional("mean_gain")) o.mean_gain = r.nonnegative(*v);
  if (auto v = m.optional("mean_tau")) o.mean_tau = r.positive(*v);
  if (auto v = m.optional("balance_gain")) o.balance_gain = r.nonnegative(*v);
  if (auto v = m.optional("balance_one_sided")) o.balance_one_sided = r.boolean(*v);
  if (auto v = m.optional("hold_off_contacts")) o.hold_off_contacts = r.boolean(*v);
  if (auto v = m.optional("heel_off_latch")) o.heel_off_latch = r.boolean(*v);
  if (auto v = m.optional("toe_off")) o.toe_off = r.nonnegative(*v);
  if (auto v = m.optional("heel_roll")) o.heel_roll = r.nonnegative(*v);
  if (auto v = m.optional("is_mirrored")) o.is_mirrored = r.boolean(*v);
  if (auto v = m.optional("backward_heel_share")) o.backward_heel_share = r.fraction(*v, "a share of the foot's load");
  if (auto v = m.optional("backward_heel_weight")) o.backward_heel_weight = r.nonnegative(*v);
  if (auto v = m.optional("backward_heel_down")) o.backward_heel_down = r.nonnegative(*v);
  if (auto v = m.optional("backward_start")) o.backward_start = r.nonnegative(*v);
  if (auto v = m.optional("backward_end")) o.backward_end = r.nonnegative(*v);
  if (auto v = m.optional("heel_down_forward")) o.heel_down_forward = r.boolean(*v);
  if (auto v = m.optional("backward_lead")) o.backward_lead = r.nonnegative(*v);
  if (auto bf = m.optional("backward_motion")) {
    // Ours: walking backwards also while the torso's low-passed velocity is below `below` (false:
    // only under a demand < 0).
    if (!bf->node.IsMap()) {
      if (!r.boolean(*bf)) o.backward_below = -std::numeric_limits<double>::infinity();
    } else {
      const Map bm(r, *bf, "the backward motion", {"below", "tau"});
      if (auto v = bm.optional("below")) {
        o.backward_below = r.number(*v);
        if (!(o.backward_below <= 0)) r.fail(*v, fmt::format("must be <= 0 m/s (a velocity backwards), got {}", o.backward_below));
      }
      if (auto v = bm.optional("tau")) o.backward_tau = r.positive(*v);
    }
  }
  if (auto v = m.optional("backward_knee_bend")) o.backward_knee_bend = r.nonnegative(*v);
  if (auto v = m.optional("backward_knee_width")) o.backward_knee_width = r.nonnegative(*v);
  try {
    build_biped_controller(sc.controller_model(), sc.measurement.dofs, o);
  } catch (const std::invalid_argument& e) {
    r.fail(f, e.what());
  }
  return o;
}

// ---- simbicon: the SIMBICON baseline for the biped (simbicon.hpp, docs/biped.md) ----------------

std::any read_simbicon(const Reader& r, const Field& f, const sim::Scenario& sc) {
  const Map m(r, f, "a simbicon controller",
              {"type", "delay", "state_duration", "torso_lean", "lean_ramp", "states", "gains", "arms", "start_state"});
  SimbiconOptions o = SimbiconOptions::walk();
  if (auto v = m.optional("state_duration")) o.state_duration = r.positive(*v);
  if (auto v = m.optional("torso_lean")) o.torso_lean = r.number(*v);
  if (auto v = m.optional("lean_ramp")) o.lean_ramp = r.nonnegative(*v);
  if (auto v = m.optional("start_state")) {
    const double s = r.number(*v);
    if (s != 0 && s != 2) r.fail(*v, "must be 0 (right stance first) or 2 (left stance first)");
    o.start_state = static_cast<int>(s);
  }
  if (auto sf = m.optional("states")) {
    // Two maps: the targets of states 0 and 2, and of states 1 and 3.
    const auto items = r.list(*sf);
    if (items.size() != 2) r.fail(*sf, fmt::format("expected 2 entries (states 0/2, states 1/3), got {}", items.size()));
    for (std::size_t i = 0; i < 2; ++i) {
      const Map pm(r, items[i], "the targets of a state",
                   {"swing_hip", "swing_knee", "swing_ankle", "stance_knee", "stance_ankle", "c_d", "c_v"});
      SimbiconPhase& p = o.phases[i];
      const std::pair<const char*, double*> keys[] = {{"swing_hip", &p.swing_hip},     {"swing_knee", &p.swing_knee},
                                                      {"swing_ankle", &p.swing_ankle}, {"stance_knee", &p.stance_knee},
                                                      {"stance_ankle", &p.stance_ankle}, {"c_d", &p.c_d},
                                                      {"c_v", &p.c_v}};
      for (const auto& [k, dst] : keys)
        if (auto v = pm.optional(k)) *dst = r.number(*v);
    }
  }
  if (auto gf = m.optional("gains")) {
    const Map gm(r, *gf, "the PD gains",
                 {"torso", "swing_hip", "swing_knee", "swing_ankle", "stance_knee", "stance_ankle", "shoulder", "elbow"});
    const std::pair<const char*, SimbiconGain*> keys[] = {
        {"torso", &o.torso},           {"swing_hip", &o.swing_hip},     {"swing_knee", &o.swing_knee},
        {"swing_ankle", &o.swing_ankle}, {"stance_knee", &o.stance_knee}, {"stance_ankle", &o.stance_ankle},
        {"shoulder", &o.shoulder},     {"elbow", &o.elbow}};
    for (const auto& [k, dst] : keys)
      if (auto v = gm.optional(k)) {
        const Map km(r, *v, "a PD gain", {"kp", "kd"});
        if (auto x = km.optional("kp")) dst->kp = r.nonnegative(*x);
        if (auto x = km.optional("kd")) dst->kd = r.nonnegative(*x);
      }
  }
  if (auto af = m.optional("arms")) {
    const Map am(r, *af, "the arms' posture", {"shoulder", "elbow"});
    if (auto v = am.optional("shoulder")) o.shoulder_target = r.number(*v);
    if (auto v = am.optional("elbow")) o.elbow_target = r.number(*v);
  }
  try {
    SimbiconController check(sc.controller_model(), sc.measurement.dofs, o);
  } catch (const std::invalid_argument& e) {
    r.fail(f, e.what());
  }
  return o;
}

/// One controller type of this library: its reader, and its graph (graph types) or its controller.
struct ControlType {
  std::string name;
  decltype(sim::ExternalControllerType::read) read;
  std::function<std::unique_ptr<Graph>(const sim::Scenario&)> graph;     ///< graph controllers
  std::function<std::unique_ptr<sim::Controller>(const sim::Scenario&)> controller;  ///< the others
};

const std::vector<ControlType>& control_types() {
  static const std::vector<ControlType> t{
      {"cartpole_hierarchical", read_cartpole,
       [](const sim::Scenario& sc) {
         // The extrapolation horizon of (6.6) is the scenario's sampling period, whatever it is now.
         CartpoleControllerOptions o = std::any_cast<const CartpoleControllerOptions&>(sc.controller.external);
         o.period = sc.sampling_period;
         return build_cartpole_controller(sc.controller_model(), sc.measurement.dofs, o);
       },
       nullptr},
      {"biped_hierarchical", read_biped,
       [](const sim::Scenario& sc) {
         BipedControllerOptions o = std::any_cast<const BipedControllerOptions&>(sc.controller.external);
         o.period = sc.sampling_period;
         return build_biped_controller(sc.controller_model(), sc.measurement.dofs, o);
       },
       nullptr},
      {"astrom_furuta", read_astrom_furuta, nullptr,
       [](const sim::Scenario& sc) -> std::unique_ptr<sim::Controller> {
         return std::make_unique<AstromFurutaController>(sc.controller_model(), sc.measurement.dofs, sc.sampling_period,
                                                         std::any_cast<const AstromFurutaParams&>(sc.controller.external));
       }},
      {"simbicon", read_simbicon, nullptr,
       [](const sim::Scenario& sc) -> std::unique_ptr<sim::Controller> {
         return std::make_unique<SimbiconController>(sc.controller_model(), sc.measurement.dofs,
                                                     std::any_cast<const SimbiconOptions&>(sc.controller.external));
       }},
  };
  return t;
}

const std::vector<sim::ExternalControllerType>& types() {
  static const std::vector<sim::ExternalControllerType> t = [] {
    std::vector<sim::ExternalControllerType> out;
    for (const ControlType& c : control_types()) {
      auto build = c.graph ? decltype(sim::ExternalControllerType::build)([g = c.graph](const sim::Scenario& sc) {
        return std::unique_ptr<sim::Controller>(std::make_unique<GraphController>(g(sc)));
      })
                           : c.controller;
      out.push_back({c.name, c.read, build});
    }
    return out;
  }();
  return t;
}

}  // namespace

std::span<const sim::ExternalControllerType> controller_types() { return types(); }

sim::Scenario load_scenario_file(const std::string& path) { return sim::load_scenario_file(path, types()); }

sim::Scenario load_scenario_string(const std::string& yaml, const std::string& filename, const std::string& base_dir) {
  return sim::load_scenario_string(yaml, filename, base_dir, types());
}

std::unique_ptr<Graph> make_graph(const sim::Scenario& sc) {
  if (sc.controller.type != sim::ControllerSpec::Type::external) return nullptr;
  for (const ControlType& c : control_types())
    if (c.name == sc.controller.external_type && c.graph) return c.graph(sc);
  return nullptr;
}

}  // namespace dyadic::control
