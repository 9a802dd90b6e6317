#include "dyadic/control/update_extrapolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dyadic/control/model_signals.hpp"
#include "dyadic/mechanics/position_increment.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {

UpdateExtrapolation::UpdateExtrapolation(const model::Model& model, UpdateExtrapolationOptions o, std::string name)
    : Node(std::move(name), Level::information),
      m_(model),
      o_(std::move(o)),
      sv_(model),
      tree_(mechanics::spanning_tree(model)),
      kin_(model),
      s_(model),
      pos_task_(model, mechanics::TaskKind::position),
      vel_task_(model, mechanics::TaskKind::velocity),
      pos_lsq_(pos_task_.pattern()),
      vel_lsq_(vel_task_.pattern()),
      link_of_dof_(pin_spinors(model)) {
  const size_t nm = o_.measured.size();
  FusionGains& f = o_.fusion;
  if (f.p_q.empty()) f.p_q.assign(nm, 1.0);
  if (f.p_qdot.empty()) f.p_qdot.assign(nm, 1.0);
  if (f.k_q_qdot.empty()) f.k_q_qdot.assign(nm, 0.0);
  if (f.k_qdot_q.empty()) f.k_qdot_q.assign(nm, 0.0);
  if (f.p_q.size() != nm || f.p_qdot.size() != nm || f.k_q_qdot.size() != nm || f.k_qdot_q.size() != nm)
    throw std::invalid_argument(this->name() + ": p_q, p_qdot and the cross gains need one value per measured dof");
  for (size_t i = 0; i < nm; ++i)
    if (!std::isfinite(f.k_q_qdot[i]) || !std::isfinite(f.k_qdot_q[i]))
      throw std::invalid_argument(this->name() + ": the cross gains must be finite");
  for (size_t i = 0; i < nm; ++i) {
    if (!(f.p_q[i] >= 0 && f.p_q[i] <= 1 && f.p_qdot[i] >= 0 && f.p_qdot[i] <= 1))
      throw std::invalid_argument(this->name() + ": p of (6.6) must lie in [0, 1]");
    const int d = o_.measured[i];
    if (d < 0 || d >= static_cast<int>(model.dofs.size())) throw std::invalid_argument(this->name() + ": measured dof out of range");
  }
  if (!(o_.dt > 0)) throw std::invalid_argument(this->name() + ": dt must be > 0");
  for (int d : o_.measured)
    if (model.dofs[d].kind == model::DofKind::rotation && link_of_dof_[d] < 0)
      throw std::invalid_argument(this->name() + ": measured dof '" + model.dofs[d].name +
                                  "' is part of a ball joint (only pins and slides can be measured)");
  const int nmi = static_cast<int>(nm);
  inputs_ = {{o_.q, nmi, "measured coordinates"}, {o_.qdot, nmi, "measured rates"},
             {o_.estimate, sv_.size(), "estimate at t"}, {o_.accelerations, accelerations_width(model), "predicted accelerations"}};
  if (!o_.contact.empty()) {
    contact_normal_ = model.contact_dofs();
    for (int n : contact_normal_) contact_tangent_.push_back(model.friction_dof(n));
    inputs_.push_back({o_.contact, static_cast<int>(contact_normal_.size()), "contact switches (6.19)"});
    was_on_.assign(contact_normal_.size(), 0);
  }
  outputs_ = {{o_.output, sv_.size(), "state extrapolated to t + dt (6.6)"}};
}

void UpdateExtrapolation::bind(const Signals& s) {
  q_ = s.id(o_.q), qdot_ = s.id(o_.qdot), est_ = s.id(o_.estimate), acc_ = s.id(o_.accelerations), out_ = s.id(o_.output);
  if (!o_.contact.empty()) contact_ = s.id(o_.contact);
}

