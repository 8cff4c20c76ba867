// The project's own scenario files, loaded as a user's `--scenario` would load them.
#pragma once

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "world/scenario/scenario_world.hpp"

namespace drm1::fixtures {

/// The text of scenarios/<file>.
inline std::string shipped_scenario_text(const std::string& file) {
  std::ifstream in(std::string(DRM1_SOURCE_DIR) + "/scenarios/" + file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The world scenarios/<file> builds.
inline std::unique_ptr<World> shipped_scenario(const std::string& file) {
  return scenario::load_world(shipped_scenario_text(file), file);
}

}  // namespace drm1::fixtures
