// MJCF export (src/dyadic/model/mjcf_export.hpp) and the MuJoCo reference
// (tests/support/mujoco_reference.hpp), checked against OUR conventions: the hinge constraint
// (3.31) {R_alpha|X_alpha}{S'_a|s'_a} = {R_beta|X_beta} composed here with src/dyadic/ga, its time
// derivative, finite differences along MuJoCo's own integration, and closed-form dynamics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dyadic/ga/displacement.hpp"
#include "dyadic/model/load_model.hpp"
#include "dyadic/model/mjcf_export.hpp"
#include "mujoco_reference.hpp"

namespace {

using namespace dyadic;
using ga::Displacement;
using ga::Spinor;
using ga::Vec3;
using model::DofKind;
using model::Model;
using model::RotationKind;
using model::Space;
using model::State;
using dyadic::testing::BodyAccelerations;
using dyadic::testing::MujocoReference;

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

// ---- building models by hand (the loader's conventions, model.hpp) ---------------------------

struct LinkSpec {
  Vec3 offset;
  RotationKind rotation = RotationKind::fixed;
  Vec3 pin_axis{0, 0, 1};
  std::vector<Vec3> slides;
  Spinor fixed;  // fixed links only
};

struct HingeSpec {
  std::string name;
  int alpha, beta;
  std::vector<LinkSpec> links;
};

Vec3 unit_vector(Vec3 v) { return (1.0 / ga::norm(v)) * v; }

// Bodies (name, mass, inertia) and hinges -> a Model: dofs rotations first, then translations, both
// in (hinge, link, k) order; a hinge with one dof names it after itself, otherwise
// "<hinge>.<link>.r<k>" / ".t<k>" (1-based, as the loader).
Model make_model(const std::string& name, Space space, const std::vector<model::Body>& bodies,
                 const std::vector<HingeSpec>& hinges) {
  Model m;
  m.name = name;
  m.space = space;
  m.gravity = space == Space::planar ? Vec3{0, -kG, 0} : Vec3{0, 0, -kG};
  m.bodies.push_back({"ground", 0.0, {}});
  for (const auto& b : bodies) m.bodies.push_back(b);
  for (const auto& hs : hinges) {
    model::Hinge h;
    h.name = hs.name;
    h.alpha = hs.alpha;
    h.beta = hs.beta;
    h.links.resize(hs.links.size());
    m.hinges.push_back(h);
  }
  const auto count = [&](const HingeSpec& hs) {
    int n = 0;
    for (const auto& l : hs.links)
      n += (l.rotation == RotationKind::pin ? 1 : l.rotation == RotationKind::ball ? 3 : 0) +
           static_cast<int>(l.slides.size());
    return n;
  };
  for (int pass = 0; pass < 2; ++pass) {
    int index = 0;
    for (std::size_t a = 0; a < hinges.size(); ++a) {
      const int ndof = count(hinges[a]);
      for (std::size_t j = 0; j < hinges[a].links.size(); ++j) {
        const LinkSpec& ls = hinges[a].links[j];
        model::Link& l = m.hinges[a].links[j];
        const auto add = [&](DofKind kind, int k, Vec3 axis) {
          model::Dof d;
          d.kind = kind;
          d.hinge = static_cast<int>(a);
          d.link = static_cast<int>(j);
          d.k = k;
          d.index_in_kind = index++;
          d.axis = axis;
          d.name = ndof == 1 ? hinges[a].name
                             : hinges[a].name + "." + std::to_string(j + 1) + (kind == DofKind::rotation ? ".r" : ".t") +
                                   std::to_string(k + 1);
          m.dofs.push_back(d);
          return static_cast<int>(m.dofs.size()) - 1;
        };
        if (pass == 0) {
          l.offset = ls.offset;
          l.rotation = ls.rotation;
          l.fixed_rotation = ls.fixed;
          if (ls.rotation == RotationKind::pin) l.rotation_dofs.push_back(add(DofKind::rotation, 0, ls.pin_axis));
          if (ls.rotation == RotationKind::ball)
            for (int k = 0; k < 3; ++k) l.rotation_dofs.push_back(add(DofKind::rotation, k, ga::unit(k)));
          if (ls.rotation != RotationKind::fixed) l.spinor = m.num_link_spinors++;
        } else {
          for (std::size_t k = 0; k < ls.slides.size(); ++k)
            l.translation.push_back(add(DofKind::translation, static_cast<int>(k), ls.slides[k]));
        }
      }
    }
    if (pass == 0) m.num_rotation_dofs = static_cast<int>(m.dofs.size());
  }
  return m;
}

model::Dof& dof(Model& m, const std::string& name) {
  for (auto& d : m.dofs)
    if (d.name == name) return d;
  throw std::runtime_error("no dof " + name);
}
int dof_index(const Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.dofs.size(); ++i)
    if (m.dofs[i].name == name) return static_cast<int>(i);
  throw std::runtime_error("no dof " + name);
}
void add_actuator(Model& m, const std::string& name, const std::vector<std::pair<std::string, double>>& drives,
                  double lower = -model::kInf, double upper = model::kInf) {
  model::Actuator a;
  a.name = name;
  for (const auto& [d, c] : drives) a.drives.push_back({dof_index(m, d), c});
  a.lower = lower;
  a.upper = upper;
  m.actuators.push_back(a);
}

LinkSpec fixed(Vec3 offset, Spinor r = {}) { return {offset, RotationKind::fixed, {}, {}, r}; }
LinkSpec pin(Vec3 offset = {}, Vec3 axis = {0, 0, 1}, std::vector<Vec3> slides = {}) {
  return {offset, RotationKind::pin, axis, slides, {}};
}
LinkSpec ball(Vec3 offset = {}, std::vector<Vec3> slides = {}) { return {offset, RotationKind::ball, {}, slides, {}}; }
LinkSpec slide(Vec3 axis, Vec3 offset = {}) { return {offset, RotationKind::fixed, {}, {axis}, {}}; }

// A pendulum: centre of mass lc below the pivot at the ground's origin for phi = 0. Reversed: the
// hinge runs from the pendulum (alpha) to the ground (beta), so MuJoCo must invert the chain.
constexpr double kPendulumMass = 2.0, kPendulumInertia = 0.3, kPendulumLc = 0.7;
Model pendulum(bool reversed) {
  const std::vector<model::Body> bodies{{"rod", kPendulumMass, {0, 0, kPendulumInertia}}};
  if (!reversed) return make_model("pendulum", Space::planar, bodies, {{"phi", 0, 1, {fixed({0, -kPendulumLc, 0}), pin()}}});
  return make_model("pendulum_reversed", Space::planar, bodies, {{"phi", 1, 0, {fixed({}), pin({0, kPendulumLc, 0})}}});
}

