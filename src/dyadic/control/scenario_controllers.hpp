// The controller types of dyadic::control in scenario files (docs/scenario-format.md):
//   cartpole_hierarchical   the cart-pole controller of section 6.1.2 (cartpole_controller.hpp)
//   biped_hierarchical      the biped controller of section 6.2.2 (biped_controller.hpp)
//   astrom_furuta           the baseline: energy swing-up + LQR catch (astrom_furuta.hpp)
//   simbicon                the biped's baseline: SIMBICON (simbicon.hpp)
// each registered once (its options reader and its builder) with the scenario loader of sim, which
// does not know them; sim::make_controller then builds any scenario's controller.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "dyadic/control/graph.hpp"
#include "dyadic/sim/controller.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::control {

/// The types to pass to sim::load_scenario_file.
std::span<const sim::ExternalControllerType> controller_types();

/// sim::load_scenario_file with this library's controller types.
sim::Scenario load_scenario_file(const std::string& path);
sim::Scenario load_scenario_string(const std::string& yaml, const std::string& filename = "<string>",
                                   const std::string& base_dir = ".");

/// The controller graph of a scenario with a graph controller (nullptr for other types).
std::unique_ptr<Graph> make_graph(const sim::Scenario& scenario);

}  // namespace dyadic::control
