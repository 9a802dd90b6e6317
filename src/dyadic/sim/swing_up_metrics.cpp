// Scoring of a cart-pole swing-up (swing_up_metrics.hpp).
#include "dyadic/sim/swing_up_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dyadic::sim {

namespace {

constexpr double kPi = std::numbers::pi;

int dof_by_name(const model::Model& m, const std::string& name) {
  const int d = m.dof_index(name);
  if (d < 0) throw std::invalid_argument("cart-pole: the model has no dof named \"" + name + "\"");
  return d;
}

}  // namespace

CartPoleDofs find_cartpole_dofs(const model::Model& model, const std::string& x, const std::string& phi) {
  return {dof_by_name(model, x), dof_by_name(model, phi)};
}

model::Model scale_cartpole(model::Model m, double f_m1, double f_m2, double f_l) {
  const CartPoleDofs d = find_cartpole_dofs(m);
  const model::Hinge& track = m.hinges[m.dofs[d.x].hinge];
  model::Hinge& pivot = m.hinges[m.dofs[d.phi].hinge];
  m.bodies[track.beta].mass *= f_m1;
  m.bodies[pivot.beta].mass *= f_m2;
  for (int j = 0; j < m.dofs[d.phi].link; ++j) pivot.links[j].offset *= f_l;
  return m;
}

model::Model cartpole_with_error(const model::Model& m, double e) { return scale_cartpole(m, 1.0 - e, 1.0 + e, 1.0 + e); }

double angle_from_upright(double phi) {
  double th = std::remainder(phi - 0.5 * kPi, 2.0 * kPi);  // in [-pi, pi]
  if (th <= -kPi) th += 2.0 * kPi;
  return th;
}

double time_to_upright(std::span<const double> t, std::span<const double> phi, double tolerance) {
  if (t.size() != phi.size()) throw std::invalid_argument("time_to_upright: t and phi differ in length");
  double first = std::numeric_limits<double>::infinity();
  for (std::size_t k = t.size(); k-- > 0;) {
    if (std::abs(angle_from_upright(phi[k])) > tolerance) break;
    first = t[k];
  }
  return first;
}

SwingUpRecorder::SwingUpRecorder(const model::Model& plant_model, CartPoleDofs dofs) {
  dofs_ = dofs.x < 0 && dofs.phi < 0 ? find_cartpole_dofs(plant_model) : dofs;
  const model::Dof& dx = plant_model.dofs[dofs_.x];
  x_limit_ = std::min(-dx.lower, dx.upper);
}

void SwingUpRecorder::on_sample(const Sample& s) {
  t.push_back(s.t);
  x.push_back(s.q[dofs_.x]);
  phi.push_back(s.q[dofs_.phi]);
  double ud = 0.0, ua = 0.0;
  for (double v : s.u_demanded) ud = std::max(ud, std::abs(v));
  for (double v : s.u_applied) ua = std::max(ua, std::abs(v));
  u_demanded.push_back(ud);
  u_applied.push_back(ua);
}

void SwingUpRecorder::on_event(const PlantEvent& e) {
  if (e.dof == dofs_.x && e.what.find("bound reached") != std::string::npos) hit_stop_ = true;
}

SwingUpRecorder::Metrics SwingUpRecorder::metrics(double tolerance, double hold) const {
  Metrics m;
  m.time_to_upright = time_to_upright(t, phi, tolerance);
  bool in_band = false;
  for (size_t k = 1; k < t.size() && t[k] <= m.time_to_upright; ++k) {
    const double h0 = std::cos(angle_from_upright(phi[k - 1])), h1 = std::cos(angle_from_upright(phi[k]));
    if (h0 < 0 && h1 >= 0) ++m.swings;
    const bool now = std::abs(angle_from_upright(phi[k])) <= tolerance;
    if (in_band && !now) ++m.falls;
    in_band = now;
  }
  if (std::isfinite(m.time_to_upright) && m.swings == 0) m.swings = 1;  // started in the band
  int n = 0, in = 0;
  double sum2 = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t.back() - hold) continue;
    const double a = angle_from_upright(phi[k]);
    ++n, in += std::abs(a) <= tolerance, sum2 += a * a;
  }
  m.in_band_last = n ? static_cast<double>(in) / n : 0.0;
  m.rms_deg_last = n ? std::sqrt(sum2 / n) * 180.0 / std::numbers::pi : 0.0;
  for (double v : x) m.max_abs_x = std::max(m.max_abs_x, std::abs(v));
  for (double v : u_demanded) m.max_abs_u_demanded = std::max(m.max_abs_u_demanded, v);
  for (double v : u_applied) m.max_abs_u_applied = std::max(m.max_abs_u_applied, v);
  m.hit_stop = hit_stop_;
  m.x_limit = x_limit_;
  m.t_end = t.empty() ? 0.0 : t.back();
  return m;
}

}  // namespace dyadic::sim
