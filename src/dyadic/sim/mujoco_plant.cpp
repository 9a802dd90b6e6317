// The MuJoCo plant (mujoco_plant.hpp, docs/mujoco-plant.md).
#include "dyadic/sim/mujoco_plant.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "dyadic/mechanics/energy.hpp"
#include "dyadic/mechanics/forward_kinematics.hpp"

namespace dyadic::sim {

using ga::Vec3;
using model::MjcfJoint;

namespace {

model::MjcfOptions mjcf_options(const MujocoPlantOptions& o) {
  if (!(o.timestep > 0.0)) throw std::invalid_argument("MujocoPlant: timestep must be positive");
  model::MjcfOptions m;
  m.drop_hinges = o.drop_hinges;
  m.timestep = o.timestep;
  m.integrator = o.integrator;
  m.contacts = o.contacts;
  m.contact_timeconst = o.contact_timeconst;
  m.stiff_limits = true;
  if (!o.ground.flat()) m.ground = o.ground;
  return m;
}

// Row i of the constraint Jacobian times f, added to out (nv), dense or sparse.
void add_row(const mjModel* m, const mjData* d, int i, double f, mjtNum* out) {
  if (mj_isSparse(m)) {
    for (int k = d->efc_J_rowadr[i]; k < d->efc_J_rowadr[i] + d->efc_J_rownnz[i]; ++k)
      out[d->efc_J_colind[k]] += d->efc_J[k] * f;
  } else {
    for (int v = 0; v < m->nv; ++v) out[v] += d->efc_J[i * m->nv + v] * f;
  }
}

// ---- MuJoCo's message handlers ----------------------------------------------------------------
// mju_user_warning / mju_user_error are process-global function pointers; unset, MuJoCo prints a
// warning and appends it to MUJOCO_LOG.TXT in the working directory (an error also exits). A
// HandlerScope lives on the stack of every plant call that runs MuJoCo: the first scope in the
// process installs the trampolines below (saving the handlers found), the last one restores them.
// The trampolines route what MuJoCo raises on a thread with an open scope to that scope (MuJoCo
// calls the handler on the thread that calls it) and anything else to the saved handlers, or to
// stderr: so plants on several threads work, each on its own thread, as long as nobody else
// changes the pointers meanwhile. The plant itself reads the kind and dof of a warning from
// mjData::warning (check_warnings); the handler only keeps MuJoCo from logging it.
std::mutex handler_mutex;
int open_scopes = 0;                              // guarded by handler_mutex
void (*saved_warning)(const char*) = nullptr;     // written before the trampolines go in
void (*saved_error)(const char*) = nullptr;
thread_local int scopes_on_this_thread = 0;

void warning_trampoline(const char* msg) {
  if (scopes_on_this_thread > 0) return;  // the plant reads it from mjData::warning
  if (saved_warning) saved_warning(msg);
  else std::fprintf(stderr, "MuJoCo warning: %s\n", msg);
}

// MuJoCo's errors (arena overflow, invalid arguments) must not return into MuJoCo: throw. MuJoCo's
// C frames carry unwind tables (.eh_frame), so the exception reaches the plant's caller; the
// plant's mjData is left as it was and must be reset() before further use.
void error_trampoline(const char* msg) {
  if (scopes_on_this_thread == 0 && saved_error) saved_error(msg);
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}

class HandlerScope {
 public:
  HandlerScope() {
    std::lock_guard lock(handler_mutex);
    if (open_scopes++ == 0) {
      saved_warning = mju_user_warning, saved_error = mju_user_error;
      mju_user_warning = warning_trampoline, mju_user_error = error_trampoline;
    }
    ++scopes_on_this_thread;
  }
  ~HandlerScope() {
    std::lock_guard lock(handler_mutex);
    --scopes_on_this_thread;
    if (--open_scopes == 0) mju_user_warning = saved_warning, mju_user_error = saved_error;
  }
  HandlerScope(const HandlerScope&) = delete;
  HandlerScope& operator=(const HandlerScope&) = delete;
};

// MuJoCo's own test for a bad number (mju_isBad): NaN, Inf or beyond mjMAXVAL.
bool bad(mjtNum x) { return !(x >= -mjMAXVAL && x <= mjMAXVAL); }

}  // namespace

struct MujocoPlant::Tree {
  std::vector<mechanics::TreeHinge> hinges;  // a spanning tree of all hinges
  mechanics::Kinematics kin;
};

MujocoPlant::MujocoPlant(const model::Model& model, const MujocoPlantOptions& options)
    : mj_(model, mjcf_options(options)), timestep_(options.timestep), on_warning_(options.on_warning) {
  HandlerScope handlers;
  const mjModel* m = mj_.mj_model();
  const model::Model& our = mj_.model();
  d_ = mj_makeData(m);
  try {
    tree_.reset(new Tree{mechanics::spanning_tree(our), mechanics::Kinematics(our)});
  } catch (const std::invalid_argument&) {
    // A body the hinges do not connect to the ground: floating roots from the body coordinates.
  }
  dof_of_joint_.assign(m->njnt, -1);
  for (int f = 0; f < static_cast<int>(our.dofs.size()); ++f)
    if (mj_.dof_address(f) >= 0) dof_of_joint_[mj_.joint_id(f)] = f;
  contact_of_geom_.assign(m->ngeom, -1);
  for (int c = 0; c < static_cast<int>(mj_.layout().contacts.size()); ++c) contact_of_geom_[mj_.contact_geom(c)] = c;
  u_.assign(our.actuators.size(), 0.0);
  external_force_.assign(our.bodies.size(), Vec3{});
  pending_impulse_.assign(our.bodies.size(), Vec3{});
  forces_.assign(our.dofs.size(), 0.0);
  held_.assign(our.dofs.size(), 0);
  row_velocity_.assign(our.dofs.size(), 0.0);
  row_force_.assign(our.dofs.size(), 0.0);
  mj_forward(m, d_);
  check_warnings(0.0);
  refresh();
  events_.clear();
}

MujocoPlant::~MujocoPlant() { mj_deleteData(d_); }

// The contact force on the touching body (beta) of MuJoCo contact i, world, our frame; its layout
// contact in `c` (-1 if the contact is not one of ours or is excluded) and its efc_state.
Vec3 MujocoPlant::contact_force(int i, int& c, int& efc_state) const {
  const mjContact& con = d_->contact[i];
  const int c1 = contact_of_geom_[con.geom1], c2 = contact_of_geom_[con.geom2];
  c = c2 >= 0 ? c2 : c1;
  if (c < 0 || con.efc_address < 0) return c = -1, Vec3{};
  efc_state = d_->efc_state[con.efc_address];
  mjtNum f[6];
  mj_contactForce(mj_.mj_model(), d_, i, f);  // contact frame; acts on geom2 along the normal
  Vec3 w;
  for (int k = 0; k < 3; ++k) w += f[k] * Vec3{con.frame[3 * k], con.frame[3 * k + 1], con.frame[3 * k + 2]};
  return model::from_mujoco(mj_.model().space, c2 >= 0 ? w : -w);
}

// dof_held (and the rows' velocities and forces) from MuJoCo's active constraints in d_.
void MujocoPlant::classify(std::vector<char>& out) {
  std::fill(out.begin(), out.end(), 0);
  for (int i = 0; i < d_->nefc; ++i) {
    if (d_->efc_type[i] != mjCNSTR_LIMIT_JOINT) continue;
    const int f = dof_of_joint_[d_->efc_id[i]];
    if (f < 0 || !(d_->efc_force[i] > 0.0)) continue;
    out[f] = 1, row_velocity_[f] = d_->efc_vel[i], row_force_[f] = d_->efc_force[i];
  }
  for (int i = 0; i < d_->ncon; ++i) {
    int c = -1, efc_state = 0;
    const Vec3 force = contact_force(i, c, efc_state);
    if (c < 0) continue;
    const model::MjcfContact& k = mj_.layout().contacts[c];
    const double fn = ga::dot(force, k.normal);
    if (!(fn > 0.0)) continue;
    out[k.normal_dof] = 1;
    row_velocity_[k.normal_dof] = d_->efc_vel[d_->contact[i].efc_address], row_force_[k.normal_dof] = fn;
    for (std::size_t t = 0; t < k.tangent_dofs.size(); ++t) {
      // Elliptic cone: "quadratic" = strictly inside the cone (static), "cone" = on it (sliding).
      out[k.tangent_dofs[t]] = k.friction > 0.0 && efc_state == mjCNSTRSTATE_QUADRATIC;
      row_force_[k.tangent_dofs[t]] = ga::dot(force, k.tangents[t]);
    }
  }
}

// Events for the changes from held_ to `now` at time `at`; then held_ = now.
void MujocoPlant::record(const std::vector<char>& now, double at) {
  const model::Model& m = mj_.model();
  for (std::size_t f = 0; f < now.size(); ++f) {
    if (now[f] == held_[f]) continue;
    const bool tangent = m.dofs[f].friction_normal >= 0 && !m.dofs[f].contact_normal;
    const char* what = tangent ? (now[f] ? "stick" : "slip") : (now[f] ? "bound reached" : "bound released");
    events_.push_back({at, static_cast<int>(f), what, now[f] && !tangent ? row_velocity_[f] : row_force_[f]});
  }
  held_ = now;
}

// Our state, held dofs and dof forces of the current MuJoCo state (after mj_forward).
void MujocoPlant::refresh() {
  const mjModel* m = mj_.mj_model();
  state_ = mj_.state(d_);
  std::vector<char> now(held_.size());
  classify(now);
  record(now, t_);
  // Tree dofs: actuator + passive + the dof's own limit and friction-loss constraint forces.
  std::vector<mjtNum> q(d_->qfrc_actuator, d_->qfrc_actuator + m->nv);
  for (int v = 0; v < m->nv; ++v) q[v] += d_->qfrc_passive[v];
  for (int i = 0; i < d_->nefc; ++i)
    if (d_->efc_type[i] == mjCNSTR_LIMIT_JOINT || d_->efc_type[i] == mjCNSTR_FRICTION_DOF) add_row(m, d_, i, d_->efc_force[i], q.data());
  forces_ = mj_.dof_vector(d_, q.data());
  for (double& f : forces_)
    if (std::isnan(f)) f = 0.0;  // loop and dropped dofs transmit nothing ...
  for (int i = 0; i < d_->ncon; ++i) {  // ... except contacts
    int c = -1, efc_state = 0;
    const Vec3 force = contact_force(i, c, efc_state);
    if (c < 0) continue;
    const model::MjcfContact& k = mj_.layout().contacts[c];
    forces_[k.normal_dof] += ga::dot(force, k.normal);
    for (std::size_t t = 0; t < k.tangent_dofs.size(); ++t) forces_[k.tangent_dofs[t]] += ga::dot(force, k.tangents[t]);
  }
}

void MujocoPlant::reset(const model::State& state, double t) {
  HandlerScope handlers;
  const mjModel* m = mj_.mj_model();
  model::State st = state;
  if (tree_) mechanics::complete_state(mj_.model(), tree_->hinges, st, tree_->kin);
  mj_resetData(m, d_);  // also zeroes xfrc_applied
  std::fill(external_force_.begin(), external_force_.end(), Vec3{});
  std::fill(pending_impulse_.begin(), pending_impulse_.end(), Vec3{});
  impulse_pending_ = false;
  mj_.set_state(d_, st);
  mj_.set_controls(d_, u_);
  d_->time = t_ = t;
  mj_forward(m, d_);
  check_warnings(t);
  refresh();
  events_.clear();
}

void MujocoPlant::set_input(std::span<const double> u) {
  if (u.size() != u_.size()) throw std::invalid_argument("MujocoPlant::set_input: one entry per actuator");
  u_.assign(u.begin(), u.end());
  mj_.set_controls(d_, u);
}

void MujocoPlant::set_external_force(int body, const Vec3& force) {
  check_disturbance(mj_.model(), body, force, "MujocoPlant::set_external_force");
  external_force_[body] = force;
  set_xfrc(false, 0.0);
}

void MujocoPlant::apply_impulse(int body, const Vec3& impulse) {
  check_disturbance(mj_.model(), body, impulse, "MujocoPlant::apply_impulse");
  pending_impulse_[body] += impulse;
  impulse_pending_ = true;
}

// xfrc_applied of every body: its external force, plus its pending impulse / h for a step of h.
void MujocoPlant::set_xfrc(bool with_impulses, double h) {
  const model::Model& our = mj_.model();
  for (int b = 1; b <= our.num_bodies(); ++b) {
    const Vec3 f = model::to_mujoco(our.space, with_impulses ? external_force_[b] + (1.0 / h) * pending_impulse_[b] : external_force_[b]);
    mjtNum* x = d_->xfrc_applied + 6 * mj_.body_id(b);
    x[0] = f.x, x[1] = f.y, x[2] = f.z, x[3] = x[4] = x[5] = 0.0;
  }
}

void MujocoPlant::advance(double t_end) {
  if (!(t_end >= t_)) throw std::invalid_argument("MujocoPlant::advance: t_end is before time()");
  if (t_end == t_) return;
  HandlerScope handlers;
  mjModel* m = mj_.mj_model();
  const double span = t_end - t_;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / timestep_ * (1 - 1e-12))));
  m->opt.timestep = span / static_cast<double>(n);
  std::vector<char> now(held_.size());
  // An impulse is p / h over the first step. A span far below the timestep (an impulse at 2.8 s is
  // before the sample at 280 * 0.01 = 2.8000000000000003 s) would make that force unbounded: the
  // impulse then waits for the next advance, which starts at the same instant to round-off.
  const bool impulse_now = impulse_pending_ && m->opt.timestep >= 0.5 * timestep_;
  for (long k = 1; k <= n; ++k) {
    if (k == 1 && impulse_now) set_xfrc(true, m->opt.timestep);
    mj_step(m, d_);
    if (k == 1 && impulse_now) {
      std::fill(pending_impulse_.begin(), pending_impulse_.end(), Vec3{});
      impulse_pending_ = false;
      set_xfrc(false, 0.0);
    }
    ++steps_;
    // MuJoCo tests qpos, qvel at the step's start and qacc at its first evaluation (d->time: the
    // step's start, or 0 if MuJoCo reset the data).
    check_warnings(t_ + static_cast<double>(k - 1) * m->opt.timestep);
    classify(now);  // constraints of the step's last evaluation (RK4: its 4th stage)
    record(now, k == n ? t_end : t_ + static_cast<double>(k) * m->opt.timestep);
  }
  if (on_warning_ == MujocoPlantOptions::OnWarning::stop) {
    // MuJoCo would see a bad qpos/qvel the last step made only at the next step: report it at
    // t_end rather than sample a NaN state.
    for (int i = 0; i < m->nq; ++i)
      if (bad(d_->qpos[i])) mj_warning(d_, mjWARN_BADQPOS, i);
    for (int i = 0; i < m->nv; ++i)
      if (bad(d_->qvel[i])) mj_warning(d_, mjWARN_BADQVEL, i);
    check_warnings(t_end);
  }
  d_->time = t_ = t_end;
  mj_forward(m, d_);  // positions, constraints and forces at t_end itself
  check_warnings(t_end);
  refresh();
}

