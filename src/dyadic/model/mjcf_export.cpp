// MJCF export (mjcf_export.hpp, docs/mjcf.md). Three stages:
//  1. structure: spanning tree (breadth first from the ground, then from each unconnected body),
//     loop hinges, floating roots, their reference poses;
//  2. the closed reference: if loops exist and the reference configuration does not close them,
//     Levenberg-Marquardt on the tree's pin/slide coordinates (exported as joint 'ref' = qpos0);
//  3. per tree edge, the link chain as a sequence of factors (constants and joints), rewritten as
//     C_total * (D1^-1 J1 D1) * (D2^-1 J2 D2) ... (D_k = the constants right of joint k): body
//     pos/quat = C_total, each joint re-expressed in child coordinates. Then the text.
#include "dyadic/model/mjcf_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numbers>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace dyadic::model {

using ga::Displacement;
using ga::Spinor;
using ga::Vec3;

// ---- frames ----------------------------------------------------------------------------------

Vec3 to_mujoco(Space space, const Vec3& v) {
  return space == Space::planar ? Vec3{v.x, -v.z, v.y} : v;
}
Vec3 from_mujoco(Space space, const Vec3& v) {
  return space == Space::planar ? Vec3{v.x, v.z, -v.y} : v;
}
Spinor to_mujoco(Space space, const Spinor& r) { return {r.a, to_mujoco(space, r.b)}; }
Spinor from_mujoco(Space space, const Spinor& r) { return {r.a, from_mujoco(space, r.b)}; }

namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("export_mjcf: " + message);
}

Displacement translation(const Vec3& v) { return {Spinor{}, v}; }
Displacement rotation(const Spinor& s) { return {s, Vec3{}}; }

// Link j = {S'_j | offset + sum_k q_k axis_k} (3.6)-(3.12); ball links at the identity.
Displacement link_displacement(const Model& m, const Link& l, const std::vector<double>& q) {
  Vec3 s = l.offset;
  for (int t : l.translation) s += q[t] * m.dofs[t].axis;
  Spinor r;
  switch (l.rotation) {
    case RotationKind::fixed: r = l.fixed_rotation; break;
    case RotationKind::pin: r = ga::from_axis_angle(m.dofs[l.rotation_dofs[0]].axis, q[l.rotation_dofs[0]]); break;
    case RotationKind::ball: r = Spinor{}; break;
  }
  return {r, s};
}

// {S'_a | s'_a} = L_n ... L_1 (3.5) for the coordinates q (per dof; balls: identity).
Displacement hinge_displacement(const Model& model, int h, const std::vector<double>& q) {
  Displacement d;
  for (const Link& l : model.hinges[h].links) d = link_displacement(model, l, q) * d;
  return d;
}

// ---- stage 1: structure ----------------------------------------------------------------------

struct Edge {
  int hinge, parent, child;
  bool reversed;
};

struct Structure {
  std::vector<MjcfHingeRole> role;
  std::vector<Edge> edges;             // breadth-first order: parents before children
  std::vector<int> roots;              // floating roots (our body indices)
  std::vector<Displacement> root_pose; // per body (only roots used), our frame
  std::vector<std::vector<int>> children;  // per body: edge indices
};

void validate(const Model& m) {
  if (m.bodies.empty()) fail("the model has no ground body (bodies[0])");
  std::set<std::string> names;
  for (int b = 1; b <= m.num_bodies(); ++b) {
    const Body& body = m.bodies[b];
    if (body.name.empty()) fail(fmt::format("body {} has no name", b));
    if (body.name == "world") fail("body name 'world' is MuJoCo's ground; rename the body");
    if (!names.insert(body.name).second) fail(fmt::format("duplicate body name '{}'", body.name));
    if (!(body.mass > 0.0) || !std::isfinite(body.mass))
      fail(fmt::format("body '{}': mass must be positive and finite (MuJoCo needs it), got {}", body.name, body.mass));
    for (int k = 0; k < 3; ++k)
      if (!(body.inertia[k] >= 0.0) || !std::isfinite(body.inertia[k]))
        fail(fmt::format("body '{}': principal inertia {} must be finite and >= 0", body.name, body.inertia[k]));
  }
  for (int h = 0; h < m.num_hinges(); ++h) {
    const Hinge& hinge = m.hinges[h];
    if (hinge.alpha < 0 || hinge.alpha > m.num_bodies() || hinge.beta < 0 || hinge.beta > m.num_bodies())
      fail(fmt::format("hinge '{}': body index out of range", hinge.name));
    if (hinge.alpha == hinge.beta) fail(fmt::format("hinge '{}' connects body {} to itself", hinge.name, hinge.alpha));
    for (const Link& l : hinge.links) {
      for (int t : l.translation)
        if (t < 0 || t >= static_cast<int>(m.dofs.size()) || m.dofs[t].kind != DofKind::translation)
          fail(fmt::format("hinge '{}': bad translation dof index {}", hinge.name, t));
      const std::size_t nr = l.rotation == RotationKind::fixed ? 0 : (l.rotation == RotationKind::pin ? 1 : 3);
      if (l.rotation_dofs.size() != nr) fail(fmt::format("hinge '{}': link with {} rotation dofs", hinge.name, l.rotation_dofs.size()));
      for (int d : l.rotation_dofs)
        if (d < 0 || d >= static_cast<int>(m.dofs.size()) || m.dofs[d].kind != DofKind::rotation)
          fail(fmt::format("hinge '{}': bad rotation dof index {}", hinge.name, d));
      if (l.rotation != RotationKind::fixed && (l.spinor < 0 || l.spinor >= m.num_link_spinors))
        fail(fmt::format("hinge '{}': bad link spinor index {}", hinge.name, l.spinor));
      if (m.space == Space::planar && l.rotation == RotationKind::ball)
        fail(fmt::format("hinge '{}': ball link in a planar model", hinge.name));
    }
  }
  for (std::size_t a = 0; a < m.actuators.size(); ++a)
    for (const auto& d : m.actuators[a].drives)
      if (d.dof < 0 || d.dof >= static_cast<int>(m.dofs.size()))
        fail(fmt::format("actuator '{}': bad dof index {}", m.actuators[a].name, d.dof));
}

