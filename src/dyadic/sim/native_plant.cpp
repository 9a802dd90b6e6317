#include "dyadic/sim/native_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dyadic/lsq/plan.hpp"
#include "dyadic/lsq/sparse_solve.hpp"
#include "dyadic/mechanics/bounds.hpp"
#include "dyadic/mechanics/dynamics.hpp"
#include "dyadic/mechanics/energy.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/position_increment.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/mechanics/task.hpp"
#include "dyadic/sim/integrator.hpp"

namespace dyadic::sim {

using ga::Vec3;
using model::DofKind;

namespace {

// Weights of the projections (docs/plant.md): constraints (D1) against the pull towards the
// unprojected state (D0); held dofs are kept by a D0 as heavy as the constraints.
constexpr double kFree = 1e-8, kHard = 1e12;
constexpr double kArm = 1e-11;  // [m or sin(phi/2)] how far beyond a bound its event fires
constexpr double kReleaseForce = 1e-9;  // [N or N m] a held dof is released below minus this

// Puts a dof exactly on a bound value (pins: b' = value, a' = sqrt(1 - b'^2) >= 0; no trigonometry).
void snap(const model::Model& m, model::State& s, int d, double value) {
  const model::Dof& dof = m.dofs[d];
  if (dof.kind == DofKind::translation) {
    s.s[dof.index_in_kind] = value;
    return;
  }
  const double b = std::clamp(value, -1.0, 1.0);
  s.link_spinor[m.hinges[dof.hinge].links[dof.link].spinor] = {std::sqrt(1.0 - b * b), b * dof.axis};
}

bool pin_bounded(const model::Dof& d) { return d.lower > -1.0 || d.upper < 1.0; }

}  // namespace

struct NativePlant::Impl final : OdeSystem {
  const model::Model& m;
  NativePlantOptions opt;
  // A non-flat ground profile (opt.ground): its contacts, per dof the contact it belongs to (normal
  // or tangent, else -1) and the slope under each contact's dofs at the state of the last solve.
  bool terrain = false;
  std::vector<model::GroundContact> gc;
  std::vector<int> contact_of;
  std::vector<double> slope;
  mechanics::Dynamics plain_dyn;
  // The dynamics in use: plain_dyn until the first external force or impulse, then one whose
  // Newton rows take them (built then, once: the extra b entries cost every solve something).
  std::unique_ptr<mechanics::Dynamics> forced_dyn;
  mechanics::Dynamics* dyn = &plain_dyn;
  std::vector<Vec3> external_force, external_impulse;  // per body ([0] ground, unused)
  mechanics::Task pos, vel;
  lsq::Plan pos_plan, vel_plan;
  lsq::Workspace pos_ws, vel_ws;
  lsq::ProblemData pos_v, vel_v;
  mechanics::Kinematics kin;
  std::unique_ptr<Integrator> integrator;
  model::State st, scratch;
  std::vector<double> y, z_pos, z_vel, u, forces, constraint;
  std::vector<char> held;
  std::vector<int> side;        // per dof: -1 held at lower, +1 at upper (0: free, or sticking)
  std::vector<int> unilateral;  // dofs with bounds or contacts; events 2k (lower), 2k+1 (upper)
  std::vector<int> tangential;  // contact dofs with friction; events 2 U + k (stick -> slip, slide -> stop)
  std::vector<double> sliding;  // per dof: sgn(v) while sliding, else 0
  std::vector<PlantEvent> events_out;
  double t = 0.0;
  Statistics stats;
  // The last forward dynamics solved at a y vector (rhs, events, boundary test): the same state
  // with the same inputs and the same held/sliding sets is not solved again (the first stage of a
  // step and the event functions at its start share the boundary test's solve).
  std::vector<double> cache_y, cache_u, cache_sliding;
  std::vector<char> cache_held;
  bool cache_valid = false;
  bool cache_hit(std::span<const double> v) const {
    return cache_valid && std::equal(v.begin(), v.end(), cache_y.begin()) && cache_u == u && cache_held == held &&
           cache_sliding == sliding;
  }
  void cache_store(std::span<const double> v) {
    std::copy(v.begin(), v.end(), cache_y.begin());
    cache_u = u, cache_held = held, cache_sliding = sliding, cache_valid = true;
  }
  const mechanics::DynamicsResult& forward_y(std::span<const double> v) {  // scratch = unpack(v) already
    const std::span<const double> h = slopes(scratch);  // also on a hit: the slopes of the cached solve
    if (!cache_hit(v)) dyn->forward(scratch, u, held, sliding, body_forces(), h), cache_store(v);
    return dyn->result();
  }