// Takes the warnings MuJoCo raised since the last call out of mjData::warning (zeroing its counts:
// MuJoCo's reset keeps only the last warning's count, so they are summed here) and, with
// on_warning = stop, throws for the first.
void MujocoPlant::check_warnings(double at) {
  int first = -1;
  for (int k = 0; k < mjNWARNING; ++k) {
    if (d_->warning[k].number <= 0) continue;
    warnings_[k] += d_->warning[k].number;
    d_->warning[k].number = 0;
    if (first < 0) first = k;
  }
  if (first < 0 || on_warning_ != MujocoPlantOptions::OnWarning::stop) return;
  const int info = d_->warning[first].lastinfo;
  const char* what = "";
  switch (first) {
    case mjWARN_BADQPOS: what = "the simulation is unstable: NaN, Inf or huge position (qpos)"; break;
    case mjWARN_BADQVEL: what = "the simulation is unstable: NaN, Inf or huge velocity (qvel)"; break;
    case mjWARN_BADQACC: what = "the simulation is unstable: NaN, Inf or huge acceleration (qacc)"; break;
    case mjWARN_BADCTRL: what = "NaN, Inf or huge control (ctrl)"; break;
    case mjWARN_INERTIA: what = "the inertia matrix is (nearly) singular"; break;
    case mjWARN_CONTACTFULL: what = "MuJoCo's contact buffer is full"; break;
    case mjWARN_CNSTRFULL: what = "MuJoCo's constraint buffer is full"; break;
    default: what = "warning"; break;
  }
  throw std::runtime_error(fmt::format("MuJoCo plant stopped at t = {:.6g} s: {} {} [{}]", at, what,
                                       where(first, info), warning_name(first)));
}