// A hinge from the ground with a contact-normal dof: a contact (MjcfOptions::contacts).
bool ground_contact(const Model& m, int h) {
  if (m.hinges[h].alpha != 0) return false;
  for (const Link& l : m.hinges[h].links)
    for (int t : l.translation)
      if (m.dofs[t].contact_normal) return true;
  return false;
}

Structure structure(const Model& m, const MjcfOptions& o) {
  const int nb = static_cast<int>(m.bodies.size());
  Structure s;
  s.role.assign(m.hinges.size(), MjcfHingeRole::tree);
  std::vector<bool> dropped(m.hinges.size(), false), decided(m.hinges.size(), false);
  for (const std::string& name : o.drop_hinges) {
    bool found = false;
    for (int h = 0; h < m.num_hinges(); ++h)
      if (m.hinges[h].name == name) dropped[h] = decided[h] = found = true, s.role[h] = MjcfHingeRole::dropped;
    if (!found) fail(fmt::format("drop_hinges names '{}', which is not a hinge of model '{}'", name, m.name));
  }
  if (o.contacts)
    for (int h = 0; h < m.num_hinges(); ++h)
      if (ground_contact(m, h)) dropped[h] = decided[h] = true, s.role[h] = MjcfHingeRole::dropped;
  std::vector<std::vector<int>> incident(nb);
  for (int h = 0; h < m.num_hinges(); ++h) {
    incident[m.hinges[h].alpha].push_back(h);
    incident[m.hinges[h].beta].push_back(h);
  }
  std::vector<bool> visited(nb, false);
  s.children.assign(nb, {});
  const auto bfs = [&](int start) {
    std::deque<int> queue{start};
    visited[start] = true;
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      for (int h : incident[u]) {
        if (decided[h]) continue;
        decided[h] = true;
        const Hinge& hinge = m.hinges[h];
        const int v = hinge.alpha == u ? hinge.beta : hinge.alpha;
        if (visited[v]) {
          s.role[h] = MjcfHingeRole::loop;
          continue;
        }
        visited[v] = true;
        s.children[u].push_back(static_cast<int>(s.edges.size()));
        s.edges.push_back({h, u, v, hinge.beta == u});
        queue.push_back(v);
      }
    }
  };
  bfs(0);
  for (int b = 1; b < nb; ++b)
    if (!visited[b]) {
      s.roots.push_back(b);
      bfs(b);
    }

  // Reference poses of the floating roots: through all hinges (dropped ones included) at q = 0,
  // so that a biped with its feet hinges dropped starts standing; identity if unreachable.
  s.root_pose.assign(nb, Displacement{});
  std::vector<bool> reached(nb, false);
  std::deque<int> queue{0};
  reached[0] = true;
  const std::vector<double> zero(m.dofs.size(), 0.0);
  std::vector<Displacement> pose(nb);
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int h : incident[u]) {
      const Hinge& hinge = m.hinges[h];
      const int v = hinge.alpha == u ? hinge.beta : hinge.alpha;
      if (reached[v]) continue;
      const Displacement l = hinge_displacement(m, h, zero);
      pose[v] = hinge.alpha == u ? pose[u] * l : pose[u] * inverse(l);
      reached[v] = true;
      queue.push_back(v);
    }
  }
  for (int r : s.roots)
    if (reached[r]) s.root_pose[r] = pose[r];
  return s;
}

// The constant parts of hinge h's chain around link r: above = L_n ... L_{r+1}, below =
// L_{r-1} ... L_1 (at zero coordinates).
void split_chain(const Model& m, int h, int r, Displacement& above, Displacement& below) {
  const std::vector<double> zero(m.dofs.size(), 0.0);
  above = below = Displacement{};
  for (int j = 0; j < static_cast<int>(m.hinges[h].links.size()); ++j) {
    const Displacement l = link_displacement(m, m.hinges[h].links[j], zero);
    if (j < r) below = l * below;
    if (j > r) above = l * above;
  }
}

// A loop hinge as a point constraint: the pivot of its single rotating link.
MjcfLoop loop_pivot(const Model& m, int h) {
  const Hinge& hinge = m.hinges[h];
  int rotating = -1;
  for (int j = 0; j < static_cast<int>(hinge.links.size()); ++j) {
    const Link& l = hinge.links[j];
    if (!l.translation.empty())
      fail(fmt::format("hinge '{}' closes a loop but has translational dofs: only a pin (planar) or a ball "
                       "(spatial) can close a loop (a <connect>); drop it or restructure the model", hinge.name));
    if (l.rotation == RotationKind::fixed) continue;
    if (rotating >= 0)
      fail(fmt::format("hinge '{}' closes a loop with more than one rotating link; not exportable", hinge.name));
    rotating = j;
  }
  const RotationKind need = m.space == Space::planar ? RotationKind::pin : RotationKind::ball;
  if (rotating < 0 || hinge.links[rotating].rotation != need)
    fail(fmt::format("hinge '{}' closes a loop but is not a single {} (only those become a <connect>)",
                     hinge.name, m.space == Space::planar ? "pin" : "ball"));
  for (const Link& l : hinge.links)
    for (int d : l.rotation_dofs) {
      const Dof& dof = m.dofs[d];
      const bool bounded = dof.lower > -1.0 || dof.upper < 1.0;
      if (bounded || dof.stiffness != 0.0 || dof.damping != 0.0 || dof.coulomb != 0.0)
        fail(fmt::format("dof '{}' of loop-closing hinge '{}' has bounds or passive forces, which a <connect> "
                         "cannot carry", dof.name, hinge.name));
    }
  Displacement above, below;  // L_n ... L_{r+1} and L_{r-1} ... L_1
  split_chain(m, h, rotating, above, below);
  MjcfLoop loop;
  loop.hinge = h;
  loop.body1 = hinge.alpha;
  loop.body2 = hinge.beta;
  loop.anchor1 = ga::apply(above, hinge.links[rotating].offset);
  loop.anchor2 = inverse(below).a;
  return loop;
}