  // ---- the ground profile (opt.ground; without one every helper is the flat ground's)
  double contact_x(const model::State& s, int k) const { return gc[k].x_offset + s.s[m.dofs[gc[k].tangent].index_in_kind]; }
  // The slopes under the contacts at s (stored in `slope` for the forces of the solve that follows).
  std::span<const double> slopes(const model::State& s) {
    if (!terrain) return {};
    for (int k = 0; k < static_cast<int>(gc.size()); ++k) slope[gc[k].normal] = slope[gc[k].tangent] = opt.ground.slope(contact_x(s, k));
    return slope;
  }
  bool on_profile(int d) const { return terrain && contact_of[d] >= 0 && m.dofs[d].contact_normal; }
  // The lower bound of dof d at s: a contact normal's surface, raised by h(x) under the contact.
  double lower_of(const model::State& s, int d) const {
    const model::Dof& dof = m.dofs[d];
    if (!dof.contact_normal) return dof.lower;
    return on_profile(d) ? dof.surface() + opt.ground.height(contact_x(s, contact_of[d])) : dof.surface();
  }
  // Normal force of a held bound or contact (>= 0 pushing at a lower bound) and the friction force
  // of a tangential dof, from the last solve: on a profile f_a . n and f_a . t with n = (-h', 1),
  // t = (1, h') normalised (the contact's slides carry no drive or passive force: ground_contacts).
  double normal_force(int d) const {
    if (!on_profile(d)) return dyn->constraint_force(d);
    const double h = slope[d], fx = dyn->dof_force(gc[contact_of[d]].tangent), fy = dyn->dof_force(d);
    return (fy - h * fx) / std::sqrt(1.0 + h * h);
  }
  double tangent_force(int t) const {
    if (!terrain || contact_of[t] < 0) return dyn->constraint_force(t);
    const double h = slope[t], fx = dyn->dof_force(t), fy = dyn->dof_force(gc[contact_of[t]].normal);
    return (fx + h * fy) / std::sqrt(1.0 + h * h);
  }
  // Rate of dof d along the contact normal: n . (sdot'_t, sdot'_n) on a profile.
  double normal_rate(const model::State& s, int d) const {
    if (!on_profile(d)) return dof_rate(s, d);
    const int t = gc[contact_of[d]].tangent;
    const double h = opt.ground.slope(contact_x(s, contact_of[d]));
    return (dof_rate(s, d) - h * dof_rate(s, t)) / std::sqrt(1.0 + h * h);
  }
  // y in mechanics::StateVector's layout; the offsets of its blocks for the right-hand side.
  mechanics::StateVector sv;
  size_t oR = 0, oX = 0, oS = 0, os = 0, ow = 0, oV = 0, oth = 0, osd = 0, ny = 0;