// Where MuJoCo's warning `kind` with its info (a MuJoCo dof, qpos index, actuator or size) points,
// in our names: "at dof 'phi' (MuJoCo DOF 0)".
std::string MujocoPlant::where(int kind, int info) const {
  const mjModel* m = mj_.mj_model();
  const model::Model& our = mj_.model();
  auto at_joint = [&](int jnt, const std::string& mj_index) {
    std::string names;
    for (int f = 0; f < static_cast<int>(our.dofs.size()); ++f)
      if (mj_.joint_id(f) == jnt) names += (names.empty() ? "'" : ", '") + our.dofs[f].name + "'";
    if (!names.empty())
      return fmt::format("at {} {} ({})", names.find(',') == std::string::npos ? "dof" : "dofs", names, mj_index);
    const char* body = mj_id2name(m, mjOBJ_BODY, m->jnt_bodyid[jnt]);
    return fmt::format("at the floating root of body '{}' ({})", body ? body : "?", mj_index);
  };
  switch (kind) {
    case mjWARN_INERTIA:
    case mjWARN_BADQVEL:
    case mjWARN_BADQACC:
      if (info >= 0 && info < m->nv) return at_joint(m->dof_jntid[info], fmt::format("MuJoCo DOF {}", info));
      break;
    case mjWARN_BADQPOS:  // MuJoCo's message says DOF, but it is the qpos index
      for (int j = m->njnt - 1; j >= 0; --j)
        if (info >= m->jnt_qposadr[j]) return at_joint(j, fmt::format("MuJoCo qpos {}", info));
      break;
    case mjWARN_BADCTRL:
      if (info >= 0 && info < m->nu) {
        const char* name = mj_id2name(m, mjOBJ_ACTUATOR, info);
        return fmt::format("at actuator '{}' (MuJoCo actuator {})", name ? name : "?", info);
      }
      break;
    default: return fmt::format("(size {})", info);
  }
  return fmt::format("(MuJoCo index {})", info);
}

