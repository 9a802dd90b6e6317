// Tests of the model file loader (src/dyadic/model/load_model.cpp, docs/model-format.md):
// the examples load with the thesis' counts, the compiled Model follows the index conventions
// of model.hpp, and every invalid input is a ModelError "FILE:LINE: FIELD: what is wrong".
#include "dyadic/model/load_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace dyadic::model {
namespace {

const std::string kExamples = DYADIC_EXAMPLES_DIR;
constexpr double kPi = std::numbers::pi;

/// The error message of loading `yaml` as file "t.yaml", or "(loaded)" if it loads.
std::string error_of(const std::string& yaml) {
  try {
    load_model_string(yaml, "t.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(loaded)";
}

/// Expects loading `yaml` to fail at `line` in `field` with a message containing `problem`.
#define EXPECT_MODEL_ERROR(yaml, line, field, problem)                                       \
  do {                                                                                        \
    const std::string what_ = error_of(yaml);                                                 \
    const std::string prefix_ = "t.yaml:" + std::to_string(line) + ": " + (field) + ": ";     \
    EXPECT_EQ(what_.substr(0, prefix_.size()), prefix_) << what_;                             \
    EXPECT_NE(what_.find(problem), std::string::npos) << "expected \"" << (problem) << "\" in\n" \
                                                      << what_;                               \
    EXPECT_EQ(what_.find('\n'), std::string::npos) << what_;                                  \
  } while (0)

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// A valid planar model; most error tests are a small edit of it. Line numbers:
//  1 name     3 body a       7 hinge h      11 link 1       14 actuator
const std::string kValid = R"(name: t
bodies:
  - {name: a, mass: 1, inertia: 0.1}
  - {name: b, mass: 2, inertia: 0.2}
hinges:
  - {name: h0, alpha: ground, beta: a, links: [{rotation: pin}]}
  - name: h
    alpha: a
    beta: b
    links:
      - offset: [0, -0.5]
        rotation: pin
        dof: {name: q, limits: [-1, 1]}
actuators:
  - {name: u, dof: q}
)";

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos == std::string::npos) return text;
  return text.substr(0, pos) + to + text.substr(pos + from.size());
}

/// kValid with the first occurrence of `from` replaced by `to`.
std::string edit(const std::string& from, const std::string& to) { return replaced(kValid, from, to); }

TEST(LoadModel, ValidBaseLoads) { EXPECT_EQ(error_of(kValid), "(loaded)"); }

// ---------------------------------------------------------------------------------------------
// The examples

TEST(LoadModelExamples, CartPole) {
  const Model m = load_model_file(kExamples + "/cartpole/cartpole.yaml");
  EXPECT_EQ(m.space, Space::planar);
  ASSERT_EQ(m.num_bodies(), 2);
  ASSERT_EQ(m.num_hinges(), 2);
  ASSERT_EQ(m.num_rotation_dofs, 1);
  ASSERT_EQ(m.num_translation_dofs(), 1);
  ASSERT_EQ(m.actuators.size(), 1u);
  EXPECT_EQ(m.num_link_spinors, 1);
  EXPECT_EQ(3 * m.num_bodies() + static_cast<int>(m.dofs.size()), 8);  // z_pos (6.8)
  EXPECT_EQ(m.gravity, (ga::Vec3{0, -9.81, 0}));
  // Table 6.1
  EXPECT_EQ(m.bodies[0].name, "ground");
  EXPECT_EQ(m.bodies[0].mass, 0.0);
  EXPECT_EQ(m.bodies[1].mass, 1.0);
  EXPECT_EQ(m.bodies[2].mass, 0.1);
  EXPECT_EQ(m.bodies[2].inertia.z, 0.0);
  // (6.1), (6.3): hinge 1 = {1 | s'_11 e1}, ground -> cart, s' in [-5, 5]
  const Hinge& h1 = m.hinges[0];
  EXPECT_EQ(h1.alpha, 0);
  EXPECT_EQ(h1.beta, 1);
  ASSERT_EQ(h1.links.size(), 1u);
  EXPECT_EQ(h1.links[0].rotation, RotationKind::fixed);
  ASSERT_EQ(h1.links[0].translation.size(), 1u);
  const Dof& x = m.dofs[h1.links[0].translation[0]];
  EXPECT_EQ(x.kind, DofKind::translation);
  EXPECT_EQ(x.axis, ga::unit(0));
  EXPECT_EQ(x.lower, -5.0);
  EXPECT_EQ(x.upper, 5.0);
  // (6.2): hinge 2 = {a'_22 + i b'_22 e3 | 0}{1 | 1 e1}, cart -> pole
  const Hinge& h2 = m.hinges[1];
  EXPECT_EQ(h2.alpha, 1);
  EXPECT_EQ(h2.beta, 2);
  ASSERT_EQ(h2.links.size(), 2u);
  EXPECT_EQ(h2.links[0].rotation, RotationKind::fixed);
  EXPECT_EQ(h2.links[0].offset, (ga::Vec3{1, 0, 0}));
  EXPECT_EQ(h2.links[1].rotation, RotationKind::pin);
  EXPECT_EQ(h2.links[1].offset, (ga::Vec3{0, 0, 0}));
  EXPECT_EQ(h2.links[1].spinor, 0);
  ASSERT_EQ(h2.links[1].rotation_dofs.size(), 1u);
  EXPECT_EQ(h2.links[1].rotation_dofs[0], 0);
  EXPECT_EQ(m.dofs[0].axis, ga::unit(2));
  EXPECT_EQ(m.dofs[0].lower, -kInf);
  // (6.4): u1 drives the slide
  ASSERT_EQ(m.actuators[0].drives.size(), 1u);
  EXPECT_EQ(m.actuators[0].drives[0].dof, h1.links[0].translation[0]);
  EXPECT_EQ(m.actuators[0].drives[0].coefficient, 1.0);
  EXPECT_EQ(m.actuators[0].lower, -20.0);
  EXPECT_EQ(m.actuators[0].upper, 20.0);
}

