// ODE integrators of the plant simulator (docs/integrators.md): variable-step Kutta-Merson
// (the thesis' integrator, 6.1.3) and fixed-step classical Runge-Kutta for comparison, with a
// projection hook and located, terminal events. They know nothing of models: a system is
// dy/dt = f(t, y) on a flat state of fixed dimension n (docs/integrators.md).
//
// Data-flow contract of one `advance(system, t, y, t_end)`:
//   * in:  t, y (n) — the caller's state, possibly just changed (impact, new constraints, new
//          zero-order-hold input); nothing from an earlier call is reused but the step size;
//   * loop over steps: k1 = f(t, y); trial step h (rejected and retried while the error estimate
//          exceeds the tolerance); events g(t + h, y_new) compared with g at the step start; on a
//          sign change the crossing is located by re-stepping from the step start (Illinois
//          method on the step length), and the step is cut there; project(t_new, y_new) once;
//   * out: t, y at t_end exactly (status reached_end) or at the first event before it (status
//          event, the events that fired in `AdvanceResult::events`), statistics updated, the
//          proposed next step size kept for the next call.
// Every buffer is sized at construction (state) or at the first call that sees a system with
// more event functions (events): no allocation per step.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace dyadic::sim {

/// Which sign changes of an event function g_i count (time increasing).
enum class EventDirection {
  either,   ///< both
  rising,   ///< g from < 0 to >= 0
  falling,  ///< g from > 0 to <= 0
};

/// An ODE system dy/dt = f(t, y) of fixed dimension, with optional projection and events.
/// The members are non-const: a plant may cache (kinematics, factorisations) between calls.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// n, the length of y.
  virtual std::size_t dimension() const = 0;
  /// dydt (n) = f(t, y (n)). Must not keep the spans.
  virtual void rhs(double t, std::span<const double> y, std::span<double> dydt) = 0;
  /// Called once on the end state of every accepted step (after event location), before the
  /// state is handed on: renormalize spinors, project onto constraints. Default: nothing.
  virtual void project(double /*t*/, std::span<double> /*y*/) {}
  /// m, the number of event functions. Default 0.
  virtual std::size_t event_count() const { return 0; }
  /// g (m) = g_i(t, y (n)), all at once (e.g. all contact gaps of one kinematics pass).
  virtual void events(double /*t*/, std::span<const double> /*y*/, std::span<double> /*g*/) {}
  /// Which sign changes of g_i fire. Default: either.
  virtual EventDirection event_direction(std::size_t /*i*/) const { return EventDirection::either; }
};

/// An OdeSystem from callables (tests, small examples). Empty project/events mean none.
class FunctionSystem final : public OdeSystem {
 public:
  using Rhs = std::function<void(double t, std::span<const double> y, std::span<double> dydt)>;
  using Project = std::function<void(double t, std::span<double> y)>;
  using Events = std::function<void(double t, std::span<const double> y, std::span<double> g)>;

  FunctionSystem(std::size_t n, Rhs rhs) : n_(n), rhs_(std::move(rhs)) {}
  FunctionSystem& with_project(Project p) { project_ = std::move(p); return *this; }
  /// m event functions; directions empty = all `either`, else of length m.
  FunctionSystem& with_events(std::size_t m, Events g, std::vector<EventDirection> directions = {});

  std::size_t dimension() const override { return n_; }
  void rhs(double t, std::span<const double> y, std::span<double> dydt) override { rhs_(t, y, dydt); }
  void project(double t, std::span<double> y) override { if (project_) project_(t, y); }
  std::size_t event_count() const override { return m_; }
  void events(double t, std::span<const double> y, std::span<double> g) override { if (events_) events_(t, y, g); }
  EventDirection event_direction(std::size_t i) const override {
    return directions_.empty() ? EventDirection::either : directions_[i];
  }

 private:
  std::size_t n_, m_ = 0;
  Rhs rhs_;
  Project project_;
  Events events_;
  std::vector<EventDirection> directions_;
};

/// Weighted norm of the error estimate: e_i / (atol + rtol max(|y_i|, |y_new_i|)).
enum class ErrorNorm {
  rms,  ///< sqrt(mean(e_i^2)) (Hairer-Norsett-Wanner)
  max,  ///< max |e_i| (every component within its own tolerance)
};