// A dropped ground-contact hinge as a sphere on beta against a plane (MjcfOptions::contacts).
MjcfContact contact_of(const Model& m, int h) {
  const Hinge& hinge = m.hinges[h];
  const int n = static_cast<int>(hinge.links.size());
  MjcfContact c;
  c.hinge = h;
  c.body = hinge.beta;
  c.geom = hinge.name + ".contact";
  int link = -1;
  for (int j = 0; j < n; ++j)
    for (int t : hinge.links[j].translation)
      if (m.dofs[t].contact_normal) {
        if (c.normal_dof >= 0) fail(fmt::format("contact hinge '{}' has more than one contact-normal dof", hinge.name));
        c.normal_dof = t, link = j;
      }
  for (int j = 0; j < n; ++j) {
    const Link& l = hinge.links[j];
    if (j != link && (!l.translation.empty() || l.rotation != RotationKind::fixed))
      fail(fmt::format("contact hinge '{}': link {} has dofs; only the link of the contact slides may have dofs to "
                       "become a contact sphere", hinge.name, j + 1));
  }
  const Dof& normal = m.dofs[c.normal_dof];
  if (!std::isfinite(normal.lower)) fail(fmt::format("contact dof '{}' has no lower bound (the surface)", normal.name));
  Displacement above, below;
  split_chain(m, h, link, above, below);
  c.point = inverse(below).a;
  c.normal = ga::rotate(above.r, normal.axis);
  bool first = true;
  for (int t : hinge.links[link].translation) {
    if (t == c.normal_dof) continue;
    const Dof& d = m.dofs[t];
    if (d.friction_normal != c.normal_dof && d.friction != 0.0)
      fail(fmt::format("contact hinge '{}': slide '{}' has friction against another normal dof", hinge.name, d.name));
    if (std::abs(ga::dot(d.axis, normal.axis)) > 1e-12)
      fail(fmt::format("contact hinge '{}': slide '{}' is not orthogonal to the contact normal '{}'", hinge.name,
                       d.name, normal.name));
    if (!first && d.friction != c.friction)
      fail(fmt::format("contact hinge '{}': its tangential dofs have different friction coefficients (MuJoCo's "
                       "contact friction is isotropic)", hinge.name));
    c.friction = d.friction, first = false;
    c.tangent_dofs.push_back(t);
    c.tangents.push_back(ga::rotate(above.r, d.axis));
  }
  return c;
}

// ---- stage 2: closing the loops --------------------------------------------------------------

std::vector<Displacement> tree_poses(const Model& m, const Structure& s, const std::vector<double>& q) {
  std::vector<Displacement> pose(m.bodies.size());
  for (int r : s.roots) pose[r] = s.root_pose[r];
  for (const Edge& e : s.edges) {
    const Displacement l = hinge_displacement(m, e.hinge, q);
    pose[e.child] = e.reversed ? pose[e.parent] * inverse(l) : pose[e.parent] * l;
  }
  return pose;
}

std::vector<double> loop_residual(const Model& m, const Structure& s, const std::vector<MjcfLoop>& loops,
                                  const std::vector<double>& q) {
  const std::vector<Displacement> pose = tree_poses(m, s, q);
  std::vector<double> r;
  for (const MjcfLoop& l : loops) {
    const Vec3 d = ga::apply(pose[l.body1], l.anchor1) - ga::apply(pose[l.body2], l.anchor2);
    for (int k = 0; k < m.n_trans(); ++k) r.push_back(d[k]);
  }
  return r;
}

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Solves A x = b (n x n, row-major) by Gaussian elimination with partial pivoting; false if singular.
bool solve_dense(std::vector<double> a, std::vector<double>& b) {
  const int n = static_cast<int>(b.size());
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[p * n + c])) p = r;
    if (a[p * n + c] == 0.0) return false;
    if (p != c) {
      for (int k = 0; k < n; ++k) std::swap(a[p * n + k], a[c * n + k]);
      std::swap(b[p], b[c]);
    }
    for (int r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      for (int k = c; k < n; ++k) a[r * n + k] -= f * a[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    for (int k = c + 1; k < n; ++k) b[c] -= a[c * n + k] * b[k];
    b[c] /= a[c * n + c];
  }
  return true;
}

constexpr double kClosureTolerance = 1e-12;  // [m], residual of the loop pivots at qpos0

