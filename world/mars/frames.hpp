// The one place that converts between Mars's frames: Orbiter's ecliptic, the Mars-centred inertial
// frame N, the planet-fixed frame P, longitude/latitude/altitude, and the local horizon.
//
// Frames (all right-handed; Orbiter's own left-handed axes appear only at the file boundary):
//  E  J2000 ecliptic, x to the vernal equinox, z to the ecliptic north pole.
//  N  Mars-centred inertial: z along the spin axis, x along the node of the equator, fixed at the
//     scenario epoch (the axis precesses by ~1e-5 rad a year, far below anything a mission sees).
//  P  planet-fixed: z north pole, x through longitude 0, y through 90 E.
//  H  local horizon at a point: north, east, up.
#pragma once

#include "world/math.hpp"

namespace drm1::mars {

/// Longitude and latitude (planetocentric, east positive) and altitude above the reference sphere.
struct Geo {
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  double alt_m = 0.0;
};

/// Orbiter writes vectors in a left-handed frame with y up; ours swap y and z.
Vec3 from_orbiter_axes(const Vec3& v_orbiter);
Vec3 to_orbiter_axes(const Vec3& v);

class MarsFrames {
 public:
  /// Frames fixed at `epoch_mjd`, as Orbiter's rotation and precession elements give them there.
  explicit MarsFrames(double epoch_mjd);

  double epoch_mjd() const { return epoch_mjd_; }
  /// Angle of the prime meridian east of N's x axis at `mjd` (Orbiter's r(t)).
  double rotation_angle_rad(double mjd) const;
  /// Spin rate of the planet (and of its atmosphere) in N.
  static Vec3 spin_N();

  /// Rotation taking N components to E components (constant).
  const Mat3& R_EN() const { return R_EN_; }
  /// Rotation taking P components to N components at `mjd`.
  Mat3 R_NP(double mjd) const;

  Vec3 position_N_to_P(const Vec3& r_N, double mjd) const;
  Vec3 position_P_to_N(const Vec3& r_P, double mjd) const;
  /// Velocity relative to the rotating surface (P components) from inertial position/velocity.
  Vec3 velocity_N_to_P(const Vec3& r_N, const Vec3& v_N, double mjd) const;
  Vec3 velocity_P_to_N(const Vec3& r_P, const Vec3& v_P, double mjd) const;

 private:
  double epoch_mjd_;
  Mat3 R_EN_;
  double rotation_at_epoch_rad_;
};

/// Velocity relative to the rotating surface (and the air it carries), in N components.
Vec3 velocity_over_ground_N(const Vec3& r_N, const Vec3& v_N);

Geo geo_from_fixed(const Vec3& r_P);
Vec3 fixed_from_geo(const Geo& g);
/// Columns are the north, east and up unit vectors at (lon, lat), in P components.
Mat3 R_PH(double lon_rad, double lat_rad);

/// Great-circle distance on the reference sphere and initial bearing (rad, from north, east +).
double surface_distance_m(double lon1, double lat1, double lon2, double lat2);
double initial_bearing_rad(double lon1, double lat1, double lon2, double lat2);

}  // namespace drm1::mars