/// Options of KuttaMerson. Defaults in brackets are those of the members.
struct KuttaMersonOptions {
  double rtol = 1e-6;          ///< relative tolerance per step
  double atol = 1e-9;          ///< absolute tolerance per step (per component, same units as y)
  ErrorNorm norm = ErrorNorm::rms;
  double safety = 0.9;         ///< h_new = h min(max_growth, max(max_shrink, safety err^-exponent))
  double exponent = 0.2;       ///< 1/5: local error of a 4th-order step ~ h^5
  double max_growth = 5.0;     ///< largest step growth factor after an accepted step
  double max_shrink = 0.2;     ///< smallest factor (a NaN error estimate shrinks by exactly this)
  double min_step = 0.0;       ///< a step that must be smaller fails the call; 0: 16 eps max(1,|t|)
  double max_step = std::numeric_limits<double>::infinity();  ///< also bounds missed double crossings
  double initial_step = 0.0;   ///< first step of the first call; 0: automatic (1 extra f evaluation)
  double fixed_step = 0.0;     ///< > 0: step-size control off, steps of this size (last one cut)
  double event_tol = 1e-12;    ///< width of the final bracket of an event time (absolute, in t)
  std::size_t max_steps = 10'000'000;  ///< per advance call (accepted + rejected); 0: unlimited
};

/// Options of ClassicalRk4.
struct Rk4Options {
  double step = 1e-3;          ///< fixed step (the last one before t_end or an event is cut)
  double event_tol = 1e-12;    ///< as KuttaMersonOptions::event_tol
  std::size_t max_steps = 10'000'000;  ///< per advance call; 0: unlimited
};

/// Counters, cumulative over advance calls until reset_statistics().
struct Statistics {
  std::size_t accepted = 0;          ///< accepted steps (a step cut at an event counts once)
  std::size_t rejected = 0;          ///< rejected trial steps (error estimate above tolerance)
  std::size_t rhs_evaluations = 0;   ///< calls of OdeSystem::rhs, event location included
  std::size_t event_evaluations = 0; ///< calls of OdeSystem::events
  std::size_t projections = 0;       ///< calls of OdeSystem::project (== accepted)
  std::size_t events_located = 0;    ///< advance calls that stopped at an event
  std::size_t locate_iterations = 0; ///< re-steps spent locating events (4 f evaluations each)
  double last_step = 0.0;            ///< size of the last accepted step (cut ones included)
  double last_error = 0.0;           ///< weighted error norm of the last accepted step (<= 1 if adaptive; 0 for RK4)
};

/// Why advance returned.
enum class Outcome {
  reached_end,     ///< t == t_end exactly
  event,           ///< stopped at the first event in (t, t_end] (t may equal t_end)
  step_too_small,  ///< the error test needs a step below min_step; t, y at the last accepted step
  too_many_steps,  ///< max_steps exceeded; t, y at the last accepted step
};

/// One event that fired.
struct EventHit {
  std::size_t index;         ///< i of g_i
  EventDirection direction;  ///< rising (g was < 0) or falling (g was > 0)
};

struct AdvanceResult {
  Outcome outcome = Outcome::reached_end;
  /// The events whose g changed sign between the start of the last step and the returned state,
  /// in index order (several only if they cross within event_tol of each other). Views a buffer
  /// of the integrator: valid until its next advance.
  std::span<const EventHit> events;
};