// Levenberg-Marquardt from q on the unknowns u; true if the residual dropped below the tolerance.
bool close_loops(const Model& m, const Structure& s, const std::vector<MjcfLoop>& loops,
                 const std::vector<int>& u, std::vector<double>& q) {
  std::vector<double> r = loop_residual(m, s, loops, q);
  double f = norm(r), lambda = 1e-3;
  const int nu = static_cast<int>(u.size()), nr = static_cast<int>(r.size());
  for (int it = 0; it < 200 && f > kClosureTolerance; ++it) {
    std::vector<double> jac(static_cast<std::size_t>(nr) * nu);  // column-major: jac[c * nr + i]
    for (int c = 0; c < nu; ++c) {
      constexpr double h = 1e-7;
      std::vector<double> qp = q, qm = q;
      qp[u[c]] += h;
      qm[u[c]] -= h;
      const std::vector<double> rp = loop_residual(m, s, loops, qp), rm = loop_residual(m, s, loops, qm);
      for (int i = 0; i < nr; ++i) jac[c * nr + i] = (rp[i] - rm[i]) / (2 * h);
    }
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      std::vector<double> a(static_cast<std::size_t>(nu) * nu), g(nu);
      for (int c = 0; c < nu; ++c) {
        for (int d = 0; d < nu; ++d) {
          double x = 0;
          for (int i = 0; i < nr; ++i) x += jac[c * nr + i] * jac[d * nr + i];
          a[c * nu + d] = x;
        }
        a[c * nu + c] += lambda;
        double x = 0;
        for (int i = 0; i < nr; ++i) x -= jac[c * nr + i] * r[i];
        g[c] = x;
      }
      if (!solve_dense(a, g)) return false;
      std::vector<double> qn = q;
      for (int c = 0; c < nu; ++c) qn[u[c]] += g[c];
      const std::vector<double> rn = loop_residual(m, s, loops, qn);
      const double fn = norm(rn);
      if (fn < f) {
        q = qn, r = rn, f = fn;
        lambda = std::max(lambda / 10, 1e-15);
        improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return f <= kClosureTolerance;
}

std::vector<double> closed_reference(const Model& m, const Structure& s, const std::vector<MjcfLoop>& loops) {
  std::vector<double> q(m.dofs.size(), 0.0);
  if (loops.empty() || norm(loop_residual(m, s, loops, q)) <= kClosureTolerance) return q;
  std::vector<int> u;  // the tree's pin and slide coordinates
  for (const Edge& e : s.edges)
    for (const Link& l : m.hinges[e.hinge].links) {
      if (l.rotation == RotationKind::pin) u.push_back(l.rotation_dofs[0]);
      for (int t : l.translation) u.push_back(t);
    }
  if (u.empty()) fail("the reference configuration does not close the loops and the tree has no pin or slide to move");
  // From the reference first; a stretched reference (all bars in line) is singular, so then from
  // pseudo-random angles (a fixed sequence: the export is deterministic).
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int attempt = 0; attempt < 50; ++attempt) {
    std::vector<double> trial(m.dofs.size(), 0.0);
    if (attempt > 0)
      for (int d : u) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double x = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
        if (m.dofs[d].kind == DofKind::rotation) trial[d] = (2 * x - 1) * std::numbers::pi;
      }
    if (close_loops(m, s, loops, u, trial)) {
      for (int d : u)
        if (m.dofs[d].kind == DofKind::rotation) trial[d] = std::remainder(trial[d], 2 * std::numbers::pi);
      return trial;
    }
  }
  std::string names;
  for (const MjcfLoop& l : loops) names += (names.empty() ? "" : ", ") + m.hinges[l.hinge].name;
  fail(fmt::format("cannot find a configuration that closes the loops ({}); check the geometry", names));
}

// ---- stage 3: link chains as MuJoCo bodies ---------------------------------------------------

struct Factor {
  enum Kind { constant, pin, slide, ball } kind;
  Displacement c;  // constant
  Vec3 axis;       // pin, slide
  int dof = -1, link = -1;
};

std::vector<Factor> edge_factors(const Model& m, const Edge& e, const std::vector<double>& ref) {
  const Hinge& h = m.hinges[e.hinge];
  const int n = static_cast<int>(h.links.size());
  std::vector<Factor> f;
  const auto constant = [&](const Displacement& c) { f.push_back({Factor::constant, c, {}, -1, -1}); };
  if (!e.reversed) {  // parent = alpha: L_n ... L_1, each L_j = T(offset) slides rotation
    for (int j = n - 1; j >= 0; --j) {
      const Link& l = h.links[j];
      constant(translation(l.offset));
      for (int t : l.translation) {
        if (ref[t] != 0.0) constant(translation(ref[t] * m.dofs[t].axis));
        f.push_back({Factor::slide, {}, m.dofs[t].axis, t, j});
      }
      if (l.rotation == RotationKind::fixed) {
        constant(rotation(l.fixed_rotation));
      } else if (l.rotation == RotationKind::pin) {
        const int d = l.rotation_dofs[0];
        if (ref[d] != 0.0) constant(rotation(ga::from_axis_angle(m.dofs[d].axis, ref[d])));
        f.push_back({Factor::pin, {}, m.dofs[d].axis, d, j});
      } else {
        f.push_back({Factor::ball, {}, {}, l.rotation_dofs[0], j});
      }
    }
  } else {  // parent = beta: L_1^-1 ... L_n^-1, each L_j^-1 = rotation^-1 T(-offset) slides^-1
    for (int j = 0; j < n; ++j) {
      const Link& l = h.links[j];
      if (l.rotation == RotationKind::fixed) {
        constant(rotation(reverse(l.fixed_rotation)));
      } else if (l.rotation == RotationKind::pin) {
        const int d = l.rotation_dofs[0];
        if (ref[d] != 0.0) constant(rotation(ga::from_axis_angle(-m.dofs[d].axis, ref[d])));
        f.push_back({Factor::pin, {}, -m.dofs[d].axis, d, j});
      } else {
        f.push_back({Factor::ball, {}, {}, l.rotation_dofs[0], j});
      }
      constant(translation(-l.offset));
      for (int t : l.translation) {
        if (ref[t] != 0.0) constant(translation(-ref[t] * m.dofs[t].axis));
        f.push_back({Factor::slide, {}, -m.dofs[t].axis, t, j});
      }
    }
  }
  return f;
}

bool vacuous_lower(const Dof& d) { return d.kind == DofKind::rotation ? !(d.lower > -1.0) : !std::isfinite(d.lower); }
bool vacuous_upper(const Dof& d) { return d.kind == DofKind::rotation ? !(d.upper < 1.0) : !std::isfinite(d.upper); }