  Impl(const model::Model& model, const NativePlantOptions& o)
      : m(model),
        opt(o),
        terrain(!o.ground.flat()),
        plain_dyn(model, lsq::Strategy::best, false, terrain),
        external_force(model.bodies.size()),
        external_impulse(model.bodies.size()),
        pos(model, mechanics::TaskKind::position),
        vel(model, mechanics::TaskKind::velocity),
        pos_plan(lsq::analyze(pos.pattern())),
        vel_plan(lsq::analyze(vel.pattern())),
        pos_ws(pos_plan),
        vel_ws(vel_plan),
        kin(model),
        st(model),
        scratch(model),
        z_pos(pos.n()),
        z_vel(vel.n()),
        u(model.actuators.size(), 0.0),
        forces(model.dofs.size(), 0.0),
        constraint(model.dofs.size(), 0.0),
        held(model.dofs.size(), 0),
        side(model.dofs.size(), 0),
        sliding(model.dofs.size(), 0.0),
        sv(model) {
    if (terrain) {
      gc = model::ground_contacts(m);  // throws for a model whose contacts cannot follow a profile
      contact_of.assign(m.dofs.size(), -1), slope.assign(m.dofs.size(), 0.0);
      for (int k = 0; k < static_cast<int>(gc.size()); ++k) contact_of[gc[k].normal] = contact_of[gc[k].tangent] = k;
    }
    const size_t N = m.bodies.size() - 1, L = m.num_link_spinors, nr = m.num_rotation_dofs, nt = m.num_translation_dofs();
    oR = 0, oX = oR + 4 * N, oS = oX + 3 * N, os = oS + 4 * L, ow = os + nt, oV = ow + 3 * N, oth = oV + 3 * N, osd = oth + nr;
    ny = osd + nt;
    if (ny != static_cast<size_t>(sv.size())) throw std::logic_error("native plant: state layout differs from StateVector");
    y.assign(ny, 0.0);
    cache_y.assign(ny, 0.0);
    pos_v = {std::vector<double>(pos.pattern().nnz()), std::vector<double>(pos.m(), 0.0), std::vector<double>(pos.m(), 1.0),
             std::vector<double>(pos.n(), 0.0), std::vector<double>(pos.n(), kFree)};
    vel_v = {std::vector<double>(vel.pattern().nnz()), std::vector<double>(vel.m(), 0.0), std::vector<double>(vel.m(), kHard),
             std::vector<double>(vel.n(), 0.0), std::vector<double>(vel.n(), 1.0)};
    for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d) {
      const model::Dof& dof = m.dofs[d];
      const bool bounded = dof.kind == DofKind::translation ? (std::isfinite(dof.lower) || std::isfinite(dof.upper))
                                                            : (m.hinges[dof.hinge].links[dof.link].rotation == model::RotationKind::pin && pin_bounded(dof));
      if (bounded || dof.contact_normal) unilateral.push_back(d);
      if (dof.friction > 0.0 && dof.friction_normal >= 0) tangential.push_back(d);
    }
    if (opt.method == NativePlantOptions::Method::kutta_merson) {
      KuttaMersonOptions k;
      k.rtol = opt.rtol, k.atol = opt.atol, k.max_step = opt.max_step, k.max_steps = opt.max_steps;
      integrator = std::make_unique<KuttaMerson>(ny, k);
    } else {
      Rk4Options r;
      r.step = opt.rk4_step, r.max_steps = opt.max_steps;
      integrator = std::make_unique<ClassicalRk4>(ny, r);
    }
  }

  // ---- state <-> y
  void pack(const model::State& s) { pack_to(s, y); }
  void pack_to(const model::State& s, std::span<double> y) const { sv.pack(s, y); }
  void unpack(std::span<const double> v, model::State& s) const { sv.unpack(v, s); }

  // ---- OdeSystem
  size_t dimension() const override { return ny; }

  void rhs(double, std::span<const double> v, std::span<double> dv) override {
    unpack(v, scratch);
    const mechanics::DynamicsResult& r = forward_y(v);
    for (int b = 1; b <= m.num_bodies(); ++b) {
      const size_t i = b - 1;
      const ga::Spinor dR = 0.5 * ga::times_i(scratch.R[b], scratch.omega[b]);  // dR/dt = 1/2 R i omega
      dv[oR + 4 * i] = dR.a;
      for (int k = 0; k < 3; ++k) {
        dv[oR + 4 * i + 1 + k] = dR.b[k];
        dv[oX + 3 * i + k] = scratch.Xdot[b][k];
        dv[ow + 3 * i + k] = r.acc.omegadot[b][k];
        dv[oV + 3 * i + k] = r.acc.Xddot[b][k];
      }
    }
    for (const auto& h : m.hinges)
      for (const auto& link : h.links) {
        if (link.spinor < 0) continue;
        Vec3 w;  // theta'_aj in the frame of link j + 1
        for (int d : link.rotation_dofs) w += scratch.theta[m.dofs[d].index_in_kind] * m.dofs[d].axis;
        const ga::Spinor dS = 0.5 * ga::times_i(scratch.link_spinor[link.spinor], w);
        dv[oS + 4 * link.spinor] = dS.a;
        for (int k = 0; k < 3; ++k) dv[oS + 4 * link.spinor + 1 + k] = dS.b[k];
      }
    for (size_t d = 0; d < m.dofs.size(); ++d) {
      const model::Dof& dof = m.dofs[d];
      if (dof.kind == DofKind::rotation) dv[oth + dof.index_in_kind] = r.acc.qddot[d];
      else dv[os + dof.index_in_kind] = scratch.sdot[dof.index_in_kind], dv[osd + dof.index_in_kind] = r.acc.qddot[d];
    }
    ++stats.rhs_evaluations;
  }