TEST(LoadModelExamples, Biped) {
  const Model m = load_model_file(kExamples + "/biped/biped.yaml");
  ASSERT_EQ(m.num_bodies(), 11);
  ASSERT_EQ(m.num_hinges(), 14);
  ASSERT_EQ(m.num_rotation_dofs, 14);
  ASSERT_EQ(m.num_translation_dofs(), 8);
  ASSERT_EQ(m.actuators.size(), 10u);
  EXPECT_EQ(m.num_link_spinors, 14);
  EXPECT_EQ(3 * m.num_bodies() + static_cast<int>(m.dofs.size()), 55);  // n_pos (App. G)
  // Table 6.4
  const double mass[] = {0, 47.0, 9.0, 5.0, 1.6, 9.0, 5.0, 1.6, 2.35, 2.35, 2.35, 2.35};
  const double inertia[] = {0, 2.25, 0.167, 0.09, 0.006, 0.167, 0.09, 0.006, 0.019, 0.019, 0.019, 0.019};
  for (int b = 1; b <= 11; ++b) {
    EXPECT_EQ(m.bodies[b].mass, mass[b]) << b;
    EXPECT_EQ(m.bodies[b].inertia.z, inertia[b]) << b;
  }
  // Structure (our reading of Fig. 6.26): alpha, beta of hinges 1..14
  const int alpha[] = {2, 3, 4, 0, 0, 5, 6, 7, 0, 0, 8, 9, 10, 11};
  const int beta[] = {1, 2, 3, 4, 4, 1, 5, 6, 7, 7, 1, 8, 1, 10};
  for (int a = 0; a < 14; ++a) {
    EXPECT_EQ(m.hinges[a].alpha, alpha[a]) << a;
    EXPECT_EQ(m.hinges[a].beta, beta[a]) << a;
    // (6.18): link 1 fixed, link 2 a pin about e3
    ASSERT_EQ(m.hinges[a].links.size(), 2u);
    EXPECT_EQ(m.hinges[a].links[0].rotation, RotationKind::fixed);
    EXPECT_EQ(m.hinges[a].links[1].rotation, RotationKind::pin);
    EXPECT_EQ(m.hinges[a].links[1].spinor, a);
    EXPECT_EQ(m.hinges[a].links[1].rotation_dofs, std::vector<int>{a});
    EXPECT_EQ(m.dofs[a].axis, ga::unit(2));
  }
  // Table 6.5: the hip (torso centre 0.32 above it, it 0.225 above the thigh centre) and the ball of the right foot
  EXPECT_EQ(m.hinges[0].links[0].offset, (ga::Vec3{0, 0.32, 0}));
  EXPECT_EQ(m.hinges[0].links[1].offset, (ga::Vec3{0, 0.225, 0}));
  EXPECT_EQ(m.hinges[2].links[1].offset, (ga::Vec3{-0.1, 0, 0}));
  EXPECT_EQ(m.hinges[3].links[0].offset, (ga::Vec3{-0.1, 0, 0}));
  EXPECT_EQ(m.hinges[4].links[0].offset, (ga::Vec3{0.1, 0, 0}));
  EXPECT_EQ(m.hinges[10].links[0].offset, (ga::Vec3{0, -0.18, 0}));
  EXPECT_EQ(m.hinges[11].links[1].offset, (ga::Vec3{0, 0.15, 0}));
  // Table 6.6 as sin(phi/2) bounds
  const auto sin_half = [](double phi) { return std::sin(0.5 * phi); };
  for (int a : {1, 6}) {  // knees
    EXPECT_DOUBLE_EQ(m.dofs[a].lower, sin_half(-kPi / 72));
    EXPECT_EQ(m.dofs[a].upper, 1.0);
  }
  for (int a : {2, 7}) {  // ankles
    EXPECT_DOUBLE_EQ(m.dofs[a].lower, sin_half(-kPi / 4));
    EXPECT_EQ(m.dofs[a].upper, 1.0);
  }
  for (int a : {11, 13}) {  // elbows
    EXPECT_EQ(m.dofs[a].lower, -1.0);
    EXPECT_EQ(m.dofs[a].upper, 0.0);
  }
  for (int a : {0, 5, 10, 12}) {  // hips, shoulders
    EXPECT_EQ(m.dofs[a].lower, -kInf);
    EXPECT_EQ(m.dofs[a].upper, kInf);
  }
  // Contacts of hinges 4, 5, 9, 10: tangential e1 with friction against normal e2 (surface 0)
  for (int a : {3, 4, 8, 9}) {
    const Link& l = m.hinges[a].links[1];
    ASSERT_EQ(l.translation.size(), 2u);
    const Dof& t = m.dofs[l.translation[0]];
    const Dof& n = m.dofs[l.translation[1]];
    EXPECT_EQ(t.axis, ga::unit(0));
    EXPECT_EQ(n.axis, ga::unit(1));
    EXPECT_EQ(t.friction, 0.5);
    EXPECT_EQ(t.friction_normal, l.translation[1]);
    EXPECT_FALSE(t.contact_normal);
    EXPECT_TRUE(n.contact_normal);
    EXPECT_EQ(n.lower, 0.0);
    EXPECT_EQ(n.upper, kInf);
    EXPECT_EQ(m.hinges[a].links[1].offset, (ga::Vec3{-0.1, 0, 0}));
  }
  // Table 6.7: u1..u3 -> hinges 1..3, u4..u6 -> 6..8, u7..u10 -> 11..14
  const int driven[] = {0, 1, 2, 5, 6, 7, 10, 11, 12, 13};
  for (int p = 0; p < 10; ++p) {
    EXPECT_EQ(m.actuators[p].name, "u" + std::to_string(p + 1));
    ASSERT_EQ(m.actuators[p].drives.size(), 1u);
    EXPECT_EQ(m.actuators[p].drives[0].dof, driven[p]);
  }
}

struct ExampleCounts {
  const char* file;
  int bodies, hinges, rotations, translations, actuators, spinors;
  Space space;
};

class LoadModelExampleCounts : public ::testing::TestWithParam<ExampleCounts> {};

