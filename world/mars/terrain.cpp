// Procedural Mars relief on the unit sphere, with flat pads and level plains at the known sites.
#include "world/mars/terrain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>

#include "world/mars/constants.hpp"
#include "world/mars/sites.hpp"

namespace drm1::mars {

namespace {

constexpr double kRadiusM = kReferenceRadiusM;

// Site shaping radii. They are compared with the straight chord, which at 150 km is only 12 m
// short of the distance along the ground and costs no trigonometry.
constexpr double kPadRadiusM = 2000.0;
constexpr double kPadBlendEndM = 5000.0;
constexpr double kPlainsRadiusM = 30000.0;
constexpr double kPlainsBlendEndM = 150000.0;

// Relief spectrum: amplitude proportional to wavelength (Mars' topography is close to that over
// these scales), from 2048 km down to 1.3 km. A lacunarity of 2.5 rather than 2 spans that in
// nine octaves instead of twelve, which is most of the cost of a call. The octaves at or below
// kFineMaxWavelengthM make up only a few tens of metres and are kept on the site plains, so
// those are level rather than glassy.
constexpr std::size_t kOctaves = 9;
constexpr double kLongestWavelengthM = 2048.0e3;
constexpr double kLacunarity = 2.5;
constexpr double kAmplitudePerWavelength = 2200.0 / 1024.0e3;  // peak metres per metre
constexpr double kFineMaxWavelengthM = 9.0e3;
constexpr std::uint32_t kTerrainSeed = 0x4D415253u;  // "MARS": the one world everybody shares

// A broad feature: a compactly supported bump (1 - x)^power with x = chord^2 / radius^2, which
// is smooth, needs one dot product, and vanishes with zero slope at its rim.
struct FeatureDef {
  double lon_deg;
  double lat_deg;
  double radius_m;
  double height_m;
  int power;
};

// Named after what they imitate; sizes rounded from MOLA, heights tuned so that the sum with
// the hemispheric step and the noise stays within Mars' real span (about -8 to +22 km).
constexpr std::array<FeatureDef, 11> kFeatures = {{
    {-105.0, 2.0, 2800.0e3, 5000.0, 2},    // Tharsis rise
    {-133.8, 18.65, 300.0e3, 20000.0, 3},  // Olympus Mons
    {-104.4, 11.9, 220.0e3, 12000.0, 3},   // Ascraeus Mons
    {-113.4, 1.0, 200.0e3, 10000.0, 3},    // Pavonis Mons
    {-120.5, -8.3, 230.0e3, 12000.0, 3},   // Arsia Mons
    {-110.0, 40.5, 700.0e3, 4000.0, 2},    // Alba Mons
    {146.9, 24.8, 250.0e3, 12000.0, 3},    // Elysium Mons
    {70.0, -42.4, 1100.0e3, -8000.0, 2},   // Hellas
    {-43.0, -49.7, 500.0e3, -4000.0, 2},   // Argyre
    {87.0, 7.0, 1000.0e3, -7000.0, 2},     // Isidis (a low basin around the DRM1 base)
    {-70.0, -10.0, 1500.0e3, -1000.0, 2},  // Valles Marineris region, a broad sag
}};

// The crustal dichotomy: southern highlands against northern lowlands, a step across a small
// circle about an axis tilted so that the boundary runs near 40 N at lon 0 and near 10 S at 180.
constexpr double kDichotomyAxisLonDeg = 180.0;
constexpr double kDichotomyAxisLatDeg = 65.0;
constexpr double kDichotomyOffset = 0.25;
constexpr double kDichotomyHalfWidth = 0.12;
constexpr double kHighlandsM = 1500.0;
constexpr double kLowlandsM = -3500.0;

struct Feature {
  Vec3 centre;
  double inv_radius2;  // per unit-sphere chord^2
  double height_m;
  int power;
};

struct SiteShape {
  Vec3 centre;
  double elevation_m;
};

struct Octave {
  double frequency;  // lattice cells per unit of the unit-sphere direction
  double amplitude_m;
  std::array<double, 3> offset;  // keeps the octaves' lattices from lining up
  std::uint32_t seed;
};

struct Tables {
  std::array<Feature, kFeatures.size()> features;
  std::array<SiteShape, 8> sites;  // room for more than known_sites() holds today
  std::size_t site_count;
  std::array<Octave, kOctaves> octaves;
  std::size_t coarse_octaves;  // octaves [0, coarse_octaves) are flattened on the plains
  Vec3 dichotomy_axis;
};

Vec3 direction(double lon_rad, double lat_rad) {
  const double c = std::cos(lat_rad);
  return {c * std::cos(lon_rad), c * std::sin(lon_rad), std::sin(lat_rad)};
}

std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Tables make_tables() {
  Tables t{};
  for (std::size_t i = 0; i < kFeatures.size(); ++i) {
    const FeatureDef& f = kFeatures[i];
    const double r = f.radius_m / kRadiusM;
    t.features[i] = {direction(f.lon_deg * kDegToRad, f.lat_deg * kDegToRad), 1.0 / (r * r),
                     f.height_m, f.power};
  }
  const auto sites = known_sites();
  t.site_count = std::min(sites.size(), t.sites.size());
  for (std::size_t i = 0; i < t.site_count; ++i) {
    t.sites[i] = {direction(sites[i].lon_deg * kDegToRad, sites[i].lat_deg * kDegToRad),
                  sites[i].elevation_m};
  }
  std::uint64_t state = kTerrainSeed;
  double wavelength = kLongestWavelengthM;
  t.coarse_octaves = 0;
  for (std::size_t k = 0; k < kOctaves; ++k) {
    Octave& o = t.octaves[k];
    o.frequency = kRadiusM / wavelength;
    o.amplitude_m = kAmplitudePerWavelength * wavelength;
    for (double& c : o.offset) {
      c = 1000.0 * static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
    }
    o.seed = static_cast<std::uint32_t>(splitmix64(state));
    if (wavelength > kFineMaxWavelengthM) t.coarse_octaves = k + 1;
    wavelength /= kLacunarity;
  }
  t.dichotomy_axis = direction(kDichotomyAxisLonDeg * kDegToRad, kDichotomyAxisLatDeg * kDegToRad);
  return t;
}

const Tables& tables() {
  static const Tables t = make_tables();
  return t;
}

double smoothstep(double edge0, double edge1, double x) {
  const double u = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// A linear lattice code followed by one multiply-xorshift round: only the top four bits are used
// (the gradient index), and those depend on every input bit.
std::uint32_t hash3(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t seed) {
  std::uint32_t h = seed + x * 0x9E3779B1u + y * 0x85EBCA77u + z * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 13;
  return h >> 28;
}

// Perlin's improved gradient set: the twelve cube edges, four of them twice so a 4-bit index
// suffices. Output lies within about +-1.
constexpr double kGrad[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};

double corner(std::uint32_t h, double x, double y, double z) {
  const double* g = kGrad[h];
  return g[0] * x + g[1] * y + g[2] * z;
}

double lerp(double a, double b, double t) {
  return a + t * (b - a);
}

// Quintic fade: C2, so the relief has continuous curvature across lattice cells.
double fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// std::floor is a library call on baseline x86-64; the lattice coordinate also has to become an
// integer anyway. Coordinates stay within a few thousand cells, so int32 holds them.
std::int32_t floor_int(double x) {
  const auto i = static_cast<std::int32_t>(x);
  return (x < static_cast<double>(i)) ? i - 1 : i;
}

double gradient_noise(double x, double y, double z, std::uint32_t seed) {
  const std::int32_t jx = floor_int(x);
  const std::int32_t jy = floor_int(y);
  const std::int32_t jz = floor_int(z);
  const double dx = x - static_cast<double>(jx);
  const double dy = y - static_cast<double>(jy);
  const double dz = z - static_cast<double>(jz);
  // Wrapping to uint32 only serves the hash.
  const auto ix = static_cast<std::uint32_t>(jx);
  const auto iy = static_cast<std::uint32_t>(jy);
  const auto iz = static_cast<std::uint32_t>(jz);
  const double u = fade(dx);
  const double v = fade(dy);
  const double w = fade(dz);
  const double n000 = corner(hash3(ix, iy, iz, seed), dx, dy, dz);
  const double n100 = corner(hash3(ix + 1, iy, iz, seed), dx - 1.0, dy, dz);
  const double n010 = corner(hash3(ix, iy + 1, iz, seed), dx, dy - 1.0, dz);
  const double n110 = corner(hash3(ix + 1, iy + 1, iz, seed), dx - 1.0, dy - 1.0, dz);
  const double n001 = corner(hash3(ix, iy, iz + 1, seed), dx, dy, dz - 1.0);
  const double n101 = corner(hash3(ix + 1, iy, iz + 1, seed), dx - 1.0, dy, dz - 1.0);
  const double n011 = corner(hash3(ix, iy + 1, iz + 1, seed), dx, dy - 1.0, dz - 1.0);
  const double n111 = corner(hash3(ix + 1, iy + 1, iz + 1, seed), dx - 1.0, dy - 1.0, dz - 1.0);
  const double x00 = lerp(n000, n100, u);
  const double x10 = lerp(n010, n110, u);
  const double x01 = lerp(n001, n101, u);
  const double x11 = lerp(n011, n111, u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

double octaves(const Tables& t, const Vec3& p, std::size_t first, std::size_t last) {
  double h = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    const Octave& o = t.octaves[k];
    h += o.amplitude_m * gradient_noise(p.x() * o.frequency + o.offset[0],
                                        p.y() * o.frequency + o.offset[1],
                                        p.z() * o.frequency + o.offset[2], o.seed);
  }
  return h;
}

// Everything but the fine octaves: what the site plains flatten.
double broad_relief(const Tables& t, const Vec3& p) {
  double h = octaves(t, p, 0, t.coarse_octaves);
  const double s = smoothstep(-kDichotomyHalfWidth, kDichotomyHalfWidth,
                              p.dot(t.dichotomy_axis) - kDichotomyOffset);
  h += kHighlandsM + (kLowlandsM - kHighlandsM) * s;
  for (const Feature& f : t.features) {
    const double x = (p - f.centre).squaredNorm() * f.inv_radius2;
    if (x >= 1.0) continue;
    const double b = 1.0 - x;
    h += f.height_m * (f.power == 3 ? b * b * b : b * b);
  }
  return h;
}

// p must be a unit vector.
double elevation_unit(const Vec3& p) {
  // A NaN would reach the float-to-int conversion of the lattice, which is undefined behaviour;
  // answer NaN so that the caller's own bug stays visible.
  if (!std::isfinite(p.x() + p.y() + p.z())) return std::numeric_limits<double>::quiet_NaN();
  const Tables& t = tables();
  constexpr double kFarChord2 = (kPlainsBlendEndM / kRadiusM) * (kPlainsBlendEndM / kRadiusM);

  std::array<double, std::tuple_size_v<decltype(Tables::sites)>> pad_weight{};
  // Plains weight W = 1 - prod(1 - w_i) (smooth, and 1 wherever any site's is) and target
  // height E, the w-weighted mean of the sites' elevations.
  double not_plains = 1.0;
  double weight_sum = 0.0;
  double weighted_elevation = 0.0;
  for (std::size_t i = 0; i < t.site_count; ++i) {
    const double chord2 = (p - t.sites[i].centre).squaredNorm();
    if (chord2 >= kFarChord2) continue;
    const double d = std::sqrt(chord2) * kRadiusM;
    pad_weight[i] = 1.0 - smoothstep(kPadRadiusM, kPadBlendEndM, d);
    // Pads never overlap, so a full pad weight settles the answer exactly.
    if (pad_weight[i] >= 1.0) return t.sites[i].elevation_m;
    const double w = 1.0 - smoothstep(kPlainsRadiusM, kPlainsBlendEndM, d);
    not_plains *= 1.0 - w;
    weight_sum += w;
    weighted_elevation += w * t.sites[i].elevation_m;
  }

  double h = octaves(t, p, t.coarse_octaves, kOctaves);
  if (not_plains > 0.0) {
    const double broad = broad_relief(t, p);
    h += (weight_sum > 0.0) ? lerp(weighted_elevation / weight_sum, broad, not_plains) : broad;
  } else {
    h += weighted_elevation / weight_sum;
  }
  for (std::size_t i = 0; i < t.site_count; ++i) {
    if (pad_weight[i] > 0.0) h = lerp(h, t.sites[i].elevation_m, pad_weight[i]);
  }
  return h;
}

struct Gradient {
  double east;   // dh/ds along the local east
  double north;  // dh/ds along the local north
};

// Central differences over kStepM in the local horizon, evaluated on directions so that the
// poles need no special case.
Gradient gradient(double lon_rad, double lat_rad, Vec3& up, Vec3& east, Vec3& north) {
  constexpr double kStepM = 10.0;
  const double cl = std::cos(lon_rad);
  const double sl = std::sin(lon_rad);
  const double cb = std::cos(lat_rad);
  const double sb = std::sin(lat_rad);
  up = {cb * cl, cb * sl, sb};
  east = {-sl, cl, 0.0};
  north = {-sb * cl, -sb * sl, cb};
  const double a = kStepM / kRadiusM;
  const double he_p = elevation_unit((up + a * east).normalized());
  const double he_m = elevation_unit((up - a * east).normalized());
  const double hn_p = elevation_unit((up + a * north).normalized());
  const double hn_m = elevation_unit((up - a * north).normalized());
  // The step on the ground scales with the ground's radius, not the sphere's.
  const double mean_h = 0.25 * (he_p + he_m + hn_p + hn_m);
  const double step = 2.0 * kStepM * (kRadiusM + mean_h) / kRadiusM;
  return {(he_p - he_m) / step, (hn_p - hn_m) / step};
}

}  // namespace

double terrain_elevation_m(double lon_rad, double lat_rad) {
  // The same places are asked for again and again: a step's end is where the next one's air
  // is sampled, and a target is looked up every cycle. The last few answers, by exact place.
  struct Remembered {
    double lon_rad = std::numeric_limits<double>::quiet_NaN();
    double lat_rad = 0.0;
    double elevation_m = 0.0;
  };
  thread_local std::array<Remembered, 4> recent;
  thread_local std::size_t next = 0;
  for (const Remembered& r : recent)
    if (r.lon_rad == lon_rad && r.lat_rad == lat_rad) return r.elevation_m;
  const double h = elevation_unit(direction(lon_rad, lat_rad));
  recent[next] = {lon_rad, lat_rad, h};
  next = (next + 1) % recent.size();
  return h;
}

double terrain_elevation_m(const Vec3& dir_fixed) {
  return elevation_unit(dir_fixed.normalized());
}

Vec3 terrain_normal_fixed(double lon_rad, double lat_rad) {
  Vec3 up;
  Vec3 east;
  Vec3 north;
  const Gradient g = gradient(lon_rad, lat_rad, up, east, north);
  return (up - g.east * east - g.north * north).normalized();
}

double terrain_slope_rad(double lon_rad, double lat_rad) {
  Vec3 up;
  Vec3 east;
  Vec3 north;
  const Gradient g = gradient(lon_rad, lat_rad, up, east, north);
  return std::atan(std::hypot(g.east, g.north));
}

}  // namespace drm1::mars