/// The common interface: advance a state to t_end or to the first event before it.
class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Integrates system from (t, y) up to t_end (>= t) exactly, or to the first located event
  /// before it. On return t, y hold the reached state (projected). y.size() and
  /// system.dimension() must equal dimension(). Throws std::invalid_argument on misuse.
  AdvanceResult advance(OdeSystem& system, double& t, std::span<double> y, double t_end);

  virtual const char* name() const = 0;
  std::size_t dimension() const { return n_; }
  const Statistics& statistics() const { return stats_; }
  void reset_statistics() { stats_ = Statistics{}; }
  /// The step size the next advance call starts with (0 before the first call of an adaptive
  /// integrator without initial_step); kept across calls, so a run continues across sampling
  /// intervals with its last good step size (not the one cut to land on t_end).
  double next_step() const { return h_next_; }
  /// Overrides the next step (e.g. after a discontinuity the caller knows to be severe).
  void set_next_step(double h) { h_next_ = h; }

 protected:
  /// The step-size policy the shared loop runs (derived constructors fill it).
  struct Control {
    bool adaptive = false;
    double fixed_step = 0.0;
    double rtol = 0.0, atol = 0.0;
    ErrorNorm norm = ErrorNorm::rms;
    double safety = 0.9, exponent = 0.2, max_growth = 5.0, max_shrink = 0.2;
    double min_step = 0.0, max_step = std::numeric_limits<double>::infinity();
    double initial_step = 0.0;
    double event_tol = 1e-12;
    std::size_t max_steps = 0;
    int order = 4;
  };

  Integrator(std::size_t n, const Control& control);

  /// One trial step of size h from (t, y) with k1() = f(t, y) already evaluated (and not to be
  /// overwritten); writes y_out (n) and returns the weighted error norm (0 without estimate).
  /// Counts its own f evaluations.
  virtual double trial_step(OdeSystem& system, double t, std::span<const double> y, double h,
                            std::span<double> y_out) = 0;

  std::span<double> k1() { return k1_; }
  /// Weighted norm of e (n) with the scale atol + rtol max(|y0_i|, |y1_i|).
  double weighted_norm(std::span<const double> e, std::span<const double> y0, std::span<const double> y1) const;

  Control control_;
  Statistics stats_;

 private:
  double starting_step(OdeSystem& system, double t, std::span<const double> y, double t_end);
  bool armed(std::size_t i, double g_start, double g_end) const;
  bool any_fired(std::span<const double> g_from, std::span<const double> g_to) const;
  double locate(OdeSystem& system, double t0, std::span<const double> y0, double h);

  std::size_t n_;
  std::size_t m_ = 0;                      // event count of the current call
  double h_next_ = 0.0;
  std::vector<double> k1_, y_new_, y_c_;   // n each
  std::vector<double> g0_, g1_, ga_, gc_;  // m each (capacity grows at first use)
  std::vector<EventDirection> dir_;        // m
  std::vector<EventHit> hits_;             // m
};

/// Merson's 4th-order, 5-stage Runge-Kutta method (1957) with its embedded error estimate and
/// step-size control (docs/integrators.md):
///   k1 = f(t, y)                        k2 = f(t + h/3, y + h k1/3)
///   k3 = f(t + h/3, y + h (k1 + k2)/6)  k4 = f(t + h/2, y + h (k1 + 3 k3)/8)
///   k5 = f(t + h,   y + h (k1 - 3 k3 + 4 k4)/2)
///   y_new = y + h (k1 + 4 k4 + k5)/6,   err = h (2 k1 - 9 k3 + 8 k4 - k5)/30 (estimates y_new - y(t+h)).
class KuttaMerson final : public Integrator {
 public:
  explicit KuttaMerson(std::size_t n, const KuttaMersonOptions& options = {});
  const char* name() const override { return "kutta-merson"; }
  const KuttaMersonOptions& options() const { return options_; }

  /// One raw step (no control, no events, no projection): y_out (n), err (n) = the signed
  /// estimate of y_out - y(t + h). 5 f evaluations (counted).
  void single_step(OdeSystem& system, double t, std::span<const double> y, double h,
                   std::span<double> y_out, std::span<double> err);

 private:
  double trial_step(OdeSystem& system, double t, std::span<const double> y, double h,
                    std::span<double> y_out) override;
  void stages(OdeSystem& system, double t, std::span<const double> y, double h, std::span<double> y_out);

  KuttaMersonOptions options_;
  std::vector<double> k2_, k3_, k4_, k5_, ys_, err_;  // n each
};

/// The classical 4th-order Runge-Kutta method, fixed step:
///   k1 = f(t, y), k2 = f(t + h/2, y + h k1/2), k3 = f(t + h/2, y + h k2/2), k4 = f(t + h, y + h k3),
///   y_new = y + h (k1 + 2 k2 + 2 k3 + k4)/6.
class ClassicalRk4 final : public Integrator {
 public:
  explicit ClassicalRk4(std::size_t n, const Rk4Options& options = {});
  const char* name() const override { return "rk4"; }
  const Rk4Options& options() const { return options_; }

  /// One raw step: y_out (n). 4 f evaluations (counted).
  void single_step(OdeSystem& system, double t, std::span<const double> y, double h, std::span<double> y_out);

 private:
  double trial_step(OdeSystem& system, double t, std::span<const double> y, double h,
                    std::span<double> y_out) override;

  Rk4Options options_;
  std::vector<double> k2_, k3_, k4_, ys_;  // n each
};

}  // namespace dyadic::sim