TEST_P(LoadModelExampleCounts, Counts) {
  const ExampleCounts& c = GetParam();
  const Model m = load_model_file(kExamples + "/" + c.file);
  EXPECT_EQ(m.space, c.space);
  EXPECT_EQ(m.num_bodies(), c.bodies);
  EXPECT_EQ(m.num_hinges(), c.hinges);
  EXPECT_EQ(m.num_rotation_dofs, c.rotations);
  EXPECT_EQ(m.num_translation_dofs(), c.translations);
  EXPECT_EQ(static_cast<int>(m.actuators.size()), c.actuators);
  EXPECT_EQ(m.num_link_spinors, c.spinors);
  // Invariants of model.hpp on every example
  EXPECT_EQ(m.bodies[0].name, "ground");
  for (int i = 0; i < static_cast<int>(m.dofs.size()); ++i) {
    const Dof& d = m.dofs[i];
    const bool rot = i < m.num_rotation_dofs;
    EXPECT_EQ(d.kind, rot ? DofKind::rotation : DofKind::translation);
    EXPECT_EQ(d.index_in_kind, rot ? i : i - m.num_rotation_dofs);
    EXPECT_NEAR(ga::norm(d.axis), 1.0, 1e-15);
    const Link& l = m.hinges[d.hinge].links[d.link];
    const auto& list = rot ? l.rotation_dofs : l.translation;
    ASSERT_LT(d.k, static_cast<int>(list.size()));
    EXPECT_EQ(list[d.k], i);
  }
  for (const auto& b : m.bodies) EXPECT_TRUE(std::isfinite(b.mass));
}

INSTANTIATE_TEST_SUITE_P(
    All, LoadModelExampleCounts,
    ::testing::Values(ExampleCounts{"pendulum.yaml", 1, 1, 1, 0, 1, 1, Space::planar},
                      ExampleCounts{"double_pendulum.yaml", 2, 2, 2, 0, 2, 2, Space::planar},
                      ExampleCounts{"cartpole/cartpole.yaml", 2, 2, 1, 1, 1, 1, Space::planar},
                      ExampleCounts{"biped/biped.yaml", 11, 14, 14, 8, 10, 14, Space::planar},
                      ExampleCounts{"spatial_chain.yaml", 3, 3, 9, 0, 0, 3, Space::spatial},
                      ExampleCounts{"floating_body.yaml", 1, 1, 3, 3, 0, 1, Space::spatial},
                      ExampleCounts{"four_bar.yaml", 3, 4, 4, 0, 1, 4, Space::planar}),
    [](const auto& info) {
      std::string n = info.param.file;
      n = n.substr(n.rfind('/') + 1);
      n = n.substr(0, n.find('.'));
      return n;
    });

TEST(LoadModelExamples, PendulumInertiaAndGeometry) {
  const Model m = load_model_file(kExamples + "/pendulum.yaml");
  EXPECT_DOUBLE_EQ(m.bodies[1].inertia.z, 1.0 / 12.0);
  EXPECT_EQ(m.hinges[0].links[0].offset, (ga::Vec3{0, -0.5, 0}));
}

TEST(LoadModelExamples, FloatingBodyIsAFreeJoint) {
  const Model m = load_model_file(kExamples + "/floating_body.yaml");
  const Link& l = m.hinges[0].links[0];
  EXPECT_EQ(l.rotation, RotationKind::ball);
  EXPECT_EQ(l.rotation_dofs, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(l.translation, (std::vector<int>{3, 4, 5}));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(m.dofs[k].axis, ga::unit(k));
    EXPECT_EQ(m.dofs[3 + k].axis, ga::unit(k));
  }
  EXPECT_EQ(m.gravity, (ga::Vec3{0, 0, -9.81}));
}

// ---------------------------------------------------------------------------------------------
// Conventions of model.hpp

TEST(LoadModel, DofOrderIndicesSpinorsAndDefaultNames) {
  const Model m = load_model_string(R"(name: order
space: spatial
bodies:
  - {name: a, mass: 1, inertia: [1, 1, 1]}
  - {name: b, mass: 1, inertia: [1, 1, 1]}
hinges:
  - name: h1
    alpha: ground
    beta: a
    links:
      - slides: [{axis: [1, 0, 0]}, {axis: [0, 1, 0], name: sy}]
      - rotation: ball
      - offset: [1, 2, 3]
  - name: h2
    alpha: a
    beta: b
    links:
      - rotation: pin
        axis: [0, 2, 0]
        slides: [{axis: [0, 0, 3]}]
)");
  // rotations (h1 ball: 3, h2 pin: 1), then translations (h1: 2, h2: 1)
  ASSERT_EQ(m.dofs.size(), 7u);
  EXPECT_EQ(m.num_rotation_dofs, 4);
  const char* names[] = {"h1.2.r1", "h1.2.r2", "h1.2.r3", "h2.1.r1", "h1.1.t1", "sy", "h2.1.t1"};
  const int hinge[] = {0, 0, 0, 1, 0, 0, 1}, link[] = {1, 1, 1, 0, 0, 0, 0}, k[] = {0, 1, 2, 0, 0, 1, 0};
  const int in_kind[] = {0, 1, 2, 3, 0, 1, 2};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(m.dofs[i].name, names[i]) << i;
    EXPECT_EQ(m.dofs[i].hinge, hinge[i]) << i;
    EXPECT_EQ(m.dofs[i].link, link[i]) << i;
    EXPECT_EQ(m.dofs[i].k, k[i]) << i;
    EXPECT_EQ(m.dofs[i].index_in_kind, in_kind[i]) << i;
  }
  EXPECT_EQ(m.dofs[0].axis, ga::unit(0));
  EXPECT_EQ(m.dofs[2].axis, ga::unit(2));
  EXPECT_EQ(m.dofs[3].axis, ga::unit(1));  // normalized
  EXPECT_EQ(m.dofs[6].axis, ga::unit(2));  // normalized
  EXPECT_EQ(m.hinges[0].links[0].translation, (std::vector<int>{4, 5}));
  EXPECT_EQ(m.hinges[0].links[0].spinor, -1);
  EXPECT_EQ(m.hinges[0].links[1].rotation_dofs, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.hinges[0].links[1].spinor, 0);
  EXPECT_EQ(m.hinges[0].links[2].spinor, -1);
  EXPECT_EQ(m.hinges[0].links[2].offset, (ga::Vec3{1, 2, 3}));
  EXPECT_EQ(m.hinges[1].links[0].spinor, 1);
  EXPECT_EQ(m.hinges[1].links[0].rotation_dofs, (std::vector<int>{3}));
  EXPECT_EQ(m.hinges[1].links[0].translation, (std::vector<int>{6}));
  EXPECT_EQ(m.num_link_spinors, 2);
  EXPECT_EQ(m.gravity, (ga::Vec3{0, 0, -9.81}));
  const State s(m);
  EXPECT_EQ(s.link_spinor.size(), 2u);
  EXPECT_EQ(s.theta.size(), 4u);
  EXPECT_EQ(s.s.size(), 3u);
}

