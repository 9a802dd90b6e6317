// The measurement model (sensors.hpp).
#include "dyadic/sim/sensors.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace dyadic::sim {

void set_dof_values(const model::Model& m, std::span<const double> q, std::span<const double> qdot, model::State& st) {
  for (const model::Hinge& h : m.hinges)
    for (const model::Link& l : h.links) {
      if (l.rotation == model::RotationKind::pin) {
        const int d = l.rotation_dofs[0];
        st.link_spinor[l.spinor] = ga::from_axis_angle(m.dofs[d].axis, q[d]);
      } else if (l.rotation == model::RotationKind::ball) {
        ga::Vec3 v;  // the rotation vector phi n in the frame of link j+1
        for (int k = 0; k < 3; ++k) v[k] = q[l.rotation_dofs[k]];
        const double phi = ga::norm(v);
        st.link_spinor[l.spinor] = phi > 0.0 ? ga::from_axis_angle((1.0 / phi) * v, phi) : ga::Spinor{};
      }
    }
  for (std::size_t d = 0; d < m.dofs.size(); ++d) {
    const model::Dof& dof = m.dofs[d];
    if (dof.kind == model::DofKind::translation) {
      st.s[dof.index_in_kind] = q[d];
      st.sdot[dof.index_in_kind] = qdot[d];
    } else {
      st.theta[dof.index_in_kind] = qdot[d];
    }
  }
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

const ga::Spinor& link_spinor(const model::Model& m, const model::State& s, const model::Dof& dof) {
  return s.link_spinor[m.hinges[dof.hinge].links[dof.link].spinor];
}

bool is_pin(const model::Model& m, const model::Dof& dof) {
  return dof.kind == model::DofKind::rotation && m.hinges[dof.hinge].links[dof.link].rotation == model::RotationKind::pin;
}

}  // namespace

double dof_coordinate(const model::Model& m, const model::State& s, int d) {
  const model::Dof& dof = m.dofs[d];
  if (dof.kind == model::DofKind::translation) return s.s[dof.index_in_kind];
  const ga::Spinor& S = link_spinor(m, s, dof);
  if (is_pin(m, dof)) return 2.0 * std::atan2(ga::dot(S.b, dof.axis), S.a);
  // Ball: component of the rotation vector phi n, phi in [0, pi] (the sign of S with a' >= 0).
  const double sign = S.a >= 0.0 ? 1.0 : -1.0;
  const double nb = ga::norm(S.b);
  if (nb == 0.0) return 0.0;
  return 2.0 * std::atan2(nb, sign * S.a) * sign * ga::dot(S.b, dof.axis) / nb;
}

// ---------------------------------------------------------------------------------------------

DofTracker::DofTracker(const model::Model& model)
    : model_(model), q_(model.dofs.size()), qdot_(model.dofs.size()), unwrap_(model.dofs.size()) {
  for (std::size_t d = 0; d < model.dofs.size(); ++d) unwrap_[d] = is_pin(model, model.dofs[d]);
}

void DofTracker::reset(const model::State& state, std::span<const double> hint) {
  if (!hint.empty() && hint.size() != q_.size())
    throw std::invalid_argument("DofTracker::reset: the hint needs one value per dof");
  for (std::size_t d = 0; d < q_.size(); ++d) {
    const double raw = dof_coordinate(model_, state, static_cast<int>(d));
    const double ref = hint.empty() ? 0.0 : hint[d];
    q_[d] = unwrap_[d] ? ref + std::remainder(raw - ref, kTwoPi) : raw;
    qdot_[d] = dof_rate(model_, state, static_cast<int>(d));
  }
}

void DofTracker::update(const model::State& state) {
  for (std::size_t d = 0; d < q_.size(); ++d) {
    const double raw = dof_coordinate(model_, state, static_cast<int>(d));
    q_[d] = unwrap_[d] ? q_[d] + std::remainder(raw - q_[d], kTwoPi) : raw;
    qdot_[d] = dof_rate(model_, state, static_cast<int>(d));
  }
}

// ---------------------------------------------------------------------------------------------

Sensors::Sensors(const model::Model& model, SensorOptions options)
    : model_(model), options_(std::move(options)), truth_(model), rng_(options_.seed) {
  const std::size_t n = options_.dofs.size();
  for (int d : options_.dofs)
    if (d < 0 || d >= static_cast<int>(model.dofs.size()))
      throw std::invalid_argument("Sensors: measured dof index " + std::to_string(d) + " out of range");
  if (options_.sigma_q.empty()) options_.sigma_q.assign(n, 0.0);
  if (options_.sigma_qdot.empty()) options_.sigma_qdot.assign(n, 0.0);
  if (options_.sigma_q.size() != n || options_.sigma_qdot.size() != n)
    throw std::invalid_argument("Sensors: one sigma per measured dof expected");
  for (std::size_t i = 0; i < n; ++i)
    if (!(options_.sigma_q[i] >= 0.0) || !(options_.sigma_qdot[i] >= 0.0) || !std::isfinite(options_.sigma_q[i]) ||
        !std::isfinite(options_.sigma_qdot[i]))
      throw std::invalid_argument("Sensors: sigmas must be finite and >= 0");
  contact_dofs_ = model.contact_dofs();
  if (!options_.ground.flat())
    for (const model::GroundContact& c : model::ground_contacts(model))  // in contact_dofs order
      contact_x_offset_.push_back(c.x_offset), contact_tangent_.push_back(c.tangent);
  y_.q.resize(n);
  y_.qdot.resize(n);
  y_.contact.resize(contact_dofs_.size());
  if (options_.contact_debounce_on < 1 || options_.contact_debounce_off < 1)
    throw std::invalid_argument("Sensors: contact_debounce_on and _off must be >= 1");
  other_.assign(contact_dofs_.size(), 0);
}

void Sensors::reset(const model::State& state, std::span<const double> hint) {
  truth_.reset(state, hint);
  rng_.seed(options_.seed);
  normal_.reset();
  first_ = true;
}

const Measurement& Sensors::measure(double t, const model::State& state, std::span<const char> held) {
  truth_.update(state);
  y_.t = t;
  for (std::size_t i = 0; i < options_.dofs.size(); ++i) {
    const int d = options_.dofs[i];
    const double nq = normal_(rng_), nqdot = normal_(rng_);
    y_.q[i] = truth_.q()[d] + options_.sigma_q[i] * nq;
    y_.qdot[i] = truth_.qdot()[d] + options_.sigma_qdot[i] * nqdot;
  }
  for (std::size_t c = 0; c < contact_dofs_.size(); ++c) {
    const int d = contact_dofs_[c];
    double surface = model_.dofs[d].lower;
    if (!contact_tangent_.empty())
      surface += options_.ground.height(contact_x_offset_[c] + state.s[model_.dofs[contact_tangent_[c]].index_in_kind]);
    const bool touching = state.s[model_.dofs[d].index_in_kind] <= surface + options_.contact_tolerance;
    const bool is_held = !held.empty() && held[d] != 0;
    const char raw = touching || is_held ? 1 : 0;
    // Debounce: the switch follows the contact once it has read the other way n times running
    // (n of a touch, n of a release).
    other_[c] = first_ || raw == y_.contact[c] ? 0 : other_[c] + 1;
    if (first_ || other_[c] >= (raw ? options_.contact_debounce_on : options_.contact_debounce_off)) y_.contact[c] = raw, other_[c] = 0;
  }
  first_ = false;
  return y_;
}

}  // namespace dyadic::sim
