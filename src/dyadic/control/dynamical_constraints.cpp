#include "dyadic/control/dynamical_constraints.hpp"

#include <algorithm>
#include <stdexcept>

#include "dyadic/control/model_signals.hpp"

namespace dyadic::control {

namespace {
// The task's pattern, with z_d possibly non-zero also on every column a demand or a force floor
// sets (the dynamical task marks only u, the accelerations and the dofs; (5.29) lets any of z_dyn
// be demanded, e.g. the contact forces of the biped). column_of reports an unknown column.
lsq::Pattern demand_pattern(const mechanics::Task& task, const DynamicalConstraintsOptions& o) {
  const lsq::Pattern& p = task.pattern();
  std::vector<char> zd(p.zd_nonzero().begin(), p.zd_nonzero().end());
  for (const DemandRow& r : o.demands) zd[column_of(task, r.column, "dynamical constraints")] = 1;
  for (const ForceFloor& f : o.floors) zd[column_of(task, f.column, "dynamical constraints")] = 1;
  return p.with_zd_nonzero(std::move(zd));
}

// What the floor and cap re-solves change (evaluate()): a held force's D0 and z_d, a capped
// contact's joint row. The plan runs the steps that depend on them last, and a re-solve restarts
// there (lsq::resolve_tail).
lsq::AnalyzeOptions resolve_tail(const model::Model& model, const mechanics::Task& task, const DynamicalConstraintsOptions& o) {
  lsq::AnalyzeOptions a;
  for (const ForceFloor& f : o.floors) {
    a.tail_unknowns.push_back(column_of(task, f.column, "dynamical constraints"));
    const int t = f.cap_friction && f.dof >= 0 ? model.friction_dof(f.dof) : -1;
    if (t >= 0) a.tail_rows.push_back(task.joint_row(t));
  }
  return a;
}
}  // namespace

DynamicalConstraints::DynamicalConstraints(const model::Model& model, DynamicalConstraintsOptions o, std::string name)
    : Node(std::move(name), Level::execution),
      m_(model),
      o_(std::move(o)),
      task_(model, mechanics::TaskKind::dynamics),
      lsq_(demand_pattern(task_, o_), resolve_tail(model, task_, o_)),
      sv_(model),
      kin_(model),
      s_(model),
      z_fwd_(task_.n()),
      sliding_(model.dofs.size(), 0.0) {
  const int n = task_.n(), nd = static_cast<int>(model.dofs.size());
  d0_const_.assign(n, 0.0);
  std::vector<char> used(n, 0);
  auto claim = [&](int c, const std::string& what) {
    if (used[c]) throw std::invalid_argument(this->name() + ": column '" + task_.column_name(c) + "' has two explicit rows (" + what + ")");
    used[c] = 1;
  };
  for (const auto& [col, w] : o_.d0) {
    if (!(w >= 0)) throw std::invalid_argument(this->name() + ": weight of '" + col + "' must be >= 0");
    const int c = column_of(task_, col, this->name());
    claim(c, "d0");
    d0_const_[c] = w;
  }
  auto declare = [&](const std::string& signal, int width, const std::string& what) {
    for (const Port& p : inputs_)
      if (p.name == signal) {
        if (p.width != width) throw std::invalid_argument(this->name() + ": signal '" + signal + "' read with two widths");
        return;
      }
    inputs_.push_back({signal, width, what});
  };
  for (const DemandRow& r : o_.demands) {
    const int c = column_of(task_, r.column, this->name());
    claim(c, "demand");
    if (r.index < 0 || r.index >= r.width) throw std::invalid_argument(this->name() + ": demand on '" + r.column + "': index outside its signal");
    demand_col_.push_back(c);
    declare(r.value, r.width, r.width == 1 ? "demanded " + r.column : "demanded accelerations");
    declare(r.weight, r.width, r.width == 1 ? "weight of " + r.column : "weights of the demands");
  }
  for (int d : o_.bounded) {
    if (d < 0 || d >= nd) throw std::invalid_argument(this->name() + ": bounded dof out of range");
    // A bounded dof may also have a demand: an active bound replaces it (evaluate()).
    const int c = task_.layout().col_dof(model, d);
    const bool demanded = std::find(demand_col_.begin(), demand_col_.end(), c) != demand_col_.end();
    if (!demanded) claim(c, "boundary test");
    bound_col_.push_back(c);
    demanded_.push_back(demanded);
  }
  for (const ForceFloor& f : o_.floors) {
    const auto it = std::find(o_.bounded.begin(), o_.bounded.end(), f.dof);
    if (it == o_.bounded.end()) throw std::invalid_argument(this->name() + ": force floor on '" + f.column + "': its dof is not bounded");
    if (f.index < 0 || f.index >= f.width) throw std::invalid_argument(this->name() + ": force floor on '" + f.column + "': index outside its signal");
    floor_col_.push_back(column_of(task_, f.column, this->name()));
    floor_bound_.push_back(static_cast<int>(it - o_.bounded.begin()));
    floor_held_.push_back(0);
    const int t = f.cap_friction ? model.friction_dof(f.dof) : -1;
    const auto bt = std::find(o_.bounded.begin(), o_.bounded.end(), t);
    if (f.cap_friction && (t < 0 || bt == o_.bounded.end()))
      throw std::invalid_argument(this->name() + ": friction cap on '" + f.column + "': its contact has no bounded tangential dof");
    cap_dof_.push_back(t);
    cap_bound_.push_back(t < 0 ? -1 : static_cast<int>(bt - o_.bounded.begin()));
    cap_held_.push_back(0);
    declare(f.hold, f.width, "contacts to keep");
  }
  const int nb = static_cast<int>(o_.bounded.size());
  inputs_.insert(inputs_.begin(), {o_.state, sv_.size(), "estimate"});
  if (nb > 0) {
    inputs_.push_back({o_.bound_active, nb, "boundary test: active flags"});
    inputs_.push_back({o_.bound_weight, nb, "boundary test: weights"});
    inputs_.push_back({o_.bound_demand, nb, "boundary test: demanded accelerations"});
    inputs_.push_back({o_.bound_sliding, nb, "boundary test: sliding contacts"});
  }
  outputs_ = {{o_.u, static_cast<int>(model.actuators.size()), "control vector (demanded)"},
              {o_.accelerations, accelerations_width(model), "predicted accelerations"},
              {o_.hinge_forces, model.num_hinges() * (task_.layout().nr + task_.layout().nt), "tau_a, f_a per hinge (world)"},
              {o_.constraint_forces, nd, "per dof: force of its joint row left unexplained (bounds)"}};
  fwd_d0_.assign(n, 0.0), fwd_zd_.assign(n, 0.0);
}

void DynamicalConstraints::bind(const Signals& s) {
  state_ = s.id(o_.state), u_ = s.id(o_.u), acc_ = s.id(o_.accelerations), cf_ = s.id(o_.constraint_forces);
  hf_ = s.id(o_.hinge_forces);
  demand_value_.clear(), demand_weight_.clear();
  for (const DemandRow& r : o_.demands) demand_value_.push_back(s.id(r.value)), demand_weight_.push_back(s.id(r.weight));
  floor_hold_.clear();
  for (const ForceFloor& f : o_.floors) floor_hold_.push_back(s.id(f.hold));
  if (!o_.bounded.empty())
    ba_ = s.id(o_.bound_active), bw_ = s.id(o_.bound_weight), bd_ = s.id(o_.bound_demand), bs_ = s.id(o_.bound_sliding);
}

void DynamicalConstraints::outputs_from(std::span<const double> z, Signals& sig) {
  const mechanics::Layout& L = task_.layout();
  const int N = m_.num_bodies();
  auto acc = sig[acc_];
  for (int b = 1; b <= N; ++b) {
    for (int k = 0; k < 3; ++k) acc[3 * (b - 1) + k] = 0.0, acc[3 * N + 3 * (b - 1) + k] = 0.0;
    for (int k = 0; k < L.nr; ++k) acc[3 * (b - 1) + L.rot_comp[k]] = z[L.col_rot(b, k)];
    for (int k = 0; k < L.nt; ++k) acc[3 * N + 3 * (b - 1) + L.trans_comp[k]] = z[L.col_trans(b, k)];
  }
  for (size_t d = 0; d < m_.dofs.size(); ++d) acc[6 * N + d] = z[L.col_dof(m_, static_cast<int>(d))];
  auto hf = sig[hf_];
  for (int a = 0, i = 0; a < m_.num_hinges(); ++a) {
    for (int k = 0; k < L.nr; ++k) hf[i++] = z[L.col_torque(a, k)];
    for (int k = 0; k < L.nt; ++k) hf[i++] = z[L.col_force(a, k)];
  }
}

void DynamicalConstraints::evaluate(Signals& sig) {
  const model::State* st = &s_;
  const mechanics::Kinematics* kin = &kin_;
  if (o_.kinematics) {
    st = &o_.kinematics->state(), kin = &o_.kinematics->kinematics();
  } else {
    sv_.unpack(sig[state_], s_);
    kin_.update(m_, s_);
  }
  lsq::ProblemData& v = lsq_.values();
  if (!bound_col_.empty()) {
    const auto sl = sig[bs_];
    for (size_t i = 0; i < bound_col_.size(); ++i) sliding_[o_.bounded[i]] = sl[i];
  }
  task_.fill(*st, *kin, v.a, v.b, sliding_);
  std::copy(d0_const_.begin(), d0_const_.end(), v.d0.begin());
  std::fill(v.zd.begin(), v.zd.end(), 0.0);
  std::fill(v.d1.begin(), v.d1.end(), o_.d1);
  for (size_t i = 0; i < demand_col_.size(); ++i) {
    const int k = o_.demands[i].index;
    v.zd[demand_col_[i]] = sig[demand_value_[i]][k];
    v.d0[demand_col_[i]] = std::max(0.0, sig[demand_weight_[i]][k]);
  }
  if (!bound_col_.empty()) {
    const auto a = sig[ba_], w = sig[bw_], dem = sig[bd_];
    for (size_t i = 0; i < bound_col_.size(); ++i) {
      const double ai = std::clamp(a[i], 0.0, 1.0);
      if (ai > 0 || !demanded_[i]) v.d0[bound_col_[i]] = std::max(0.0, w[i]), v.zd[bound_col_[i]] = dem[i];
      v.d1[task_.joint_row(o_.bounded[i])] = (1.0 - ai) * o_.d1;
    }
  }
  lsq_.solve();
  if (!floor_col_.empty()) {
    const auto a = sig[ba_];
    std::fill(floor_held_.begin(), floor_held_.end(), 0);
    std::fill(cap_held_.begin(), cap_held_.end(), 0);
    for (int pass = 0; pass < o_.floor_passes; ++pass) {
      bool held = false, refill = false;
      for (size_t i = 0; i < floor_col_.size(); ++i) {
        const int c = floor_col_[i];
        if (a[floor_bound_[i]] < 0.5 || sig[floor_hold_[i]][o_.floors[i].index] < 0.5) continue;
        if (!floor_held_[i] && lsq_.z()[c] < o_.floor_force) v.zd[c] = o_.floor_force, v.d0[c] = o_.floor_weight, floor_held_[i] = held = true;
        const int t = cap_dof_[i];
        if (t < 0 || cap_held_[i] || a[cap_bound_[i]] < 0.5) continue;
        // f_t and f_n as the joint rows see them (the constraint forces along s_t and s_n).
        const double f_t = lsq::row_residual(task_.pattern(), v.a, v.b, lsq_.z(), task_.joint_row(t));
        const double f_n = lsq::row_residual(task_.pattern(), v.a, v.b, lsq_.z(), task_.joint_row(o_.floors[i].dof));
        if (std::abs(f_t) <= o_.friction_margin * m_.dofs[t].friction * std::max(f_n, 0.0)) continue;
        sliding_[t] = -o_.friction_margin * (f_t > 0 ? 1.0 : -1.0);  // f_t + mu sigma f_n = 0
        cap_held_[i] = held = refill = true;
      }
      if (refill)  // sliding_ changed at the capped dofs only: their joint rows are the rows that read it
        for (size_t i = 0; i < cap_dof_.size(); ++i)
          if (cap_held_[i]) task_.fill_joint_row(cap_dof_[i], *st, *kin, v.a, v.b, sliding_), v.d1[task_.joint_row(cap_dof_[i])] = o_.d1;
      if (!held) break;
      lsq_.resolve();  // other zero weights than the first solve's: kept out of its replay record
    }
  }
  const auto z = lsq_.z();
  const mechanics::Layout& L = task_.layout();
  auto u = sig[u_];
  bool clipped = false;
  for (size_t p = 0; p < m_.actuators.size(); ++p) {
    u[p] = z[L.col_u(static_cast<int>(p))];
    clipped = clipped || u[p] < m_.actuators[p].lower || u[p] > m_.actuators[p].upper;
  }
  // Constraint forces: residuals of the joint rows (as Dynamics::constraint_force).
  auto cf = sig[cf_];
  for (int d = 0; d < static_cast<int>(m_.dofs.size()); ++d) cf[d] = lsq::row_residual(task_.pattern(), v.a, v.b, z, task_.joint_row(d));
  if (!(clipped && o_.predict_with_limits)) {
    outputs_from(z, sig);
    return;
  }
  // The plant gets the clipped u: predict with that (forward dynamics, Remark 5.4) — the same rows
  // (A, b, D1 with the bounds as weighted above), explicit rows only on u and the bounded dofs.
  std::fill(fwd_d0_.begin(), fwd_d0_.end(), 0.0);
  std::fill(fwd_zd_.begin(), fwd_zd_.end(), 0.0);
  for (size_t p = 0; p < m_.actuators.size(); ++p) {
    const int c = L.col_u(static_cast<int>(p));
    fwd_d0_[c] = 1.0, fwd_zd_[c] = std::clamp(u[p], m_.actuators[p].lower, m_.actuators[p].upper);
  }
  for (int c : bound_col_) fwd_d0_[c] = v.d0[c], fwd_zd_[c] = v.zd[c];
  lsq_.solve({v.a, v.b, v.d1, fwd_zd_, fwd_d0_}, z_fwd_);
  outputs_from(z_fwd_, sig);
}

}  // namespace dyadic::control