TEST(LoadModel, PropertiesDefaultsAndExpressions) {
  const Model m = load_model_string(R"(name: props
gravity: [1, -9]
bodies:
  - {name: a, mass: 2*3, inertia: [0.1, 0.2, 0.3]}
hinges:
  - name: h
    alpha: ground
    beta: a
    links:
      - axis: [0, 0, -1]
        angle: pi/2
      - rotation: pin
        axis: [0, 0, -2]
        dof:
          name: q
          limits: [-pi/2, ~]
          spring: {stiffness: 10, rest: pi/4}
          damping: 0.5
          coulomb: 0.25
      - slides:
          - {axis: [3, 4], name: n, contact: true}
          - {axis: [-4, 3], name: t, friction: 0.7, normal: n, limits: [~, 2]}
      - slides:
          - {axis: [0, 1], name: n2, contact: true, limits: [0.1, 0.2]}
          - {axis: [1, 0], name: t2, friction: 0, normal: 1}
actuators:
  - name: u
    drives: [{dof: q}, {dof: t, coefficient: -0.5}]
    limits: [-1, ~]
)");
  EXPECT_EQ(m.gravity, (ga::Vec3{1, -9, 0}));
  EXPECT_EQ(m.bodies[1].mass, 6.0);
  EXPECT_EQ(m.bodies[1].inertia, (ga::Vec3{0.1, 0.2, 0.3}));
  const auto& l = m.hinges[0].links;
  const ga::Spinor r = ga::from_axis_angle({0, 0, -1}, kPi / 2);
  EXPECT_EQ(l[0].fixed_rotation.a, r.a);
  EXPECT_EQ(l[0].fixed_rotation.b, r.b);
  const Dof& q = m.dofs[0];
  EXPECT_EQ(q.axis, (ga::Vec3{0, 0, -1}));
  EXPECT_DOUBLE_EQ(q.lower, -std::sqrt(0.5));
  EXPECT_EQ(q.upper, kInf);
  EXPECT_EQ(q.stiffness, 10.0);
  EXPECT_EQ(q.rest, kPi / 4);
  EXPECT_EQ(q.damping, 0.5);
  EXPECT_EQ(q.coulomb, 0.25);
  const Dof& n = m.dofs[1];
  const Dof& t = m.dofs[2];
  EXPECT_EQ(n.name, "n");
  EXPECT_NEAR(n.axis.x, 0.6, 1e-15);
  EXPECT_NEAR(n.axis.y, 0.8, 1e-15);
  EXPECT_TRUE(n.contact_normal);
  EXPECT_EQ(n.lower, 0.0);  // contact surface by default at 0
  EXPECT_EQ(n.upper, kInf);
  EXPECT_EQ(t.friction, 0.7);
  EXPECT_EQ(t.friction_normal, 1);
  EXPECT_EQ(t.lower, -kInf);
  EXPECT_EQ(t.upper, 2.0);
  EXPECT_EQ(m.dofs[3].lower, 0.1);
  EXPECT_EQ(m.dofs[3].upper, 0.2);
  EXPECT_EQ(m.dofs[4].friction_normal, 3);  // by slide number
  ASSERT_EQ(m.actuators[0].drives.size(), 2u);
  EXPECT_EQ(m.actuators[0].drives[1].dof, 2);
  EXPECT_EQ(m.actuators[0].drives[1].coefficient, -0.5);
  EXPECT_EQ(m.actuators[0].lower, -1.0);
  EXPECT_EQ(m.actuators[0].upper, kInf);
}

TEST(LoadModel, PinLimitsOfPlusMinusPiAreExact) {
  const Model m = load_model_string(edit("limits: [-1, 1]", "limits: [-pi, pi]"), "t.yaml");
  EXPECT_EQ(m.dofs[1].lower, -1.0);
  EXPECT_EQ(m.dofs[1].upper, 1.0);
}

TEST(LoadModel, ClosedChainAndParallelHingesAreAllowed) {
  EXPECT_EQ(error_of(edit("actuators:\n", "  - {name: h2, alpha: ground, beta: b, links: [{rotation: pin}]}\n"
                                           "  - {name: h3, alpha: ground, beta: b, links: [{}]}\nactuators:\n")),
            "(loaded)");
}

// ---------------------------------------------------------------------------------------------
// Errors: the file as a whole

TEST(LoadModelErrors, EmptyFile) {
  EXPECT_MODEL_ERROR("", 1, "model", "the file is empty");
  EXPECT_MODEL_ERROR("# only a comment\n\n", 1, "model", "the file is empty");
}

TEST(LoadModelErrors, YamlSyntaxError) {
  EXPECT_MODEL_ERROR("name: t\nbodies: [a, b]]\n", 2, "yaml", "illegal flow end");
  EXPECT_MODEL_ERROR("name: t\nbodies:\n  - {name: a}\n - b\n", 4, "yaml", "end of map not found");
  EXPECT_MODEL_ERROR("name: t\n  bodies: 1\n", 2, "yaml", "illegal map value");
}

TEST(LoadModelErrors, MoreThanOneDocument) {
  EXPECT_MODEL_ERROR(kValid + "---\nname: u\n", 17, "model", "one YAML document");
}

TEST(LoadModelErrors, RootIsNotAMap) {
  EXPECT_MODEL_ERROR("- a\n- b\n", 1, "model", "expected a model (keys: name,");
}