// Double pendulum, the second hinge reversed (alpha = lower rod, beta = upper rod), with passive
// forces, bounds and an actuator on the reversed pin.
Model double_pendulum() {
  Model m = make_model("double_pendulum", Space::planar, {{"upper", 1.0, {0, 0, 0.09}}, {"lower", 0.8, {0, 0, 0.05}}},
                       {{"shoulder", 0, 1, {fixed({0, -0.5, 0}), pin()}},
                        {"elbow", 2, 1, {fixed({0, 0.5, 0}), pin({0, 0.4, 0})}}});
  dof(m, "elbow").damping = 0.3;
  dof(m, "elbow").stiffness = 2.0;
  dof(m, "elbow").rest = 0.2;
  dof(m, "elbow").lower = std::sin(-0.5 * 2.5);  // phi in [-2.5, 2.0]
  dof(m, "elbow").upper = std::sin(0.5 * 2.0);
  add_actuator(m, "tau_elbow", {{"elbow", -1.5}}, -3, 3);
  return m;
}

// The cart-pole of the thesis (6.1)-(6.5), Table 6.1: a slide, then a pin with a 1 m offset.
Model cart_pole() {
  Model m = make_model("cartpole", Space::planar, {{"cart", 1.0, {}}, {"pole", 0.1, {}}},
                       {{"track", 0, 1, {slide({1, 0, 0})}}, {"pivot", 1, 2, {fixed({1, 0, 0}), pin()}}});
  dof(m, "track").lower = -5;
  dof(m, "track").upper = 5;
  add_actuator(m, "u1", {{"track", 1.0}}, -20, 20);
  return m;
}

// A spatial chain: balls (forward, behind a rotated fixed link), a reversed pin with a slide in
// the same link, a reversed ball between two links of which one is rotated.
Model spatial_chain() {
  const Spinor r0 = ga::from_axis_angle(unit_vector({1, 2, 3}), 0.7);
  const Spinor r1 = ga::from_axis_angle({0, 1, 0}, 0.4);
  const Spinor r2 = ga::from_axis_angle(unit_vector({-1, 0.5, 2}), 1.1);
  Model m = make_model(
      "spatial_chain", Space::spatial,
      {{"b1", 1.0, {0.02, 0.03, 0.04}}, {"b2", 0.8, {0.01, 0.012, 0.015}}, {"b3", 0.6, {0.02, 0.02, 0.005}},
       {"b4", 0.5, {0.003, 0.004, 0.005}}},
      {{"h1", 0, 1, {fixed({0, 0, -0.3}), ball()}},
       {"h2", 1, 2, {fixed({0.05, 0, -0.25}, r0), ball({0, 0.02, -0.3})}},
       {"h3", 3, 2, {fixed({0.1, 0, 0.1}, r1), pin({0, 0, 0.25}, unit_vector({1, 1, 0}), {{0, 0, 1}})}},
       {"h4", 4, 3, {fixed({0, 0, 0.2}), ball({0.05, 0, 0.1}), fixed({0.01, 0.02, 0.03}, r2)}}});
  for (int k = 1; k <= 3; ++k) dof(m, "h1.2.r" + std::to_string(k)).damping = 0.05;
  add_actuator(m, "tau3", {{"h3.2.r1", 2.0}});
  add_actuator(m, "f3", {{"h3.2.t1", -0.5}});
  return m;
}

// A free rigid body (no hinges): a free joint.
Model floating_body() {
  return make_model("floating_body", Space::spatial, {{"box", 2.0, {0.1, 0.2, 0.25}}}, {});
}

// A planar foot on the ground like the biped's (6.18), {pin | (s1 - 0.1) e1 + s2 e2}{1 | -0.1 e1};
// with `heel` a second contact hinge closes a loop through slides.
Model foot(bool heel) {
  std::vector<HingeSpec> hinges{{"ball", 0, 1, {fixed({-0.1, 0, 0}), pin({-0.1, 0, 0}, {0, 0, 1}, {{1, 0, 0}, {0, 1, 0}})}}};
  if (heel) hinges.push_back({"heel", 0, 1, {fixed({0.1, 0, 0}), pin({-0.1, 0, 0}, {0, 0, 1}, {{1, 0, 0}, {0, 1, 0}})}});
  return make_model("foot", Space::planar, {{"foot", 1.6, {0, 0, 0.006}}}, hinges);
}

// A planar four-bar (Grashof crank-rocker): crank 1 m up from O = (0, 0), coupler 2.2 m, rocker
// 1.5 m from B = (2, 0). In the reference configuration (all angles 0) the loop is open.
Model four_bar() {
  return make_model("four_bar", Space::planar,
                    {{"crank", 0.5, {0, 0, 0.04}}, {"coupler", 1.1, {0, 0, 0.45}}, {"rocker", 0.75, {0, 0, 0.14}}},
                    {{"crank_pivot", 0, 1, {fixed({0, 0.5, 0}), pin()}},
                     {"crank_coupler", 1, 2, {fixed({1.1, 0, 0}), pin({0, 0.5, 0})}},
                     {"coupler_rocker", 2, 3, {fixed({0, -0.75, 0}), pin({1.1, 0, 0})}},
                     {"rocker_ground", 3, 0, {fixed({-2, 0, 0}), pin({0, -0.75, 0})}}});
}

// A body riding on a pendulum (planar) or a ball-hung rod (spatial) through a hinge whose dofs span
// the relative motion (pin + 2 slides; ball + 3 slides between rotated fixed links), dropped: the
// rider floats and its hinge coordinates come from the poses, with a moving alpha.
Model rider(Space space) {
  if (space == Space::planar)
    return make_model("rider_planar", space, {{"arm", 1.0, {0, 0, 0.1}}, {"rider", 0.5, {0, 0, 0.02}}},
                      {{"pivot", 0, 1, {fixed({0, -0.5, 0}), pin()}},
                       {"ride", 1, 2, {fixed({0.2, 0.1, 0}), pin({0, -0.5, 0}, {0, 0, 1}, {{1, 0, 0}, {0, 1, 0}})}}});
  return make_model("rider_spatial", space, {{"arm", 1.0, {0.02, 0.03, 0.04}}, {"rider", 0.5, {0.01, 0.01, 0.015}}},
                    {{"pivot", 0, 1, {fixed({0, 0, -0.4}), ball()}},
                     {"ride", 1, 2,
                      {fixed({0.1, 0.2, 0.05}, ga::from_axis_angle(unit_vector({1, -1, 2}), 0.9)),
                       ball({0, 0, -0.4}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}),
                       fixed({0.05, -0.1, 0.2}, ga::from_axis_angle(unit_vector({0, 1, 1}), 0.5))}}});
}