  void project(double, std::span<double> v) override {
    unpack(v, scratch);
    project_state(scratch);
    pack_to(scratch, v);
    ++stats.projections;
  }

  size_t event_count() const override { return 2 * unilateral.size() + tangential.size(); }
  EventDirection event_direction(size_t) const override { return EventDirection::falling; }

  // Free side: the gap to the bound. Held side: the constraint force in the admissible direction
  // (pushing), which falls through zero when the joint would have to pull.
  void events(double, std::span<const double> v, std::span<double> g) override {
    unpack(v, scratch);
    bool any_held = false;
    for (size_t d = 0; d < m.dofs.size(); ++d) any_held = any_held || held[d] || sliding[d] != 0.0;
    if (any_held) forward_y(v);
    for (size_t k = 0; k < unilateral.size(); ++k) {
      const int d = unilateral[k];
      const model::Dof& dof = m.dofs[d];
      if (held[d]) {
        const double f = normal_force(d);
        g[2 * k] = side[d] < 0 ? f + kReleaseForce : 1.0;
        g[2 * k + 1] = side[d] > 0 ? -f + kReleaseForce : 1.0;
      } else {
        // The gap, armed a hair (kArm) beyond the bound: a dof released exactly on its bound has gap
        // 0, and an event that starts at 0 would not fire if the dof moved back into the bound.
        const double lower = lower_of(scratch, d);
        g[2 * k] = std::isfinite(lower) ? mechanics::bound_gap(m, scratch, d, -1, lower) + kArm : 1.0;
        g[2 * k + 1] = std::isfinite(dof.upper) ? mechanics::bound_gap(m, scratch, d, 1, dof.upper) + kArm : 1.0;
      }
    }
    // Friction: sticking lasts while |f_t| <= mu f_n; sliding until the velocity reaches zero.
    const size_t base = 2 * unilateral.size();
    for (size_t k = 0; k < tangential.size(); ++k) {
      const int d = tangential[k];
      if (held[d]) g[base + k] = m.dofs[d].friction * normal_force(m.dofs[d].friction_normal) - std::abs(tangent_force(d));
      else if (sliding[d] != 0.0) g[base + k] = sliding[d] * dof_rate(scratch, d);
      else g[base + k] = 1.0;
    }
  }

  // ---- projections onto the constraints (docs/plant.md)
  double bound_value(const model::State& s, int d) const {
    return side[d] < 0 ? (on_profile(d) ? lower_of(s, d) : m.dofs[d].lower) : m.dofs[d].upper;
  }

  double position_residual(model::State& s) {
    kin.update(m, s);
    pos.fill(s, kin, pos_v.a, pos_v.b);
    double r = 0;
    for (int i = 0; i < pos.m(); ++i)
      if (pos.pattern().b_nonzero()[i]) r = std::max(r, std::abs(pos_v.b[i]));
    return r;
  }

  void project_state(model::State& s, int iterations = 6) {
    for (int b = 1; b <= m.num_bodies(); ++b) s.R[b] = ga::normalized(s.R[b]);
    for (auto& S : s.link_spinor) S = ga::normalized(S);
    for (size_t d = 0; d < m.dofs.size(); ++d)
      if (held[d] && side[d] != 0) snap(m, s, static_cast<int>(d), bound_value(s, static_cast<int>(d)));
    const mechanics::Layout& L = pos.layout();
    for (int it = 0; it < iterations && position_residual(s) > opt.projection_tol; ++it) {  // Gauss-Newton on (5.13)
      std::fill(pos_v.d0.begin(), pos_v.d0.end(), kFree);
      for (size_t d = 0; d < m.dofs.size(); ++d)
        if (held[d]) pos_v.d0[L.col_dof(m, static_cast<int>(d))] = kHard;
      // A contact sliding on a profile keeps its x too: moved by the projection, its snapped height
      // would be off by h' dx, which on a steep ramp grows from projection to projection.
      for (int k = 0; terrain && k < static_cast<int>(gc.size()); ++k)
        if (held[gc[k].normal]) pos_v.d0[L.col_dof(m, gc[k].tangent)] = kHard;
      lsq::solve(pos_plan, pos_v.view(), pos_ws, z_pos);
      mechanics::apply_position_increment(m, L, z_pos, s);
    }
    project_velocities(s);
  }

