#include "dyadic/control/biped_parts.hpp"

#include <stdexcept>

namespace dyadic::control {

namespace {
int body(const model::Model& m, const std::string& name) {
  const int b = m.body_index(name);
  if (b < 0) throw std::invalid_argument("biped: the model has no body '" + name + "'");
  return b;
}
int dof(const model::Model& m, const std::string& name) {
  const int d = m.dof_index(name);
  if (d < 0) throw std::invalid_argument("biped: the model has no dof '" + name + "'");
  return d;
}
}  // namespace

BipedParts::BipedParts(const model::Model& m, const BipedNames& n)
    : torso(body(m, n.torso)), thigh_r(body(m, n.thigh_r)), shank_r(body(m, n.shank_r)), foot_r(body(m, n.foot_r)),
      thigh_l(body(m, n.thigh_l)), shank_l(body(m, n.shank_l)), foot_l(body(m, n.foot_l)),
      hip_r(dof(m, n.hip_r)), knee_r(dof(m, n.knee_r)), ankle_r(dof(m, n.ankle_r)),
      hip_l(dof(m, n.hip_l)), knee_l(dof(m, n.knee_l)), ankle_l(dof(m, n.ankle_l)) {
  if (m.space != model::Space::planar) throw std::invalid_argument("biped: the model must be planar");
  for (int i = 0; i < 4; ++i) arms[i] = body(m, n.arms[i]), arm_dofs[i] = dof(m, n.arm_dofs[i]);
  const std::vector<int> switches = m.contact_dofs();
  num_switches = static_cast<int>(switches.size());
  for (int i = 0; i < 4; ++i) {
    BipedContact& c = contacts[i];
    for (int a = 0; a < m.num_hinges(); ++a)
      if (m.hinges[a].name == n.contacts[i]) c.hinge = a;
    if (c.hinge < 0) throw std::invalid_argument("biped: the model has no hinge '" + n.contacts[i] + "'");
    const model::Hinge& h = m.hinges[c.hinge];
    if (h.alpha != 0 || h.links.size() != 2 || h.links[0].rotation != model::RotationKind::fixed)
      throw std::invalid_argument("biped: contact hinge '" + h.name + "' must run from the ground to a foot as (6.18)");
    c.foot = h.beta, c.offset = h.links[0].offset;
    for (size_t d = 0; d < m.dofs.size(); ++d) {
      const model::Dof& x = m.dofs[d];
      if (x.hinge != c.hinge) continue;
      if (x.kind == model::DofKind::rotation) c.pin = static_cast<int>(d);
      else if (x.contact_normal) c.normal = static_cast<int>(d);
    }
    if (c.normal >= 0) c.tangent = m.friction_dof(c.normal);
    if (c.pin < 0 || c.normal < 0 || c.tangent < 0)
      throw std::invalid_argument("biped: contact hinge '" + n.contacts[i] + "' needs a pin, a tangential slide with friction and a contact normal slide");
    for (size_t k = 0; k < switches.size(); ++k)
      if (switches[k] == c.normal) c.switch_index = static_cast<int>(k);
  }
  for (int b = 1; b <= m.num_bodies(); ++b) total_mass += m.bodies[b].mass;
}

}  // namespace dyadic::control
