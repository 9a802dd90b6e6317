#include "dyadic/control/constraint_fits.hpp"

#include <algorithm>
#include <stdexcept>

#include "dyadic/mechanics/position_increment.hpp"

namespace dyadic::control {

std::vector<double> fit_weights(const model::Model& m, const mechanics::Task& task, const ConstraintFitOptions& o,
                                const std::string& node) {
  const mechanics::Layout& L = task.layout();
  std::vector<double> d0(task.n(), o.body_d0);
  for (size_t d = 0; d < m.dofs.size(); ++d) d0[L.col_dof(m, static_cast<int>(d))] = o.dof_d0;
  for (const auto& [name, w] : o.d0) {
    int col = -1;
    for (int c = 0; c < task.n(); ++c)
      if (task.column_name(c) == name) col = c;
    if (col < 0) {
      std::string known;
      for (int c = 0; c < task.n(); ++c) known += (c ? ", " : "") + task.column_name(c);
      throw std::invalid_argument(node + ": no column '" + name + "' (columns: " + known + ")");
    }
    if (!(w >= 0)) throw std::invalid_argument(node + ": weight of '" + name + "' must be >= 0");
    d0[col] = w;
  }
  return d0;
}

namespace {
std::vector<Port> state_port(const std::string& name, int width, const char* what) { return {{name, width, what}}; }
}  // namespace

PositionFit::PositionFit(const model::Model& model, ConstraintFitOptions o, std::string name)
    : Node(std::move(name), Level::information),
      m_(model),
      o_(std::move(o)),
      task_(model, mechanics::TaskKind::position),
      lsq_(task_.pattern()),
      sv_(model),
      kin_(model),
      s_(model) {
  if (o_.input.empty()) o_.input = "extrapolated";
  if (o_.output.empty()) o_.output = "positions fitted";
  lsq_.values().d0 = fit_weights(model, task_, o_, this->name());
  std::fill(lsq_.values().d1.begin(), lsq_.values().d1.end(), o_.d1);
  inputs_ = state_port(o_.input, sv_.size(), "estimate");
  outputs_ = state_port(o_.output, sv_.size(), "estimate with consistent positions (5.13)");
}

void PositionFit::bind(const Signals& s) { in_ = s.id(o_.input), out_ = s.id(o_.output); }

void PositionFit::evaluate(Signals& sig) {
  sv_.unpack(sig[in_], s_);
  kin_.update(m_, s_);
  lsq::ProblemData& v = lsq_.values();
  task_.fill(s_, kin_, v.a, v.b);
  lsq_.solve();  // one Gauss-Newton step per cycle, as the thesis' controller
  mechanics::apply_position_increment(m_, task_.layout(), lsq_.z(), s_);
  sv_.pack(s_, sig[out_]);
}

VelocityFit::VelocityFit(const model::Model& model, ConstraintFitOptions o, std::string name)
    : Node(std::move(name), Level::information),
      m_(model),
      o_(std::move(o)),
      task_(model, mechanics::TaskKind::velocity),
      lsq_(task_.pattern()),
      sv_(model),
      kin_(model),
      s_(model) {
  if (o_.input.empty()) o_.input = "positions fitted";
  if (o_.output.empty()) o_.output = "estimate";
  lsq_.values().d0 = fit_weights(model, task_, o_, this->name());
  std::fill(lsq_.values().d1.begin(), lsq_.values().d1.end(), o_.d1);
  inputs_ = state_port(o_.input, sv_.size(), "estimate");
  outputs_ = state_port(o_.output, sv_.size(), "estimate with consistent rates (5.18)");
}

void VelocityFit::bind(const Signals& s) { in_ = s.id(o_.input), out_ = s.id(o_.output); }

void VelocityFit::evaluate(Signals& sig) {
  sv_.unpack(sig[in_], s_);
  kin_.update(m_, s_);
  lsq::ProblemData& v = lsq_.values();
  task_.fill(s_, kin_, v.a, v.b);
  mechanics::rates_to_z(m_, task_.layout(), s_, v.zd);  // z_d = the estimated rates (5.18)
  lsq_.solve();
  mechanics::z_to_rates(m_, task_.layout(), lsq_.z(), s_);
  sv_.pack(s_, sig[out_]);
}

}  // namespace dyadic::control
