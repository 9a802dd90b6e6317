// Link-chain recursions (5.4)-(5.10): for every hinge a, the world frames ^jS_a, ^js_a, their
// angular velocities ^j theta_a and the acceleration terms ^jg_a, ^jh_a, walking from body alpha
// (j = n_a + 1) through link n_a down to link 1; plus the world axis of every dof. No
// trigonometry; update() allocates nothing.
#pragma once

#include <vector>

#include "dyadic/ga/spinor.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::mechanics {

/// Frame ^jS_a, ^js_a after links j..n_a of a hinge (j = 1..n_a + 1; n_a + 1 is body alpha).
struct LinkFrame {
  ga::Spinor S;      ///< ^jS_a (5.4): orientation, body -> world
  ga::Vec3 s;        ///< ^js_a (5.5): origin; the pivot of link j-1's rotation
  ga::Vec3 theta;    ///< ^j theta_a (5.6): angular velocity, world
  ga::Vec3 g;        ///< ^jg_a (5.7)
  ga::Vec3 h;        ///< ^jh_a (5.8)
};

class Kinematics {
 public:
  explicit Kinematics(const model::Model& model);

  /// Evaluates (5.4)-(5.10) for `state` (body poses and velocities of the alpha bodies, link
  /// spinors, slide positions and all hinge rates).
  void update(const model::Model& model, const model::State& state);
  /// The positional part of update alone: ^jS_a, ^js_a, the axes and the arms, the same numbers
  /// as update's (theta, g and h keep the values of the last update). All the positional and the
  /// velocity task read (their fill); the dynamical task needs update.
  void update_positions(const model::Model& model, const model::State& state);
  /// update for hinge a alone: its frames, and the axes and arms of its dofs (a hinge's chain
  /// depends only on its body alpha and its own dofs).
  void update_hinge(const model::Model& model, const model::State& state, int a);

  /// Frame j of hinge a, j = 0 .. n_a: frame(a, 0) is ^1S_a, ^1s_a (the end of the chain, S_a and
  /// s_a of (3.33), (3.34)); frame(a, n_a) is body alpha. Link j (0-based) maps frame j + 1 to j.
  const LinkFrame& frame(int hinge, int j) const { return frames_[first_[hinge] + j]; }
  const LinkFrame& end(int hinge) const { return frames_[first_[hinge]]; }
  /// World axis of a dof: b_ajk (5.9) or s_ajk (5.10) (of frame j + 1 of its link).
  const ga::Vec3& axis(int dof) const { return axis_[dof]; }
  /// Moment arm s_a - ^js_a of a rotation dof of link j about its pivot ^js_a ((3.44), J2).
  const ga::Vec3& arm(int dof) const { return arm_[dof]; }

 private:
  template <bool Rates>
  void recurse(const model::Model& model, const model::State& state, int begin, int end);  // hinges begin..end-1

  std::vector<int> first_;
  std::vector<LinkFrame> frames_;
  std::vector<ga::Vec3> axis_, arm_;
};

/// Whether frame j (0..n_a) of a hinge has a constant orientation for every state: body alpha is
/// the ground and the links j..n_a - 1 have fixed rotations. World axes taken in such frames are
/// constants, whose exact zeros the task patterns leave out.
bool constant_orientation(const model::Model& model, int hinge, int j);

}  // namespace dyadic::mechanics