  // Least-squares projection of the velocities onto (5.16)-(5.17): nearest rates (D0 = 1) that
  // satisfy the rows (D1 = 1e12); held dofs' rates pinned to zero (a sliding contact's normal rate
  // on a ground profile to h' times its tangential rate: it slides along the segment under it).
  void project_velocities(model::State& s) {
    kin.update(m, s);
    vel.fill(s, kin, vel_v.a, vel_v.b);
    const mechanics::Layout& L = vel.layout();
    mechanics::rates_to_z(m, L, s, vel_v.zd);
    std::fill(vel_v.d0.begin(), vel_v.d0.end(), 1.0);
    for (size_t d = 0; d < m.dofs.size(); ++d)
      if (held[d]) {
        const int col = L.col_dof(m, static_cast<int>(d));
        vel_v.zd[col] = 0.0, vel_v.d0[col] = kHard;
      }
    // A contact sliding on a profile: its point's velocity projected onto the segment's tangent
    // (1, h') and both rates pinned there (as its position in project_state).
    for (int k = 0; terrain && k < static_cast<int>(gc.size()); ++k) {
      if (!held[gc[k].normal] || held[gc[k].tangent]) continue;
      const double h = opt.ground.slope(contact_x(s, k));
      const double v = (dof_rate(s, gc[k].tangent) + h * dof_rate(s, gc[k].normal)) / (1.0 + h * h);
      const int ct = L.col_dof(m, gc[k].tangent), cn = L.col_dof(m, gc[k].normal);
      vel_v.zd[ct] = v, vel_v.d0[ct] = kHard, vel_v.zd[cn] = h * v;
    }
    lsq::solve(vel_plan, vel_v.view(), vel_ws, z_vel);
    mechanics::z_to_rates(m, L, z_vel, s);
  }

  // ---- unilateral logic
  double dof_rate(const model::State& s, int d) const { return mechanics::dof_rate(m, s, d); }

  void free_tangentials_of(int normal) {
    for (int t : tangential)
      if (m.dofs[t].friction_normal == normal) held[t] = 0, sliding[t] = 0.0;
  }

  // The boundary test (Table 6.2 generalized): a held bound or contact whose force would pull is
  // released (and the friction of a released contact with it); a sticking contact whose friction
  // force would exceed mu f_n slides, against the force that held it. Repeated until nothing
  // changes. Returns whether anything did.
  bool any_unilateral_active() const {
    for (size_t d = 0; d < m.dofs.size(); ++d)
      if (held[d] || sliding[d] != 0.0) return true;
    return false;
  }

  // One pass of the boundary test on the last solve's constraint forces (or, after an impulse
  // solve, impulses): a sticking contact beyond its cone slides, against what held it; only if
  // none does, a held bound or contact that pulls is released. Friction first: a negative normal
  // force under sticking may only be the sticking's doing. Returns whether anything changed.
  bool release_pass() {
    bool changed = false;
    int worst = -1;  // on a profile: only the contact furthest beyond its cone slides per pass
    double worst_excess = 0.0, worst_ft = 0.0;
    for (int d : tangential) {
      if (!held[d]) continue;
      const double ft = tangent_force(d), fn = normal_force(m.dofs[d].friction_normal);
      const double excess = std::abs(ft) - (m.dofs[d].friction * std::max(fn, 0.0) * (1 + 1e-12) + 1e-12);
      if (excess > 0.0 && terrain) {
        if (worst < 0 || excess > worst_excess) worst = d, worst_excess = excess, worst_ft = ft;
      } else if (excess > 0.0) {
        held[d] = 0, sliding[d] = ft > 0 ? -1.0 : 1.0, changed = true;
        events_out.push_back({t, d, "slip", ft});
      }
    }
    if (worst >= 0) {
      held[worst] = 0, sliding[worst] = worst_ft > 0 ? -1.0 : 1.0, changed = true;
      events_out.push_back({t, worst, "slip", worst_ft});
    }
    if (changed) return true;
    for (int d : unilateral) {
      if (!held[d]) continue;
      const double f = normal_force(d);
      // Released only when it really pulls: a force at round-off level (a dof resting on its
      // bound with nothing pressing) stays held, else it would chatter between held and free.
      if ((side[d] < 0 && f < -kReleaseForce) || (side[d] > 0 && f > kReleaseForce)) {
        held[d] = 0, side[d] = 0, changed = true;
        free_tangentials_of(d);
        events_out.push_back({t, d, "bound released", f});
      }
    }
    return changed;
  }

