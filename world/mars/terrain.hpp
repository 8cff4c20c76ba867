// Mars ground height above the reference sphere: smooth seeded relief, flat pads at known sites.
#pragma once

#include "world/math.hpp"

namespace drm1::mars {

/// Ground height above the reference sphere (kReferenceRadiusM) [m]. Deterministic and smooth
/// (C1) everywhere, with no seam at +-180 deg and no pole singularity; exactly a site's
/// elevation within 2 km of each known site, level plains (+-~40 m) out to 30 km, natural
/// relief again beyond 150 km.
double terrain_elevation_m(double lon_rad, double lat_rad);
/// The same for a planet-fixed direction (any non-zero length), which spares the physics a
/// round trip through longitude and latitude.
double terrain_elevation_m(const Vec3& dir_fixed);

/// Unit upward normal of the ground in the planet-fixed frame (z north pole, x at lon 0, y at
/// lon 90 E), from central differences of the elevation over 10 m.
Vec3 terrain_normal_fixed(double lon_rad, double lat_rad);
/// Angle between the ground normal and the local vertical.
double terrain_slope_rad(double lon_rad, double lat_rad);

}  // namespace drm1::mars
