#include "dyadic/model/ground.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace dyadic::model {

bool GroundProfile::flat() const {
  return std::all_of(h.begin(), h.end(), [](double v) { return v == 0.0; });
}

int GroundProfile::segment(double at) const {
  if (x.empty() || at < x.front()) return -1;
  const auto it = std::upper_bound(x.begin(), x.end(), at);  // first x_i > at
  return static_cast<int>(it - x.begin()) - 1;
}

double GroundProfile::height(double at) const {
  const int i = segment(at);
  if (x.empty()) return 0.0;
  if (i < 0) return h.front();
  if (i + 1 >= static_cast<int>(x.size())) return h.back();
  return h[i] + (h[i + 1] - h[i]) * ((at - x[i]) / (x[i + 1] - x[i]));
}

double GroundProfile::slope(double at) const {
  const int i = segment(at);
  if (i < 0 || i + 1 >= static_cast<int>(x.size())) return 0.0;
  return (h[i + 1] - h[i]) / (x[i + 1] - x[i]);
}

std::string ground_profile_problem(const std::vector<double>& x, const std::vector<double>& h, int& where) {
  where = -1;
  if (x.size() != h.size()) return "x and h differ in length";
  if (x.size() < 2) return fmt::format("expected at least 2 points [x, h], got {}", x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    where = static_cast<int>(i);
    if (!std::isfinite(x[i]) || !std::isfinite(h[i])) return "not finite";
    if (i > 0 && !(x[i] > x[i - 1]))
      return fmt::format("x = {} is not greater than the previous point's x = {} (x must increase strictly; a step is a "
                         "short steep ramp)", x[i], x[i - 1]);
  }
  where = -1;
  return {};
}

std::vector<GroundContact> ground_contacts(const Model& m) {
  const auto fail = [&](const std::string& what) { throw std::invalid_argument(what); };
  if (m.space != Space::planar) fail(fmt::format("model '{}' is spatial; a ground profile needs a planar model", m.name));
  const std::vector<int> normals = m.contact_dofs();
  if (normals.empty()) fail(fmt::format("model '{}' has no contacts (contact-normal dofs) for the ground to carry", m.name));
  const auto passive_or_driven = [&](int d) {
    const Dof& f = m.dofs[d];
    return f.stiffness != 0.0 || f.damping != 0.0 || f.coulomb != 0.0 || m.drive_of(d).first >= 0;
  };
  std::vector<GroundContact> out;
  for (int n : normals) {
    const Dof& dn = m.dofs[n];
    const Hinge& hinge = m.hinges[dn.hinge];
    const int t = m.friction_dof(n);
    const auto bad = [&](const std::string& why) { fail(fmt::format("contact dof '{}' cannot follow a ground profile: {}", dn.name, why)); };
    if (hinge.alpha != 0) bad("its hinge must start at the ground (alpha = ground)");
    if (dn.link + 1 != static_cast<int>(hinge.links.size())) bad("its link must be the one attached to the ground (the last)");
    if (dn.kind != DofKind::translation || ga::norm(dn.axis - ga::Vec3{0, 1, 0}) > 1e-12) bad("it must be a slide along e2 (vertical)");
    if (t < 0) bad("it needs a tangential slide with friction against it");
    const Dof& dt = m.dofs[t];
    if (dt.kind != DofKind::translation || dt.hinge != dn.hinge || dt.link != dn.link || ga::norm(dt.axis - ga::Vec3{1, 0, 0}) > 1e-12)
      bad(fmt::format("its tangential dof '{}' must be a slide along e1 of the same link", dt.name));
    if (passive_or_driven(n) || passive_or_driven(t)) bad("its slides must have no drive, spring, damping or Coulomb friction");
    out.push_back({n, t, hinge.links[dn.link].offset.x});
  }
  return out;
}

}  // namespace dyadic::model
