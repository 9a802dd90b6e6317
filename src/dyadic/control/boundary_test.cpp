#include "dyadic/control/boundary_test.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dyadic/control/model_signals.hpp"
#include "dyadic/mechanics/bounds.hpp"

namespace dyadic::control {

std::vector<int> bounded_dofs(const model::Model& m, const BoundaryTestOptions& o) {
  std::vector<int> out = o.dofs;
  for (int n : o.contacts) {
    out.push_back(n);
    if (const int t = m.friction_dof(n); t >= 0) out.push_back(t);
  }
  return out;
}

BoundaryTest::BoundaryTest(const model::Model& model, BoundaryTestOptions o, std::string name)
    : Node(std::move(name), Level::execution), m_(model), o_(std::move(o)), sv_(model), s_(model) {
  const int nd = static_cast<int>(model.dofs.size());
  for (int d : o_.dofs) {
    if (d < 0 || d >= nd) throw std::invalid_argument(this->name() + ": dof out of range");
    const model::Dof& dof = model.dofs[d];
    if (!std::isfinite(dof.lower) && !std::isfinite(dof.upper))
      throw std::invalid_argument(this->name() + ": dof '" + dof.name + "' has no finite bound");
  }
  const std::vector<int> pin = pin_spinors(model);
  for (int d : o_.dofs)
    if (model.dofs[d].kind == model::DofKind::rotation && pin[d] < 0)
      throw std::invalid_argument(this->name() + ": dof '" + model.dofs[d].name + "' is part of a ball joint");
  const std::vector<int> all_contacts = model.contact_dofs();  // the order of the contact switches
  for (int n : o_.contacts) {
    if (n < 0 || n >= nd || !model.dofs[n].contact_normal)
      throw std::invalid_argument(this->name() + ": contact " + (n >= 0 && n < nd ? "'" + model.dofs[n].name + "' " : "") +
                                  "is not a contact normal dof");
    tangent_.push_back(model.friction_dof(n));
    switch_.push_back(static_cast<int>(std::find(all_contacts.begin(), all_contacts.end(), n) - all_contacts.begin()));
  }
  const int nb = static_cast<int>(bounded_dofs(model, o_).size()), nc = static_cast<int>(o_.contacts.size());
  side_.assign(o_.dofs.size(), 0);
  touching_.assign(nc, 0);
  inputs_ = {{o_.state, sv_.size(), "estimate"},
             {o_.accelerations, accelerations_width(model), "predicted accelerations"},
             {o_.constraint_forces, nd, "constraint forces"}};
  if (nc > 0) {
    inputs_.push_back({o_.contact_switches, static_cast<int>(all_contacts.size()), "contact switches (6.19)"});
    if (!o_.contact_weight.empty()) inputs_.push_back({o_.contact_weight, nc, "D0 of active contacts (Table 6.15)"});
    if (!o_.contact_keep.empty()) inputs_.push_back({o_.contact_keep, nc, "contacts the coordination level keeps"});
  }
  outputs_ = {{o_.active, nb, "Table 6.16: 1 = bound or contact active (RB_a, TB_a2, TB_a1)"},
              {o_.weight, nb, "D0 of the active acceleration rows"},
              {o_.demand, nb, "(6.16): -k qdot"},
              {o_.sliding, nb, "sliding contacts: sgn(sdot'), else 0"}};
}

void BoundaryTest::bind(const Signals& s) {
  state_ = s.id(o_.state), acc_ = s.id(o_.accelerations), cf_ = s.id(o_.constraint_forces);
  active_ = s.id(o_.active), w_ = s.id(o_.weight), dem_ = s.id(o_.demand), sl_ = s.id(o_.sliding);
  if (!o_.contacts.empty()) {
    sw_ = s.id(o_.contact_switches);
    if (!o_.contact_weight.empty()) cw_ = s.id(o_.contact_weight);
    if (!o_.contact_keep.empty()) keep_ = s.id(o_.contact_keep);
  }
}

void BoundaryTest::reset() {
  std::fill(side_.begin(), side_.end(), 0);
  std::fill(touching_.begin(), touching_.end(), 0);
}

void BoundaryTest::evaluate(Signals& sig) {
  sv_.unpack(sig[state_], s_);
  const auto acc = sig[acc_], cf = sig[cf_];
  auto active = sig[active_], w = sig[w_], dem = sig[dem_], sl = sig[sl_];
  const int N = m_.num_bodies();
  size_t i = 0;
  for (size_t e = 0; e < o_.dofs.size(); ++e, ++i) {
    const int d = o_.dofs[e];
    const model::Dof& dof = m_.dofs[d];
    const double demand = -o_.k * mechanics::dof_rate(m_, s_, d);  // (6.16)
    // Table 6.16's ds'_min = b_l - b' and ds'_max = b_u - b' enter only by their signs; they are
    // taken from the gap of the link spinor, which, unlike b', changes sign also at a bound at
    // phi = +-pi (the elbows' sin(-pi/2)), where b' taken with a' >= 0 jumps to the other end.
    const double d_min = std::isfinite(dof.lower) ? -mechanics::bound_gap(m_, s_, d, -1, dof.lower) : -1.0;
    const double d_max = std::isfinite(dof.upper) ? mechanics::bound_gap(m_, s_, d, +1, dof.upper) : 1.0;
    const double d_acc = demand - acc[6 * N + d];
    const double f = cf[d];
    int& side = side_[e];
    if (side == 0) {
      if (std::isfinite(dof.lower) && d_min > 0 && d_acc > 0) side = -1;
      else if (std::isfinite(dof.upper) && d_max < 0 && d_acc < 0) side = +1;
    } else if (side < 0) {
      if (d_min <= 0 || d_acc <= -o_.eps || f < 0) side = 0;
    } else {
      if (d_max >= 0 || d_acc >= o_.eps || f > 0) side = 0;
    }
    active[i] = side != 0 ? 1.0 : 0.0;
    w[i] = active[i] * o_.bound_d0;
    dem[i] = demand, sl[i] = 0.0;
  }
  for (size_t c = 0; c < o_.contacts.size(); ++c) {
    const int n = o_.contacts[c], t = tangent_[c];
    const bool on = sig[sw_][switch_[c]] > 0.5;
    const double demand = -o_.k * mechanics::dof_rate(m_, s_, n);
    const double d_acc = demand - acc[6 * N + n], f_n = cf[n];
    char& touching = touching_[c];
    const bool kept = keep_.valid() && sig[keep_][c] >= 0.5, given_up = keep_.valid() && !kept;
    if (!touching) {
      if (on && (d_acc > 0 || f_n > 0)) touching = 1;
    } else if (!on || f_n < 0 || (d_acc <= -o_.contact_eps && !kept) || (given_up && f_n < o_.release_force)) {
      touching = 0;
    }
    const double scale = cw_.valid() ? std::max(0.0, sig[cw_][c]) : o_.bound_d0;
    active[i] = touching, w[i] = touching * scale, dem[i] = demand, sl[i] = 0.0;
    ++i;
    if (t < 0) continue;
    const double v = mechanics::dof_rate(m_, s_, t);
    const bool stick = touching && std::abs(cf[t]) - m_.dofs[t].friction * f_n <= 0 && std::abs(v) < o_.static_speed;
    active[i] = stick, w[i] = stick * scale, dem[i] = -o_.k * v;
    sl[i] = touching && !stick ? (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0) : 0.0;
    ++i;
  }
}

}  // namespace dyadic::control
