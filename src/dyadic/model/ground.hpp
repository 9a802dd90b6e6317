// The ground's height profile (scenario `ground:`, docs/scenario-format.md): h(x) piecewise linear
// in x through the points (x_i, h_i), constant beyond the ends. Planar models only: x along e1,
// heights along e2. Both plants take it (native: the contacts' bounds, docs/plant.md; MuJoCo: one
// box per segment, docs/mujoco-plant.md); the controller is told nothing of it (Remark 6.1: its
// terrain guess comes from its own contacts).
#pragma once

#include <string>
#include <vector>

#include "dyadic/model/model.hpp"

namespace dyadic::model {

struct GroundProfile {
  std::vector<double> x, h;  ///< x strictly increasing, at least 2 points; empty: flat at 0

  /// Empty, or every h_i = 0: the flat ground of the models (the plants behave as without a profile).
  bool flat() const;
  /// The segment under x: i with x_i <= x < x_{i+1}; -1 left of x_0, x.size() - 1 from the last
  /// point on (at a kink the segment to its right).
  int segment(double at) const;
  double height(double at) const;  ///< h(x) [m]
  double slope(double at) const;   ///< h'(x) of segment(x); 0 beyond the ends
};

/// What is wrong with the points (x, h), or empty: fewer than 2, a non-finite value, x not
/// strictly increasing. `where`: set to the index of the offending point (-1 for the count).
std::string ground_profile_problem(const std::vector<double>& x, const std::vector<double>& h, int& where);

/// A contact that follows a ground profile: its normal dof is a vertical slide (e2) and its
/// tangential dof (friction against it) a horizontal one (e1), both of the link of a hinge from
/// the ground that is attached to the ground, so that the contact point is at
/// (x_offset + s'_t, y_offset + s'_n) in the world. Its bound becomes s'_n >= lower + h(x).
struct GroundContact {
  int normal = -1, tangent = -1;  ///< Model::dofs
  double x_offset = 0.0;          ///< world x of the contact point at s'_t = 0
};

/// The contacts of `model` as ground contacts (Model::contact_dofs order). Throws
/// std::invalid_argument naming the model or dof when the model is not planar, has no contact
/// normal dof, or a contact is not of the form above (or its slides have drives or passive forces).
std::vector<GroundContact> ground_contacts(const Model& model);

}  // namespace dyadic::model