TEST(LoadModelErrors, MissingFile) {
  try {
    load_model_file(kExamples + "/no_such_model.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), kExamples + "/no_such_model.yaml:1: file: no such file");
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.field(), "file");
  }
}

TEST(LoadModelErrors, FileNameAndLineInMessageOfLoadModelFile) {
  const std::string path = ::testing::TempDir() + "/dyadic_load_model_test.yaml";
  {
    std::ofstream out(path);
    out << edit("mass: 2,", "mass: -2,");
  }
  try {
    load_model_file(path);
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":4: bodies[1].mass: the mass must be > 0, got -2");
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "bodies[1].mass");
    EXPECT_EQ(e.message(), "the mass must be > 0, got -2");
  }
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------------------------
// Errors: keys and types

TEST(LoadModelErrors, UnknownKeysAtEveryLevel) {
  EXPECT_MODEL_ERROR(edit("bodies:", "bodys:"), 2, "bodys", "unknown key (did you mean 'bodies'?)");
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mas: 1,"), 3, "bodies[0].mas", "unknown key (did you mean 'mass'?); a body has: name, mass, inertia");
  EXPECT_MODEL_ERROR(edit("    beta: b", "    beta: b\n    bta: b"), 10, "hinges[1].bta", "unknown key (did you mean 'beta'?)");
  EXPECT_MODEL_ERROR(edit("rotation: pin\n        dof", "rotaton: pin\n        dof"), 12, "hinges[1].links[0].rotaton",
                     "unknown key (did you mean 'rotation'?)");
  EXPECT_MODEL_ERROR(edit("{name: q,", "{nam: q,"), 13, "hinges[1].links[0].dof.nam", "unknown key (did you mean 'name'?)");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]}", "limits: [-1, 1], spring: {stifness: 1}}"), 13,
                     "hinges[1].links[0].dof.spring.stifness", "unknown key (did you mean 'stiffness'?)");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, dfo: q}"), 15, "actuators[0].dfo", "unknown key");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, drives: [{dof: q, coef: 2}]}"), 15,
                     "actuators[0].drives[0].coef", "unknown key (did you mean 'coefficient'?); a drive has: dof, coefficient");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "offset: [0, -0.5]\n        slides: [{axis: [1, 0], frction: 1}]"), 12,
                     "hinges[1].links[0].slides[0].frction", "unknown key (did you mean 'friction'?)");
}

TEST(LoadModelErrors, DuplicateKey) {
  EXPECT_MODEL_ERROR(edit("    beta: b", "    beta: b\n    beta: a"), 10, "hinges[1].beta", "duplicate key (first given at line 9)");
}

TEST(LoadModelErrors, MissingRequiredFields) {
  EXPECT_MODEL_ERROR(edit("name: t\n", ""), 1, "name", "required key is missing");
  EXPECT_MODEL_ERROR("name: t\nbodies: [{name: a, mass: 1, inertia: 1}]\n", 1, "hinges", "required key is missing");
  EXPECT_MODEL_ERROR(edit("mass: 2, ", ""), 4, "bodies[1].mass", "required key is missing");
  EXPECT_MODEL_ERROR(edit(", inertia: 0.2", ""), 4, "bodies[1].inertia", "required key is missing");
  EXPECT_MODEL_ERROR(edit("    alpha: a\n", ""), 7, "hinges[1].alpha", "required key is missing");
  EXPECT_MODEL_ERROR(edit("beta: a, links: [{rotation: pin}]", "beta: a"), 6, "hinges[0].links", "required key is missing");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{name: s}]"), 11, "hinges[1].links[0].slides[0].axis",
                     "required key is missing");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u}"), 15, "actuators[0].dof", "required key is missing (or give `drives`)");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]}", "spring: {rest: 1}}"), 13, "hinges[1].links[0].dof.spring.stiffness",
                     "required key is missing");
}

TEST(LoadModelErrors, KeyWithoutValue) {
  EXPECT_MODEL_ERROR(edit("name: t", "name:"), 1, "name", "no value given");
}

TEST(LoadModelErrors, WrongTypes) {
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mass: heavy,"), 3, "bodies[0].mass", "expected a number, got 'heavy'");
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mass: \"1\","), 3, "bodies[0].mass", "expected a number, got the string '1' (remove the quotes)");
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mass: [1],"), 3, "bodies[0].mass", "expected a number, got a list");
  EXPECT_MODEL_ERROR(edit("inertia: 0.1", "inertia: {I3: 0.1}"), 3, "bodies[0].inertia", "expected a number (I3) or [I1, I2, I3], got a map");
  EXPECT_MODEL_ERROR(edit("{name: a,", "{name: [a],"), 3, "bodies[0].name", "expected a string, got a list");
  EXPECT_MODEL_ERROR("name: t\nbodies: 3\nhinges: []\n", 2, "bodies", "expected a list, got a scalar");
  EXPECT_MODEL_ERROR(edit("      - offset: [0, -0.5]", "      - offset: [0, -0.5, 1, 2]"), 11, "hinges[1].links[0].offset",
                     "expected 2 or 3 components, got 4");
  EXPECT_MODEL_ERROR(edit("      - offset: [0, -0.5]", "      - offset: 3"), 11, "hinges[1].links[0].offset",
                     "expected a vector [x, y] or [x, y, z], got a scalar");
  EXPECT_MODEL_ERROR(edit("      - offset: [0, -0.5]", "      - offset: [0, 1 +]"), 11, "hinges[1].links[0].offset[1]",
                     "expected a number, got '1 +'");
  EXPECT_MODEL_ERROR(edit("rotation: pin\n        dof", "rotation: hinge\n        dof"), 12, "hinges[1].links[0].rotation",
                     "expected fixed, pin or ball, got 'hinge'");
  EXPECT_MODEL_ERROR(edit("name: t\n", "name: t\nspace: 3d\n"), 2, "space", "expected planar or spatial, got '3d'");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [0, 1], contact: yes}]"), 11,
                     "hinges[1].links[0].slides[0].contact", "expected true or false, got 'yes'");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: 1"), 13, "hinges[1].links[0].dof.limits", "expected [lower, upper], got a scalar");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: [1]"), 13, "hinges[1].links[0].dof.limits", "expected [lower, upper], got 1 value");
  EXPECT_MODEL_ERROR(edit("name: t\n", "name: t\nversion: 2\n"), 2, "version", "unsupported format version 2");
}