std::string joint_name(const Model& m, const Factor& f, int hinge) {
  if (f.kind != Factor::ball) return m.dofs[f.dof].name.empty() ? fmt::format("dof{}", f.dof) : m.dofs[f.dof].name;
  return fmt::format("{}.{}", m.hinges[hinge].name, f.link + 1);
}

// A ground profile's boxes in place of each plane (MjcfOptions::ground): segment i from
// (x_i, offset + h_i) to (x_i+1, offset + h_i+1), the two constant ends 1000 m long; the top face
// lowered by the sphere radius along its normal, so that a sphere touches it when its centre (the
// contact point) is on the segment.
void ground_boxes(const Model& m, const MjcfOptions& o, MjcfLayout& L) {
  constexpr double kEnd = 1000.0, kHalfThickness = 0.5;
  if (m.space != Space::planar) fail("a ground profile needs a planar model");
  for (MjcfPlane& p : L.planes) {
    if (ga::norm(p.normal - Vec3{0, 1, 0}) > 1e-12)
      fail(fmt::format("a ground profile needs contact normals along e2; plane '{}' has another normal", p.geom));
    const GroundProfile& g = o.ground;
    std::vector<double> xs = g.x, hs = g.h;
    xs.insert(xs.begin(), g.x.front() - kEnd), hs.insert(hs.begin(), g.h.front());
    xs.push_back(g.x.back() + kEnd), hs.push_back(g.h.back());
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const Vec3 a{xs[i], p.offset + hs[i], 0}, b{xs[i + 1], p.offset + hs[i + 1], 0};
      const double len = ga::norm(b - a);
      const Vec3 t = (1.0 / len) * (b - a), n{-t.y, t.x, 0};
      MjcfPlane::Box box;
      box.geom = fmt::format("{}.{}", p.geom, i);
      box.tangent = t;
      box.half_length = 0.5 * len, box.half_thickness = kHalfThickness;
      box.centre = 0.5 * (a + b) - (o.contact_radius + kHalfThickness) * n;
      p.boxes.push_back(std::move(box));
    }
  }
}

MjcfLayout build(const Model& m, const MjcfOptions& o) {
  validate(m);
  const Structure s = structure(m, o);
  MjcfLayout L;
  L.hinge_role = s.role;
  for (int h = 0; h < m.num_hinges(); ++h)
    if (s.role[h] == MjcfHingeRole::loop) L.loops.push_back(loop_pivot(m, h));
  L.qpos0 = closed_reference(m, s, L.loops);
  if (o.contacts) {
    const std::vector<double> zero(m.dofs.size(), 0.0);
    for (int h = 0; h < m.num_hinges(); ++h) {
      if (s.role[h] != MjcfHingeRole::dropped || !ground_contact(m, h)) continue;
      MjcfContact c = contact_of(m, h);
      // The surface: the contact point with its normal dof at the lower bound, tangents at 0.
      std::vector<double> q = zero;
      q[c.normal_dof] = m.dofs[c.normal_dof].lower;
      const double offset = ga::dot(c.normal, ga::apply(hinge_displacement(m, h, q), c.point));
      c.plane = -1;
      for (int p = 0; p < static_cast<int>(L.planes.size()); ++p)
        if (ga::norm(L.planes[p].normal - c.normal) < 1e-12 && std::abs(L.planes[p].offset - offset) < 1e-12) c.plane = p;
      if (c.plane < 0) {
        c.plane = static_cast<int>(L.planes.size());
        L.planes.push_back({c.normal, offset, c.plane == 0 ? "ground" : fmt::format("ground.{}", c.plane + 1)});
      }
      L.contacts.push_back(std::move(c));
    }
    if (!o.ground.flat()) ground_boxes(m, o, L);
  }
  L.dof_joint.assign(m.dofs.size(), -1);
  const Space sp = m.space;

  // Bodies in depth-first order (MuJoCo numbers bodies in the order of the XML).
  std::vector<int> edge_of(m.bodies.size(), -1);
  for (int i = 0; i < static_cast<int>(s.edges.size()); ++i) edge_of[s.edges[i].child] = i;
  std::vector<int> order;
  const auto visit = [&](int b, auto&& self) -> void {
    if (b != 0) order.push_back(b);
    for (int e : s.children[b]) self(s.edges[e].child, self);
  };
  visit(0, visit);
  for (int r : s.roots) visit(r, visit);

  std::set<std::string> joint_names;
  const auto add_joint = [&](MjcfJoint j) {
    if (!joint_names.insert(j.name).second) fail(fmt::format("two MuJoCo joints would be named '{}'; rename a dof", j.name));
    L.joints.push_back(std::move(j));
    return static_cast<int>(L.joints.size()) - 1;
  };

  for (int b : order) {
    MjcfBody body;
    body.body = b;
    if (edge_of[b] < 0) {  // floating root
      body.parent = 0;
      const Displacement p = s.root_pose[b];
      body.pose = {to_mujoco(sp, p.r), to_mujoco(sp, p.a)};
      const std::string& name = m.bodies[b].name;
      if (sp == Space::spatial) {
        MjcfJoint j;
        j.name = name + ".free";
        j.type = MjcfJoint::Type::free;
        j.body = b;
        body.joints.push_back(add_joint(j));
      } else {
        const double angle = 2 * std::atan2(p.r.b.z, p.r.a);
        const Vec3 axes[3] = {ga::unit(0), ga::unit(1), ga::unit(2)};
        const char* suffix[3] = {".x", ".y", ".angle"};
        const double refs[3] = {p.a.x, p.a.y, angle};
        for (int k = 0; k < 3; ++k) {
          MjcfJoint j;
          j.name = name + suffix[k];
          j.type = k < 2 ? MjcfJoint::Type::slide : MjcfJoint::Type::hinge;
          j.body = b;
          j.root_coordinate = k;
          j.axis = to_mujoco(sp, ga::rotate_inverse(p.r, axes[k]));
          j.ref = refs[k];
          body.joints.push_back(add_joint(j));
        }
      }
    } else {
      const Edge& e = s.edges[edge_of[b]];
      body.parent = e.parent;
      body.hinge = e.hinge;
      body.reversed = e.reversed;
      const std::vector<Factor> f = edge_factors(m, e, L.qpos0);
      std::vector<MjcfJoint> joints;
      Displacement d;  // product of the constants right of the current factor
      for (int k = static_cast<int>(f.size()) - 1; k >= 0; --k) {
        if (f[k].kind == Factor::constant) {
          d = f[k].c * d;
          continue;
        }
        MjcfJoint j;
        j.name = joint_name(m, f[k], e.hinge);
        j.body = b;
        j.hinge = e.hinge;
        j.dof = f[k].dof;
        j.reversed = e.reversed;
        const Displacement dinv = inverse(d);
        if (f[k].kind == Factor::ball) {
          j.type = MjcfJoint::Type::ball;
          j.pos = to_mujoco(sp, dinv.a);
          j.conjugation = d.r;
        } else {
          j.type = f[k].kind == Factor::pin ? MjcfJoint::Type::hinge : MjcfJoint::Type::slide;
          j.axis = to_mujoco(sp, ga::rotate_inverse(d.r, f[k].axis));
          if (f[k].kind == Factor::pin) j.pos = to_mujoco(sp, dinv.a);
          j.ref = L.qpos0[f[k].dof];
        }
        joints.push_back(j);
      }
      body.pose = {to_mujoco(sp, d.r), to_mujoco(sp, d.a)};
      for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
        const int id = add_joint(*it);
        body.joints.push_back(id);
        const MjcfJoint& j = L.joints[id];
        if (j.type == MjcfJoint::Type::ball) {
          for (int d3 : m.hinges[j.hinge].links[m.dofs[j.dof].link].rotation_dofs) L.dof_joint[d3] = id;
        } else {
          L.dof_joint[j.dof] = id;
        }
      }
    }
    L.bodies.push_back(std::move(body));
  }
  return L;
}