  bool settle(model::State& s) {
    if (!any_unilateral_active()) return false;  // nothing held, nothing sliding: nothing to test
    bool changed_any = false;
    for (int d : tangential)  // a sliding contact at rest (e.g. stopped by an impact elsewhere) sticks
      if (sliding[d] != 0.0 && std::abs(dof_rate(s, d)) < 1e-12) sliding[d] = 0.0, held[d] = 1;
    for (int pass = 0; pass < 10; ++pass) {
      cache_valid = false;
      dyn->forward(s, u, held, sliding, body_forces(), slopes(s));
      if (!release_pass()) {  // dyn holds the solve of s with the final sets
        pack_to(s, cache_y), cache_u = u, cache_held = held, cache_sliding = sliding, cache_valid = true;
        break;
      }
      changed_any = true;
    }
    return changed_any;
  }

  void hold(model::State& s, int d, int which) {
    const double approach = normal_rate(s, d);
    held[d] = 1, side[d] = which;
    snap(m, s, d, bound_value(s, d));
    for (int t : tangential)  // a contact made sticks first (the impact removes its sliding too)
      if (m.dofs[t].friction_normal == d) held[t] = 1, sliding[t] = 0.0;
    cache_valid = false;
    add_jump(s, dyn->impulse(s, held, {}, {}, slopes(s)));  // plastic impact
    events_out.push_back({t, d, which < 0 ? "lower bound reached" : "upper bound reached", approach});
    ++stats.events;
  }

  // The velocity jumps of an impulse solve (Dynamics::impulse) added to the rates of s.
  void add_jump(model::State& s, const mechanics::DynamicsResult& r) const {
    for (int b = 1; b <= m.num_bodies(); ++b) s.omega[b] += r.acc.omegadot[b], s.Xdot[b] += r.acc.Xddot[b];
    for (size_t k = 0; k < m.dofs.size(); ++k) {
      const model::Dof& dof = m.dofs[k];
      (dof.kind == DofKind::rotation ? s.theta : s.sdot)[dof.index_in_kind] += r.acc.qddot[k];
    }
  }

  // ---- external forces and impulses (Plant::set_external_force, apply_impulse)
  std::span<const Vec3> body_forces() const { return forced_dyn ? std::span<const Vec3>(external_force) : std::span<const Vec3>(); }
  void use_forced_dynamics() {
    if (!forced_dyn) forced_dyn = std::make_unique<mechanics::Dynamics>(m, lsq::Strategy::best, true, terrain), dyn = forced_dyn.get();
    cache_valid = false, forces_valid = false;
  }

  // An impulse p on `body` at its centre of mass: the momentum-level solve of a plastic impact
  // with p in the Newton rows, holding what is held. A held bound or contact whose share of the
  // impulse would pull is released (it separates), a sticking contact whose tangential share
  // exceeds mu times its normal one slides, and the solve is repeated until nothing changes (the
  // boundary test of settle() on impulses instead of forces). Then as after an impact: the
  // projection and the boundary test on forces.
  void kick(int body, const Vec3& p) {
    use_forced_dynamics();
    std::fill(external_impulse.begin(), external_impulse.end(), Vec3{});
    external_impulse[body] = p;
    for (int pass = 0; pass < 10; ++pass) {
      dyn->impulse(st, held, external_impulse, sliding, slopes(st));
      if (!release_pass()) break;
    }
    add_jump(st, dyn->result());
    for (int d : tangential)  // a contact sliding on keeps its friction against its new velocity
      if (sliding[d] != 0.0) {
        const double v = dof_rate(st, d);
        if (v != 0.0) sliding[d] = v > 0.0 ? 1.0 : -1.0;
      }
    ++stats.events;
    project_state(st);
    if (settle(st)) project_state(st);
    pack(st);
    cache_valid = false, forces_valid = false;
  }