TEST(LoadModelErrors, BadNames) {
  EXPECT_MODEL_ERROR(edit("{name: a,", "{name: 'my body',"), 3, "bodies[0].name", "bad name 'my body'");
  EXPECT_MODEL_ERROR(edit("{name: a,", "{name: 1a,"), 3, "bodies[0].name", "names start with a letter or '_'");
  EXPECT_MODEL_ERROR(edit("{name: a,", "{name: '',"), 3, "bodies[0].name", "a name must not be empty");
  EXPECT_MODEL_ERROR(edit("{name: b,", "{name: ground,"), 4, "bodies[1].name", "'ground' is reserved");
}

// ---------------------------------------------------------------------------------------------
// Errors: numbers and physics

TEST(LoadModelErrors, NonFiniteNumbers) {
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mass: .nan,"), 3, "bodies[0].mass", "'.nan' is not a finite number");
  EXPECT_MODEL_ERROR(edit("inertia: 0.1", "inertia: .inf"), 3, "bodies[0].inertia", "'.inf' is not a finite number");
  EXPECT_MODEL_ERROR(edit("      - offset: [0, -0.5]", "      - offset: [0, -.Inf]"), 11, "hinges[1].links[0].offset[1]",
                     "'-.Inf' is not a finite number");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: [.NaN, 1]"), 13, "hinges[1].links[0].dof.limits[0]", "not a finite number");
  EXPECT_MODEL_ERROR(edit("name: t\n", "name: t\ngravity: [0, 1e999]\n"), 2, "gravity[1]", "'1e999' is out of the range of double");
  EXPECT_MODEL_ERROR(edit("mass: 2,", "mass: 1/0,"), 4, "bodies[1].mass", "'1/0' is not a finite number");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, dof: q, limits: [-inf, 1]}"), 15, "actuators[0].limits[0]",
                     "not a finite number");
}

TEST(LoadModelErrors, NonPositiveMass) {
  EXPECT_MODEL_ERROR(edit("mass: 1,", "mass: 0,"), 3, "bodies[0].mass", "the mass must be > 0, got 0");
  EXPECT_MODEL_ERROR(edit("mass: 2,", "mass: -2,"), 4, "bodies[1].mass", "the mass must be > 0, got -2");
}

TEST(LoadModelErrors, NegativeInertia) {
  EXPECT_MODEL_ERROR(edit("inertia: 0.1", "inertia: -0.1"), 3, "bodies[0].inertia", "a moment of inertia must be >= 0, got -0.1");
  EXPECT_MODEL_ERROR(edit("inertia: 0.1", "inertia: [1, -1, 1]"), 3, "bodies[0].inertia[1]", "a moment of inertia must be >= 0, got -1");
  EXPECT_MODEL_ERROR(edit("inertia: 0.1", "inertia: [1, 1]"), 3, "bodies[0].inertia", "expected [I1, I2, I3], got 2 values");
}

TEST(LoadModelErrors, SpatialInertia) {
  const std::string spatial = R"(name: s
space: spatial
bodies:
  - name: a
    mass: 1
    inertia: [1, 1, 3]
hinges:
  - {name: h, alpha: ground, beta: a, links: [{rotation: ball}]}
)";
  EXPECT_MODEL_ERROR(spatial, 6, "bodies[0].inertia", "triangle inequality: I3 = 3 > I1 + I2 = 2");
  EXPECT_MODEL_ERROR(replaced(spatial, "[1, 1, 3]", "[0.5, 2, 1]"), 6, "bodies[0].inertia",
                     "triangle inequality: I2 = 2 > I3 + I1 = 1.5");
  EXPECT_MODEL_ERROR(replaced(spatial, "[1, 1, 3]", "1"), 6, "bodies[0].inertia",
                     "a spatial body needs its three principal moments [I1, I2, I3]");
  // a thin disc: equality is allowed
  EXPECT_EQ(error_of(replaced(spatial, "[1, 1, 3]", "[1, 1, 2]")), "(loaded)");
}

TEST(LoadModelErrors, NonPlanarVectorsInPlanarModel) {
  EXPECT_MODEL_ERROR(edit("      - offset: [0, -0.5]", "      - offset: [0, -0.5, 0.1]"), 11, "hinges[1].links[0].offset[2]",
                     "a planar model lies in the e1-e2 plane: the e3 component must be 0, got 0.1");
  EXPECT_MODEL_ERROR(edit("name: t\n", "name: t\ngravity: [0, -9.81, 1]\n"), 2, "gravity[2]", "the e3 component must be 0");
}

// ---------------------------------------------------------------------------------------------
// Errors: structure

TEST(LoadModelErrors, UnknownBodyName) {
  EXPECT_MODEL_ERROR(edit("    alpha: a", "    alpha: aa"), 8, "hinges[1].alpha",
                     "unknown body 'aa' (did you mean 'a'?); the bodies are: ground, a, b");
  EXPECT_MODEL_ERROR(edit("    beta: b", "    beta: torso"), 9, "hinges[1].beta", "unknown body 'torso'");
}

TEST(LoadModelErrors, HingeToItself) {
  EXPECT_MODEL_ERROR(edit("    beta: b", "    beta: a"), 9, "hinges[1].beta", "the hinge connects body 'a' to itself (alpha == beta)");
  EXPECT_MODEL_ERROR(edit("beta: a, links", "beta: ground, links"), 6, "hinges[0].beta", "connects body 'ground' to itself");
}

TEST(LoadModelErrors, DisconnectedBody) {
  // b and c are joined to each other but not to the ground
  EXPECT_MODEL_ERROR(R"(name: t
bodies:
  - {name: a, mass: 1, inertia: 1}
  - {name: b, mass: 1, inertia: 1}
  - {name: c, mass: 1, inertia: 1}
hinges:
  - {name: h1, alpha: ground, beta: a, links: [{rotation: pin}]}
  - {name: h2, alpha: c, beta: b, links: [{rotation: pin}]}
)",
                     4, "bodies[1]", "body 'b' is not connected to the ground through hinges");
  EXPECT_MODEL_ERROR("name: t\nbodies:\n  - {name: a, mass: 1, inertia: 1}\nhinges: []\n", 3, "bodies[0]",
                     "body 'a' is not connected to the ground");
}

