// Camera requests (chase, target, ground, orbit, free) and how each becomes an eye and a look-at.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "render/scene_snapshot.hpp"

namespace drm1::render {

struct CameraRequest {
  enum class Mode { Chase, Target, Ground, Orbit, Free };
  Mode mode = Mode::Chase;
  /// The vessel the camera follows (every mode but Free, where it is optional).
  std::string vessel;
  /// Free camera, inertial frame N (as the world's RigidState).
  Vec3 position_N = Vec3::Zero();
  Vec3 look_at_N = Vec3::Zero();
  /// Ground observer: the base to stand at; empty for the base nearest the vessel.
  std::string base;
  /// Vertical field of view; 0 picks one (ground: zooms so the vessel stays visible).
  double fov_deg = 0.0;
  /// Chase: distance from the vessel; 0 picks one from the vessel's size.
  double distance_m = 0.0;
};

/// "chase", "target", "ground", "orbit", "free" (exactly those, lower case); nullopt otherwise.
std::optional<CameraRequest::Mode> parse_camera_mode(std::string_view name);
std::string_view to_string(CameraRequest::Mode mode);
/// The names parse_camera_mode accepts, for error messages: "chase, target, ground, orbit, free".
std::string_view camera_mode_names();

/// A resolved camera in the planet-fixed frame P.
struct CameraPose {
  Vec3 eye_P = Vec3::Zero();
  Vec3 look_at_P = Vec3::UnitX();
  Vec3 up_P = Vec3::UnitZ();
  double fov_y_rad = 0.87;
};

/// Throws RenderError for an unknown vessel or base, a vessel without a target (Target mode),
/// or a free camera whose eye and look-at coincide.
CameraPose resolve_camera(const SceneSnapshot& scene, const CameraRequest& request);

}  // namespace drm1::render