struct Case {
  std::string name;
  Model model;
  model::MjcfOptions options;
  std::vector<int> spanning = {};  // dropped hinges whose dofs span the relative motion: (3.31) holds
};

std::vector<Case> hand_built() {
  model::MjcfOptions feet_free, ride_free;
  feet_free.drop_hinges = {"ball"};
  ride_free.drop_hinges = {"ride"};
  return {{"pendulum", pendulum(false), {}},
          {"pendulum_reversed", pendulum(true), {}},
          {"double_pendulum", double_pendulum(), {}},
          {"cartpole", cart_pole(), {}},
          {"spatial_chain", spatial_chain(), {}},
          {"floating_body", floating_body(), {}},
          {"foot_dropped", foot(false), feet_free, {0}},
          {"foot_tree", foot(false), {}},
          {"rider_planar", rider(Space::planar), ride_free, {1}},
          {"rider_spatial", rider(Space::spatial), ride_free, {1}},
          {"four_bar", four_bar(), {}}};
}

// ---- our side of the checks: (3.31) and its time derivative, composed with ga ---------------

// {S'_a|s'_a} = {S'_a,n|s'_a,n} ... {S'_a1|s'_a1}, link j = {S'_aj | offset + sum_k s'_ajk axis_k}.
Displacement link_chain(const Model& m, const model::Hinge& h, const State& st) {
  Displacement d;
  for (const model::Link& l : h.links) {
    Vec3 s = l.offset;
    for (int t : l.translation) s += st.s[m.dofs[t].index_in_kind] * m.dofs[t].axis;
    const Spinor r = l.rotation == RotationKind::fixed ? l.fixed_rotation : st.link_spinor[l.spinor];
    d = Displacement{r, s} * d;
  }
  return d;
}

// max(|S - R_beta| (sign of R_beta closest to S), |s - X_beta|) of (3.31).
double hinge_residual(const Model& m, int a, const State& st) {
  const model::Hinge& h = m.hinges[a];
  const Displacement lhs = Displacement{st.R[h.alpha], st.X[h.alpha]} * link_chain(m, h, st);
  const Spinor rb = ga::dot4(lhs.r, st.R[h.beta]) >= 0 ? st.R[h.beta] : -st.R[h.beta];
  return std::max(std::sqrt(ga::norm2(lhs.r - rb)), ga::norm(lhs.a - st.X[h.beta]));
}

// The time derivative of (3.31): beta's velocity predicted from alpha's and the hinge rates
// (each link j turns the links below it about its pivot, the origin of frame j, with theta'_j
// in frame j+1, and moves them along its slides), minus beta's actual velocity.
double hinge_velocity_residual(const Model& m, int a, const State& st) {
  const model::Hinge& h = m.hinges[a];
  Vec3 omega = st.omega[h.alpha];
  Vec3 v = st.Xdot[h.alpha] + ga::cross(st.omega[h.alpha], st.X[h.beta] - st.X[h.alpha]);
  Displacement frame{st.R[h.alpha], st.X[h.alpha]};  // world pose of frame j+1
  for (int j = static_cast<int>(h.links.size()) - 1; j >= 0; --j) {
    const model::Link& l = h.links[j];
    Vec3 s = l.offset;
    for (int t : l.translation) s += st.s[m.dofs[t].index_in_kind] * m.dofs[t].axis;
    const Vec3 pivot = ga::apply(frame, s);
    for (int d : l.rotation_dofs) {
      const Vec3 w = st.theta[m.dofs[d].index_in_kind] * ga::rotate(frame.r, m.dofs[d].axis);
      omega += w;
      v += ga::cross(w, st.X[h.beta] - pivot);
    }
    for (int t : l.translation) v += st.sdot[m.dofs[t].index_in_kind] * ga::rotate(frame.r, m.dofs[t].axis);
    const Spinor r = l.rotation == RotationKind::fixed ? l.fixed_rotation : st.link_spinor[l.spinor];
    frame = frame * Displacement{r, s};
  }
  return std::max(ga::norm(omega - st.omega[h.beta]), ga::norm(v - st.Xdot[h.beta]));
}

// Hinges whose (3.31) must hold in any MuJoCo state: the tree's and the dropped ones whose dofs
// span the relative motion (checked by the caller's choice).
std::vector<int> tree_hinges(const MujocoReference& ref) {
  std::vector<int> h;
  for (int a = 0; a < ref.model().num_hinges(); ++a)
    if (ref.layout().hinge_role[a] == model::MjcfHingeRole::tree) h.push_back(a);
  return h;
}

Spinor aligned(const Spinor& r, const Spinor& to) { return ga::dot4(r, to) >= 0 ? r : -r; }

// Checks (3.31), its derivative and the finite differences of the positions along qvel for
// `states` random states.
void check_kinematics(MujocoReference& ref, const std::vector<int>& hinges, int states, std::uint64_t seed) {
  const Model& m = ref.model();
  std::mt19937_64 rng(seed);
  for (int n = 0; n < states; ++n) {
    const std::vector<double> q = ref.random_qpos(rng), v = ref.random_qvel(rng);
    ref.set(q, v);
    const State st = ref.state();
    for (int a : hinges) {
      EXPECT_LT(hinge_residual(m, a, st), 1e-12) << "(3.31), hinge " << m.hinges[a].name << ", state " << n;
      EXPECT_LT(hinge_velocity_residual(m, a, st), 1e-12) << "d/dt (3.31), hinge " << m.hinges[a].name << ", state " << n;
    }
    // Finite differences along MuJoCo's own integration of the positions.
    constexpr double h = 1e-6, tol = 1e-6;
    std::vector<double> qp = q, qm = q;
    mj_integratePos(ref.mj_model(), qp.data(), v.data(), h);
    mj_integratePos(ref.mj_model(), qm.data(), v.data(), -h);
    ref.set(qp, v);
    const State sp = ref.state();
    ref.set(qm, v);
    const State sm = ref.state();
    for (int b = 1; b <= m.num_bodies(); ++b) {
      const Vec3 xdot = (1 / (2 * h)) * (sp.X[b] - sm.X[b]);
      EXPECT_LT(ga::norm(xdot - st.Xdot[b]), tol) << "Xdot of body " << m.bodies[b].name;
      const Spinor rdot = (1 / (2 * h)) * (aligned(sp.R[b], st.R[b]) - aligned(sm.R[b], st.R[b]));
      EXPECT_LT(std::sqrt(ga::norm2(rdot - 0.5 * ga::times_i(st.R[b], st.omega[b]))), tol)
          << "Rdot = 1/2 R i omega, body " << m.bodies[b].name;
    }
    for (int a : hinges)
      for (const model::Link& l : m.hinges[a].links) {
        if (l.rotation != RotationKind::fixed) {  // dS'/dt = 1/2 S' i theta', theta' in frame j+1 (3.18)
          Vec3 theta;
          for (int d : l.rotation_dofs) theta += st.theta[m.dofs[d].index_in_kind] * m.dofs[d].axis;
          const Spinor s = st.link_spinor[l.spinor];
          const Spinor sdot = (1 / (2 * h)) * (aligned(sp.link_spinor[l.spinor], s) - aligned(sm.link_spinor[l.spinor], s));
          EXPECT_LT(std::sqrt(ga::norm2(sdot - 0.5 * ga::times_i(s, theta))), tol) << "theta' of hinge " << m.hinges[a].name;
        }
        for (int t : l.translation) {
          const int i = m.dofs[t].index_in_kind;
          EXPECT_NEAR((sp.s[i] - sm.s[i]) / (2 * h), st.sdot[i], tol) << "sdot' of " << m.dofs[t].name;
        }
      }
  }
}