void UpdateExtrapolation::apply_contacts(std::span<const double> c) {
  for (size_t i = 0; i < contact_normal_.size(); ++i) {
    const model::Dof& n = m_.dofs[contact_normal_[i]];
    const double surface = n.surface();
    double& s = s_.s[n.index_in_kind];
    const bool on = c[i] > 0.5;
    if (on) {
      s = surface, s_.sdot[n.index_in_kind] = 0.0;
      if (contact_tangent_[i] >= 0) s_.sdot[m_.dofs[contact_tangent_[i]].index_in_kind] = 0.0;
    } else {
      s = std::max(s, surface);
    }
  }
}

void UpdateExtrapolation::make_consistent(std::span<const double> c) {
  const mechanics::Layout& Lp = pos_task_.layout();
  const mechanics::Layout& Lv = vel_task_.layout();
  for (LsqTask* t : {&pos_lsq_, &vel_lsq_}) {
    std::fill(t->values().d0.begin(), t->values().d0.end(), 1e-6);
    std::fill(t->values().d1.begin(), t->values().d1.end(), 1.0);
  }
  for (int d : o_.measured) pos_lsq_.values().d0[Lp.col_dof(m_, d)] = 1.0, vel_lsq_.values().d0[Lv.col_dof(m_, d)] = 1.0;
  for (size_t i = 0; i < contact_normal_.size(); ++i)
    if (c[i] > 0.5) {
      pos_lsq_.values().d0[Lp.col_dof(m_, contact_normal_[i])] = 1.0;
      vel_lsq_.values().d0[Lv.col_dof(m_, contact_normal_[i])] = 1.0;
      if (contact_tangent_[i] >= 0) vel_lsq_.values().d0[Lv.col_dof(m_, contact_tangent_[i])] = 1.0;
    }
  for (int it = 0; it < 30; ++it) {
    kin_.update(m_, s_);
    lsq::ProblemData& v = pos_lsq_.values();
    pos_task_.fill(s_, kin_, v.a, v.b);
    pos_lsq_.solve();
    mechanics::apply_position_increment(m_, Lp, pos_lsq_.z(), s_);
    double step = 0.0;
    for (double z : pos_lsq_.z()) step = std::max(step, std::abs(z));
    if (step < 1e-13) break;
  }
  kin_.update(m_, s_);
  lsq::ProblemData& v = vel_lsq_.values();
  vel_task_.fill(s_, kin_, v.a, v.b);
  mechanics::rates_to_z(m_, Lv, s_, v.zd);
  vel_lsq_.solve();
  mechanics::z_to_rates(m_, Lv, vel_lsq_.z(), s_);
}

void UpdateExtrapolation::initialize(std::span<const double> q, std::span<const double> qdot) {
  // Every variable back to identity / zero, in place (no allocation, also after reset()).
  std::fill(s_.R.begin(), s_.R.end(), ga::Spinor{});
  std::fill(s_.link_spinor.begin(), s_.link_spinor.end(), ga::Spinor{});
  for (auto* v : {&s_.X, &s_.omega, &s_.Xdot}) std::fill(v->begin(), v->end(), ga::Vec3{});
  for (auto* v : {&s_.s, &s_.theta, &s_.sdot}) std::fill(v->begin(), v->end(), 0.0);
  for (size_t i = 0; i < o_.measured.size(); ++i) {
    const int d = o_.measured[i];
    const model::Dof& dof = m_.dofs[d];
    if (dof.kind == model::DofKind::rotation) {
      s_.link_spinor[link_of_dof_[d]] = ga::from_axis_angle(dof.axis, q[i]);
      s_.theta[dof.index_in_kind] = qdot[i];
    } else {
      s_.s[dof.index_in_kind] = q[i], s_.sdot[dof.index_in_kind] = qdot[i];
    }
  }
  mechanics::complete_state(m_, tree_, s_, kin_);
  initialized_ = true;
}

