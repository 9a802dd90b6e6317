// Link-chain recursions (5.4)-(5.10) against the direct composition of rigid displacements
// (3.5), (3.31); consistent states from the spanning tree satisfy the positional and velocity
// constraints of the tree hinges exactly.
#include <gtest/gtest.h>

#include "dyadic/ga/displacement.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/task.hpp"
#include "mechanics_support.hpp"

namespace dyadic::mechanics {
namespace {

TEST(Kinematics, RecursionEqualsTheCompositionOfTheLinks) {
  std::mt19937_64 rng(21);
  for (const auto& [name, m] : testing::example_models()) {
    Kinematics kin(m);
    for (int trial = 0; trial < 5; ++trial) {
      const model::State s = testing::random_state(m, rng);
      kin.update(m, s);
      for (int a = 0; a < m.num_hinges(); ++a) {
        const model::Hinge& h = m.hinges[a];
        // {R_alpha|X_alpha}{S'_an|s'_an}...{S'_a1|s'_a1} (3.5), (3.31)
        ga::Displacement d{s.R[h.alpha], s.X[h.alpha]};
        for (int j = static_cast<int>(h.links.size()) - 1; j >= 0; --j) {
          const model::Link& link = h.links[j];
          ga::Vec3 t = link.offset;
          for (int dof : link.translation) t += s.s[m.dofs[dof].index_in_kind] * m.dofs[dof].axis;
          const ga::Spinor S = link.spinor >= 0 ? s.link_spinor[link.spinor] : link.fixed_rotation;
          d = d * ga::Displacement{S, t};
          EXPECT_TRUE(ga::same_rotation(d.r, kin.frame(a, j).S, 1e-13)) << name << " hinge " << a << " link " << j;
          EXPECT_LT(ga::norm(d.a - kin.frame(a, j).s), 1e-13) << name << " hinge " << a << " link " << j;
        }
      }
    }
  }
}

// update_hinge(a) is update restricted to hinge a: the same frames, axes and arms bit for bit
// (complete_state relies on it, one hinge per step of the tree).
TEST(Kinematics, OneHingesUpdateEqualsTheFullUpdateOnThatHinge) {
  std::mt19937_64 rng(23);
  for (const auto& [name, m] : testing::example_models()) {
    Kinematics full(m), one(m);
    for (int trial = 0; trial < 3; ++trial) {
      const model::State s = testing::random_state(m, rng);
      full.update(m, s);
      for (int a = 0; a < m.num_hinges(); ++a) {
        one.update_hinge(m, s, a);
        const model::Hinge& h = m.hinges[a];
        for (int j = 0; j <= static_cast<int>(h.links.size()); ++j) {
          const LinkFrame &f = full.frame(a, j), &o = one.frame(a, j);
          EXPECT_TRUE(f.S.a == o.S.a && f.S.b == o.S.b && f.s == o.s && f.theta == o.theta && f.g == o.g && f.h == o.h)
              << name << " hinge " << a << " frame " << j;
        }
        for (const model::Link& link : h.links) {
          for (int d : link.rotation_dofs) EXPECT_TRUE(full.axis(d) == one.axis(d) && full.arm(d) == one.arm(d)) << name << " dof " << d;
          for (int d : link.translation) EXPECT_TRUE(full.axis(d) == one.axis(d)) << name << " dof " << d;
        }
      }
    }
  }
}

// Residuals of the tree hinges vanish; for the biped, the foot-ground hinges are left out and the
// torso is given, so every other hinge is entered at beta (the reversed path).
TEST(Kinematics, CompletedStatesSatisfyTheTreeConstraints) {
  std::mt19937_64 rng(22);
  for (const auto& [name, m] : testing::example_models()) {
    std::vector<char> skip(m.hinges.size(), 0);
    std::vector<int> given;
    bool any_reversed = false;
    for (int a = 0; a < m.num_hinges(); ++a)
      if (m.hinges[a].alpha == 0 && name == "biped/biped.yaml") skip[a] = 1;
    if (name == "biped/biped.yaml") given.push_back(1);
    std::vector<TreeHinge> tree = spanning_tree(m, skip, given);
    for (const TreeHinge& t : tree) any_reversed = any_reversed || t.reversed;
    if (name == "biped/biped.yaml") { EXPECT_TRUE(any_reversed); }
    std::vector<char> in_tree(m.hinges.size(), 0);
    for (const TreeHinge& t : tree) in_tree[t.hinge] = 1;
    const Task pos(m, TaskKind::position), vel(m, TaskKind::velocity);
    Kinematics kin(m);
    for (int trial = 0; trial < 5; ++trial) {
      model::State s = testing::random_state(m, rng);
      complete_state(m, tree, s, kin);
      kin.update(m, s);
      std::vector<double> a(pos.pattern().nnz()), b(pos.m(), 0.0), av(vel.pattern().nnz()), bv(vel.m(), 0.0);
      pos.fill(s, kin, a, b);
      vel.fill(s, kin, av, bv);
      const auto rv = testing::residual(vel, av, bv, testing::as_z(m, vel, testing::velocities(m, s)));
      const Layout& L = pos.layout();
      for (int h = 0; h < m.num_hinges(); ++h) {
        if (!in_tree[h]) continue;
        for (int c = 0; c < L.ns; ++c) EXPECT_LT(std::abs(b[h * L.ns + c]), 1e-13) << name << " hinge " << h;
        for (int c = 0; c < L.nt; ++c) EXPECT_LT(std::abs(b[m.num_hinges() * L.ns + h * L.nt + c]), 1e-13) << name;
        for (int c = 0; c < L.nr; ++c) EXPECT_LT(std::abs(rv[h * L.nr + c]), 1e-13) << name << " hinge " << h;
        for (int c = 0; c < L.nt; ++c) EXPECT_LT(std::abs(rv[m.num_hinges() * L.nr + h * L.nt + c]), 1e-12) << name;
      }
    }
  }
}

}  // namespace
}  // namespace dyadic::mechanics