// ---- text ------------------------------------------------------------------------------------

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string num(double x) { return fmt::format("{}", x == 0.0 ? 0.0 : x); }  // shortest round trip
std::string vec(const Vec3& v) { return fmt::format("{} {} {}", num(v.x), num(v.y), num(v.z)); }
std::string quat(const Spinor& r) { return fmt::format("{} {} {} {}", num(r.a), num(r.b.x), num(r.b.y), num(r.b.z)); }

std::string range_text(const Dof& d) {
  if (vacuous_lower(d) && vacuous_upper(d)) return {};
  double lo, hi;
  if (d.kind == DofKind::rotation) {  // b' = sin(phi/2) with a' >= 0: phi in [-pi, pi]
    lo = vacuous_lower(d) ? -std::numbers::pi : 2 * std::asin(std::clamp(d.lower, -1.0, 1.0));
    hi = vacuous_upper(d) ? std::numbers::pi : 2 * std::asin(std::clamp(d.upper, -1.0, 1.0));
  } else {
    lo = vacuous_lower(d) ? -kUnboundedRange : d.lower;
    hi = vacuous_upper(d) ? kUnboundedRange : d.upper;
  }
  if (!(lo < hi)) fail(fmt::format("dof '{}': empty range [{}, {}]", d.name, d.lower, d.upper));
  return fmt::format(" limited=\"true\" range=\"{} {}\"", num(lo), num(hi));
}

std::string passive_text(const Dof& d) {
  std::string t;
  if (d.damping != 0.0) t += fmt::format(" damping=\"{}\"", num(d.damping));
  if (d.coulomb != 0.0) t += fmt::format(" frictionloss=\"{}\"", num(d.coulomb));
  if (d.stiffness != 0.0) t += fmt::format(" stiffness=\"{}\" springref=\"{}\"", num(d.stiffness), num(d.rest));
  return t;
}

std::string joint_text(const Model& m, const MjcfJoint& j) {
  const std::string name = xml_escape(j.name);
  switch (j.type) {
    case MjcfJoint::Type::free: return fmt::format("<joint name=\"{}\" type=\"free\"/>", name);
    case MjcfJoint::Type::ball: {
      const auto& dofs = m.hinges[j.hinge].links[m.dofs[j.dof].link].rotation_dofs;
      for (int d : dofs) {
        const Dof& dof = m.dofs[d];
        if (!vacuous_lower(dof) || !vacuous_upper(dof))
          fail(fmt::format("dof '{}': bounds on a ball dof (b'_k) are not a MuJoCo ball range; not exportable", dof.name));
        if (dof.stiffness != 0.0 || dof.coulomb != 0.0)
          fail(fmt::format("dof '{}': springs and Coulomb friction on a ball dof are not exportable", dof.name));
        if (dof.damping != m.dofs[dofs[0]].damping)
          fail(fmt::format("dof '{}': a ball's damping must be the same for its 3 dofs to be exported", dof.name));
      }
      const double damping = m.dofs[dofs[0]].damping;
      return fmt::format("<joint name=\"{}\" type=\"ball\" pos=\"{}\"{}/>", name, vec(j.pos),
                         damping != 0.0 ? fmt::format(" damping=\"{}\"", num(damping)) : std::string());
    }
    case MjcfJoint::Type::hinge:
    case MjcfJoint::Type::slide: {
      std::string t = fmt::format("<joint name=\"{}\" type=\"{}\" axis=\"{}\"", name,
                                  j.type == MjcfJoint::Type::hinge ? "hinge" : "slide", vec(j.axis));
      if (j.type == MjcfJoint::Type::hinge) t += fmt::format(" pos=\"{}\"", vec(j.pos));
      if (j.ref != 0.0) t += fmt::format(" ref=\"{}\"", num(j.ref));
      if (j.dof >= 0) t += range_text(m.dofs[j.dof]) + passive_text(m.dofs[j.dof]);
      return t + "/>";
    }
  }
  return {};
}