void UpdateExtrapolation::evaluate(Signals& sig) {
  const auto q = sig[q_], qdot = sig[qdot_];
  if (!initialized_) {
    initialize(q, qdot);
    if (contact_.valid()) apply_contacts(sig[contact_]);
    // Trees are consistent as built; loops and contacts are closed here.
    if (static_cast<int>(tree_.size()) < m_.num_hinges() || contact_.valid())
      make_consistent(contact_.valid() ? sig[contact_] : std::span<const double>{});
  } else {
    sv_.unpack(sig[est_], s_);
    // Ours: a contact that came on since the last cycle is an impact, which the predicted rates
    // know nothing of, so this cycle takes the measured rates as read (with p = 1 a no-op).
    bool impact = false;
    if (contact_.valid()) {
      const auto c = sig[contact_];
      for (size_t k = 0; k < c.size(); ++k) impact |= c[k] > 0.5 && !was_on_[k];
    }
    // Update: the measured variables move towards their measurements by p (6.6), and by the cross
    // gains of a steady-state fusion towards the other one's (steady_state_fusion.hpp).
    const FusionGains& f = o_.fusion;
    for (size_t i = 0; i < o_.measured.size(); ++i) {
      const int d = o_.measured[i];
      const model::Dof& dof = m_.dofs[d];
      if (dof.kind == model::DofKind::rotation) {
        const double phi = sim::dof_coordinate(m_, s_, d);  // the sensors' angle of the pin
        double& rate = s_.theta[dof.index_in_kind];
        const double dq = std::remainder(q[i] - phi, 2.0 * M_PI), dv = qdot[i] - rate;
        s_.link_spinor[link_of_dof_[d]] = ga::from_axis_angle(dof.axis, phi + f.p_q[i] * dq + f.k_q_qdot[i] * dv);
        rate += impact ? dv : f.p_qdot[i] * dv + f.k_qdot_q[i] * dq;
      } else {
        double &s = s_.s[dof.index_in_kind], &rate = s_.sdot[dof.index_in_kind];
        const double dq = q[i] - s, dv = qdot[i] - rate;
        s += f.p_q[i] * dq + f.k_q_qdot[i] * dv;
        rate += impact ? dv : f.p_qdot[i] * dv + f.k_qdot_q[i] * dq;
      }
    }
  }
  if (contact_.valid()) {
    const auto c = sig[contact_];
    apply_contacts(c);
    for (size_t k = 0; k < c.size(); ++k) was_on_[k] = c[k] > 0.5;
  }
  // Extrapolation to t + dt: positions with the rates, rates with the predicted accelerations.
  const double dt = o_.dt;
  const auto acc = sig[acc_];
  const int N = m_.num_bodies();
  for (int b = 1; b <= N; ++b) {
    s_.R[b] = ga::update(s_.R[b], dt * s_.omega[b]);  // (3.47), world increment omega dt
    s_.X[b] += dt * s_.Xdot[b];
    for (int k = 0; k < 3; ++k) s_.omega[b][k] += dt * acc[3 * (b - 1) + k], s_.Xdot[b][k] += dt * acc[3 * N + 3 * (b - 1) + k];
  }
  for (const auto& h : m_.hinges)
    for (const auto& link : h.links) {
      if (link.spinor < 0) continue;
      ga::Vec3 w;
      for (int d : link.rotation_dofs) w += (dt * s_.theta[m_.dofs[d].index_in_kind]) * m_.dofs[d].axis;
      s_.link_spinor[link.spinor] = ga::update(s_.link_spinor[link.spinor], w);  // (3.47)
    }
  for (size_t d = 0; d < m_.dofs.size(); ++d) {
    const model::Dof& dof = m_.dofs[d];
    if (dof.kind == model::DofKind::rotation) {
      s_.theta[dof.index_in_kind] += dt * acc[6 * N + d];
    } else {
      s_.s[dof.index_in_kind] += dt * s_.sdot[dof.index_in_kind];
      s_.sdot[dof.index_in_kind] += dt * acc[6 * N + d];
    }
  }
  // A switch that is on holds its point at t + dt too: the predicted acceleration of a contact the
  // dynamics let slide or lift (a landing foot) must not extrapolate a rate the switch denies.
  if (contact_.valid()) apply_contacts(sig[contact_]);
  sv_.pack(s_, sig[out_]);
}

}  // namespace dyadic::control