long MujocoPlant::warning_count() const {
  long n = 0;
  for (long w : warnings_) n += w;
  return n;
}

std::vector<std::pair<std::string, long>> MujocoPlant::warning_counts() const {
  std::vector<std::pair<std::string, long>> c;
  for (int k = 0; k < mjNWARNING; ++k) c.emplace_back(warning_name(k), warnings_[k]);
  return c;
}

const char* MujocoPlant::warning_name(int kind) {
  static const char* const names[mjNWARNING] = {"inertia",  "contact_full", "constraint_full", "vgeom_full",
                                                "bad_qpos", "bad_qvel",     "bad_qacc",        "bad_ctrl"};
  return kind >= 0 && kind < mjNWARNING ? names[kind] : "unknown";
}

double MujocoPlant::energy() const {
  const model::Model& m = mj_.model();
  double e = mechanics::kinetic_and_gravity_energy(m, state_);
  // MuJoCo's springs are linear in its qpos (our phi' or s'): 1/2 k (q - rest)^2.
  for (int f = 0; f < static_cast<int>(m.dofs.size()); ++f) {
    if (m.dofs[f].stiffness == 0.0 || mj_.dof_address(f) < 0) continue;
    const double q = d_->qpos[mj_.mj_model()->jnt_qposadr[mj_.joint_id(f)]] - m.dofs[f].rest;
    e += 0.5 * m.dofs[f].stiffness * q * q;
  }
  return e;
}

double MujocoPlant::penetration() const {
  double depth = 0.0;
  for (int i = 0; i < d_->ncon; ++i) {
    int c = -1, efc_state = 0;
    contact_force(i, c, efc_state);
    if (c >= 0) depth = std::max(depth, -d_->contact[i].dist);
  }
  return depth;
}

}  // namespace dyadic::sim