TEST(LoadModelErrors, EmptyLists) {
  EXPECT_MODEL_ERROR("name: t\nbodies: []\nhinges: []\n", 2, "bodies", "at least one body");
  EXPECT_MODEL_ERROR(edit("links: [{rotation: pin}]", "links: []"), 6, "hinges[0].links", "at least one link");
}

TEST(LoadModelErrors, BadDofCount) {
  EXPECT_MODEL_ERROR(edit("rotation: pin\n        dof: {name: q, limits: [-1, 1]}", "rotation: ball"), 12,
                     "hinges[1].links[0].rotation", "a ball has 3 rotational dofs, a planar model only rotates about e3");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0]}, {axis: [0, 1]}, {axis: [1, 1]}]"), 11,
                     "hinges[1].links[0].slides", "3 slides, but a link has at most 2 translational dofs in a planar model");
  EXPECT_MODEL_ERROR(R"(name: s
space: spatial
bodies: [{name: a, mass: 1, inertia: [1, 1, 1]}]
hinges:
  - name: h
    alpha: ground
    beta: a
    links:
      - slides: [{axis: [1, 0, 0]}, {axis: [0, 1, 0]}, {axis: [0, 0, 1]}, {axis: [1, 1, 1]}]
)",
                     9, "hinges[0].links[0].slides", "4 slides, but a link has at most 3 translational dofs");
  EXPECT_MODEL_ERROR(edit("rotation: pin\n        dof", "rotation: pin\n        axis: [1, 0, 0]\n        dof"), 13,
                     "hinges[1].links[0].axis", "a planar model rotates about e3 only: the axis must be [0, 0, 1] or [0, 0, -1]");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0, 0.5]}]"), 11, "hinges[1].links[0].slides[0].axis",
                     "a planar slide moves in the e1-e2 plane");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [0, 0]}]"), 11, "hinges[1].links[0].slides[0].axis",
                     "the axis is the zero vector");
  EXPECT_MODEL_ERROR(edit("rotation: pin\n        dof", "rotation: pin\n        axis: [0, 0, 0]\n        dof"), 13,
                     "hinges[1].links[0].axis", "the axis is the zero vector");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0]}, {axis: [-2, 0]}]"), 11,
                     "hinges[1].links[0].slides[1].axis", "parallel to the axis of slides[0]");
}

TEST(LoadModelErrors, SpatialDofs) {
  const std::string base = R"(name: s
space: spatial
bodies: [{name: a, mass: 1, inertia: [1, 1, 1]}]
hinges:
  - name: h
    alpha: ground
    beta: a
    links:
      - LINK
)";
  const auto with = [&](const std::string& link) { return replaced(base, "LINK", link); };
  EXPECT_MODEL_ERROR(with("{rotation: pin}"), 9, "hinges[0].links[0].axis", "required key is missing (a spatial pin needs an axis)");
  EXPECT_MODEL_ERROR(with("{rotation: ball, axis: [0, 0, 1]}"), 9, "hinges[0].links[0].axis", "not allowed on a ball link");
  EXPECT_MODEL_ERROR(with("{rotation: ball, dofs: [{}, {}]}"), 9, "hinges[0].links[0].dofs", "a ball has 3 dofs (about e1, e2, e3), got 2");
  EXPECT_MODEL_ERROR(with("{slides: [{axis: [1, 0, 0]}, {axis: [0, 1, 0]}, {axis: [1, 1, 0]}]}"), 9,
                     "hinges[0].links[0].slides[2].axis", "in the plane of the axes of slides[0] and slides[1]");
  EXPECT_MODEL_ERROR(with("{angle: 1}"), 9, "hinges[0].links[0].axis", "a spatial fixed rotation needs an axis");
  EXPECT_EQ(error_of(with("{rotation: ball, dofs: [{name: x}, {limits: [-1, 1]}, {damping: 1}]}")), "(loaded)");
}

TEST(LoadModelErrors, KeysOfTheWrongLinkKind) {
  EXPECT_MODEL_ERROR(edit("links: [{rotation: pin}]", "links: [{axis: [0, 0, 1]}]"), 6, "hinges[0].links[0].axis",
                     "a fixed link with an axis needs an angle");
  EXPECT_MODEL_ERROR(edit("        rotation: pin\n", ""), 12, "hinges[1].links[0].dof",
                     "not allowed on a fixed link: only a pin has `dof`");
  EXPECT_MODEL_ERROR(edit("        rotation: pin\n", "        rotation: pin\n        angle: 1\n"), 13, "hinges[1].links[0].angle",
                     "not allowed on a pin link");
  EXPECT_MODEL_ERROR(edit("links: [{rotation: pin}]", "links: [{rotation: pin, dofs: [{}]}]"), 6, "hinges[0].links[0].dofs",
                     "not allowed on a pin link: a pin has one dof: use `dof`");
}

TEST(LoadModelErrors, DuplicateNames) {
  EXPECT_MODEL_ERROR(edit("{name: b,", "{name: a,"), 4, "bodies[1].name", "duplicate body name 'a' (first used by bodies[0] at line 3)");
  EXPECT_MODEL_ERROR(edit("  - name: h\n", "  - name: h0\n"), 7, "hinges[1].name",
                     "duplicate hinge name 'h0' (first used by hinges[0] at line 6)");
  EXPECT_MODEL_ERROR(kValid + "  - {name: u, dof: q}\n", 16, "actuators[1].name",
                     "duplicate actuator name 'u' (first used by actuators[0] at line 15)");
  // two explicit dof names
  EXPECT_MODEL_ERROR(edit("links: [{rotation: pin}]", "links: [{rotation: pin, dof: {name: q}}]"), 13,
                     "hinges[1].links[0].dof.name", "duplicate dof name 'q' (also the name of the dof of hinges[0].links[0].dof at line 6)");
  // an explicit name equal to a default name
  EXPECT_MODEL_ERROR(edit("{name: q, limits", "{name: h0.1.r1, limits"), 13, "hinges[1].links[0].dof.name",
                     "duplicate dof name 'h0.1.r1'");
}