double total_mass(const Model& m) {
  double s = 0;
  for (const auto& b : m.bodies) s += b.mass;
  return s;
}

// ---- tests on hand-built models --------------------------------------------------------------

TEST(MjcfExport, HandBuiltModelsLoadInMuJoCoWithOurMassesAndNames) {
  for (const Case& c : hand_built()) {
    SCOPED_TRACE(c.name);
    MujocoReference ref(c.model, c.options);
    EXPECT_NEAR(ref.total_mass(), total_mass(c.model), 1e-12);
    const mjModel* mm = ref.mj_model();
    EXPECT_EQ(mm->nbody, c.model.num_bodies() + 1);
    // MuJoCo numbers bodies and joints as the layout lists them, and knows our names.
    for (std::size_t i = 0; i < ref.layout().bodies.size(); ++i) {
      const int b = ref.layout().bodies[i].body;
      EXPECT_EQ(ref.body_id(b), static_cast<int>(i) + 1);
      EXPECT_DOUBLE_EQ(mm->body_mass[ref.body_id(b)], c.model.bodies[b].mass);
    }
    EXPECT_EQ(mm->njnt, static_cast<int>(ref.layout().joints.size()));
    for (std::size_t d = 0; d < c.model.dofs.size(); ++d) {
      const int j = ref.layout().dof_joint[d];
      if (j >= 0 && ref.layout().joints[j].type != model::MjcfJoint::Type::ball) {
        EXPECT_EQ(mj_name2id(mm, mjOBJ_JOINT, c.model.dofs[d].name.c_str()), ref.joint_id(static_cast<int>(d)));
      }
    }
    // The exporter is deterministic.
    EXPECT_EQ(model::export_mjcf(c.model, c.options), ref.xml());
  }
}

TEST(MjcfExport, RandomStatesSatisfyTheHingeConstraintAndItsDerivative) {
  std::uint64_t seed = 1;
  for (const Case& c : hand_built()) {
    SCOPED_TRACE(c.name);
    MujocoReference ref(c.model, c.options);
    std::vector<int> hinges = tree_hinges(ref);
    hinges.insert(hinges.end(), c.spanning.begin(), c.spanning.end());
    check_kinematics(ref, hinges, 20, seed++);
  }
}

TEST(MjcfExport, QposZeroIsTheReferenceConfiguration) {
  for (const Case& c : hand_built()) {
    SCOPED_TRACE(c.name);
    MujocoReference ref(c.model, c.options);
    const mjModel* mm = ref.mj_model();
    std::vector<double> q = ref.qpos0();
    for (int j = 0; j < mm->njnt; ++j) {  // tree joints to 0 / identity, floating roots stay
      const bool root = ref.layout().joints[j].dof < 0;
      if (root) continue;
      double* p = q.data() + mm->jnt_qposadr[j];
      if (mm->jnt_type[j] == mjJNT_BALL) {
        p[0] = 1, p[1] = p[2] = p[3] = 0;
      } else {
        p[0] = 0;
      }
    }
    ref.set(q, std::vector<double>(ref.nv(), 0.0));
    const State st = ref.state();
    for (int a : tree_hinges(ref)) {
      for (const auto& l : c.model.hinges[a].links) {
        if (l.spinor >= 0) {
          EXPECT_LT(std::sqrt(ga::norm2(st.link_spinor[l.spinor] - Spinor{})), 1e-15);
        }
        for (int t : l.translation) EXPECT_EQ(st.s[c.model.dofs[t].index_in_kind], 0.0);
      }
      EXPECT_LT(hinge_residual(c.model, a, st), 1e-12);
    }
    // Without loops MuJoCo's qpos0 is exactly that configuration.
    if (ref.layout().loops.empty()) {
      EXPECT_EQ(q, ref.qpos0());
    }
  }
}

TEST(MjcfExport, PlanarModelsStayInTheXZPlaneAndTurnAboutMinusY) {
  for (const Case& c : hand_built()) {
    if (c.model.space != Space::planar) continue;
    SCOPED_TRACE(c.name);
    MujocoReference ref(c.model, c.options);
    const mjModel* mm = ref.mj_model();
    const mjData* md = ref.mj_data();
    std::mt19937_64 rng(7);
    for (int n = 0; n < 10; ++n) {
      ref.set_random(rng);
      for (int b = 1; b < mm->nbody; ++b) {
        EXPECT_EQ(md->xpos[3 * b + 1], 0.0) << "y of body " << b;
        EXPECT_NEAR(md->xquat[4 * b + 1], 0.0, 1e-16);
        EXPECT_NEAR(md->xquat[4 * b + 3], 0.0, 1e-16);
      }
      for (int j = 0; j < mm->njnt; ++j)
        if (mm->jnt_type[j] == mjJNT_HINGE) {
          EXPECT_NEAR(std::abs(md->xaxis[3 * j + 1]), 1.0, 1e-15);
        } else {
          EXPECT_NEAR(md->xaxis[3 * j + 1], 0.0, 1e-15);
        }
      const State st = ref.state();
      for (int b = 1; b <= c.model.num_bodies(); ++b) {
        EXPECT_EQ(st.R[b].b.x, 0.0);
        EXPECT_EQ(st.R[b].b.y, 0.0);
        EXPECT_EQ(st.X[b].z, 0.0);
      }
    }
  }
  // A pin about our +e3 is a hinge about MuJoCo's -y: phi > 0 swings the pendulum to +x.
  MujocoReference ref(pendulum(false));
  EXPECT_EQ(ref.xml().find("axis=\"0 -1 0\"") != std::string::npos, true);
  const double phi = 0.4;
  ref.set({phi}, {0.0});
  const mjtNum* x = ref.mj_data()->xpos + 3 * ref.body_id(1);
  EXPECT_NEAR(x[0], kPendulumLc * std::sin(phi), 1e-15);
  EXPECT_NEAR(x[2], -kPendulumLc * std::cos(phi), 1e-15);
  EXPECT_NEAR(ref.mj_model()->opt.gravity[2], -kG, 0);
}

