// The multi-body model (chapter 3): bodies, hinges made of links, degrees of freedom with bounds,
// contacts, actuators, passive forces, gravity. Immutable once loaded; the per-state numbers live
// in State (below) and in mechanics::Data.
//
// Indexing (the thesis' (3.1), (3.30), (F1)):
//  * bodies[0] is the ground (inertial frame, "body 0", no unknowns); moving bodies are 1..N.
//  * hinge a connects body alpha (where its link chain starts, c_alpha,a = +1) to body beta (where
//    it ends, c_beta,a = -1): {R_alpha|X_alpha}{S'_a|s'_a} = {R_beta|X_beta} (3.31), with
//    {S'_a|s'_a} = {S'_a,n_a|s'_a,n_a} ... {S'_a1|s'_a1} (3.5): links[0] (link 1) acts first on
//    beta's coordinates, links.back() (link n_a) is attached to alpha.
//  * Link j = {S'_aj | s'_aj}: s'_aj = offset + sum_k s'_ajk axis_k (3.7) is expressed in the frame
//    of link j+1 (alpha's side), S'_aj rotates about the point ^j s_a.
//  * dofs: every rotational dof (pin: 1, ball: 3) in (hinge, link, k) order, then every
//    translational dof in the same order: z = [.. dphi' .. ds' ..] as (5.13). Dof::index_in_kind
//    is i_r or i_t of (3.30).
#pragma once

#include <cmath>

#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dyadic/ga/spinor.hpp"

namespace dyadic::model {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// planar: rotation about e3, translation in the e1-e2 plane (n_rot = 1, n_trans = 2);
/// spatial: n_rot = 3, n_trans = 3.
enum class Space { planar, spatial };
constexpr int n_rot(Space s) { return s == Space::planar ? 1 : 3; }
constexpr int n_trans(Space s) { return s == Space::planar ? 2 : 3; }

struct Body {
  std::string name;
  double mass = 0.0;   ///< m_alpha [kg] > 0 (ground: 0)
  ga::Vec3 inertia;    ///< principal moments I_alpha1..3 [kg m^2] >= 0 about the body axes at the
                       ///< centre of mass (Remark 3.7); planar models use inertia.z only
};

enum class DofKind { rotation, translation };

struct Dof {
  std::string name;        ///< unique; e.g. "hip_r" or "<hinge>.<link>.<k>"
  DofKind kind = DofKind::rotation;
  int hinge = -1, link = -1, k = 0;  ///< where it sits: hinge a, link j (0-based), component k
  int index_in_kind = 0;   ///< i_r (rotation) or i_t (translation) of (3.30), 0-based
  ga::Vec3 axis;           ///< b'_ajk or s'_ajk direction, unit, in the frame of link j+1
  /// Bounds (3.48)-(3.49). Rotation: on b'_ajk = sin(phi/2) of the link spinor with a' >= 0
  /// (Table 6.6's bounds are on sin(phi/2)); translation: on s'_ajk [m]. -inf/+inf = none.
  double lower = -kInf, upper = kInf;
  /// Unilateral contact normal: the bound `lower` is a contact (the constraint force may only
  /// push, f >= 0), released when the force would pull. Otherwise bounds are end stops.
  bool contact_normal = false;
  /// The contact surface of a contact normal: its lower bound, 0 if it has none.
  double surface() const { return std::isfinite(lower) ? lower : 0.0; }
  /// Tangential contact dof: Coulomb friction coefficient mu against the force of dof
  /// `friction_normal` (static while |f_t| <= mu f_n, sliding otherwise: Tables 6.6, 6.7).
  double friction = 0.0;
  int friction_normal = -1;
  /// Passive force (3.26)-(3.27): tau_P = -stiffness (q - rest) - damping qdot - coulomb sgn(qdot),
  /// q = 2 b'_rel for rotations (b'_rel = sin((phi - rest)/2): no trigonometry; ~ phi - rest).
  double stiffness = 0.0, rest = 0.0, damping = 0.0, coulomb = 0.0;
};

enum class RotationKind { fixed, pin, ball };

struct Link {
  ga::Vec3 offset;               ///< s'_aj0: constant part of the translation (frame of link j+1)
  std::vector<int> translation;  ///< indices into Model::dofs of the translational dofs (n_taj)
  RotationKind rotation = RotationKind::fixed;
  ga::Spinor fixed_rotation;     ///< S'_aj of a fixed link (identity unless given)
  std::vector<int> rotation_dofs;  ///< pin: 1 dof (its axis), ball: 3 dofs (e1, e2, e3 of frame j+1)
  int spinor = -1;               ///< pin/ball: index into State::link_spinor
};

struct Hinge {
  std::string name;
  int alpha = 0, beta = 0;  ///< body indices (0 = ground), alpha != beta
  std::vector<Link> links;  ///< links[0] = link 1 (beta's side)
};

struct Actuator {
  std::string name;
  struct Drive {
    int dof;             ///< index into Model::dofs
    double coefficient;  ///< b_1u or b_2u of (3.28)-(3.29): u_hat_p . axis
  };
  std::vector<Drive> drives;
  double lower = -kInf, upper = kInf;  ///< actuator limits on u_p
};

struct Model {
  std::string name;
  Space space = Space::planar;
  ga::Vec3 gravity;               ///< [m/s^2]; default -9.81 e2 (planar) or -9.81 e3 (spatial)
  std::vector<Body> bodies;       ///< [0] = ground
  std::vector<Hinge> hinges;
  std::vector<Dof> dofs;          ///< rotations first, then translations (see top)
  int num_rotation_dofs = 0;      ///< dofs[0 .. num_rotation_dofs) are rotations
  int num_link_spinors = 0;       ///< pin and ball links
  std::vector<Actuator> actuators;

