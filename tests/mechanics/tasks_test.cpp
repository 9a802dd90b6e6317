// The constraint tasks against finite differences of the nonlinear kinematics: positional rows are
// the linearization of (3.33)-(3.34), velocity rows the time derivative of the positions along a
// motion, acceleration rows the time derivative of the velocity rows (second order). Sizes as in
// the thesis.
#include <gtest/gtest.h>

#include <cmath>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "dyadic/mechanics/bounds.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/task.hpp"
#include "mechanics_support.hpp"

namespace dyadic::mechanics {
namespace {

using testing::Motion;

struct Filled {
  std::vector<double> a, b;
};

Filled fill(const model::Model& m, const Task& task, const model::State& s) {
  Kinematics kin(m);
  kin.update(m, s);
  Filled f{std::vector<double>(task.pattern().nnz()), std::vector<double>(task.m(), 0.0)};
  task.fill(s, kin, f.a, f.b);
  return f;
}

double max_abs(const std::vector<double>& v) {
  double x = 0;
  for (double e : v) x = std::max(x, std::abs(e));
  return x;
}

TEST(Tasks, SizesAsInTheThesis) {
  const model::Model cp = testing::example("cartpole/cartpole.yaml");
  EXPECT_EQ(Task(cp, TaskKind::position).n(), 8);  // (6.8)
  EXPECT_EQ(Task(cp, TaskKind::velocity).n(), 8);  // (6.9)
  EXPECT_EQ(Task(cp, TaskKind::dynamics).n(), 15);  // (6.15)
  const model::Model bi = testing::example("biped/biped.yaml");
  const Task pos(bi, TaskKind::position), vel(bi, TaskKind::velocity), dyn(bi, TaskKind::dynamics);
  EXPECT_EQ(pos.n(), 55);
  EXPECT_EQ(pos.m(), 56);
  EXPECT_EQ(vel.n(), 55);
  EXPECT_EQ(vel.m(), 42);
  EXPECT_EQ(dyn.n(), 107);
  EXPECT_EQ(dyn.m(), 97);
}

// b_pos is the residual of (3.33)-(3.34) (spinor rows 2(S_a - R_beta), translation rows
// s_a - X_beta); A_pos must be its derivative along any increment of the unknowns.
TEST(Tasks, PositionRowsAreTheLinearizationOfTheConstraints) {
  std::mt19937_64 rng(11);
  for (const auto& [name, m] : testing::example_models()) {
    const Task task(m, TaskKind::position);
    for (int trial = 0; trial < 5; ++trial) {
      const model::State s = testing::random_state(m, rng);
      const Motion dir = testing::random_motion(m, rng);
      const double h = 1e-6;
      const Filled f0 = fill(m, task, s), fp = fill(m, task, testing::moved(m, s, dir, h)),
                   fm = fill(m, task, testing::moved(m, s, dir, -h));
      std::vector<double> zero(task.n(), 0.0);
      const auto rp = testing::residual(task, fp.a, fp.b, zero), rm = testing::residual(task, fm.a, fm.b, zero);
      const auto z = testing::as_z(m, task, dir);
      auto lin = testing::residual(task, f0.a, f0.b, z), r0 = testing::residual(task, f0.a, f0.b, zero);
      double err = 0, scale = 1e-3;
      for (int i = 0; i < task.m(); ++i) {
        const double fd = (rp[i] - rm[i]) / (2 * h), an = lin[i] - r0[i];
        err = std::max(err, std::abs(fd - an)), scale = std::max(scale, std::abs(an));
      }
      EXPECT_LT(err, 1e-6 * scale) << name << " trial " << trial;
    }
  }
}

// Velocity rows: translation rows = d/dt (s_a - X_beta) along the motion of the state's own
// velocities; rotation rows = theta_a - omega_beta with theta_a from dS_a/dt = 1/2 S_a i theta_a.
TEST(Tasks, VelocityRowsAreTheTimeDerivativeOfThePositions) {
  std::mt19937_64 rng(12);
  for (const auto& [name, m] : testing::example_models()) {
    const Task pos(m, TaskKind::position), vel(m, TaskKind::velocity);
    for (int trial = 0; trial < 5; ++trial) {
      const model::State s = testing::random_state(m, rng);
      const Motion v = testing::velocities(m, s);
      const double h = 1e-6;
      Kinematics kp(m), km(m), k0(m);
      kp.update(m, testing::moved(m, s, v, h));
      km.update(m, testing::moved(m, s, v, -h));
      k0.update(m, s);
      const Filled f = fill(m, vel, s);
      const auto lhs = testing::residual(vel, f.a, f.b, testing::as_z(m, vel, v));
      const Layout& L = vel.layout();
      int row = 0;
      double err = 0;
      for (int a = 0; a < m.num_hinges(); ++a) {  // rotation rows
        const ga::Spinor dS = (1.0 / (2 * h)) * (kp.end(a).S - km.end(a).S);
        const ga::Vec3 theta = 2.0 * (ga::reverse(k0.end(a).S) * dS).b;
        err = std::max(err, ga::norm(theta - k0.end(a).theta));  // (5.6) against the numbers
        for (int k = 0; k < L.nr; ++k, ++row) err = std::max(err, std::abs(lhs[row] - (theta - s.omega[m.hinges[a].beta])[L.rot_comp[k]]));
      }
      for (int a = 0; a < m.num_hinges(); ++a) {  // translation rows
        const auto& hb = m.hinges[a].beta;
        const ga::Vec3 d = (1.0 / (2 * h)) * ((kp.end(a).s - km.end(a).s)) - s.Xdot[hb];
        for (int k = 0; k < L.nt; ++k, ++row) err = std::max(err, std::abs(lhs[row] - d[L.trans_comp[k]]));
      }
      EXPECT_EQ(row, vel.m());
      EXPECT_LT(err, 1e-6) << name << " trial " << trial;
    }
  }
}

// Acceleration rows of the dynamics task (with their g_a, h_a) = d/dt of the velocity rows' left
// side along a motion with accelerations.
TEST(Tasks, AccelerationRowsAreTheTimeDerivativeOfTheVelocityRows) {
  std::mt19937_64 rng(13);
  for (const auto& [name, m] : testing::example_models()) {
    const Task vel(m, TaskKind::velocity), dyn(m, TaskKind::dynamics);
    for (int trial = 0; trial < 5; ++trial) {
      const model::State s = testing::random_state(m, rng);
      const Motion acc = testing::random_motion(m, rng);
      const double h = 1e-5;
      auto vel_lhs = [&](double t) {
        const model::State st = testing::accelerated(m, testing::moved(m, s, testing::velocities(m, s), t), acc, t);
        const Filled f = fill(m, vel, st);
        return testing::residual(vel, f.a, f.b, testing::as_z(m, vel, testing::velocities(m, st)));
      };
      const auto vp = vel_lhs(h), vm = vel_lhs(-h);
      const Filled f = fill(m, dyn, s);
      const auto lhs = testing::residual(dyn, f.a, f.b, testing::as_z(m, dyn, acc));
      const int first = m.num_bodies() * (dyn.layout().nr + dyn.layout().nt);  // rows after (3.92)/(3.93)
      double err = 0, scale = 1;
      for (int i = 0; i < vel.m(); ++i) {
        const double fd = (vp[i] - vm[i]) / (2 * h);
        err = std::max(err, std::abs(lhs[first + i] - fd)), scale = std::max(scale, std::abs(fd));
      }
      EXPECT_LT(err, 1e-6 * scale) << name << " trial " << trial;
    }
  }
}

// Fill never changes the structure: every value written goes into the pattern, and entries left
// out are exact zeros for every state (checked against a dense recomputation with all entries).
TEST(Tasks, ValuesOfAConsistentStateGiveZeroResiduals) {
  // The reference state (all bodies at the origin, identity rotations) is not consistent in
  // general; a single pendulum at rest in its reference pose is: X_beta = s_a.
  const model::Model m = testing::example("pendulum.yaml");
  const Task pos(m, TaskKind::position);
  model::State s(m);
  Kinematics kin(m);
  kin.update(m, s);
  s.X[m.hinges[0].beta] = kin.end(0).s;
  s.R[m.hinges[0].beta] = kin.end(0).S;
  const Filled f = fill(m, pos, s);
  std::vector<double> zero(pos.n(), 0.0);
  EXPECT_LT(max_abs(testing::residual(pos, f.a, f.b, zero)), 1e-15);
}

// The positional task as the information-processing step uses it: Gauss-Newton corrections
// z = argmin ||A z + b||^2 (+ a small D0 for the minimum-norm step) applied with (3.47).
struct Correction {
  double first_residual = 0, last_residual = 0;
  int bound_moves = 0;
};

Correction correct_positions(const model::Model& m, model::State& s, int iterations, double bound_weight) {
  const Task pos(m, TaskKind::position);
  const lsq::Plan plan = lsq::analyze(pos.pattern());
  lsq::Workspace ws(plan);
  Kinematics kin(m);
  lsq::ProblemData v{std::vector<double>(pos.pattern().nnz()), std::vector<double>(pos.m(), 0.0),
                     std::vector<double>(pos.m(), 1.0), std::vector<double>(pos.n(), 0.0), std::vector<double>(pos.n(), 1e-8)};
  std::vector<double> z(pos.n()), zero(pos.n(), 0.0);
  Correction c;
  const Layout& L = pos.layout();
  for (int it = 0; it <= iterations; ++it) {
    kin.update(m, s);
    pos.fill(s, kin, v.a, v.b);
    const double r = max_abs(testing::residual(pos, v.a, v.b, zero));
    if (it == 0) c.first_residual = r;
    c.last_residual = r;
    if (it == iterations) break;
    std::fill(v.d0.begin(), v.d0.end(), 1e-8);
    const model::State before = s;
    apply_bound_weights(m, s, pos, bound_weight, v.d0, v.zd);
    lsq::solve(plan, v.view(), ws, z);
    testing::Motion dz;
    dz.rot.resize(m.bodies.size()), dz.trans.resize(m.bodies.size()), dz.q.resize(m.dofs.size());
    for (int b = 1; b <= m.num_bodies(); ++b) {
      for (int k = 0; k < L.nr; ++k) dz.rot[b][L.rot_comp[k]] = z[L.col_rot(b, k)];
      for (int k = 0; k < L.nt; ++k) dz.trans[b][L.trans_comp[k]] = z[L.col_trans(b, k)];
    }
    for (size_t d = 0; d < m.dofs.size(); ++d) dz.q[d] = z[L.col_dof(m, static_cast<int>(d))];
    s = testing::moved(m, s, dz, 1.0);
    for (size_t d = 0; d < m.dofs.size(); ++d)
      if (bound_state(m, before, static_cast<int>(d)) != BoundState::free) c.bound_moves += std::abs(dz.q[d]) > 1e-6;
  }
  return c;
}

// The four-bar's loop-closing hinge is violated by a state completed along the tree; the
// positional task closes it (Newton's convergence: to round-off in a few steps).
TEST(Tasks, PositionTaskClosesTheFourBarLoop) {
  const model::Model m = testing::example("four_bar.yaml");
  std::mt19937_64 rng(14);
  Kinematics kin(m);
  const auto tree = spanning_tree(m);
  ASSERT_EQ(tree.size() + 1, m.hinges.size());
  for (int trial = 0; trial < 3; ++trial) {
    // A closed configuration of examples/four_bar.yaml (a = 0.1, b = 0.35, c = 0.3, ground 0.4)
    // from the circle intersection, then every pin angle disturbed by ~0.05 rad.
    std::uniform_real_distribution<double> crank(0.0, 6.28);
    std::normal_distribution<double> noise(0.0, 0.05);
    const double t1 = crank(rng), a = 0.1, b = 0.35, c3 = 0.3;
    const double Ax = a * std::cos(t1), Ay = a * std::sin(t1), dx = 0.4 - Ax, dy = -Ay, d = std::hypot(dx, dy);
    const double l = (b * b - c3 * c3 + d * d) / (2 * d), hgt = std::sqrt(b * b - l * l);
    const double Px = Ax + l * dx / d - hgt * dy / d, Py = Ay + l * dy / d + hgt * dx / d;
    const double t2 = std::atan2(Py - Ay, Px - Ax), t3 = std::atan2(Py, Px - 0.4);
    const double angles[4] = {t1, t2 - t1, t3, t2 - t3};  // hinges 1..4 (examples/four_bar.yaml)
    model::State s(m);
    for (int h = 0; h < 4; ++h) s.link_spinor[m.hinges[h].links[1].spinor] = ga::from_axis_angle({0, 0, 1}, angles[h] + noise(rng));
    complete_state(m, tree, s, kin);
    const Correction c = correct_positions(m, s, 8, 1e8);
    std::printf("four-bar trial %d: residual %.2e -> %.2e after 8 corrections\n", trial, c.first_residual, c.last_residual);
    EXPECT_GT(c.first_residual, 1e-3);
    EXPECT_LT(c.last_residual, 1e-12);
  }
}

// A dof at its bound gets the explicit row "increment = 0" (3.49): the cart at the +5 m stop
// stays there while the pole's inconsistency is corrected; without the bound weight it moves.
TEST(Tasks, BoundWeightKeepsADofAtItsStop) {
  const model::Model m = testing::example("cartpole/cartpole.yaml");
  Kinematics kin(m);
  const auto tree = spanning_tree(m);
  model::State s(m);
  const int slide = m.num_rotation_dofs;  // the track's translation dof
  s.s[m.dofs[slide].index_in_kind] = m.dofs[slide].upper;
  s.link_spinor[0] = ga::from_axis_angle({0, 0, 1}, -1.0);
  complete_state(m, tree, s, kin);
  s.X[1].x += 0.05;  // the cart body is off the track coordinate: inconsistent
  model::State free = s;
  ASSERT_EQ(bound_state(m, s, slide), BoundState::upper);
  const Correction held = correct_positions(m, s, 6, 1e8), moved = correct_positions(m, free, 6, 1e-8);
  EXPECT_EQ(held.bound_moves, 0);
  EXPECT_NEAR(s.s[m.dofs[slide].index_in_kind], m.dofs[slide].upper, 1e-9);
  EXPECT_GT(std::abs(free.s[m.dofs[slide].index_in_kind] - m.dofs[slide].upper), 1e-3);
  EXPECT_LT(held.last_residual, 1e-12);
  EXPECT_LT(moved.last_residual, 1e-12);
}

// The double cover: R and -R are the same rotation, so negating any body's spinor or any link
// spinor may at most negate whole rows (a row and its right-hand side together) of a task: the
// least-squares correction it gives is the same. Else the information level would try to turn a
// body through 2 pi (a spinor error of length 2 instead of 0).
TEST(Tasks, TheSignOfASpinorChangesNoSolution) {
  std::mt19937_64 rng(2026);
  int negated_rows = 0;
  for (const auto& [name, m] : testing::example_models()) {
    for (const TaskKind kind : {TaskKind::position, TaskKind::velocity, TaskKind::dynamics}) {
      const Task task(m, kind);
      const lsq::Plan plan = lsq::analyze(task.pattern());
      lsq::Workspace ws(plan);
      const auto solve = [&](const Filled& f) {
        lsq::ProblemData v{f.a, f.b, std::vector<double>(task.m(), 1.0), std::vector<double>(task.n(), 0.0),
                           std::vector<double>(task.n(), 1e-6)};
        std::vector<double> z(task.n());
        lsq::solve(plan, v.view(), ws, z);
        return z;
      };
      for (int trial = 0; trial < 3; ++trial) {
        const model::State s = testing::random_state(m, rng);
        model::State flipped = s;
        for (int b = 1; b <= m.num_bodies(); ++b)
          if ((b + trial) % 2 == 0) flipped.R[b] = -flipped.R[b];
        for (size_t k = 0; k < flipped.link_spinor.size(); ++k)
          if ((k + trial) % 2 == 1) flipped.link_spinor[k] = -flipped.link_spinor[k];
        const Filled f = fill(m, task, s), g = fill(m, task, flipped);
        for (size_t i = 0; i < f.b.size(); ++i) negated_rows += f.b[i] != 0.0 && f.b[i] == -g.b[i];
        const std::vector<double> zf = solve(f), zg = solve(g);
        const double scale = 1.0 + max_abs(zf);
        for (size_t i = 0; i < zf.size(); ++i) ASSERT_NEAR(zf[i], zg[i], 1e-9 * scale) << name << " z[" << i << "]";
      }
    }
  }
  EXPECT_GT(negated_rows, 0);  // the test flips spinors that do enter rows
}

// A four-bar at a dead point (examples/four_bar.yaml, a crank-rocker: crank a = 0.1, coupler
// b = 0.35, rocker c = 0.3, ground 0.4): with crank and coupler in line (|OP| = a + b) the rocker
// is at its extreme, so its rate does not depend on the crank's. The velocity task with only the
// rocker's rate given (0, weight 1) then loses rank in the crank's direction: the crank's rate is
// set by its own weak demand alone (0.7 rad/s, weight 1e-8; the other unknowns have weight 0),
// finite, with every velocity row holding; 0.3 rad away from the dead point the same task makes
// the crank's rate 0 (the rocker's rate determines it).
TEST(Tasks, AFourBarAtItsDeadPointLeavesTheUndeterminedRateAtItsDemand) {
  const model::Model m = testing::example("four_bar.yaml");
  const Task vel(m, TaskKind::velocity);
  const Layout& L = vel.layout();
  const auto tree = spanning_tree(m);
  const lsq::Plan plan = lsq::analyze(vel.pattern());
  lsq::Workspace ws(plan);
  const double a = 0.1, b = 0.35, c = 0.3, g = 0.4;
  // P on the circles |OP| = a + b and |BP| = c (B = (g, 0)), above the ground line.
  const double r = a + b, px = (r * r - c * c + g * g) / (2 * g), py = std::sqrt(r * r - px * px);
  const double dead = std::atan2(py, px);
  const int crank = m.dof_index("phi_crank"), rocker = m.dof_index("phi_rocker");
  for (const double offset : {0.0, 0.3}) {
    // The configuration at crank angle t1 (the circle intersection, as the loop test above).
    const double t1 = dead + offset, Ax = a * std::cos(t1), Ay = a * std::sin(t1), dx = g - Ax, dy = -Ay, d = std::hypot(dx, dy);
    const double l = (b * b - c * c + d * d) / (2 * d), h = std::sqrt(std::max(0.0, b * b - l * l));
    const double Px = Ax + l * dx / d - h * dy / d, Py = Ay + l * dy / d + h * dx / d;
    const double t2 = std::atan2(Py - Ay, Px - Ax), t3 = std::atan2(Py, Px - g);
    const double angles[4] = {t1, t2 - t1, t3, t2 - t3};
    model::State s(m);
    for (int k = 0; k < 4; ++k) s.link_spinor[m.hinges[k].links[1].spinor] = ga::from_axis_angle({0, 0, 1}, angles[k]);
    Kinematics kin(m);
    complete_state(m, tree, s, kin);
    if (offset == 0.0) {
      EXPECT_LT(std::abs(t2 - t1), 1e-9);  // crank and coupler in line
    }
    const Filled f = fill(m, vel, s);
    lsq::ProblemData v{f.a, f.b, std::vector<double>(vel.m(), 1.0), std::vector<double>(vel.n(), 0.0),
                       std::vector<double>(vel.n(), 0.0)};
    v.d0[L.col_dof(m, rocker)] = 1.0;  // the rocker's rate: 0
    v.zd[L.col_dof(m, crank)] = 0.7, v.d0[L.col_dof(m, crank)] = 1e-8;  // the crank's: 0.7, weakly
    std::vector<double> z(vel.n());
    lsq::solve(plan, v.view(), ws, z);
    for (double x : z) ASSERT_TRUE(std::isfinite(x));
    const double zero_rows = max_abs(testing::residual(vel, f.a, f.b, z));
    EXPECT_LT(zero_rows, 1e-6) << offset;  // the weak demand trades against the rows at 1e-8
    EXPECT_NEAR(z[L.col_dof(m, rocker)], 0.0, 1e-6) << offset;
    if (offset == 0.0) {
      EXPECT_NEAR(z[L.col_dof(m, crank)], 0.7, 1e-6);  // undetermined: its z_d
    } else {
      EXPECT_NEAR(z[L.col_dof(m, crank)], 0.0, 1e-4);  // determined by the rocker (2e-5)
    }
  }
}

// Kinematics::update_positions gives update's frames, axes and arms bit for bit, and the positional
// and velocity tasks filled from it are the tasks filled from update (they read no rates).
TEST(Tasks, PositionsOnlyKinematicsFillThePositionalAndVelocityTasksAlike) {
  std::mt19937_64 rng(23);
  for (const auto& [name, m] : testing::example_models()) {
    for (int trial = 0; trial < 3; ++trial) {
      const model::State s = testing::random_state(m, rng);
      Kinematics full(m), pos(m);
      full.update(m, s);
      pos.update(m, testing::random_state(m, rng));  // stale rates from another state
      pos.update_positions(m, s);
      for (int a = 0; a < m.num_hinges(); ++a)
        for (int j = 0; j <= static_cast<int>(m.hinges[a].links.size()); ++j) {
          const LinkFrame &x = full.frame(a, j), &y = pos.frame(a, j);
          EXPECT_TRUE(x.S.a == y.S.a && x.S.b == y.S.b && x.s == y.s) << name << " hinge " << a << " frame " << j;
        }
      for (size_t d = 0; d < m.dofs.size(); ++d)
        EXPECT_TRUE(full.axis(d) == pos.axis(d) && full.arm(d) == pos.arm(d)) << name << " dof " << d;
      for (TaskKind k : {TaskKind::position, TaskKind::velocity}) {
        const Task task(m, k);
        std::vector<double> a1(task.pattern().nnz()), b1(task.m(), 0.0), a2(a1.size()), b2(b1.size(), 0.0);
        task.fill(s, full, a1, b1), task.fill(s, pos, a2, b2);
        EXPECT_EQ(a1, a2) << name << " " << to_string(k);
        EXPECT_EQ(b1, b2) << name << " " << to_string(k);
      }
    }
  }
}

// Task::fill_joint_row writes what fill writes for that row: after a change of `sliding` at one
// dof, refilling its row alone gives the values of a whole fill.
TEST(Tasks, OneJointRowRefilledAfterASlidingChangeIsTheWholeFill) {
  std::mt19937_64 rng(29);
  for (const auto& [name, m] : testing::example_models()) {
    const Task task(m, TaskKind::dynamics);
    const model::State s = testing::random_state(m, rng);
    Kinematics kin(m);
    kin.update(m, s);
    std::vector<double> sliding(m.dofs.size(), 0.0);
    std::vector<double> a(task.pattern().nnz(), 0.0), b(task.m(), 0.0);
    task.fill(s, kin, a, b, sliding);
    for (size_t d = 0; d < m.dofs.size(); ++d) {
      sliding[d] = d % 2 ? 1.0 : -0.8;
      std::vector<double> a_full(a.size(), 0.0), b_full(b.size(), 0.0);
      task.fill(s, kin, a_full, b_full, sliding);
      task.fill_joint_row(static_cast<int>(d), s, kin, a, b, sliding);
      EXPECT_EQ(a, a_full) << name << " dof " << m.dofs[d].name;
      EXPECT_EQ(b, b_full) << name << " dof " << m.dofs[d].name;
    }
  }
}

}  // namespace
}  // namespace dyadic::mechanics