// phi'' = (-m g lc sin phi - k (phi - rest) - d phidot + gear u) / (I + m lc^2): MuJoCo's spring is
// linear (ours is 2k sin((phi - rest)/2), docs/mjcf.md). Forward and reversed hinge alike.
TEST(MjcfExport, PendulumAccelerationMatchesTheClosedForm) {
  for (bool reversed : {false, true}) {
    SCOPED_TRACE(reversed ? "reversed" : "forward");
    Model m = pendulum(reversed);
    const double k = 1.7, rest = -0.3, d = 0.4, gear = 2.5;
    dof(m, "phi").stiffness = k;
    dof(m, "phi").rest = rest;
    dof(m, "phi").damping = d;
    add_actuator(m, "tau", {{"phi", gear}});
    MujocoReference ref(m);
    const double inertia = kPendulumInertia + kPendulumMass * kPendulumLc * kPendulumLc;
    for (double phi : {0.0, 0.7, -2.0, 3.0}) {
      for (double phidot : {0.0, -1.3}) {
        const double u = 0.4;
        ref.set({phi}, {phidot});
        const std::vector<double> acc = ref.dof_accelerations({u});
        const double expected =
            (-kPendulumMass * kG * kPendulumLc * std::sin(phi) - k * (phi - rest) - d * phidot + gear * u) / inertia;
        EXPECT_NEAR(acc[0], expected, 1e-12 * (1 + std::abs(expected))) << "phi " << phi;
        // Body accelerations (mj_rnePostConstraint): the centre of mass on its circle.
        const BodyAccelerations ba = ref.body_accelerations();
        const double sign = reversed ? -1.0 : 1.0;  // the body turns by +phi (forward) or -phi (reversed)
        EXPECT_NEAR(ba.omegadot[1].z, sign * expected, 1e-12 * (1 + std::abs(expected)));
        const State st = ref.state();
        const Vec3 r = st.X[1];  // from the pivot at the origin
        const Vec3 expected_acc = ga::cross(ba.omegadot[1], r) - phidot * phidot * r;
        EXPECT_LT(ga::norm(ba.Xddot[1] - expected_acc), 1e-12);
      }
    }
  }
}

// The cart-pole's Lagrange equations with the pole a point mass at 1 m (Table 6.1) and the exported
// inertia floor I = 1e-9 m: [[M+m, -m l s], [-m l s, m l^2 + I]] [x''; phi''] = [u + m l c phi'^2; -m g l c].
TEST(MjcfExport, CartPoleAccelerationsMatchLagrange) {
  MujocoReference ref(cart_pole());
  const double mc = 1.0, mp = 0.1, l = 1.0, inertia = model::kInertiaFloor * mp;
  std::mt19937_64 rng(3);
  for (int n = 0; n < 10; ++n) {
    const double phi = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    const double phidot = std::uniform_real_distribution<double>(-3, 3)(rng);
    const double x = std::uniform_real_distribution<double>(-4, 4)(rng);
    const double xdot = std::uniform_real_distribution<double>(-2, 2)(rng);
    const double u = std::uniform_real_distribution<double>(-15, 15)(rng);
    // MuJoCo's order is the tree's (slide, then pin); ours is rotations first.
    ref.set({x, phi}, {xdot, phidot});
    const std::vector<double> acc = ref.dof_accelerations({u});
    const double s = std::sin(phi), c = std::cos(phi);
    const double a11 = mc + mp, a12 = -mp * l * s, a22 = mp * l * l + inertia;
    const double b1 = u + mp * l * c * phidot * phidot, b2 = -mp * kG * l * c;
    const double det = a11 * a22 - a12 * a12;
    const double xddot = (b1 * a22 - a12 * b2) / det, phiddot = (a11 * b2 - a12 * b1) / det;
    EXPECT_NEAR(acc[0], phiddot, 1e-10 * (1 + std::abs(phiddot)));
    EXPECT_NEAR(acc[1], xddot, 1e-10 * (1 + std::abs(xddot)));
  }
  // The thesis' bounds: the track [-5, 5] m and the force limit [-20, 20] N.
  const mjModel* mm = ref.mj_model();
  const int track = ref.joint_id(dof_index(ref.model(), "track"));
  EXPECT_TRUE(mm->jnt_limited[track]);
  EXPECT_EQ(mm->jnt_range[2 * track], -5.0);
  EXPECT_EQ(mm->jnt_range[2 * track + 1], 5.0);
  EXPECT_TRUE(mm->actuator_ctrllimited[0]);
  EXPECT_EQ(mm->actuator_ctrlrange[1], 20.0);
  // Zero inertias raised to the floor (MuJoCo needs positive inertia).
  EXPECT_DOUBLE_EQ(mm->body_inertia[3 * ref.body_id(2) + 1], inertia);
}

// A free body follows Euler's equations: Xddot = g, I omegadot' = -omega' x I omega' (body frame).
TEST(MjcfExport, FloatingBodyFollowsEulersEquations) {
  MujocoReference ref(floating_body());
  EXPECT_EQ(ref.mj_model()->jnt_type[0], mjJNT_FREE);
  const Vec3 inertia{0.1, 0.2, 0.25};
  std::mt19937_64 rng(11);
  for (int n = 0; n < 10; ++n) {
    ref.set(ref.random_qpos(rng), ref.random_qvel(rng, 3.0));
    const State st = ref.state();
    ref.dof_accelerations({});
    const BodyAccelerations ba = ref.body_accelerations();
    const Vec3 w = ga::rotate_inverse(st.R[1], st.omega[1]);
    const Vec3 iw{inertia.x * w.x, inertia.y * w.y, inertia.z * w.z};
    const Vec3 t = -ga::cross(w, iw);
    const Vec3 wdot{t.x / inertia.x, t.y / inertia.y, t.z / inertia.z};
    EXPECT_LT(ga::norm(ba.omegadot[1] - ga::rotate(st.R[1], wdot)), 1e-12);
    EXPECT_LT(ga::norm(ba.Xddot[1] - Vec3{0, 0, -kG}), 1e-12);
  }
  check_kinematics(ref, {}, 5, 12);
}