TEST(LoadModelErrors, ActuatorNamingAnUnknownDof) {
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, dof: qq}"), 15, "actuators[0].dof", "unknown dof 'qq' (did you mean 'q'?)");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, drives: [{dof: q}, {dof: knee}]}"), 15, "actuators[0].drives[1].dof",
                     "unknown dof 'knee'");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, dof: q, drives: [{dof: q}]}"), 15, "actuators[0].drives",
                     "give either `dof` or `drives`, not both");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, drives: [{dof: q, coefficient: 0}]}"), 15,
                     "actuators[0].drives[0].coefficient", "a drive with coefficient 0 drives nothing");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, drives: [{dof: q}, {dof: q}]}"), 15, "actuators[0].drives[1].dof",
                     "dof 'q' is driven twice by this actuator");
}

TEST(LoadModelErrors, LimitsLowerAboveUpper) {
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: [1, -1]"), 13, "hinges[1].links[0].dof.limits",
                     "lower limit 1 is above the upper limit -1");
  EXPECT_MODEL_ERROR(edit("{name: u, dof: q}", "{name: u, dof: q, limits: [20, -20]}"), 15, "actuators[0].limits",
                     "lower limit 20 is above the upper limit -20");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], limits: [5, -5]}]"), 11,
                     "hinges[1].links[0].slides[0].limits", "lower limit 5 is above the upper limit -5");
}

TEST(LoadModelErrors, PinLimitsBeyondPi) {
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: [-4, 1]"), 13, "hinges[1].links[0].dof.limits[0]",
                     "angle -4 is outside [-pi, pi] (rotation limits are angles phi in radians, stored as sin(phi/2))");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]", "limits: [0, 3.1416]"), 13, "hinges[1].links[0].dof.limits[1]",
                     "angle 3.1416 is outside [-pi, pi]");
}

TEST(LoadModelErrors, Friction) {
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], friction: 0.5}, {axis: [0, 1]}]"), 11,
                     "hinges[1].links[0].slides[0].friction", "friction without a normal dof");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], friction: 0.5, normal: q}]"), 11,
                     "hinges[1].links[0].slides[0].normal", "dof 'q' is not a contact normal (give it contact: true)");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], friction: 0.5, normal: 2}]"), 11,
                     "hinges[1].links[0].slides[0].normal", "slide '2' does not exist: this link has slides 1..1");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], friction: 0.5, normal: nn}]"), 11,
                     "hinges[1].links[0].slides[0].normal", "unknown dof 'nn'");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], name: s, friction: 0.5, normal: s}]"), 11,
                     "hinges[1].links[0].slides[0].normal", "a friction dof cannot be its own normal dof");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], normal: 1}]"), 11,
                     "hinges[1].links[0].slides[0].normal", "only a dof with friction names a normal dof");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], friction: -0.5}, {axis: [0, 1], contact: true}]"), 11,
                     "hinges[1].links[0].slides[0].friction", "must be >= 0, got -0.5");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], contact: true, friction: 0.5}]"), 11,
                     "hinges[1].links[0].slides[0].friction", "a contact normal dof cannot carry friction itself");
  EXPECT_MODEL_ERROR(edit("offset: [0, -0.5]", "slides: [{axis: [1, 0], contact: true, limits: [~, 1]}]"), 11,
                     "hinges[1].links[0].slides[0].limits", "a contact dof needs a lower limit: the contact surface");
}

TEST(LoadModelErrors, NegativePassiveCoefficients) {
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]}", "damping: -1}"), 13, "hinges[1].links[0].dof.damping", "must be >= 0, got -1");
  EXPECT_MODEL_ERROR(edit("limits: [-1, 1]}", "spring: {stiffness: -3}}"), 13, "hinges[1].links[0].dof.spring.stiffness",
                     "must be >= 0, got -3");
}

// ---------------------------------------------------------------------------------------------
// Never crash, never hang

TEST(LoadModelRobustness, HostileYaml) {
  const std::string cases[] = {
      "&a [*a]",                                   // a cyclic alias
      "name: &a [*a]\n",                           //
      std::string(100000, '['),                    // deep nesting
      std::string(5000, '{') + std::string(5000, '}'),
      "name: t\nbodies: *nope\n",                  // unknown alias
      "\xff\xfe\x00\x01",                          // binary
      std::string("name: t\0bodies: 1\n", 18),     // NUL byte
      "name: t\nbodies:\n  - {name: a, mass: " + std::string(100000, '(') + "1}\n",
      "? [1, 2]\n: 3\n",                           // complex key
      "name: t\nbodies: [{name: a, mass: 1, inertia: 1}]\nhinges: [{name: h, alpha: ground, beta: a, links: "
      "[{rotation: pin, dof: {limits: [0, 0]}}]}]\nactuators: [{name: u, dof: 1}]\n",
  };
  for (const auto& c : cases) {
    const std::string what = error_of(c);
    EXPECT_TRUE(starts_with(what, "t.yaml:")) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(LoadModelRobustness, MutatedExamplesLoadOrFailCleanly) {
  std::ifstream in(kExamples + "/biped/biped.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  ASSERT_FALSE(text.empty());
  std::mt19937 rng(12345);
  const std::string alphabet = " \n:-[]{},.~&*!'\"#0123456789eaz";
  int errors = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::string s = text;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: s.erase(pos, 1 + rng() % 8); break;
        case 2: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
        case 3: s.resize(pos); break;
      }
      if (s.empty()) s.push_back('x');
    }
    try {
      load_model_string(s, "m.yaml");
    } catch (const ModelError& e) {
      ++errors;
      const std::string what = e.what();
      ASSERT_TRUE(starts_with(what, "m.yaml:" + std::to_string(e.line()) + ": " + e.field() + ": ")) << what;
      ASSERT_GE(e.line(), 1) << what;
      ASSERT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_GT(errors, 500);
}

}  // namespace
}  // namespace dyadic::model