  void friction_event(int d) {
    if (held[d]) return;  // stick -> slip is decided by settle() from the forces
    if (sliding[d] != 0.0) {  // the sliding velocity reached zero: stick (settle() may slide it back)
      sliding[d] = 0.0, held[d] = 1;
      events_out.push_back({t, d, "stick", 0.0});
    }
  }

  bool forces_valid = false;  // dof_forces / constraint_forces of the current state computed
  void update_forces() {
    forces_valid = true;
    cache_valid = false;
    dyn->forward(st, u, held, sliding, body_forces(), slopes(st));
    for (size_t d = 0; d < m.dofs.size(); ++d) forces[d] = dyn->dof_force(static_cast<int>(d));
    for (size_t d = 0; d < m.dofs.size(); ++d) constraint[d] = held[d] ? dyn->constraint_force(static_cast<int>(d)) : 0.0;
  }
};

NativePlant::NativePlant(const model::Model& model, const NativePlantOptions& options) : impl_(std::make_unique<Impl>(model, options)) {}
NativePlant::~NativePlant() = default;

const model::Model& NativePlant::model() const { return impl_->m; }

void NativePlant::reset(const model::State& state, double t) {
  Impl& p = *impl_;
  p.t = t;
  p.st = state;
  mechanics::complete_state(p.m, mechanics::spanning_tree(p.m), p.st, p.kin);
  std::fill(p.held.begin(), p.held.end(), 0), std::fill(p.side.begin(), p.side.end(), 0);
  std::fill(p.sliding.begin(), p.sliding.end(), 0.0);
  std::fill(p.external_force.begin(), p.external_force.end(), Vec3{});
  p.cache_valid = false;
  for (int d : p.unilateral) {  // dofs starting on (or beyond) a bound are held there
    const model::Dof& dof = p.m.dofs[d];
    const double lower = p.lower_of(p.st, d);
    if (std::isfinite(lower) && mechanics::bound_gap(p.m, p.st, d, -1, lower) <= 1e-12) p.held[d] = 1, p.side[d] = -1;
    else if (std::isfinite(dof.upper) && mechanics::bound_gap(p.m, p.st, d, 1, dof.upper) <= 1e-12) p.held[d] = 1, p.side[d] = 1;
  }
  for (int t : p.tangential)  // resting contacts start sticking
    if (p.held[p.m.dofs[t].friction_normal]) p.held[t] = 1;
  // The initial state may be far from consistent (loops closed only approximately): more
  // Gauss-Newton iterations than in the per-step projection, and an error if they do not converge.
  p.project_state(p.st, 100);
  if (p.settle(p.st)) p.project_state(p.st, 100);
  if (p.position_residual(p.st) > 1e3 * p.opt.projection_tol)
    throw std::runtime_error("native plant: the initial state cannot be made consistent (positional residual " +
                             std::to_string(p.position_residual(p.st)) + " after 100 corrections)");
  p.pack(p.st);
  p.forces_valid = false;  // computed when asked for (dof_forces, constraint_forces)
}

void NativePlant::set_input(std::span<const double> u) {
  if (u.size() != impl_->u.size()) throw std::invalid_argument("set_input: expected " + std::to_string(impl_->u.size()) + " inputs");
  std::copy(u.begin(), u.end(), impl_->u.begin());
  impl_->forces_valid = false;
}