// The foot with its ground hinge dropped floats (slide x, slide z, hinge -y); its hinge coordinates
// come from the poses and their accelerations from finite differences: in free flight the pivot
// p = X + rotate(R, 0.1 e1) falls with g and turns with omega: s1'' = -w^2 r_1, s2'' = -g - w^2 r_2.
TEST(MjcfExport, DroppedHingeCoordinatesFollowTheFreeBody) {
  model::MjcfOptions o;
  o.drop_hinges = {"ball"};
  MujocoReference ref(foot(false), o);
  ASSERT_EQ(ref.layout().hinge_role[0], model::MjcfHingeRole::dropped);
  const mjModel* mm = ref.mj_model();
  ASSERT_EQ(mm->njnt, 3);
  EXPECT_EQ(mm->jnt_type[0], mjJNT_SLIDE);
  EXPECT_EQ(mm->jnt_type[2], mjJNT_HINGE);
  // qpos of the floating root = (X_1, X_2, angle), absolute; qpos0 = the pose at the dropped
  // hinge's reference (foot centre at (-0.2, 0)).
  EXPECT_NEAR(mm->qpos0[0], -0.2, 1e-15);
  ref.set({0.3, 0.5, 0.25}, {0, 0, 0});
  State st = ref.state();
  EXPECT_NEAR(st.X[1].x, 0.3, 1e-15);
  EXPECT_NEAR(st.X[1].y, 0.5, 1e-15);
  EXPECT_NEAR(2 * std::atan2(st.R[1].b.z, st.R[1].a), 0.25, 1e-15);

  std::mt19937_64 rng(5);
  for (int n = 0; n < 10; ++n) {
    ref.set(ref.random_qpos(rng), ref.random_qvel(rng, 3.0));
    st = ref.state();
    const std::vector<double> acc = ref.dof_accelerations({});
    const double w = st.omega[1].z;
    const Vec3 r = ga::rotate(st.R[1], {0.1, 0, 0});
    EXPECT_NEAR(acc[0], 0.0, 1e-8);                // phi'' (the foot turns freely)
    EXPECT_NEAR(acc[1], -w * w * r.x, 1e-8);       // s1''
    EXPECT_NEAR(acc[2], -kG - w * w * r.y, 1e-8);  // s2''
  }
}

// The dof accelerations must be the time derivatives of the state's rates along MuJoCo's motion:
// central differences of theta', sdot' over (q, v) +- h (q integrated along v, v along qacc).
// Exercises the ball mapping theta'-dot = M Q w-dot and the finite-difference accelerations of
// dropped hinges with a moving alpha.
TEST(MjcfExport, DofAccelerationsAreTheDerivativesOfTheRates) {
  for (const Case& c : hand_built()) {
    if (c.name != "spatial_chain" && c.name != "rider_planar" && c.name != "rider_spatial" && c.name != "double_pendulum")
      continue;
    SCOPED_TRACE(c.name);
    MujocoReference ref(c.model, c.options);
    const Model& m = ref.model();
    std::mt19937_64 rng(21);
    for (int n = 0; n < 5; ++n) {
      const std::vector<double> q = ref.random_qpos(rng, 1.0, 0.2), v = ref.random_qvel(rng);
      ref.set(q, v);
      const std::vector<double> u(m.actuators.size(), 0.3);
      const std::vector<double> acc = ref.dof_accelerations(u);
      const std::vector<double> qacc(ref.mj_data()->qacc, ref.mj_data()->qacc + ref.nv());
      constexpr double h = 1e-6;
      std::vector<double> qp = q, vp = v, qm = q, vm = v;
      mj_integratePos(ref.mj_model(), qp.data(), v.data(), h);
      mj_integratePos(ref.mj_model(), qm.data(), v.data(), -h);
      for (int i = 0; i < ref.nv(); ++i) vp[i] += h * qacc[i], vm[i] -= h * qacc[i];
      ref.set(qp, vp);
      const State sp = ref.state();
      ref.set(qm, vm);
      const State sm = ref.state();
      for (int d = 0; d < m.num_rotation_dofs; ++d)
        EXPECT_NEAR((sp.theta[d] - sm.theta[d]) / (2 * h), acc[d], 1e-5) << m.dofs[d].name;
      for (int d = 0; d < m.num_translation_dofs(); ++d)
        EXPECT_NEAR((sp.sdot[d] - sm.sdot[d]) / (2 * h), acc[m.num_rotation_dofs + d], 1e-5);
    }
  }
}

TEST(MjcfExport, FourBarLoopIsClosedByAConnect) {
  MujocoReference ref(four_bar());
  const Model& m = ref.model();
  const mjModel* mm = ref.mj_model();
  ASSERT_EQ(mm->neq, 1);
  EXPECT_EQ(mm->eq_type[0], mjEQ_CONNECT);
  ASSERT_EQ(ref.layout().loops.size(), 1u);
  const int loop = ref.layout().loops[0].hinge;
  EXPECT_EQ(m.hinges[loop].name, "coupler_rocker");
  for (const auto& b : ref.layout().bodies) {  // rocker_ground runs from the rocker (alpha) to the ground
    EXPECT_EQ(b.reversed, m.hinges[b.hinge].name == "rocker_ground") << m.hinges[b.hinge].name;
  }

  // The reference configuration is open, so MuJoCo's qpos0 is a closed configuration (joint ref);
  // there every hinge, the loop's too, satisfies (3.31).
  bool moved = false;
  for (double q : ref.layout().qpos0) moved = moved || q != 0.0;
  EXPECT_TRUE(moved);
  ref.set(ref.qpos0(), std::vector<double>(ref.nv(), 0.0));
  State st = ref.state();
  for (int a = 0; a < m.num_hinges(); ++a) EXPECT_LT(hinge_residual(m, a, st), 1e-12) << m.hinges[a].name;
  // MuJoCo derived the anchor in body2 (= beta) from qpos0: our pivot in beta's frame.
  const Vec3 anchor2 = model::to_mujoco(m.space, ref.layout().loops[0].anchor2);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mm->eq_data[3 + k], anchor2[k], 1e-12);

  // Simulated from rest under gravity for 2 s (the bars reach 8 rad/s), the loop stays closed up to
  // MuJoCo's constraint softness (solref = 2 timesteps, solimp 0.9999: about 2e-4 m here; the
  // residual equals MuJoCo's own efc_pos).
  mjData* md = ref.mj_data();
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    mj_step(mm, md);
    if (n % 100 == 0) {
      ref.set(ref.qpos(), ref.qvel());
      st = ref.state();
      worst = std::max(worst, hinge_residual(m, loop, st));
    }
  }
  EXPECT_LT(worst, 5e-4);
  // Without the connect the same motion opens the loop.
  model::MjcfOptions o;
  o.drop_hinges = {"coupler_rocker"};
  MujocoReference open(four_bar(), o);
  EXPECT_EQ(open.mj_model()->neq, 0);
  open.set(ref.qpos0(), std::vector<double>(open.nv(), 0.0));
  for (int n = 0; n < 2000; ++n) mj_step(open.mj_model(), open.mj_data());
  open.set(open.qpos(), open.qvel());
  EXPECT_GT(hinge_residual(m, loop, open.state()), 1e-2);
}

