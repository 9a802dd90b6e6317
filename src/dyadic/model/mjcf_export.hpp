// Export of a Model to MJCF, MuJoCo's XML model format (docs/mjcf.md), to view
// a model in MuJoCo and to cross-simulate it. This file only writes text: nothing here depends on
// MuJoCo (src/dyadic/sim/mujoco_model.hpp loads the result).
//
// What is written (details and reasons: docs/mjcf.md):
//  * One MuJoCo body per moving body, its frame at the centre of mass along the principal axes
//    (<inertial pos="0 0 0" diaginertia=...>); zero moments are raised to kInertiaFloor * mass.
//  * The kinematic tree: a breadth-first spanning tree from the ground over the hinges that are not
//    dropped. A hinge traversed from alpha to beta makes beta the child ("forward"); traversed from
//    beta to alpha ("reversed") alpha is the child and the link chain is inverted.
//  * Every dof of a tree hinge is one MuJoCo joint: pin -> hinge, slide -> slide, ball -> ball
//    (one joint for its 3 dofs). qpos of a pin or slide joint IS our coordinate (phi' or s'), with
//    sign +1 also for reversed hinges (their joint axes are negated); qpos = 0 is our reference
//    configuration (all link spinors 1, all s' = 0). A link chain of several links becomes one
//    MuJoCo body: the constant parts are moved in front of the joints (body pos/quat) and the
//    joints are re-expressed in the child frame (axis, anchor 'pos'). No intermediate bodies.
//  * Bodies left unconnected to the ground (e.g. after dropping hinges): the lowest-numbered body
//    of each such component is its root and gets a free joint (spatial) or slide x, slide z and a
//    hinge about MuJoCo -y (planar) whose qpos are the absolute X_1, X_2 and rotation angle.
//  * Hinges outside the tree close loops: <connect> equality constraints at the pivot (a pin in a
//    planar model, a ball in a spatial one); anything else is refused. If the reference
//    configuration does not close the loops, a closed one is solved for and used as MuJoCo's
//    qpos0 (joint 'ref'), without changing the meaning of qpos.
//  * Planar models live in MuJoCo's vertical x-z plane: our e1 -> x, e2 -> z, e3 -> -y.
//  * Actuators -> <motor> per drive (gear = coefficient); bounds -> joint range; damping, Coulomb
//    friction, springs -> damping, frictionloss, stiffness/springref.
//  * Contacts (only with MjcfOptions::contacts): every hinge from the ground with a contact-normal
//    dof is dropped and becomes a sphere on beta at the contact point, a ground plane and a
//    <contact><pair> with the tangential dofs' friction. Otherwise contacts are not exported.
#pragma once

#include <string>
#include <vector>

#include "dyadic/ga/displacement.hpp"
#include "dyadic/model/ground.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::model {

struct MjcfOptions {
  /// Hinges left out (by name), e.g. the biped's four foot-ground hinges for "feet free".
  std::vector<std::string> drop_hinges;
  double timestep = 1e-3;            ///< <option timestep> [s]
  std::string integrator = "RK4";    ///< <option integrator>: "Euler", "RK4" or "implicit"
  /// Ground contacts (docs/mjcf.md, "Contacts"): every hinge whose alpha is the ground and that has
  /// a contact-normal dof is dropped (as if named in drop_hinges) and replaced by a sphere of
  /// contact_radius on beta, centred at the contact point, a plane (the surface, lowered by the
  /// radius so that the sphere touches it exactly when the normal dof is at its lower bound) and a
  /// <pair> of the two: condim 3 with the tangential dofs' mu (condim 1 without friction),
  /// solref = "contact_timeconst 1", solimp = "0.9999 0.9999 0.001", and the elliptic friction
  /// cone (<option cone>). Off: no collision geometry at all (as before).
  bool contacts = false;
  double contact_radius = 1e-3;      ///< [m] radius of the contact spheres
  /// [s] solref time constant of the contacts (critically damped); 0: 2 * timestep, the stiffest
  /// MuJoCo allows (its convex model then lets sliding contacts hop: docs/mjcf.md, "Contacts").
  double contact_timeconst = 0.0;
  /// Joint limits as stiff as MuJoCo allows: <default><joint solreflimit="2*timestep 1"
  /// solimplimit="0.9999 0.9999 0.001">. Off: MuJoCo's default (solref 0.02 1, soft).
  bool stiff_limits = false;
  /// A ground height profile under the contacts (planar models, contact normals along e2; the
  /// scenario's `ground:`): instead of each plane, one box per segment (and one for each constant
  /// end, 1000 m long), its top face on the segment lowered by contact_radius along the face's
  /// normal, 1 m thick, with a <pair> for every contact sphere and box. Flat: the plane as without.
  GroundProfile ground{};
};