void NativePlant::advance(double t_end) {
  Impl& p = *impl_;
  // A held dof whose force turned to pulling since the last instant (new input) is released now.
  if (p.settle(p.st)) p.pack(p.st);
  while (p.t < t_end) {
    const AdvanceResult r = p.integrator->advance(p, p.t, p.y, t_end);
    if (r.outcome == Outcome::reached_end) break;
    if (r.outcome != Outcome::event) {
      const std::string why =
          r.outcome == Outcome::step_too_small ? ": the error test needs a step below the smallest one (tolerance too tight or the dynamics singular)"
          : r.outcome == Outcome::too_many_steps ? ": more than " + std::to_string(p.opt.max_steps) + " steps in one sampling interval (tolerance too tight?)"
                                                 : "";
      throw std::runtime_error("native plant: integration failed at t = " + std::to_string(p.t) + why);
    }
    p.unpack(p.y, p.st);
    for (const EventHit& e : r.events) {
      if (e.index >= 2 * p.unilateral.size()) {
        p.friction_event(p.tangential[e.index - 2 * p.unilateral.size()]);
        continue;
      }
      const int d = p.unilateral[e.index / 2], which = e.index % 2 == 0 ? -1 : 1;
      if (!p.held[d]) {
        p.hold(p.st, d, which);
      } else if (p.side[d] == which) {
        p.held[d] = 0, p.side[d] = 0, ++p.stats.events;
        p.free_tangentials_of(d);
        p.events_out.push_back({p.t, d, "bound released", 0.0});
      }
    }
    p.project_state(p.st);
    if (p.settle(p.st)) p.project_state(p.st);
    p.pack(p.st);
  }
  p.unpack(p.y, p.st);
  const sim::Statistics& s = p.integrator->statistics();
  p.stats.steps = static_cast<long>(s.accepted), p.stats.rejected = static_cast<long>(s.rejected);
  p.forces_valid = false;  // computed when asked for (dof_forces, constraint_forces)
}

void NativePlant::set_external_force(int body, const ga::Vec3& force) {
  check_disturbance(impl_->m, body, force, "set_external_force");
  impl_->use_forced_dynamics();
  impl_->external_force[body] = force;
}

void NativePlant::apply_impulse(int body, const ga::Vec3& impulse) {
  check_disturbance(impl_->m, body, impulse, "apply_impulse");
  impl_->kick(body, impulse);
}

double NativePlant::time() const { return impl_->t; }
const model::State& NativePlant::state() const { return impl_->st; }
std::span<const double> NativePlant::dof_forces() const {
  if (!impl_->forces_valid) impl_->update_forces();
  return impl_->forces;
}
std::span<const double> NativePlant::constraint_forces() const {
  if (!impl_->forces_valid) impl_->update_forces();
  return impl_->constraint;
}
std::span<const char> NativePlant::dof_held() const { return impl_->held; }

std::vector<PlantEvent> NativePlant::take_events() {
  std::vector<PlantEvent> e;
  e.swap(impl_->events_out);
  return e;
}

double NativePlant::energy() const {
  const model::Model& m = impl_->m;
  const model::State& s = impl_->st;
  double E = mechanics::kinetic_and_gravity_energy(m, s);
  for (const model::Dof& dof : m.dofs) {  // springs: 4k (1 - cos((phi - rest)/2)) for pins, 1/2 k (s - rest)^2 for slides
    if (dof.stiffness == 0.0) continue;
    if (dof.kind == DofKind::translation) {
      const double x = s.s[dof.index_in_kind] - dof.rest;
      E += 0.5 * dof.stiffness * x * x;
    } else if (m.hinges[dof.hinge].links[dof.link].rotation == model::RotationKind::pin) {
      const ga::Spinor& S = s.link_spinor[m.hinges[dof.hinge].links[dof.link].spinor];
      E += 4.0 * dof.stiffness * (1.0 - (S.a * std::cos(0.5 * dof.rest) + ga::dot(S.b, dof.axis) * std::sin(0.5 * dof.rest)));
    }
  }
  return E;
}

double NativePlant::constraint_residual() const {
  Impl& p = *impl_;
  model::State s = p.st;
  double r = p.position_residual(s);
  p.kin.update(p.m, s);
  std::vector<double> a(p.vel.pattern().nnz()), b(p.vel.m(), 0.0);
  p.vel.fill(s, p.kin, a, b);
  const lsq::Pattern& pat = p.vel.pattern();
  std::vector<double> z(p.vel.n(), 0.0);
  mechanics::rates_to_z(p.m, p.vel.layout(), s, z);
  for (int i = 0; i < pat.rows(); ++i) {
    double v = 0;
    for (int e = pat.row_start()[i]; e < pat.row_start()[i + 1]; ++e) v += a[e] * z[pat.col_index()[e]];
    r = std::max(r, std::abs(v));
  }
  return r;
}

NativePlant::Statistics NativePlant::statistics() const { return impl_->stats; }

}  // namespace dyadic::sim