TEST(MjcfExport, DofBoundsAndPassiveForcesBecomeJointAttributes) {
  MujocoReference ref(double_pendulum());
  const mjModel* mm = ref.mj_model();
  const int elbow = ref.joint_id(dof_index(ref.model(), "elbow"));
  EXPECT_TRUE(mm->jnt_limited[elbow]);
  EXPECT_NEAR(mm->jnt_range[2 * elbow], -2.5, 1e-15);  // phi = 2 asin(b')
  EXPECT_NEAR(mm->jnt_range[2 * elbow + 1], 2.0, 1e-15);
  EXPECT_EQ(mm->dof_damping[mm->jnt_dofadr[elbow]], 0.3);
  EXPECT_EQ(mm->jnt_stiffness[elbow], 2.0);
  EXPECT_EQ(mm->qpos_spring[mm->jnt_qposadr[elbow]], 0.2);
  EXPECT_EQ(mm->actuator_gear[0], -1.5);
  const int shoulder = ref.joint_id(dof_index(ref.model(), "shoulder"));
  EXPECT_FALSE(mm->jnt_limited[shoulder]);
  // The ball's isotropic damping is a ball joint's damping.
  MujocoReference chain(spatial_chain());
  const int ball = mj_name2id(chain.mj_model(), mjOBJ_JOINT, "h1.2");
  ASSERT_GE(ball, 0);
  EXPECT_EQ(chain.mj_model()->jnt_type[ball], mjJNT_BALL);
  EXPECT_EQ(chain.mj_model()->dof_damping[chain.mj_model()->jnt_dofadr[ball]], 0.05);
}