/// Zero (or tiny) principal moments are exported as max(I, kInertiaFloor * mass * 1 m^2), because
/// MuJoCo requires positive inertia; the thesis' point-mass pole has I = 0.
inline constexpr double kInertiaFloor = 1e-9;

/// Exported instead of an infinite side of a finite joint or control range (MuJoCo 2.2 ranges
/// have two sides). Rotations with one vacuous side (b' bound at +-1) use +-pi instead.
inline constexpr double kUnboundedRange = 1e10;

/// The MJCF text of `model`. Throws std::invalid_argument naming the hinge, dof or actuator when
/// something cannot be exported (see the file comment and docs/mjcf.md).
std::string export_mjcf(const Model& model, const MjcfOptions& options = {});

// ---- The layout behind the text: what each of our bodies, hinges and dofs became. -------------
// Readers of MuJoCo's state (src/dyadic/sim/mujoco_model.hpp) use it to map qpos/qvel back to
// our coordinates. Vectors marked "MuJoCo frame" are in MuJoCo coordinates (planar: mapped).

enum class MjcfHingeRole { tree, loop, dropped };

struct MjcfJoint {
  enum class Type { free, slide, hinge, ball };
  std::string name;        ///< MuJoCo joint name (mj_name2id(m, mjOBJ_JOINT, name))
  Type type = Type::hinge;
  int body = 0;            ///< our body index of the MuJoCo body that carries the joint
  int hinge = -1;          ///< our hinge; -1 for the joints of a floating root
  int dof = -1;            ///< slide/hinge: our dof, qpos = +(our coordinate); ball: its first dof;
                           ///< floating root: -1
  int root_coordinate = -1;  ///< planar floating root: 0 = X_1, 1 = X_2, 2 = angle about e3
  bool reversed = false;   ///< the hinge is traversed from beta to alpha
  ga::Vec3 axis;           ///< MuJoCo frame, child-body coordinates (slide, hinge)
  ga::Vec3 pos;            ///< MuJoCo frame, anchor in child-body coordinates (hinge, ball)
  double ref = 0.0;        ///< MuJoCo's qpos0 of a slide/hinge joint (closed loops, floating roots)
  /// Ball: the rotation Q of the constant transform between the joint and the child frame (our
  /// coordinates). With B = MuJoCo's ball quaternion as a spinor in our coordinates and w its
  /// qvel (local angular velocity, our coordinates): forward S' = Q^dagger B Q and
  /// theta' = rotate(S', rotate(Q, w)); reversed S' = (Q^dagger B Q)^dagger and theta' = -rotate(Q, w).
  ga::Spinor conjugation;
};

struct MjcfBody {
  int body = 0;            ///< our body index
  int parent = 0;          ///< our index of the MuJoCo parent body (0 = world)
  int hinge = -1;          ///< the tree hinge to the parent; -1 for a floating root
  bool reversed = false;   ///< that hinge is traversed from beta to alpha
  ga::Displacement pose;   ///< MuJoCo frame: body pos/quat relative to the parent, at qpos0
  std::vector<int> joints; ///< indices into MjcfLayout::joints, in MuJoCo order
};

