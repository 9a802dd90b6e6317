#include "dyadic/control/astrom_furuta_run.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/scenario.hpp"
#include "dyadic/sim/sensors.hpp"

namespace dyadic::control {

AstromFurutaRun run_astrom_furuta(const AstromFurutaParams& params, const model::Model& plant_model,
                                  const model::Model& controller_model, double x0, double T, double duration,
                                  sim::SwingUpRecorder* keep) {
  sim::Scenario sc;
  sc.model = plant_model;
  const sim::CartPoleDofs d = sim::find_cartpole_dofs(sc.model);
  sc.initial_q.assign(sc.model.dofs.size(), 0.0);
  sc.initial_qdot.assign(sc.model.dofs.size(), 0.0);
  sc.initial_q[d.x] = x0;
  sc.initial_q[d.phi] = -0.5 * std::numbers::pi;  // hanging
  const model::State initial = sim::initial_state(sc);

  sim::NativePlant plant(sc.model);
  sim::SensorOptions so;
  so.dofs = {d.x, d.phi};
  sim::Sensors sensors(sc.model, so);
  AstromFurutaController controller(controller_model, so.dofs, T, params);
  sim::RunSetup setup;
  setup.period = T;
  setup.periods = std::llround(duration / T);
  setup.u_lower = {-20.0};
  setup.u_upper = {20.0};
  setup.q_hint = sc.initial_q;
  sim::SwingUpRecorder rec(sc.model);
  sim::run(plant, controller, sensors, initial, setup, &rec);
  if (keep) *keep = rec;
  return {rec.metrics(), controller.catch_time(), controller.mode_switches()};
}

std::string describe(const AstromFurutaRun& o) {
  char line[160];
  std::snprintf(line, sizeof line, "t_up %6.3f s  catch %6.3f s  max|x| %5.2f m  max|u| %6.1f/%4.1f N  switches %d%s",
                o.metrics.time_to_upright, o.catch_time, o.metrics.max_abs_x, o.metrics.max_abs_u_demanded,
                o.metrics.max_abs_u_applied, o.switches, o.metrics.success() ? "" : "  FAILED");
  return line;
}

}  // namespace dyadic::control