void expect_refused(const Model& m, const model::MjcfOptions& o, const std::string& words) {
  try {
    model::export_mjcf(m, o);
    ADD_FAILURE() << "exported, expected an error about: " << words;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(MjcfExport, ContactsBecomeSpheresOnTheFeetAndAGroundPlane) {
  const Model biped = model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/biped/biped.yaml");
  // Off (the default): no collision geometry at all.
  const std::string plain = model::export_mjcf(biped, {.drop_hinges = {"ball_r", "heel_r", "ball_l", "heel_l"}});
  EXPECT_EQ(plain.find("<contact>"), std::string::npos);
  EXPECT_EQ(plain.find("plane"), std::string::npos);
  model::MjcfOptions o;
  o.contacts = true;
  MujocoReference ref(biped, o);
  ASSERT_EQ(ref.layout().contacts.size(), 4u);
  const mjModel* mm = ref.mj_model();
  EXPECT_EQ(mm->npair, 4);
  EXPECT_EQ(mm->opt.cone, mjCONE_ELLIPTIC);
  // At qpos0 the biped stands: every sphere touches the plane, and sits at our contact point.
  const State st = ref.state();
  for (const model::MjcfContact& c : ref.layout().contacts) {
    const int g = mj_name2id(mm, mjOBJ_GEOM, c.geom.c_str());
    ASSERT_GE(g, 0) << c.geom;
    EXPECT_EQ(mm->pair_dim[&c - ref.layout().contacts.data()], 3);
    EXPECT_DOUBLE_EQ(mm->pair_solref[2 * (&c - ref.layout().contacts.data())], 2 * o.timestep);
    const mjtNum* x = ref.mj_data()->geom_xpos + 3 * g;
    const Vec3 centre = model::from_mujoco(biped.space, Vec3{x[0], x[1], x[2]});
    EXPECT_LT(ga::norm(centre - ga::apply(Displacement{st.R[c.body], st.X[c.body]}, c.point)), 1e-12) << c.geom;
    EXPECT_NEAR(ga::dot(c.normal, centre) - ref.layout().planes[c.plane].offset, 0.0, 1e-12) << c.geom;
    EXPECT_NEAR(st.s[biped.dofs[c.normal_dof].index_in_kind], 0.0, 1e-12);
  }
  mj_collision(mm, ref.mj_data());
  for (int i = 0; i < ref.mj_data()->ncon; ++i) EXPECT_NEAR(ref.mj_data()->contact[i].dist, 0.0, 1e-12);
  // A tangential slide that is not orthogonal to the normal is refused.
  Model skew = biped;
  for (model::Dof& d : skew.dofs)
    if (d.friction > 0.0 && skew.hinges[d.hinge].name == "heel_l") d.axis = {std::sqrt(0.5), std::sqrt(0.5), 0};
  expect_refused(skew, o, "contact hinge 'heel_l': slide");
}

TEST(MjcfExport, RefusesWhatItCannotExportWithAClearMessage) {
  model::MjcfOptions o;
  o.drop_hinges = {"nonexistent"};
  expect_refused(pendulum(false), o, "'nonexistent', which is not a hinge");
  expect_refused(foot(true), {}, "hinge 'heel' closes a loop but has translational dofs");
  Model m = pendulum(false);
  add_actuator(m, "tau", {{"phi", 1.0}});
  o.drop_hinges = {"phi"};
  expect_refused(m, o, "actuator 'tau' drives dof 'phi' of hinge 'phi', which is not a MuJoCo joint (it is dropped)");
  Model chain = spatial_chain();
  dof(chain, "h2.2.r1").upper = 0.5;
  expect_refused(chain, {}, "bounds on a ball dof");
  Model ballact = spatial_chain();
  add_actuator(ballact, "tau_ball", {{"h2.2.r2", 1.0}});
  expect_refused(ballact, {}, "drives ball dof 'h2.2.r2'");
  Model world = pendulum(false);
  world.bodies[1].name = "world";
  expect_refused(world, {}, "'world'");
  Model massless = pendulum(false);
  massless.bodies[1].mass = 0;
  expect_refused(massless, {}, "mass must be positive");
}

// ---- the example model files (src/dyadic/model/load_model.hpp) ------------------------------

std::map<std::string, model::MjcfOptions> example_options() {
  model::MjcfOptions feet_free;
  feet_free.drop_hinges = {"ball_r", "heel_r", "ball_l", "heel_l"};  // the 4 foot-ground hinges
  return {{"biped", feet_free}};
}

// The model files of examples/ (scenario files — examples/scenarios/, examples/*/cases/ — name
// their model with a top-level `model:` key, the report lists examples/*/report.yaml their
// benchmark with `benchmark:`; neither is a model).
bool is_scenario(const std::filesystem::path& p) {
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model:", 0) == 0 || line.rfind("benchmark:", 0) == 0) return true;
  return false;
}

std::vector<std::filesystem::path> example_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(DYADIC_EXAMPLES_DIR))
    if (e.path().extension() == ".yaml" && !is_scenario(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(MjcfExportExamples, EveryExampleExportsLoadsAndSatisfiesTheHingeConstraint) {
  const auto options = example_options();
  const auto files = example_files();
  ASSERT_GE(files.size(), 7u);
  std::uint64_t seed = 100;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Model m = model::load_model_file(f.string());
    const auto it = options.find(f.stem().string());
    MujocoReference ref(m, it == options.end() ? model::MjcfOptions{} : it->second);
    EXPECT_NEAR(ref.total_mass(), total_mass(m), 1e-12);
    std::vector<int> hinges = tree_hinges(ref);
    for (int a = 0; a < m.num_hinges(); ++a)  // the biped's dropped foot hinges: pin + 2 slides span the plane
      if (ref.layout().hinge_role[a] == model::MjcfHingeRole::dropped) hinges.push_back(a);
    check_kinematics(ref, hinges, 5, seed++);
  }
}

TEST(MjcfExportExamples, BipedFeetFree) {
  const Model m = model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/biped/biped.yaml");
  // Table 6.4: torso 47, thighs 2 x 9, shanks 2 x 5, feet 2 x 1.6, arm segments 4 x 2.35 kg.
  const double table_6_4 = 47.0 + 2 * 9.0 + 2 * 5.0 + 2 * 1.6 + 4 * 2.35;
  EXPECT_NEAR(table_6_4, 87.6, 1e-12);
  MujocoReference ref(m, example_options().at("biped"));
  EXPECT_NEAR(ref.total_mass(), table_6_4, 1e-12);
  const mjModel* mm = ref.mj_model();
  // A planar floating base at the torso (3 joints) and the 10 driven pins; 10 motors.
  EXPECT_EQ(ref.layout().bodies[0].body, 1);
  EXPECT_EQ(mm->njnt, 3 + 10);
  EXPECT_EQ(mm->nu, 10);
  EXPECT_EQ(mm->neq, 0);
  // Every leg and arm hinge runs from the outer body (alpha) to the inner one (beta): all reversed.
  for (const auto& b : ref.layout().bodies) {
    if (b.hinge >= 0) {
      EXPECT_TRUE(b.reversed) << m.hinges[b.hinge].name;
    }
  }
  // Table 6.6 limits: knees [-pi/72, pi], ankles [-pi/4, pi], elbows [-pi, 0], hips unlimited.
  const auto range = [&](const char* name) {
    const int j = mj_name2id(mm, mjOBJ_JOINT, name);
    EXPECT_GE(j, 0) << name;
    return std::pair{mm->jnt_limited[j] ? mm->jnt_range[2 * j] : -model::kInf,
                     mm->jnt_limited[j] ? mm->jnt_range[2 * j + 1] : model::kInf};
  };
  EXPECT_NEAR(range("knee_r").first, -kPi / 72, 1e-12);
  EXPECT_NEAR(range("knee_r").second, kPi, 1e-12);
  EXPECT_NEAR(range("ankle_l").first, -kPi / 4, 1e-12);
  EXPECT_NEAR(range("elbow_1").first, -kPi, 1e-12);
  EXPECT_NEAR(range("elbow_1").second, 0.0, 1e-12);
  EXPECT_EQ(range("hip_r").first, -model::kInf);
  // The reference pose: standing on the dropped foot hinges at s' = 0 (foot centres at the
  // ground's height), the torso centre above them by the vertical offsets of Table 6.5: ankle
  // 0.225, knee 0.225 + 0.225, hip 0.225 + 0.32.
  const double torso_height = 0.225 + (0.225 + 0.225) + (0.225 + 0.32);
  EXPECT_NEAR(mm->qpos0[1], torso_height, 1e-12);
  // With the feet hinges kept, the second contact of each foot would close a loop through slides.
  try {
    model::export_mjcf(m);
    ADD_FAILURE() << "the biped with its foot hinges exported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("closes a loop but has translational dofs"), std::string::npos) << e.what();
  }
}

TEST(MjcfExportExamples, CartPoleFileMatchesTheHandBuiltModel) {
  const Model file = model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cartpole.yaml");
  MujocoReference a(file), b(cart_pole());
  std::mt19937_64 rng(9);
  for (int n = 0; n < 5; ++n) {
    const std::vector<double> q = b.random_qpos(rng), v = b.random_qvel(rng);
    a.set(q, v);
    b.set(q, v);
    const std::vector<double> ua = a.dof_accelerations({3.0}), ub = b.dof_accelerations({3.0});
    for (std::size_t i = 0; i < ua.size(); ++i) EXPECT_NEAR(ua[i], ub[i], 1e-12);
  }
}

TEST(MjcfExportExamples, FourBarFileClosesItsStretchedReference) {
  // All bars in line at the reference: the closing solve must leave that singular start.
  MujocoReference ref(model::load_model_file(std::string(DYADIC_EXAMPLES_DIR) + "/four_bar.yaml"));
  ASSERT_EQ(ref.mj_model()->neq, 1);
  ref.set(ref.qpos0(), std::vector<double>(ref.nv(), 0.0));
  const State st = ref.state();
  for (int a = 0; a < ref.model().num_hinges(); ++a) EXPECT_LT(hinge_residual(ref.model(), a, st), 1e-12);
}

}  // namespace
