// Terrain patch and globe meshes, sampled from world/mars/terrain.hpp.
#include "render/terrain_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"

namespace drm1::render {
namespace {

constexpr double kR = mars::kReferenceRadiusM;
constexpr int kAzimuths = 96;
constexpr double kRingGrowth = 1.09;

// Level 0 serves a camera up to ~35 m above the ground; each level doubles the innermost ring
// spacing and lengthens the reach to beyond the horizon of its highest camera.
double inner_ring_m(int level) { return 5.0 * std::pow(2.0, level); }
double top_height_m(int level) { return 35.0 * std::pow(2.0, level); }

double ground_radius(const Vec3& dir) { return kR + mars::terrain_elevation_m(dir); }

double smooth01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

Rgb terrain_albedo(const Vec3& d, double elevation_m, double slope) {
  // Regional albedo: broad dark and bright provinces as Mars shows from orbit, from a smooth
  // deterministic pattern on the unit sphere.
  const double region = 0.5 + 0.25 * std::sin(6.1 * d.x() + 2.7 * std::sin(4.3 * d.y() + 1.3)) +
                        0.25 * std::sin(5.3 * d.z() + 3.1 * std::cos(3.7 * d.x() - 0.4));
  const double high = smooth01((elevation_m + 6000.0) / 14000.0);
  Rgb c{0.40 + 0.26 * high, 0.25 + 0.14 * high, 0.17 + 0.06 * high};
  const double dark = 0.55 + 0.6 * region;
  c = {c.r * dark, c.g * dark, c.b * dark};
  // Steep ground shows darker, greyer rock.
  const double rock = smooth01(slope / 0.35);
  c = {c.r + rock * (0.30 - c.r), c.g + rock * (0.22 - c.g), c.b + rock * (0.18 - c.b)};
  return c;
}

TerrainKey terrain_key(const Vec3& eye_P) {
  const mars::Geo g = mars::geo_from_fixed(eye_P);
  const double agl = std::max(0.0, g.alt_m - mars::terrain_elevation_m(eye_P));
  int level = 0;
  while (level < 14 && agl > top_height_m(level)) ++level;
  // Snap the patch centre to a grid of half the inner ring spacing.
  const double step = 0.5 * inner_ring_m(level) / kR;
  TerrainKey k;
  k.level = level;
  k.lat_index = static_cast<std::int64_t>(std::llround(g.lat_rad / step));
  const double lat = static_cast<double>(k.lat_index) * step;
  const double lon_step = step / std::max(0.05, std::cos(lat));
  k.lon_index = static_cast<std::int64_t>(std::llround(g.lon_rad / lon_step));
  return k;
}

TerrainPatch build_terrain_patch(const TerrainKey& key) {
  TerrainPatch patch;
  patch.key = key;
  const double step = 0.5 * inner_ring_m(key.level) / kR;
  const double lat = static_cast<double>(key.lat_index) * step;
  const double lon = static_cast<double>(key.lon_index) * step / std::max(0.05, std::cos(lat));
  const Vec3 c(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  const Mat3 H = mars::R_PH(lon, lat);
  const Vec3 north = H.col(0), east = H.col(1);
  const double h_top = top_height_m(key.level);
  // Far enough for the horizon of the highest camera this level serves, plus the mountains
  // that rise above it.
  patch.reach_m = std::sqrt(2.0 * kR * h_top + h_top * h_top) * 1.3 + 40e3;

  std::vector<double> rings{0.0};
  for (double r = inner_ring_m(key.level); ; r *= kRingGrowth) {
    rings.push_back(std::min(r, patch.reach_m));
    if (r >= patch.reach_m) break;
  }
  const std::size_t n_rings = rings.size();
  std::vector<Vec3> pos;
  pos.reserve(1 + (n_rings - 1) * kAzimuths);
  std::vector<double> elev;
  patch.anchor_P = c * ground_radius(c);
  const auto sample = [&](const Vec3& d) {
    const double e = mars::terrain_elevation_m(d);
    pos.push_back(d * (kR + e) - patch.anchor_P);
    elev.push_back(e);
  };
  sample(c);
  std::vector<Vec3> az(kAzimuths);
  for (int a = 0; a < kAzimuths; ++a) {
    const double t = kTwoPi * a / kAzimuths;
    az[static_cast<std::size_t>(a)] = std::cos(t) * north + std::sin(t) * east;
  }
  for (std::size_t i = 1; i < n_rings; ++i) {
    const double th = rings[i] / kR;
    for (int a = 0; a < kAzimuths; ++a) sample(std::cos(th) * c + std::sin(th) * az[static_cast<std::size_t>(a)]);
  }
  const auto idx = [&](std::size_t ring, int a) -> std::size_t {
    if (ring == 0) return 0;
    return 1 + (ring - 1) * kAzimuths + static_cast<std::size_t>((a + kAzimuths) % kAzimuths);
  };
  Mesh& m = patch.mesh;
  m.vertices.reserve(pos.size());
  for (std::size_t i = 0; i < n_rings; ++i)
    for (int a = 0; a < (i == 0 ? 1 : kAzimuths); ++a) {
      const std::size_t k = idx(i, a);
      const Vec3 up = (pos[k] + patch.anchor_P).normalized();
      Vec3 n = up;
      if (i > 0) {
        const Vec3 along = pos[idx(std::min(i + 1, n_rings - 1), a)] - pos[idx(i - 1, a)];
        const Vec3 across = pos[idx(i, a + 1)] - pos[idx(i, a - 1)];
        n = along.cross(across).normalized();
        if (n.dot(up) < 0.0) n = -n;
      }
      const double slope = std::acos(std::clamp(n.dot(up), -1.0, 1.0));
      m.add_vertex(pos[k], n, terrain_albedo(up, elev[k], slope));
    }
  for (int a = 0; a < kAzimuths; ++a) m.add_triangle(0, static_cast<std::uint32_t>(idx(1, a)), static_cast<std::uint32_t>(idx(1, a + 1)));
  for (std::size_t i = 1; i + 1 < n_rings; ++i)
    for (int a = 0; a < kAzimuths; ++a) {
      const auto p00 = static_cast<std::uint32_t>(idx(i, a)), p01 = static_cast<std::uint32_t>(idx(i, a + 1));
      const auto p10 = static_cast<std::uint32_t>(idx(i + 1, a)), p11 = static_cast<std::uint32_t>(idx(i + 1, a + 1));
      m.add_triangle(p00, p10, p01);
      m.add_triangle(p01, p10, p11);
    }
  return patch;
}

Mesh build_globe(int lat_rows) {
  Mesh m;
  const int cols = 2 * lat_rows;
  std::vector<Vec3> pos;
  std::vector<double> elev;
  pos.reserve(static_cast<std::size_t>((lat_rows + 1) * cols));
  for (int i = 0; i <= lat_rows; ++i) {
    const double lat = -0.5 * kPi + kPi * i / lat_rows;
    for (int j = 0; j < cols; ++j) {
      const double lon = kTwoPi * j / cols;
      const Vec3 d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
      const double e = mars::terrain_elevation_m(d);
      pos.push_back(d * (kR + e));
      elev.push_back(e);
    }
  }
  const auto idx = [&](int i, int j) {
    return static_cast<std::size_t>(std::clamp(i, 0, lat_rows)) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>((j + cols) % cols);
  };
  for (int i = 0; i <= lat_rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const std::size_t k = idx(i, j);
      const Vec3 up = pos[k].normalized();
      Vec3 n = (pos[idx(i + 1, j)] - pos[idx(i - 1, j)]).cross(pos[idx(i, j + 1)] - pos[idx(i, j - 1)]);
      n = (i == 0 || i == lat_rows || n.norm() < 1e-9) ? up : Vec3(n.normalized());
      if (n.dot(up) < 0.0) n = -n;
      const double slope = std::acos(std::clamp(n.dot(up), -1.0, 1.0));
      m.add_vertex(pos[k], n, terrain_albedo(up, elev[k], slope));
    }
  for (int i = 0; i < lat_rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const auto a = static_cast<std::uint32_t>(idx(i, j)), b = static_cast<std::uint32_t>(idx(i, j + 1));
      const auto c = static_cast<std::uint32_t>(idx(i + 1, j)), d = static_cast<std::uint32_t>(idx(i + 1, j + 1));
      m.add_triangle(a, b, c);
      m.add_triangle(b, d, c);
    }
  return m;
}

}  // namespace drm1::render
