// `dyadic report biped --compare`: the hierarchical controller (walk_0.5) and the SIMBICON baseline
// (simbicon, 1 kHz) side by side on the same robot (docs/biped.md): every threshold by bisection from
// the scenario's nominal value (threshold.hpp), the nominal run's cost of transport, a run to 1000
// foot strikes and the terrain cases. The two columns run on two threads.
//
// A run "walks" when it does not fall over its duration and takes at least 5 strikes. The model
// error changes the plant (every mass and inertia times 1 + e) while the controller keeps the
// nominal model: the robot differs from what its controller was made for (for SIMBICON, which
// uses no model, only the robot changes). Pushes are a horizontal force on the torso over 0.1 s.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace dyadic::report::biped {

struct CompareOptions {
  std::string cases_dir;  ///< the case files (examples/biped/cases)
  bool quick = false;     ///< 3 s runs, 4 times coarser tolerances, no 1000-strike run (for tests)
};

/// The comparison: report.json's "comparison" (its two columns "ours" and "simbicon"). Progress on stderr.
nlohmann::ordered_json compare_controllers(const CompareOptions& o);

}  // namespace dyadic::report::biped
