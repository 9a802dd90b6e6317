// The MuJoCo plant: the same model simulated by MuJoCo from the exported MJCF, behind the Plant
// interface of the sampled-data loop, so that a controller can be run against an engine nobody
// here wrote (docs/mujoco-plant.md).
//
//  * model: export_mjcf with stiff joint limits and, with contacts, every ground-contact hinge
//    (alpha = ground, a contact-normal dof) replaced by a sphere on the foot, a ground plane and a
//    <pair> with the tangential dof's mu (docs/mjcf.md, "Contacts"). Loops: MuJoCo's <connect>.
//  * state: MuJoCo's qpos/qvel; reset maps our State in (body coordinates first completed from the
//    hinge coordinates along a spanning tree of all hinges, so the floating root of a biped with
//    its feet hinges dropped is where its feet hinges put it), state() maps MuJoCo's back.
//  * time: advance(t_end) takes n = ceil((t_end - t) / timestep) equal mj_steps of
//    (t_end - t) / n <= timestep: a sampling period that is a multiple of the timestep is stepped
//    at exactly the timestep, any other at the next smaller step, and time lands on t_end.
//  * dof_forces: tree dofs: qfrc_actuator + qfrc_passive + the dof's own joint-limit and
//    friction-loss constraint forces (not qfrc_constraint as a whole: contact and loop forces
//    mapped to the dofs are not forces the joint transmits); contact hinges: the contact force on
//    the foot along the normal and tangential dof directions (their pins: 0); loop dofs: 0.
//  * dof_held: a tree dof while its joint-limit constraint pushes (efc_force > 0); a contact's
//    normal dof while the contact pushes; its tangential dofs while, in addition, the force is
//    inside the friction cone (MuJoCo's elliptic-cone state "quadratic", i.e. not sliding).
//  * events: changes of dof_held, checked after every mj_step (one-step resolution): "bound
//    reached" / "bound released" (limits and contact normals), "stick" / "slip" (tangents).
//  * disturbances: an external force is the body's xfrc_applied (at its centre of mass, our world
//    frame mapped by to_mujoco); an impulse p is a force p / h added over exactly the first
//    mj_step (of length h) of the next advance, so the momentum MuJoCo integrates jumps by p
//    (plus one step's worth of the other forces) and MuJoCo's own constraint solver decides what
//    the contacts and loops take of it.
//  * energy: from our State, as the native plant: sum of 1/2 m |Xdot|^2 + 1/2 w'.I w' (w' in the
//    body frame) - m g.X, plus the linear springs MuJoCo simulates, 1/2 k (q - rest)^2.
//  * warnings: MuJoCo meets an instability (NaN, Inf or |x| > 1e10 in qpos, qvel or qacc) by a
//    warning, mj_resetData and carrying on from qpos0 at time 0; unhandled, it also appends the
//    warning to MUJOCO_LOG.TXT in the working directory. While a plant calls MuJoCo it routes
//    MuJoCo's warning and error handlers (process-global function pointers) to itself, so nothing
//    is logged, and checks mjData::warning after every mj_step: with on_warning = stop (default)
//    the first warning throws std::runtime_error naming the time and our dof; with count the
//    run goes on as MuJoCo does and warnings() counts them. See docs/mujoco-plant.md, "Warnings".
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dyadic/sim/mujoco_model.hpp"
#include "dyadic/sim/plant.hpp"

