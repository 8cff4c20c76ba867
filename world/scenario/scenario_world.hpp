// Orbiter scenario documents to worlds and back: the meaning of the generic vessel keys
// (STATUS, POS, HEADING, ALT, RPOS, RVEL, ELEMENTS, AROT, VROT, PRPLEVEL, THLEVEL, AFCMODE,
// NAVFREQ, RCSMODE, NAVMODE) in Orbiter's frame conventions, class keys handed to the vessels.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "world/scenario/scenario_text.hpp"
#include "world/world.hpp"

namespace drm1::scenario {

/// Builds a world from a parsed document. Throws ScenarioError (file, line, what was expected)
/// for the first bad vessel line, unknown class or unresolvable target; nothing half-loads.
std::unique_ptr<World> build_world(const ScenarioDoc& doc, std::string_view file_name,
                                   const WorldOptions& options = {});

/// The world as a scenario document at its current time. `original`, when given, supplies the
/// description and the sections the world does not own (focus, camera, MFDs ...).
ScenarioDoc capture_world(const World& world, const ScenarioDoc* original = nullptr);

/// Loads one more ship into a running world (its joints, target and what its class carries);
/// throws ScenarioError as build_world does, leaving the world as it was.
Vessel& add_ship(World& world, const ShipBlock& ship, std::string_view file_name);

/// Names of the vessels in `world` that are not in `before` (what a load or a spawn made).
std::vector<std::string> vessels_added_since(const World& world,
                                             const std::vector<const Vessel*>& before);

/// parse_scenario + build_world.
std::unique_ptr<World> load_world(std::string_view text, std::string_view file_name,
                                  const WorldOptions& options = {});

}  // namespace drm1::scenario
