// Update & Extrapolation (information processing level, section 6.1.2): every motion variable is
// corrected by its measurement, if it has one, and extrapolated to the next sampling time on its
// own, without the couplings between the variables (those are the task of the positional and
// velocity fits that follow):
//
//   x^(t + dt) = x^(t) + p_x (x_s(t) - x^(t)) + dt xdot^(t)                              (6.6)
//
// Optionally (k_q_qdot, k_qdot_q) a measured dof's coordinate and rate are corrected by both of
// its innovations, q^ += p_q dq + k_q_qdot dv, v^ += k_qdot_q dq + p_qdot dv: the steady-state
// Kalman gain of steady_state_fusion.hpp, of which (6.6) is the diagonal. Ours: in a cycle in which
// a contact switch has come on (an impact, which the predicted rates do not contain) the rates
// are taken as measured whatever p; with p = 1 (the thesis) this changes nothing.
//
// Positions are extrapolated with the (corrected) rates, rates with the accelerations the
// dynamical constraints predicted in the previous cycle; body and link spinors by (3.47). On the
// first cycle (or after reset) the estimate is built from the measurement alone: measured hinge
// coordinates and rates, the others zero, the bodies along a spanning tree, and then made
// consistent with every constraint (loops, contacts that are on) by Gauss-Newton steps of the
// positional task and one solve of the velocity task in which the measurements and the contacts
// weigh 1 and everything else 1e-6 — so unmeasured coordinates (the feet's slides) start where the
// measured ones put them.
//
// Contact switches (6.19), if `contact` names their signal: a switch that is on measures s' = 0 of
// its contact normal dof (the surface: the dof's lower bound) and, since impacts are plastic and a
// held contact does not move, its rate 0, and the tangential rate of that contact 0 too: the
// estimate assumes a point on the ground sticks (the coordination level keeps the contact forces
// inside the friction cone, Table 6.13; a sliding foot is misestimated). A switch that is off keeps
// s' above the surface.
// This is how the feet make the floating torso observable (section 6.2.2): the positional and
// velocity fits then move the bodies to these contacts.
//
// Inputs:  <measurement q> [measured dofs], <measurement qdot> [measured dofs], <contact> [contacts],
//          <estimate> [state] (previous cycle: the estimate at t), <accelerations> (previous cycle)
// Outputs: <extrapolated> [state] (the estimate at t + dt, not yet consistent)
#pragma once

#include <string>
#include <vector>

#include "dyadic/control/node.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

struct UpdateExtrapolationOptions {
  std::vector<int> measured;            ///< Model::dofs indices, the order of the measurement signals
  /// (6.6)'s p per measured dof, in [0, 1], and the cross gains of a steady-state Kalman gain (the
  /// rate's innovation added to the coordinate, the coordinate's to the rate); empty: p 1, gains 0.
  FusionGains fusion;
  double dt = 0.01;                     ///< extrapolation horizon [s] (the sampling period)
  std::string q = "meas.q", qdot = "meas.qdot";
  std::string contact;                  ///< the contact switches' signal (one per contact normal dof), or none
  std::string estimate = "estimate", accelerations = "accelerations", output = "extrapolated";
};

class UpdateExtrapolation final : public Node {
 public:
  /// Throws std::invalid_argument on a ball dof among the measured ones, sizes or p outside [0, 1].
  UpdateExtrapolation(const model::Model& model, UpdateExtrapolationOptions options, std::string name = "update & extrapolation");
  void bind(const Signals& signals) override;
  void evaluate(Signals& signals) override;
  void reset() override { initialized_ = false; }

 private:
  void initialize(std::span<const double> q, std::span<const double> qdot);
  const model::Model& m_;
  UpdateExtrapolationOptions o_;
  mechanics::StateVector sv_;
  std::vector<mechanics::TreeHinge> tree_;
  mechanics::Kinematics kin_;
  model::State s_;
  void apply_contacts(std::span<const double> c);
  void make_consistent(std::span<const double> c);
  mechanics::Task pos_task_, vel_task_;
  LsqTask pos_lsq_, vel_lsq_;
  std::vector<int> link_of_dof_;  ///< pin dofs: Link::spinor of their link, else -1
  std::vector<int> contact_normal_, contact_tangent_;  ///< per switch: its normal dof, its tangential dof or -1
  std::vector<char> was_on_;  ///< per switch: on in the previous cycle
  SignalId q_, qdot_, est_, acc_, out_, contact_;
  bool initialized_ = false;
};

}  // namespace dyadic::control
