#include "dyadic/control/biped_controller.hpp"

#include <algorithm>
#include <stdexcept>

#include "dyadic/control/biped_contact_forces.hpp"
#include "dyadic/control/biped_demanded_accelerations.hpp"
#include "dyadic/control/biped_feet_coordination.hpp"
#include "dyadic/control/biped_state_detection.hpp"
#include "dyadic/control/biped_velocity_demand.hpp"
#include "dyadic/control/boundary_test.hpp"
#include "dyadic/control/constraint_fits.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/update_extrapolation.hpp"
#include "dyadic/control/weights.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::control {

std::unique_ptr<Graph> build_biped_controller(const model::Model& m, const std::vector<int>& measured,
                                              const BipedControllerOptions& o) {
  const BipedParts p(m, o.names);
  for (const model::Actuator& a : m.actuators)
    for (const auto& drive : a.drives)
      if (std::find(measured.begin(), measured.end(), drive.dof) == measured.end())
        throw std::invalid_argument("biped controller: the actuated dof '" + m.dofs[drive.dof].name + "' must be measured");
  if (o.velocity.empty()) throw std::invalid_argument("biped controller: the demanded velocity needs at least one point");

  auto g = std::make_unique<Graph>();
  const int nm = static_cast<int>(measured.size());
  g->input("meas.q", nm, "measured joint angles");
  g->input("meas.qdot", nm, "measured joint rates");
  g->input("meas.contact", p.num_switches, "contact switches (6.19)");
  g->input("time", 1, "t [s]");

  // ---- information processing -------------------------------------------------------------
  UpdateExtrapolationOptions ue;
  ue.measured = measured, ue.dt = o.period, ue.contact = "meas.contact";
  ue.fusion = o.fusion;
  g->add(std::make_unique<UpdateExtrapolation>(m, ue));
  const auto body_name = [&](int b) { return m.bodies[b].name; };
  ConstraintFitOptions pos, vel;  // Tables G.1, G.2
  pos.body_d0 = 1e-4, vel.body_d0 = 1e-10, pos.dof_d0 = 1e-2, vel.dof_d0 = 1e-8;
  for (int foot : {p.foot_r, p.foot_l}) pos.d0["drot:" + body_name(foot) + ".z"] = pos.d0["dX:" + body_name(foot) + ".x"] =
                                            pos.d0["dX:" + body_name(foot) + ".y"] = 1e-8;
  vel.d0["rot:" + body_name(p.torso) + ".z"] = vel.d0["X:" + body_name(p.torso) + ".x"] = vel.d0["X:" + body_name(p.torso) + ".y"] = 1e-8;
  pos.contact = vel.contact = "meas.contact";
  pos.hold_off_contacts_at_surface = o.hold_off_contacts;
  for (const BipedContact& c : p.contacts) {
    const std::string pin = m.dofs[c.pin].name, t = m.dofs[c.tangent].name, n = m.dofs[c.normal].name;
    pos.d0["dq:" + pin] = 0.0, pos.d0["dq:" + t] = 1.0, pos.d0["dq:" + n] = 1e-2;
    vel.d0["q:" + pin] = 1e-10, vel.d0["q:" + t] = 1.0;
    // Ours: a contact switch that is on measures sdot' = 0 (update & extrapolation), so the normal
    // rate is held like the tangential one (G.2 has 1e-8); a point in the air follows its chain.
    vel.d0["q:" + n] = 1.0;
    pos.d0_without_contact["dq:" + t] = pos.d0_without_contact["dq:" + n] = 1e-10;
    vel.d0_without_contact["q:" + t] = vel.d0_without_contact["q:" + n] = 1e-10;
  }
  g->add(std::make_unique<ConstraintFit>(m, mechanics::TaskKind::position, pos));
  g->add(std::make_unique<ConstraintFit>(m, mechanics::TaskKind::velocity, vel));

  // ---- coordination -------------------------------------------------------------------------
  auto est = std::make_shared<EstimateKinematics>(m);
  g->add(std::make_unique<EstimateKinematicsNode>(est));
  VelocityDemandOptions vdo;
  vdo.velocity = o.velocity, vdo.period = o.period, vdo.mean_gain = o.mean_gain, vdo.mean_tau = o.mean_tau;
  vdo.backward_below = o.backward_below, vdo.backward_tau = o.backward_tau;
  g->add(std::make_unique<VelocityDemand>(p, est, vdo));
  BoundaryTestOptions bt;
  bt.dofs = {p.knee_r, p.ankle_r, p.knee_l, p.ankle_l, p.arm_dofs[1], p.arm_dofs[3]};
  for (const BipedContact& c : p.contacts) bt.contacts.push_back(c.normal);
  bt.k = 1.0 / o.period, bt.contact_eps = o.contact_eps, bt.contact_weight = "contact weights";
  bt.static_speed = o.static_speed;
  if (o.keep_contacts) bt.contact_keep = "contacts kept", bt.release_force = o.release_force;
  const std::vector<int> bounded = bounded_dofs(m, bt);
  StateDetectionOptions sd;
  sd.boundary_width = static_cast<int>(bounded.size());
  sd.is_hysteresis = o.is_hysteresis;
  sd.heel_off_latch = o.heel_off_latch, sd.toe_off = o.toe_off, sd.is_mirrored = o.is_mirrored;
  sd.backward_start = o.backward_start, sd.backward_end = o.backward_end;
  for (int i = 0; i < 4; ++i)
    sd.tb_index[i] = static_cast<int>(std::find(bounded.begin(), bounded.end(), p.contacts[i].normal) - bounded.begin());
  g->add(std::make_unique<StateDetection>(p, est, sd));
  FeetCoordinationOptions fc;
  fc.lead = o.lead, fc.step_height = o.step_height;
  fc.backward_lead = o.backward_lead;
  g->add(std::make_unique<FeetCoordination>(p, est, fc));
  ContactForcesOptions cf;
  cf.height = o.height, cf.mu0 = m.dofs[p.contacts[0].tangent].friction;
  cf.balance_gain = o.balance_gain, cf.balance_one_sided = o.balance_one_sided;
  cf.backward_heel_share = o.backward_heel_share, cf.backward_heel_weight = o.backward_heel_weight;
  g->add(std::make_unique<DemandedContactForces>(m, p, est, cf));
  DemandedAccelerationsOptions da;
  da.swing_lift = o.swing_lift, da.foot_level_k = o.foot_level_k, da.knee_flex = o.knee_flex;
  da.ball_damping = o.ball_damping, da.ball_weight = o.ball_weight, da.heel_roll = o.heel_roll;
  da.heel_down = o.backward_heel_down, da.heel_down_forward = o.heel_down_forward;
  da.knee_bend = o.backward_knee_bend, da.knee_width = o.backward_knee_width;
  auto& acc = g->add(std::make_unique<DemandedAccelerations>(m, p, est, da));

  // ---- execution ----------------------------------------------------------------------------
  DynamicalConstraintsOptions dyn;  // Table G.3
  dyn.kinematics = est;
  const mechanics::Task task(m, mechanics::TaskKind::dynamics);
  const mechanics::Layout& L = task.layout();
  for (size_t a = 0; a < m.actuators.size(); ++a) dyn.d0[task.column_name(L.col_u(static_cast<int>(a)))] = 1e-19;
  for (int b : {p.shank_r, p.shank_l, p.arms[0], p.arms[1], p.arms[2], p.arms[3]})
    dyn.d0["ddX:" + body_name(b) + ".x"] = dyn.d0["ddX:" + body_name(b) + ".y"] = 1e-19;
  for (const BipedContact& c : p.contacts) dyn.d0["ddq:" + m.dofs[c.pin].name] = 1e-19;
  const int count = acc.count();
  for (int i = 0; i < count; ++i)
    dyn.demands.push_back({acc.demand_columns()[i], "acceleration demand", "acceleration weights", i, count});
  const std::string torso = body_name(p.torso);
  const std::string torso_cols[] = {"ddrot:" + torso + ".z", "ddX:" + torso + ".x", "ddX:" + torso + ".y"};
  for (int i = 0; i < 3; ++i) dyn.demands.push_back({torso_cols[i], "torso demand", "torso weights", i, 3});
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 2; ++k)
      dyn.demands.push_back({"f:" + m.hinges[p.contacts[c].hinge].name + (k == 0 ? ".x" : ".y"), "contact force demand",
                             "contact force weights", 2 * c + k, 8});
  dyn.bounded = bounded;
  // The contacts state detection wants kept (TB_d_a2 of Table 6.10) never pull (docs/biped.md).
  for (int c = 0; c < 4 && o.force_floors; ++c)
    dyn.floors.push_back({p.contacts[c].normal, "f:" + m.hinges[p.contacts[c].hinge].name + ".y", "fuzzy", fuzzy::TB_d4 + c, fuzzy::count,
                          o.friction_margin > 0});
  dyn.friction_margin = o.friction_margin;
  dyn.floor_passes = o.friction_margin > 0 ? 4 : 3;  // a cap may need one pass more
  dyn.predict_with_limits = true;
  dyn.d1 = o.dynamics_d1;
  g->add(std::make_unique<DynamicalConstraints>(m, dyn));
  g->add(std::make_unique<BoundaryTest>(m, bt));
  // Before the first boundary test the contacts count as active (a standing start): the first
  // cycle's dynamics then predict a supported robot; a contact that is off is released at once.
  std::vector<double> active(bounded.size(), 0.0);
  for (size_t i = bt.dofs.size(); i < bounded.size(); ++i) active[i] = 1.0;
  g->initial("boundary active", active);
  g->initial("boundary weight", active);
  g->finalize();
  return g;
}

}  // namespace dyadic::control