namespace dyadic::sim {

struct MujocoPlantOptions {
  double timestep = 1e-4;           ///< [s] largest MuJoCo step (see advance)
  std::string integrator = "RK4";   ///< MuJoCo's <option integrator>: "Euler", "RK4" or "implicit"
  std::vector<std::string> drop_hinges;  ///< hinges left out (feet free), as MjcfOptions
  bool contacts = true;             ///< ground-contact hinges -> MuJoCo contacts (MjcfOptions::contacts)
  /// [s] the contacts' solref time constant (MjcfOptions::contact_timeconst; 0: 2 * timestep, the
  /// stiffest). 1 ms: a box sliding at 1 m/s hops 0.1 mm (1.7 mm at the stiffest) and is braked at
  /// mu g to 2e-4 (4e-2); a 1 m/s impact sinks in 0.4 mm (0.09 mm); at rest 3e-10 m (1e-11 m).
  double contact_timeconst = 1e-3;
  /// What a MuJoCo warning (mjtWarning: an instability and MuJoCo's reset, a singular inertia, a
  /// full contact or constraint buffer) does. stop: advance/reset throw std::runtime_error naming
  /// the time, the kind and our dof. count: the run continues as MuJoCo leaves it (after an
  /// instability: reset to qpos0 at rest), counted in MujocoPlant::warnings(). Either way nothing
  /// is printed or written to MUJOCO_LOG.TXT.
  enum class OnWarning { stop, count };
  OnWarning on_warning = OnWarning::stop;
  /// The ground's height profile (MjcfOptions::ground: one box per segment instead of the plane;
  /// docs/mujoco-plant.md, "Ground profile"). Flat: the plane.
  model::GroundProfile ground{};
};

class MujocoPlant final : public Plant {
 public:
  /// Exports and compiles `model`; throws std::invalid_argument (export) or std::runtime_error
  /// (MuJoCo). The plant starts at MuJoCo's qpos0 at rest, t = 0, zero inputs.
  explicit MujocoPlant(const model::Model& model, const MujocoPlantOptions& options = {});
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  // ---- the sampled-data loop ----
  /// Our state into MuJoCo (the inputs set before stay).
  void reset(const model::State& state, double t = 0.0) override;
  void set_input(std::span<const double> u) override;
  /// mj_step to t_end (>= time(), else std::invalid_argument), landing on it exactly.
  void advance(double t_end) override;
  void set_external_force(int body, const ga::Vec3& force) override;
  /// Pending until the next advance, whose first step applies it as a force p / h (header).
  void apply_impulse(int body, const ga::Vec3& impulse) override;
  std::vector<PlantEvent> take_events() override { return std::exchange(events_, {}); }

  // ---- what it reports, in our coordinates ----
  const char* name() const override { return "mujoco"; }
  const model::Model& model() const override { return mj_.model(); }
  double time() const override { return t_; }
  const model::State& state() const override { return state_; }
  std::span<const double> dof_forces() const override { return forces_; }
  std::span<const char> dof_held() const override { return held_; }
  double energy() const override;

  const MujocoModel& mujoco() const { return mj_; }
  const mjData* mj_data() const { return d_; }
  /// Deepest penetration of the active contacts at the current state [m] (MuJoCo's contacts are
  /// soft); 0 without contact.
  double penetration() const;
  long steps() const { return steps_; }  ///< mj_step calls since construction

  /// MuJoCo warnings since construction, per kind (mjtWarning, indexed by mjWARN_*), each time
  /// MuJoCo raised one (a bad ctrl: at every evaluation of the step). With on_warning = stop:
  /// those of the step that stopped the run.
  const std::array<long, mjNWARNING>& warnings() const { return warnings_; }
  long warning_count() const;  ///< sum of warnings()
  std::vector<std::pair<std::string, long>> warning_counts() const override;  ///< every kind, by warning_name
  /// Short name of a mjtWarning kind: "inertia", "contact_full", "constraint_full", "vgeom_full",
  /// "bad_qpos", "bad_qvel", "bad_qacc", "bad_ctrl".
  static const char* warning_name(int kind);

 private:
  struct Tree;  // body coordinates from hinge coordinates (mechanics::complete_state)

  ga::Vec3 contact_force(int i, int& contact, int& efc_state) const;
  void classify(std::vector<char>& held);
  void record(const std::vector<char>& now, double at);
  void refresh();
  void check_warnings(double at);
  std::string where(int kind, int info) const;
  void set_xfrc(bool with_impulses, double h);

  MujocoModel mj_;
  mjData* d_ = nullptr;
  double timestep_;
  MujocoPlantOptions::OnWarning on_warning_;
  std::array<long, mjNWARNING> warnings_{};
  std::unique_ptr<Tree> tree_;
  std::vector<int> dof_of_joint_;     // MuJoCo joint id -> our dof (pin/slide tree joints), -1
  std::vector<int> contact_of_geom_;  // MuJoCo geom id -> layout contact, -1

  double t_ = 0.0;
  long steps_ = 0;
  std::vector<double> u_;
  std::vector<ga::Vec3> external_force_, pending_impulse_;  // per our body ([0] ground, unused)
  bool impulse_pending_ = false;
  model::State state_;
  std::vector<double> forces_;
  std::vector<char> held_;
  // Per dof at the last classification: the constraint's velocity (efc_vel: approach < 0) and
  // force, the values of the events.
  std::vector<double> row_velocity_, row_force_;
  std::vector<PlantEvent> events_;
};

}  // namespace dyadic::sim