  int num_bodies() const { return static_cast<int>(bodies.size()) - 1; }  ///< N (moving)
  int num_hinges() const { return static_cast<int>(hinges.size()); }
  /// Index into dofs of the dof named `name`, or -1.
  int dof_index(std::string_view name) const {
    for (size_t d = 0; d < dofs.size(); ++d)
      if (dofs[d].name == name) return static_cast<int>(d);
    return -1;
  }
  /// Index into bodies of the moving body (1..N) named `name`, or -1 (the ground is not searched).
  int body_index(std::string_view name) const {
    for (int b = 1; b <= num_bodies(); ++b)
      if (bodies[b].name == name) return b;
    return -1;
  }
  int num_translation_dofs() const { return static_cast<int>(dofs.size()) - num_rotation_dofs; }
  /// The first actuator (Model::actuators order) that drives dof `dof` with a nonzero coefficient:
  /// {its index, the coefficient}, or {-1, 0} if none does.
  std::pair<int, double> drive_of(int dof) const {
    for (size_t a = 0; a < actuators.size(); ++a)
      for (const Actuator::Drive& d : actuators[a].drives)
        if (d.dof == dof && d.coefficient != 0.0) return {static_cast<int>(a), d.coefficient};
    return {-1, 0.0};
  }
  /// The contact normal dofs (Dof::contact_normal) in Model::dofs order: the order of the contact
  /// switches (6.19) of the measurement.
  std::vector<int> contact_dofs() const {
    std::vector<int> out;
    for (size_t d = 0; d < dofs.size(); ++d)
      if (dofs[d].contact_normal) out.push_back(static_cast<int>(d));
    return out;
  }
  /// The tangential dof whose friction refers to the normal dof `normal` (Dof::friction_normal), or -1.
  int friction_dof(int normal) const {
    for (size_t d = 0; d < dofs.size(); ++d)
      if (dofs[d].friction_normal == normal) return static_cast<int>(d);
    return -1;
  }
  int n_rot() const { return model::n_rot(space); }
  int n_trans() const { return model::n_trans(space); }
};

/// A configuration and its velocities: the redundant coordinates of chapter 3 (bodies and
/// hinges both). Body vectors are indexed like Model::bodies ([0] = ground, identity and zero).
struct State {
  std::vector<ga::Spinor> R;      ///< R_alpha: body to world (3.82)
  std::vector<ga::Vec3> X;        ///< X_alpha: centre of mass, world
  std::vector<ga::Vec3> omega;    ///< omega_alpha: angular velocity, world
  std::vector<ga::Vec3> Xdot;     ///< velocity of the centre of mass, world
  std::vector<ga::Spinor> link_spinor;  ///< S'_aj of every pin/ball link (Link::spinor)
  std::vector<double> s;          ///< s'_ajk per translational dof (index_in_kind)
  std::vector<double> theta;      ///< theta'_ajk per rotational dof (index_in_kind): rates about
                                  ///< the axes in the frame of link j+1 (3.18), (3.41)
  std::vector<double> sdot;       ///< sdot'_ajk per translational dof

  /// Identity rotations, zero positions and velocities, sized for `model`.
  explicit State(const Model& model);
  State() = default;
};

}  // namespace dyadic::model
