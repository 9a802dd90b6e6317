// The native plant: any model file simulated with its own constraint tasks (docs/plant.md).
//
//  * state: the redundant coordinates of model::State (bodies and hinges), integrated together;
//  * dynamics: the dynamical task (5.29) with forward weights (mechanics::Dynamics), held dofs
//    (bounds, contacts) as explicit rows "acceleration = 0" whose joint-force rows are released;
//  * drift: after every accepted step the positional and velocity tasks project the state back
//    onto all constraints (Gauss-Newton on (5.13), least-squares projection on (5.18));
//  * unilateral dofs: rigid, active-set logic of the boundary test with events located by the
//    integrator; plastic impacts as a momentum-conserving velocity jump;
//  * disturbances: external forces in the bodies' Newton rows, external impulses as the impact's
//    velocity jump with the impulse in those rows;
//  * ground profile (NativePlantOptions::ground): the contacts' bounds and normals follow it;
//  * integrator: Kutta-Merson (default) or RK4 (sim/integrator.hpp).
#pragma once

#include <memory>

#include "dyadic/model/ground.hpp"
#include "dyadic/sim/plant.hpp"

namespace dyadic::sim {

struct NativePlantOptions {
  enum class Method { kutta_merson, rk4 } method = Method::kutta_merson;
  double rtol = 1e-8, atol = 1e-10;  ///< Kutta-Merson tolerances
  double max_step = 0.01;            ///< [s] also bounds how far an event can hide inside a step
  double rk4_step = 1e-3;            ///< [s] fixed step of RK4
  double projection_tol = 1e-12;     ///< positional residual the projection iterates down to
  /// Integrator steps (accepted + rejected) one advance call may take before it fails with an error
  /// naming the time: a tolerance the integrator cannot meet ends the run instead of crawling.
  std::size_t max_steps = 100'000;
  /// The ground's height profile (scenario `ground:`; docs/plant.md, "Ground profile"): every
  /// contact's bound becomes s'_n >= lower + h(x) at the contact point's x, held contacts keep
  /// n . a = 0 with n the profile's normal there, friction acts along its tangent. Flat (empty or
  /// all h = 0): exactly the plant without a profile.
  model::GroundProfile ground{};
};

class NativePlant final : public Plant {
 public:
  explicit NativePlant(const model::Model& model, const NativePlantOptions& options = {});
  ~NativePlant() override;

  const model::Model& model() const override;
  const char* name() const override { return "native"; }
  void reset(const model::State& state, double t = 0.0) override;
  void set_input(std::span<const double> u) override;
  void advance(double t_end) override;
  /// Enters the body's Newton rows next to gravity (the first call switches to a dynamical task
  /// with b in every Newton row).
  void set_external_force(int body, const ga::Vec3& force) override;
  /// The momentum-level solve of a plastic impact with the impulse in the Newton rows (see
  /// native_plant.cpp, kick): held constraints keep their rates at zero unless their share of
  /// the impulse would pull, then they are released.
  void apply_impulse(int body, const ga::Vec3& impulse) override;
  double time() const override;
  const model::State& state() const override;
  std::span<const double> dof_forces() const override;
  std::span<const char> dof_held() const override;
  std::vector<PlantEvent> take_events() override;
  double energy() const override;

  /// Per dof: the force of its bound or contact while held (the part of dof_forces() beyond the
  /// actuators and passive forces), 0 while free. At a lower bound it is >= 0, at an upper <= 0.
  std::span<const double> constraint_forces() const;
  /// Largest positional and velocity constraint residual of the current state (max norm).
  double constraint_residual() const;
  struct Statistics {
    long steps = 0, rejected = 0, rhs_evaluations = 0, projections = 0, events = 0;
  };
  Statistics statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dyadic::sim
