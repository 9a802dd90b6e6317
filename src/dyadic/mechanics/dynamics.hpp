// Forward and inverse dynamics as the one dynamical task (5.29)-(5.31) with different weights
// (Remark 5.4). The task is planned once (lsq::analyze); every call fills values, weights and
// demanded values and runs the sparse program: no allocation per call.
//
// Weights (docs/mechanics.md, "Dynamics"):
//  * every implicit row (Newton-Euler, acceleration and joint-force constraints): D1 = 1;
//  * forward: u_p is prescribed, D0 = 1 with z_d = u; accelerations and hinge forces are free
//    (D0 = 0). Given u, the rows determine the accelerations (and, for trees, the forces)
//    uniquely, so J = 0 at the solution and the weight's size does not matter; in a closed chain
//    the redundant hinge forces are not determined and the epsilon rule of (4.36) gives them z_d = 0
//    in the eliminated directions (the accelerations are unique regardless);
//  * inverse: the accelerations are demanded, D0 = 1 on every acceleration with z_d = the
//    demand; u and the forces are free. Consistent demands (e.g. from forward()) are met exactly
//    and give back u; inconsistent ones are met in the weighted least-squares sense.
#pragma once

#include <span>
#include <vector>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::mechanics {

/// Accelerations of a model: bodies indexed like Model::bodies ([0] = ground, zero), dofs like
/// Model::dofs (thetadot'_ajk for rotations, sddot'_ajk for translations).
struct Accelerations {
  std::vector<ga::Vec3> omegadot, Xddot;
  std::vector<double> qddot;
  explicit Accelerations(const model::Model& m) : omegadot(m.bodies.size()), Xddot(m.bodies.size()), qddot(m.dofs.size()) {}
};

struct DynamicsResult {
  Accelerations acc;
  std::vector<double> u;           ///< actuator inputs (Model::actuators)
  std::vector<ga::Vec3> tau, f;    ///< hinge torque and force exerted by alpha on beta (Remark 3.6), world
  double J = 0.0;                  ///< minimum of the task's performance index
  explicit DynamicsResult(const model::Model& m) : acc(m), u(m.actuators.size()), tau(m.hinges.size()), f(m.hinges.size()) {}
};

class Dynamics {
 public:
  /// `body_forces`: the task takes external forces and impulses on the bodies (Task's
  /// body_forces; forward's body_force, impulse's body_impulse).
  /// `contact_rows`: the task's contact rows (Task), for contacts on a sloped ground profile: a
  /// held contact normal whose tangential dof is not held (it slides) is then held by its contact
  /// row n . sddot' = 0 (n from `slope`) instead of "sddot'_n = 0".
  explicit Dynamics(const model::Model& model, lsq::Strategy strategy = lsq::Strategy::best, bool body_forces = false,
                    bool contact_rows = false);

  /// u and state -> accelerations and hinge forces. `held` (optional, one flag per dof): dofs held
  /// at a bound or contact get the explicit row "acceleration = 0" and their joint-force row is
  /// released, so the joint transmits whatever constraint force holding them takes (Example 5.6).
  /// `sliding` (optional, per dof): sgn(v) of sliding tangential contact dofs (Task::fill).
  /// `body_force` (optional, per body, [0] unused; needs body_forces): external forces at the
  /// centres of mass, world frame.
  /// `slope` (optional, per dof; Task::fill): the ground's slope under each contact.
  const DynamicsResult& forward(const model::State& state, std::span<const double> u, std::span<const char> held = {},
                                std::span<const double> sliding = {}, std::span<const ga::Vec3> body_force = {},
                                std::span<const double> slope = {});
  /// Plastic impact: the velocity jumps (in result().acc: jumps of omega, Xdot, theta', sdot') and
  /// the impulses (result().tau, f) that bring the rates of the `held` dofs to zero while keeping
  /// every other constraint and the momentum balance: the dynamical task with b = 0 (no finite
  /// forces act during the impact), the held dofs' jumps demanded as -rate, u = 0.
  /// `body_impulse` (optional, per body, [0] unused; needs body_forces): external impulses at the
  /// centres of mass, world frame, in b of the Newton rows: the momentum jumps by them (less what
  /// the held constraints take). `sliding` (optional, per dof): tangential contact dofs sliding
  /// during the jump, their impulse mu times the normal one against sgn(v) (Task::fill).
  const DynamicsResult& impulse(const model::State& state, std::span<const char> held,
                                std::span<const ga::Vec3> body_impulse = {}, std::span<const double> sliding = {},
                                std::span<const double> slope = {});
  /// Force (translational dof) or torque (rotational dof) the joint of `dof` transmits, from the
  /// last result: f_a . s_ajk or tau_a . b_ajk + f_a . (b_ajk x (s_a - ^js_a)) ((3.73), (3.74)).
  double dof_force(int dof) const;
  /// The constraint force of a held dof at the last solution: the residual of its released joint
  /// row (3.73)/(3.74), i.e. what the joint transmits beyond the actuators' share and the passive
  /// force. Zero (to round-off) for a free dof, whose row is enforced.
  double constraint_force(int dof) const;
  /// Demanded accelerations and state -> u and hinge forces (and the accelerations achieved).
  const DynamicsResult& inverse(const model::State& state, const Accelerations& demanded);

  const Task& task() const { return task_; }
  bool body_forces() const { return task_.body_forces(); }
  const lsq::Plan& plan() const { return plan_; }
  const DynamicsResult& result() const { return result_; }

 private:
  void fill(const model::State& state, std::span<const double> sliding = {}, std::span<const ga::Vec3> body_force = {},
            std::span<const double> slope = {});
  void reset_weights();
  void hold(std::span<const char> held, const model::State& state, bool jump);
  void solve();

  const model::Model* model_;
  Task task_;
  lsq::Plan plan_;
  lsq::Workspace ws_;
  Kinematics kin_;
  lsq::ProblemData values_;
  std::vector<double> z_;
  DynamicsResult result_;
};

}  // namespace dyadic::mechanics
