// One swing-up of the Åström–Furuta baseline (astrom_furuta.hpp) on the native plant, as the
// baseline's tests and its measurements (tools/baseline_measurements.cpp, docs/baseline.md) run
// it: hanging at rest at x = x0, x and phi measured without noise, zero-order hold, u clipped to
// the benchmark's ±20 N, scored by sim::SwingUpRecorder from the plant's true state.
#pragma once

#include <string>

#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::control {

struct AstromFurutaRun {
  sim::SwingUpRecorder::Metrics metrics;
  double catch_time = 0.0;  ///< AstromFurutaController::catch_time()
  int switches = 0;         ///< AstromFurutaController::mode_switches()
};

/// `plant` is the plant's model, `controller_model` what the controller is built for (equal for a
/// nominal run); T the sampling period, `duration` the run's length. `keep` receives the recorder.
AstromFurutaRun run_astrom_furuta(const AstromFurutaParams& params, const model::Model& plant, const model::Model& controller_model,
                                  double x0, double T = 0.01, double duration = 10.0, sim::SwingUpRecorder* keep = nullptr);

/// One line: time to upright, catch time, track usage, peak |u| demanded / applied, mode switches,
/// and "FAILED" unless the run succeeded.
std::string describe(const AstromFurutaRun& run);

}  // namespace dyadic::control
