// Vessels made while the world runs (an admin's `spawn`): a class, a name, the class's scenario
// lines as text, and a place given by coordinates or relative to another vessel.
#pragma once

#include <optional>
#include <string>

#include "world/world.hpp"

namespace drm1::scenario {

struct SpawnAt {
  double lon_deg = 0.0;
  double lat_deg = 0.0;
  double heading_deg = 0.0;
  std::optional<double> agl_m;  // none: standing on the ground
};

/// Offset from a vessel in its local east, north, up frame.
struct SpawnNear {
  std::string vessel;
  Vec3 offset_ENU_m = Vec3::Zero();
};

struct SpawnRequest {
  std::string class_name;
  std::string name;
  std::string config;  // scenario lines of the class, one per line ("MASS 400\nSIZE 1 1 1")
  std::optional<SpawnAt> at;
  std::optional<SpawnNear> near;
};

enum class SpawnRefusal { UnknownClass, BadName, NameTaken, BadConfig, BadPlace, UnknownVessel };

struct SpawnResult {
  Vessel* vessel = nullptr;
  std::optional<SpawnRefusal> refusal;
  std::string message;
};

/// Adds the vessel (announced `created`, with whatever its class carries) or refuses, changing
/// nothing. Neither at nor near: on the ground at 0 E 0 N is no default; one of them is needed.
SpawnResult spawn_vessel(World& world, const SpawnRequest& request);

}  // namespace drm1::scenario
