// Scoring of a legged run (walk_metrics.hpp).
#include "dyadic/sim/walk_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dyadic/sim/sensors.hpp"

namespace dyadic::sim {

namespace {

bool is_contact_hinge(const model::Model& m, const model::Hinge& h) {
  if (h.alpha != 0 && h.beta != 0) return false;
  for (const model::Link& l : h.links)
    for (int d : l.translation)
      if (m.dofs[d].contact_normal) return true;
  return false;
}

}  // namespace

bool WalkRecorder::applies(const model::Model& model) {
  return std::any_of(model.dofs.begin(), model.dofs.end(), [](const model::Dof& d) { return d.contact_normal; });
}

WalkRecorder::WalkRecorder(const model::Model& model, WalkOptions options)
    : model_(model), opt_(std::move(options)), kin_(model) {
  const double g = ga::norm(model.gravity);
  g_ = g;
  // "Up" is against gravity; without gravity the model's own convention (e2 planar, e3 spatial).
  up_ = g > 0.0 ? (-1.0 / g) * model.gravity : ga::unit(model.space == model::Space::planar ? 1 : 2);
  for (int b = 1; b <= model.num_bodies(); ++b) mass_ += model.bodies[b].mass;

  for (const model::Hinge& h : model.hinges) {
    if (!is_contact_hinge(model, h)) continue;
    const int body = h.alpha == 0 ? h.beta : h.alpha;
    auto it = std::find_if(feet_.begin(), feet_.end(), [&](const Foot& f) { return f.body == body; });
    if (it == feet_.end()) it = feet_.insert(feet_.end(), Foot{body, {}, false});
    for (const model::Link& l : h.links)
      for (int d : l.translation)
        if (model.dofs[d].contact_normal) it->normals.push_back(d), normals_.push_back(d);
  }
  if (feet_.empty()) throw std::invalid_argument("WalkRecorder: the model '" + model.name + "' has no contact hinge");
  terrain_ = !opt_.ground.flat();
  if (terrain_) {
    contact_of_.resize(model.dofs.size());
    for (const model::GroundContact& c : model::ground_contacts(model)) contact_of_[c.normal] = c;
  }
  const auto is_foot = [&](int b) {
    return std::any_of(feet_.begin(), feet_.end(), [&](const Foot& f) { return f.body == b; });
  };

  if (!opt_.torso.empty()) {
    torso_ = model.body_index(opt_.torso);
    if (torso_ < 0) throw std::invalid_argument("WalkRecorder: the model has no body named '" + opt_.torso + "'");
  }
  if (torso_ > model.num_bodies() || is_foot(torso_))
    throw std::invalid_argument("WalkRecorder: the torso must be a moving body other than a foot");

  for (int b = 1; b <= model.num_bodies(); ++b)
    if (!is_foot(b)) bodies_.push_back(b);
  // Joint points between two non-foot bodies: the inner frames of their hinge (its end frames are
  // the body centres, checked above).
  for (int a = 0; a < model.num_hinges(); ++a) {
    const model::Hinge& h = model.hinges[a];
    if (h.alpha == 0 || h.beta == 0 || is_foot(h.alpha) || is_foot(h.beta)) continue;
    for (int j = 1; j < static_cast<int>(h.links.size()); ++j) joints_.emplace_back(a, j);
  }
}

std::vector<int> WalkRecorder::feet() const {
  std::vector<int> b;
  for (const Foot& f : feet_) b.push_back(f.body);
  return b;
}

double WalkRecorder::contact_height(const model::State& st, int d) const {
  const double above = dof_coordinate(model_, st, d) - model_.dofs[d].surface();
  if (!terrain_ || contact_of_[d].normal < 0) return above;
  const model::GroundContact& c = contact_of_[d];
  return above - opt_.ground.height(c.x_offset + st.s[model_.dofs[c.tangent].index_in_kind]);
}

bool WalkRecorder::on_ground(const Sample& s, int d) const {
  if (static_cast<std::size_t>(d) < s.held.size() && s.held[d]) return true;
  return contact_height(*s.state, d) <= opt_.contact_tolerance;
}

std::string WalkRecorder::fall_cause(const model::State& st) {
  if (clearance(st.X[torso_]) < opt_.fall_height * h0_) return "torso low";
  // The angle between the torso's initially upward axis and up: planar, |pitch - pitch_0| with
  // pitch = 2 atan2(b3, a) (docs/notation.md); spatial, the tilt whatever the heading.
  const ga::Vec3 w = ga::rotate(st.R[torso_], torso_up_);
  if (std::atan2(ga::norm(ga::cross(up_, w)), ga::dot(up_, w)) > opt_.fall_tilt) return "torso tilted";
  for (int b : bodies_)
    if (clearance(st.X[b]) < 0.0) return model_.bodies[b].name + " on the ground";
  if (!joints_.empty()) kin_.update(model_, st);
  for (const auto& [a, j] : joints_)
    if (clearance(kin_.frame(a, j).s) < 0.0) return model_.hinges[a].name + " on the ground";
  return {};
}

void WalkRecorder::on_sample(const Sample& s) {
  // The walk ends at the fall: what a fallen robot (or a plant that failed after it) does next is
  // not walking (a tumbling body's distance, work and penetration would swamp the metrics).
  if (t_fall_) return;
  const model::State& st = *s.state;
  const double x = st.X[torso_].x;
  const bool first = !started_;
  if (first) {
    started_ = true;
    x0_ = x, h0_ = clearance(st.X[torso_]);
    torso_up_ = ga::rotate_inverse(st.R[torso_], up_);
  } else {
    // u is held over [t_k-1, t_k): the power at t_k-1 times the hold (the last sample ends the run).
    work_ += power_last_ * (s.t - t_last_);
  }
  if (!t_settle_ && s.t >= opt_.settle) t_settle_ = s.t, x_settle_ = x;

  for (Foot& f : feet_) {
    const bool down = std::any_of(f.normals.begin(), f.normals.end(), [&](int d) { return on_ground(s, d); });
    // A strike: the foot comes down after a swing (feet on the ground at the start are not
    // strikes, nor is a bounce: down again within min_swing).
    if (!down && f.down) f.t_lift = s.t;
    if (down && !f.down && !first && s.t - f.t_lift >= opt_.min_swing) {
      ++steps_;
      if (t_settle_ && s.t > *t_settle_) ++steps_after_settle_;
    }
    f.down = down;
  }
  for (int d : normals_)
    max_penetration_ = std::max(max_penetration_, -contact_height(st, d));

  // Mechanical power of the actuators: |u_p sum_drives c qdot_d| each (what a motor spends, whether
  // it drives or brakes).
  power_last_ = 0.0;
  for (std::size_t p = 0; p < model_.actuators.size() && p < s.u_applied.size(); ++p) {
    double rate = 0.0;
    for (const auto& drive : model_.actuators[p].drives)
      if (static_cast<std::size_t>(drive.dof) < s.qdot.size()) rate += drive.coefficient * s.qdot[drive.dof];
    power_last_ += std::abs(s.u_applied[p] * rate);
  }

  if (!t_fall_) {
    std::string cause = fall_cause(st);
    if (!cause.empty()) t_fall_ = s.t, fall_cause_ = std::move(cause);
  }
  t_last_ = s.t, x_last_ = x;
}

void WalkRecorder::plant_failed(double t) {
  if (!t_fall_) t_fall_ = t, fall_cause_ = "plant failed";
}

WalkMetrics WalkRecorder::metrics() const {
  WalkMetrics m;
  m.fell = t_fall_.has_value();
  m.t_fall = t_fall_;
  m.fall_cause = fall_cause_;
  m.steps = steps_;
  m.distance = x_last_ - x0_;
  if (t_settle_ && t_last_ > *t_settle_) {
    const double span = t_last_ - *t_settle_, dx = x_last_ - *x_settle_;
    m.mean_velocity = dx / span;
    m.step_frequency = static_cast<double>(steps_after_settle_) / span;
    if (steps_after_settle_ > 0) m.step_length = dx / static_cast<double>(steps_after_settle_);
  }
  m.work = work_;
  // Either way: walking backwards costs work too.
  if (std::abs(m.distance) > 0.01 && mass_ > 0.0 && g_ > 0.0) m.cost_of_transport = work_ / (mass_ * g_ * std::abs(m.distance));
  m.max_penetration = std::max(max_penetration_, 0.0);
  return m;
}

nlohmann::ordered_json WalkRecorder::to_json() const {
  using json = nlohmann::ordered_json;
  const WalkMetrics m = metrics();
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json j;
  j["fell"] = m.fell;
  j["t_fall"] = opt(m.t_fall);
  j["fall_cause"] = m.fell ? json(m.fall_cause) : json(nullptr);
  j["steps"] = m.steps;
  j["distance"] = m.distance;
  j["mean_velocity"] = opt(m.mean_velocity);
  j["step_length"] = opt(m.step_length);
  j["step_frequency"] = opt(m.step_frequency);
  j["cost_of_transport"] = opt(m.cost_of_transport);
  j["max_penetration"] = m.max_penetration;
  return j;
}

}  // namespace dyadic::sim
