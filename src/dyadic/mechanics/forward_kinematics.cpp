#include "dyadic/mechanics/forward_kinematics.hpp"

#include <stdexcept>

#include "dyadic/ga/displacement.hpp"

namespace dyadic::mechanics {

using ga::cross;
using ga::Vec3;

std::vector<TreeHinge> spanning_tree(const model::Model& m, const std::vector<char>& skip, const std::vector<int>& given) {
  std::vector<char> reached(m.bodies.size(), 0), used(m.hinges.size(), 0);
  reached[0] = 1;
  std::vector<TreeHinge> tree;
  std::vector<int> queue{0};
  for (int b : given) reached.at(b) = 1, queue.push_back(b);
  for (size_t q = 0; q < queue.size(); ++q) {
    const int body = queue[q];
    for (int a = 0; a < m.num_hinges(); ++a) {
      if (used[a] || (!skip.empty() && skip[a])) continue;
      const model::Hinge& h = m.hinges[a];
      const bool fwd = h.alpha == body && !reached[h.beta], rev = h.beta == body && !reached[h.alpha];
      if (!fwd && !rev) continue;
      used[a] = 1;
      const int next = fwd ? h.beta : h.alpha;
      reached[next] = 1;
      queue.push_back(next);
      tree.push_back({a, rev});
    }
  }
  for (int b = 1; b <= m.num_bodies(); ++b)
    if (!reached[b]) throw std::invalid_argument("body '" + m.bodies[b].name + "' is not connected to the ground by the tree hinges");
  return tree;
}

namespace {

// Velocity of the chain's end point s_a (3.52) from the frames of `kin` and the state's rates,
// without the Xdot_alpha term.
Vec3 end_velocity_relative(const model::Model& m, const model::State& st, const Kinematics& kin, int a) {
  const model::Hinge& h = m.hinges[a];
  Vec3 v = cross(st.omega[h.alpha], kin.end(a).s - st.X[h.alpha]);
  for (const model::Link& link : h.links) {
    for (int d : link.rotation_dofs) v += st.theta[m.dofs[d].index_in_kind] * cross(kin.axis(d), kin.arm(d));
    for (int d : link.translation) v += st.sdot[m.dofs[d].index_in_kind] * kin.axis(d);
  }
  return v;
}

}  // namespace

void complete_state(const model::Model& m, const std::vector<TreeHinge>& tree, model::State& st, Kinematics& kin) {
  for (const TreeHinge& t : tree) {
    const model::Hinge& h = m.hinges[t.hinge];
    if (!t.reversed) {  // beta = {R_alpha|X_alpha}{S'_a|s'_a}, velocities by (3.51), (3.52)
      kin.update_hinge(m, st, t.hinge);
      st.R[h.beta] = kin.end(t.hinge).S;
      st.X[h.beta] = kin.end(t.hinge).s;
      st.omega[h.beta] = kin.end(t.hinge).theta;
      st.Xdot[h.beta] = st.Xdot[h.alpha] + end_velocity_relative(m, st, kin, t.hinge);
    } else {  // alpha = {R_beta|X_beta}{S'_a|s'_a}^-1: the chain evaluated from an identity alpha
      st.R[h.alpha] = {}, st.X[h.alpha] = {};
      kin.update_hinge(m, st, t.hinge);
      const ga::Displacement rel{kin.end(t.hinge).S, kin.end(t.hinge).s};
      const ga::Displacement alpha = ga::Displacement{st.R[h.beta], st.X[h.beta]} * ga::inverse(rel);
      st.R[h.alpha] = alpha.r, st.X[h.alpha] = alpha.a;
      st.omega[h.alpha] = {};
      kin.update_hinge(m, st, t.hinge);  // world axes now right; theta of the end = omega_alpha + relative rates
      st.omega[h.alpha] = st.omega[h.beta] - kin.end(t.hinge).theta;
      st.Xdot[h.alpha] = {};
      kin.update_hinge(m, st, t.hinge);
      st.Xdot[h.alpha] = st.Xdot[h.beta] - end_velocity_relative(m, st, kin, t.hinge);
    }
  }
}

}  // namespace dyadic::mechanics
