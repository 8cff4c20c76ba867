// Immutable picture-relevant copy of a world at one tick: what the renderer draws, nothing more.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "world/mars/frames.hpp"
#include "world/math.hpp"
#include "world/vessels/description.hpp"

namespace drm1::render {

/// Mirrors drm1::FlightStatus so this header needs no vessel headers.
enum class VesselStatus { Landed, Orbiting, Flying, Crashed };
std::string_view to_string(VesselStatus s);

/// One engine as the picture needs it: where it sits, where it pushes, how hard it fires now.
struct ThrusterSnapshot {
  enum class Group { Main, Retro, Hover };
  Group group = Group::Main;
  Vec3 position_B = Vec3::Zero();
  Vec3 direction_B = Vec3::UnitX();  // thrust direction; the plume leaves the other way
  double level = 0.0;                // 0..1, zero when the engine is disabled (doors, staging)
};

struct TargetSnapshot {
  std::string name;  // empty for coordinates
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  double elevation_m = 0.0;
  Vec3 r_P = Vec3::Zero();  // the ground point, planet-fixed
};

struct VesselSnapshot {
  std::string name;
  std::string class_name;
  VesselStatus status = VesselStatus::Flying;
  // Inertial state (world/vessels/vessel.hpp RigidState) and the same in the planet-fixed frame,
  // which is where the renderer works (the ground does not move there).
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Quat q_NB = Quat::Identity();  // body axes: x forward, y right, z down
  Vec3 r_P = Vec3::Zero();
  Vec3 v_ground_P = Vec3::Zero();  // velocity over the ground (and through still air)
  Quat q_PB = Quat::Identity();
  mars::Geo geo;
  double agl_m = 0.0;
  double airspeed_mps = 0.0;
  double dynamic_pressure_pa = 0.0;
  double mach = 0.0;
  double mass_kg = 0.0;
  /// Stagnation heat flux by Sutton-Graves (1 m nose radius) [W/m^2], and the entry glow it
  /// makes, 0..1.
  double heat_flux_wm2 = 0.0;
  double glow = 0.0;
  std::vector<ThrusterSnapshot> thrusters;
  double main_level = 0.0;  // the largest level in each group
  double retro_level = 0.0;
  double hover_level = 0.0;
  /// What the vessel's class says to draw (world/vessels/description.hpp): meshes the
  /// renderer knows, with their states, and primitives.
  std::vector<RenderPart> parts;
  std::optional<TargetSnapshot> target;
  std::string hud_text;  // only when capture_scene was asked for it

  /// The first part drawn with the named mesh, or null.
  const RenderPart* part(std::string_view mesh) const {
    for (const RenderPart& p : parts)
      if (p.shape == RenderPart::Shape::Mesh && p.mesh == mesh) return &p;
    return nullptr;
  }
  /// Under open (or opening) canopies: cameras frame them with the vessel.
  bool under_chutes() const { return part("DRM1_parachutes") != nullptr; }
};

/// A surface site with its structures (world/mars/sites.hpp).
struct BaseSnapshot {
  std::string name;
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  double elevation_m = 0.0;
  Vec3 r_P = Vec3::Zero();
};

struct SceneSnapshot {
  double t_s = 0.0;
  double mjd = 0.0;
  std::int64_t tick = 0;
  Mat3 R_NP = Mat3::Identity();  // planet-fixed to inertial at mjd
  Vec3 sun_P = Vec3::UnitX();    // unit vector toward the sun
  Vec3 sun_N = Vec3::UnitX();
  std::vector<VesselSnapshot> vessels;
  std::vector<BaseSnapshot> bases;

  /// Null when there is no vessel of that name.
  const VesselSnapshot* find(std::string_view name) const;
  Vec3 position_N_to_P(const Vec3& r_N) const { return R_NP.transpose() * r_N; }
};

}  // namespace drm1::render
