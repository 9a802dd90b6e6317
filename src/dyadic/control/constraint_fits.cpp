#include "dyadic/control/constraint_fits.hpp"

#include <algorithm>
#include <stdexcept>

#include "dyadic/control/model_signals.hpp"
#include "dyadic/mechanics/position_increment.hpp"

namespace dyadic::control {

namespace {
const char* node_name(mechanics::TaskKind k) {
  if (k == mechanics::TaskKind::position) return "positional constraints";
  if (k == mechanics::TaskKind::velocity) return "velocity constraints";
  throw std::invalid_argument("ConstraintFit: the task must be positional or velocity");
}
}  // namespace

ConstraintFit::ConstraintFit(const model::Model& model, mechanics::TaskKind kind, ConstraintFitOptions o)
    : Node(node_name(kind), Level::information),
      m_(model),
      o_(std::move(o)),
      task_(model, kind),
      lsq_(task_.pattern()),
      sv_(model),
      kin_(model),
      s_(model) {
  const bool pos = kind == mechanics::TaskKind::position;
  if (o_.input.empty()) o_.input = pos ? "extrapolated" : "positions fitted";
  if (o_.output.empty()) o_.output = pos ? "positions fitted" : "estimate";
  const mechanics::Layout& L = task_.layout();
  std::vector<double>& d0 = lsq_.values().d0;
  std::fill(d0.begin(), d0.end(), o_.body_d0);
  for (size_t d = 0; d < model.dofs.size(); ++d) d0[L.col_dof(model, static_cast<int>(d))] = o_.dof_d0;
  for (const auto& [col, w] : o_.d0) {
    if (!(w >= 0)) throw std::invalid_argument(name() + ": weight of '" + col + "' must be >= 0");
    d0[column_of(task_, col, name())] = w;
  }
  std::fill(lsq_.values().d1.begin(), lsq_.values().d1.end(), o_.d1);
  d0_ = d0;
  inputs_ = {{o_.input, sv_.size(), "estimate"}};
  if (!o_.d0_without_contact.empty()) {
    if (o_.contact.empty()) throw std::invalid_argument(name() + ": d0_without_contact needs the contact switches' signal");
    const std::vector<int> normals = model.contact_dofs();
    for (const auto& [col, w] : o_.d0_without_contact) {
      if (!(w >= 0)) throw std::invalid_argument(name() + ": weight of '" + col + "' must be >= 0");
      const int c = column_of(task_, col, name());
      int contact = -1, normal = -1;
      for (size_t d = 0; d < model.dofs.size(); ++d) {
        if (L.col_dof(model, static_cast<int>(d)) != c) continue;
        for (size_t i = 0; i < normals.size(); ++i)
          if (model.dofs[normals[i]].hinge == model.dofs[d].hinge) contact = static_cast<int>(i);
        if (pos && model.dofs[d].contact_normal) normal = static_cast<int>(d);
      }
      if (contact < 0) throw std::invalid_argument(name() + ": column '" + col + "' is not a dof of a contact hinge");
      switched_.push_back({c, contact, w, normal});
    }
    inputs_.push_back({o_.contact, static_cast<int>(normals.size()), "contact switches (6.19)"});
  }
  outputs_ = {{o_.output, sv_.size(), pos ? "estimate with consistent positions (5.13)" : "estimate with consistent rates (5.18)"}};
}

void ConstraintFit::bind(const Signals& s) {
  in_ = s.id(o_.input), out_ = s.id(o_.output);
  if (!switched_.empty()) contact_ = s.id(o_.contact);
}

void ConstraintFit::evaluate(Signals& sig) {
  sv_.unpack(sig[in_], s_);
  kin_.update_positions(m_, s_);  // the positional and velocity tasks read no rates
  lsq::ProblemData& v = lsq_.values();
  task_.fill(s_, kin_, v.a, v.b);
  if (!switched_.empty()) {
    const auto c = sig[contact_];
    for (const Switched& w : switched_) {
      bool on = c[w.contact] > 0.5;
      if (!on && w.normal >= 0 && o_.hold_off_contacts_at_surface) {
        const model::Dof& n = m_.dofs[w.normal];
        on = s_.s[n.index_in_kind] <= n.surface();
      }
      v.d0[w.column] = on ? d0_[w.column] : w.off;
    }
  }
  if (task_.kind() == mechanics::TaskKind::position) {
    lsq_.solve();  // one Gauss-Newton step per cycle, as the thesis' controller
    mechanics::apply_position_increment(m_, task_.layout(), lsq_.z(), s_);
  } else {
    mechanics::rates_to_z(m_, task_.layout(), s_, v.zd);  // z_d = the estimated rates (5.18)
    lsq_.solve();
    mechanics::z_to_rates(m_, task_.layout(), lsq_.z(), s_);
  }
  sv_.pack(s_, sig[out_]);
}

}  // namespace dyadic::control
