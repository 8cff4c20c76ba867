// Meshes of the Mars surface from the world's terrain function: a ring patch around the
// camera's ground point (near the surface) and the whole globe (from orbit).
#pragma once

#include <cstdint>

#include "render/mesh.hpp"

namespace drm1::render {

/// Which patch a camera needs; equal keys give identical meshes, so a cached patch is reused
/// without changing a single pixel.
struct TerrainKey {
  std::int64_t lat_index = 0;
  std::int64_t lon_index = 0;
  int level = 0;  // ring spacing and reach grow with the camera's height
  bool operator==(const TerrainKey&) const = default;
};

struct TerrainPatch {
  TerrainKey key;
  Vec3 anchor_P = Vec3::Zero();  // mesh positions are relative to this point
  Mesh mesh;
  double reach_m = 0.0;          // ground distance covered from the anchor
};

/// The patch for a camera at `eye_P` (planet-fixed).
TerrainKey terrain_key(const Vec3& eye_P);
TerrainPatch build_terrain_patch(const TerrainKey& key);

/// The globe, positions planet-centred: `lat_rows` rows of 2 * lat_rows columns.
Mesh build_globe(int lat_rows);

/// Mars surface colour (albedo) at a point given its elevation and slope; shared by both meshes.
Rgb terrain_albedo(const Vec3& dir_P, double elevation_m, double slope);

}  // namespace drm1::render