struct MjcfLoop {
  int hinge = 0;
  int body1 = 0, body2 = 0;   ///< alpha and beta of the hinge (0 = world)
  ga::Vec3 anchor1, anchor2;  ///< the pivot in alpha's and beta's body coordinates (our frame)
};

/// A ground contact hinge replaced by contact geometry (MjcfOptions::contacts). The hinge's chain
/// L_n ... L_1 is split at the link j that holds the normal dof: L_1 ... L_{j-1} and
/// L_{j+1} ... L_n must be constant, link j has the normal and tangential slides (and any rotation).
struct MjcfContact {
  int hinge = 0;
  int body = 0;                   ///< beta: the body that touches (e.g. the foot)
  int normal_dof = -1;            ///< the contact-normal slide (Dof::contact_normal)
  std::vector<int> tangent_dofs;  ///< the slides of link j with friction against normal_dof
  double friction = 0.0;          ///< their mu (all equal); 0: frictionless (condim 1)
  ga::Vec3 point;                 ///< the contact point in beta's coordinates (our frame): the origin
                                  ///< of link j's frame, (L_{j-1} ... L_1)^-1 (0); the sphere's centre
  ga::Vec3 normal;                ///< world direction of the normal dof (our frame, unit)
  std::vector<ga::Vec3> tangents; ///< world directions of the tangent dofs (our frame), same order
  int plane = 0;                  ///< index into MjcfLayout::planes
  std::string geom;               ///< MuJoCo names: the sphere "<hinge>.contact", the pair "<hinge>"
};

/// A contact surface: the points x (world, our frame) with normal . x = offset, where a contact
/// point is when its normal dof is at the lower bound. MuJoCo's plane is lowered by contact_radius.
struct MjcfPlane {
  ga::Vec3 normal;
  double offset = 0.0;
  std::string geom;               ///< "ground", then "ground.2", "ground.3", ...
  /// With a ground profile (MjcfOptions::ground): the boxes that replace the plane, one per
  /// segment, left to right, named "<geom>.<i>" (i from 0).
  struct Box {
    std::string geom;
    ga::Vec3 centre;              ///< our frame, world
    ga::Vec3 tangent;             ///< our frame: the box's x axis along the segment (its z: the face normal)
    double half_length = 0.0, half_thickness = 0.0;
  };
  std::vector<Box> boxes{};
};

struct MjcfLayout {
  std::vector<MjcfHingeRole> hinge_role;  ///< per hinge
  std::vector<MjcfBody> bodies;           ///< MuJoCo body order (depth first), world excluded
  std::vector<MjcfJoint> joints;          ///< MuJoCo joint order
  std::vector<MjcfLoop> loops;            ///< MuJoCo equality order
  std::vector<int> dof_joint;             ///< per dof: index into joints, -1 if not in the tree
  std::vector<double> qpos0;              ///< per dof: our coordinate at MuJoCo's qpos0 (0 unless
                                          ///< loops had to be closed; balls: 0)
  std::vector<MjcfContact> contacts;      ///< MuJoCo pair order (MjcfOptions::contacts only)
  std::vector<MjcfPlane> planes;
};

/// The layout export_mjcf writes (same checks, same exceptions).
MjcfLayout mjcf_layout(const Model& model, const MjcfOptions& options = {});

/// Our vectors to MuJoCo's frame and back: identity for spatial models; planar (x, y, z) ->
/// (x, -z, y) and back, i.e. e1 -> x, e2 -> z, e3 -> -y (a rotation by +90 deg about e1).
ga::Vec3 to_mujoco(Space space, const ga::Vec3& v);
ga::Vec3 from_mujoco(Space space, const ga::Vec3& v);
/// Rotations: the spinor of the same rotation in the other frame (vector part mapped).
ga::Spinor to_mujoco(Space space, const ga::Spinor& r);
ga::Spinor from_mujoco(Space space, const ga::Spinor& r);

}  // namespace dyadic::model