Vec3 diag_inertia(const Model& m, int b) {
  const Body& body = m.bodies[b];
  const double floor = std::max(kInertiaFloor * body.mass, 1e-14);
  if (m.space == Space::planar) {  // the off-plane moments do not enter planar motion: equal to I_3
    const double i3 = std::max(body.inertia.z, floor);
    return {i3, i3, i3};
  }
  Vec3 i{std::max(body.inertia.x, floor), std::max(body.inertia.y, floor), std::max(body.inertia.z, floor)};
  for (int k = 0; k < 3; ++k) {
    const double a = i[(k + 1) % 3], c = i[(k + 2) % 3];
    if (a + c < i[k]) {
      if (i[k] - (a + c) > 1e-9 * i[k])
        fail(fmt::format("body '{}': principal inertias {} {} {} violate the triangle inequality", body.name,
                         body.inertia.x, body.inertia.y, body.inertia.z));
      i[k] = a + c;
    }
  }
  return i;
}

}  // namespace

MjcfLayout mjcf_layout(const Model& model, const MjcfOptions& options) { return build(model, options); }

std::string export_mjcf(const Model& m, const MjcfOptions& o) {
  const MjcfLayout L = build(m, o);
  const Space sp = m.space;

  // Actuators: one motor per drive on a tree joint.
  std::string actuators;
  for (const Actuator& a : m.actuators) {
    for (const auto& drive : a.drives) {
      const Dof& dof = m.dofs[drive.dof];
      const int j = L.dof_joint[drive.dof];
      if (j < 0)
        fail(fmt::format("actuator '{}' drives dof '{}' of hinge '{}', which is not a MuJoCo joint ({})", a.name, dof.name,
                         m.hinges[dof.hinge].name,
                         L.hinge_role[dof.hinge] == MjcfHingeRole::loop ? "it closes a loop" : "it is dropped"));
      if (L.joints[j].type == MjcfJoint::Type::ball)
        fail(fmt::format("actuator '{}' drives ball dof '{}': a ball torque about a fixed axis of frame j+1 has no "
                         "constant MuJoCo gear; not exportable", a.name, dof.name));
      const std::string name = a.drives.size() == 1 ? a.name : a.name + "." + dof.name;
      std::string t = fmt::format("    <motor name=\"{}\" joint=\"{}\" gear=\"{}\"", xml_escape(name),
                                  xml_escape(L.joints[j].name), num(drive.coefficient));
      if (std::isfinite(a.lower) || std::isfinite(a.upper)) {
        const double lo = std::isfinite(a.lower) ? a.lower : -kUnboundedRange;
        const double hi = std::isfinite(a.upper) ? a.upper : kUnboundedRange;
        if (!(lo < hi)) fail(fmt::format("actuator '{}': empty range [{}, {}]", a.name, a.lower, a.upper));
        t += fmt::format(" ctrllimited=\"true\" ctrlrange=\"{} {}\"", num(lo), num(hi));
      }
      actuators += t + "/>\n";
    }
  }

  // Visual geometry (no collisions, no mass): a sphere at each centre of mass and a capsule from it
  // to each pivot of the body; spheres at the ground's pivots.
  std::vector<std::vector<Vec3>> points(m.bodies.size());  // our frame, body coordinates
  for (const MjcfBody& b : L.bodies) {
    if (b.hinge < 0) continue;
    const Displacement pose_our{from_mujoco(sp, b.pose.r), from_mujoco(sp, b.pose.a)};
    for (int id : b.joints) {
      const MjcfJoint& j = L.joints[id];
      if (j.type != MjcfJoint::Type::hinge && j.type != MjcfJoint::Type::ball) continue;
      const Vec3 p = from_mujoco(sp, j.pos);
      points[b.body].push_back(p);
      points[b.parent].push_back(ga::apply(pose_our, p));
    }
  }
  for (const MjcfLoop& l : L.loops) {
    points[l.body1].push_back(l.anchor1);
    points[l.body2].push_back(l.anchor2);
  }
  double size = 0.0;
  for (const auto& ps : points)
    for (const Vec3& p : ps) size = std::max(size, ga::norm(p));
  const double radius = size > 0.0 ? std::max(0.03 * size, 1e-3) : 0.05;
  const auto geoms = [&](int b, const std::string& indent) {
    std::string t;
    std::vector<Vec3> seen;
    for (const Vec3& p : points[b]) {
      bool dup = false;
      for (const Vec3& q : seen) dup = dup || ga::norm(p - q) < 1e-9;
      if (dup) continue;
      seen.push_back(p);
      if (b == 0) {
        t += fmt::format("{}<geom type=\"sphere\" size=\"{}\" pos=\"{}\" rgba=\"0.5 0.5 0.5 1\"/>\n", indent,
                         num(1.5 * radius), vec(to_mujoco(sp, p)));
      } else if (ga::norm(p) > 1e-9) {
        t += fmt::format("{}<geom type=\"capsule\" size=\"{}\" fromto=\"0 0 0 {}\"/>\n", indent, num(radius),
                         vec(to_mujoco(sp, p)));
      }
    }
    if (b != 0) t += fmt::format("{}<geom type=\"sphere\" size=\"{}\" rgba=\"0.9 0.4 0.1 1\"/>\n", indent, num(2 * radius));
    return t;
  };

  std::string out;
  out += fmt::format("<mujoco model=\"{}\">\n", xml_escape(m.name));
  out += "  <!-- Written by dyadic export_mjcf (docs/mjcf.md). Frames at the centres of mass along the principal\n"
         "       axes; qpos of each hinge/slide joint = our phi' / s' (sign +1); qpos = 0: reference configuration.";
  if (sp == Space::planar) out += "\n       Planar model: our e1 -> x, e2 -> z, e3 -> -y.";
  out += " -->\n";
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  // Contacts: the elliptic cone is Coulomb's |f_t| <= mu f_n (the pyramid only approximates it).
  out += fmt::format("  <option timestep=\"{}\" integrator=\"{}\" gravity=\"{}\"{}/>\n", num(o.timestep),
                     xml_escape(o.integrator), vec(to_mujoco(sp, m.gravity)), L.contacts.empty() ? "" : " cone=\"elliptic\"");
  // The stiffest soft constraint MuJoCo allows: time constant 2 steps, impedance at mjMAXIMP.
  const auto stiff = [&](const char* suffix, double timeconst = 0.0) {
    return fmt::format("solref{0}=\"{1} 1\" solimp{0}=\"0.9999 0.9999 0.001\"", suffix,
                       num(timeconst > 0.0 ? timeconst : 2 * o.timestep));
  };
  out += "  <default>\n    <geom contype=\"0\" conaffinity=\"0\" rgba=\"0.2 0.5 0.9 1\"/>\n";
  if (o.stiff_limits) out += "    <joint " + stiff("limit") + "/>\n";
  out += "  </default>\n";
  out += "  <worldbody>\n";
  out += geoms(0, "    ");
  for (const MjcfPlane& p : L.planes) {  // the surface lowered by the sphere radius
    if (p.boxes.empty())
      out += fmt::format("    <geom name=\"{}\" type=\"plane\" size=\"0 0 1\" pos=\"{}\" zaxis=\"{}\" rgba=\"0.8 0.8 0.8 1\"/>\n",
                         xml_escape(p.geom), vec(to_mujoco(sp, (p.offset - o.contact_radius) * p.normal)),
                         vec(to_mujoco(sp, p.normal)));
    for (const MjcfPlane::Box& b : p.boxes)  // x along the segment, y across the plane (MuJoCo y), z up out of the face
      out += fmt::format("    <geom name=\"{}\" type=\"box\" size=\"{} 1 {}\" pos=\"{}\" xyaxes=\"{} 0 1 0\" rgba=\"0.8 0.8 0.8 1\"/>\n",
                         xml_escape(b.geom), num(b.half_length), num(b.half_thickness), vec(to_mujoco(sp, b.centre)),
                         vec(to_mujoco(sp, b.tangent)));
  }
  // Bodies are in depth-first order; close each body when the next one is not its descendant.
  std::vector<int> open;  // our body indices of the open <body> elements
  const auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      out += std::string(4 + 2 * open.size(), ' ') + "</body>\n";
    }
  };
  for (const MjcfBody& b : L.bodies) {
    close_to(b.parent);
    const std::string indent(4 + 2 * open.size(), ' ');
    const Body& body = m.bodies[b.body];
    out += fmt::format("{}<body name=\"{}\" pos=\"{}\" quat=\"{}\">\n", indent, xml_escape(body.name), vec(b.pose.a),
                       quat(b.pose.r));
    out += fmt::format("{}  <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{}\"/>\n", indent, num(body.mass),
                       vec(diag_inertia(m, b.body)));
    for (int j : b.joints) out += indent + "  " + joint_text(m, L.joints[j]) + "\n";
    out += geoms(b.body, indent + "  ");
    for (const MjcfContact& c : L.contacts)
      if (c.body == b.body)
        out += fmt::format("{}  <geom name=\"{}\" type=\"sphere\" size=\"{}\" pos=\"{}\" rgba=\"0.1 0.7 0.2 1\"/>\n", indent,
                           xml_escape(c.geom), num(o.contact_radius), vec(to_mujoco(sp, c.point)));
    open.push_back(b.body);
  }
  close_to(0);
  out += "  </worldbody>\n";
  if (!L.loops.empty()) {
    out += "  <equality>\n";
    for (const MjcfLoop& l : L.loops)
      out += fmt::format("    <connect name=\"{}\" body1=\"{}\" body2=\"{}\" anchor=\"{}\" {}/>\n",
                         xml_escape(m.hinges[l.hinge].name), l.body1 == 0 ? "world" : xml_escape(m.bodies[l.body1].name),
                         l.body2 == 0 ? "world" : xml_escape(m.bodies[l.body2].name), vec(to_mujoco(sp, l.anchor1)),
                         stiff(""));
    out += "  </equality>\n";
  }
  if (!L.contacts.empty()) {
    out += "  <contact>\n";
    const auto pair = [&](const MjcfContact& c, const std::string& name, const std::string& ground) {
      out += fmt::format("    <pair name=\"{}\" geom1=\"{}\" geom2=\"{}\" condim=\"{}\" friction=\"{} {} 0 0 0\" {}/>\n",
                         xml_escape(name), xml_escape(ground), xml_escape(c.geom), c.friction > 0.0 ? 3 : 1,
                         num(c.friction), num(c.friction), stiff("", o.contact_timeconst));
    };
    for (const MjcfContact& c : L.contacts) {
      const MjcfPlane& p = L.planes[c.plane];
      if (p.boxes.empty()) pair(c, m.hinges[c.hinge].name, p.geom);
      for (std::size_t i = 0; i < p.boxes.size(); ++i) pair(c, fmt::format("{}.{}", m.hinges[c.hinge].name, i), p.boxes[i].geom);
    }
    out += "  </contact>\n";
  }
  if (!actuators.empty()) out += "  <actuator>\n" + actuators + "  </actuator>\n";
  out += "</mujoco>\n";
  return out;
}

}  // namespace dyadic::model
