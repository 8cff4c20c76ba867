// What the flight computer knows: its navigation state. Flight software reads this and its own
// on-board models, never the world's truth models.
#pragma once

#include "world/mars/frames.hpp"
#include "world/math.hpp"

namespace drm1 {

struct NavState {
  double t_s = 0.0;   // mission time
  double mjd = 0.0;
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Quat q_NB = Quat::Identity();
  Vec3 w_B = Vec3::Zero();
  mars::Geo geo;                     // longitude, latitude, altitude above the sphere
  double agl_m = 0.0;                // radar altimeter: height above the ground below
  Vec3 v_surface_H = Vec3::Zero();   // velocity over the ground: north, east, up
  Vec3 accel_nongrav_B = Vec3::Zero();  // accelerometer (drag, lift, thrust) in body axes
  double mass_kg = 0.0;              // the flight computer's mass estimate
};

/// A landing target on the ground: longitude, latitude, and the ground elevation there.
struct GroundTarget {
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  double elevation_m = 0.0;  // of the ground at the target, above the reference sphere
};

}  // namespace drm1
