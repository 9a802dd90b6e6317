// The parts of the thesis' biped (section 6.2.1, Fig. 6.26, Tables 6.4-6.7) found by name in a
// model, so the biped's coordination nodes index bodies and dofs without searching in a cycle.
// The thesis' numbering: bodies 1 torso, 2-4 right thigh, shank, foot, 5-7 left, 8-11 arms;
// hinges 4, 5 (9, 10) the ball and heel contacts of the right (left) foot.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dyadic/model/model.hpp"

namespace dyadic::control {

/// A foot contact (hinges 4, 5, 9, 10): its hinge, its normal and tangential slides, and its index
/// among the model's contact switches (the contact normal dofs in Model::dofs order, (6.19)).
struct BipedContact {
  int hinge = -1, normal = -1, tangent = -1, pin = -1, switch_index = -1;
  int foot = -1;      ///< the body the contact hinge ends at (beta)
  ga::Vec3 offset;    ///< s'_a1 in the foot's frame: the contact point is X_foot - R_foot s'_a1 (6.18)
  /// World position of the contact point (the pivot of link 2, s'_a2) for a state.
  ga::Vec3 point(const model::State& s) const { return s.X[foot] - ga::rotate(s.R[foot], offset); }
};

struct BipedNames {
  std::string torso = "torso", thigh_r = "thigh_r", shank_r = "shank_r", foot_r = "foot_r";
  std::string thigh_l = "thigh_l", shank_l = "shank_l", foot_l = "foot_l";
  std::array<std::string, 4> arms{"upperarm_1", "forearm_1", "upperarm_2", "forearm_2"};
  /// Contact hinges: ball and heel of the right, then of the left foot (hinges 4, 5, 9, 10).
  std::array<std::string, 4> contacts{"ball_r", "heel_r", "ball_l", "heel_l"};
  std::string hip_r = "hip_r", knee_r = "knee_r", ankle_r = "ankle_r", hip_l = "hip_l", knee_l = "knee_l", ankle_l = "ankle_l";
  std::array<std::string, 4> arm_dofs{"shoulder_1", "elbow_1", "shoulder_2", "elbow_2"};
};

struct BipedParts {
  /// Throws std::invalid_argument naming a body, hinge or dof the model does not have, or a
  /// contact hinge without a pin, a contact normal slide and a tangential slide.
  BipedParts(const model::Model& model, const BipedNames& names = {});

  int torso, thigh_r, shank_r, foot_r, thigh_l, shank_l, foot_l;
  std::array<int, 4> arms;
  std::array<BipedContact, 4> contacts;  ///< ball_r, heel_r, ball_l, heel_l
  int hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l;
  std::array<int, 4> arm_dofs;           ///< shoulder_1, elbow_1, shoulder_2, elbow_2
  int num_switches = 0;                  ///< contact normal dofs of the model
  double total_mass = 0.0;
};

}  // namespace dyadic::control
