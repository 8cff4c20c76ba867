// Tests of the Mars terrain model and the named-site table it flattens the ground for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include "world/mars/constants.hpp"
#include "world/mars/sites.hpp"
#include "world/mars/terrain.hpp"
#include "world/math.hpp"

namespace drm1::mars {
namespace {

struct LonLat {
  double lon_rad;
  double lat_rad;
};

// The point reached from (lon, lat) by going distance_m along the sphere on azimuth az.
LonLat destination(double lon_rad, double lat_rad, double distance_m, double azimuth_rad) {
  const double d = distance_m / kReferenceRadiusM;
  const double lat2 = std::asin(std::sin(lat_rad) * std::cos(d) +
                                std::cos(lat_rad) * std::sin(d) * std::cos(azimuth_rad));
  const double lon2 = lon_rad + std::atan2(std::sin(azimuth_rad) * std::sin(d) * std::cos(lat_rad),
                                           std::cos(d) - std::sin(lat_rad) * std::sin(lat2));
  return {lon2, lat2};
}

Vec3 up_at(double lon_rad, double lat_rad) {
  return {std::cos(lat_rad) * std::cos(lon_rad), std::cos(lat_rad) * std::sin(lon_rad),
          std::sin(lat_rad)};
}

// Small deterministic generator so the tests sample the same points on every run.
struct Lcg {
  std::uint64_t s;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

LonLat site_position(const Site& site) {
  return {site.lon_deg * kDegToRad, site.lat_deg * kDegToRad};
}

TEST(SitesTable, HoldsTheManualsSites) {
  const auto sites = known_sites();
  ASSERT_EQ(sites.size(), 3u);
  const Site* isidis = find_site("Isidis Highlands DRM1 base");
  ASSERT_NE(isidis, nullptr);
  EXPECT_DOUBLE_EQ(isidis->lon_deg, 85.891);
  EXPECT_DOUBLE_EQ(isidis->lat_deg, 2.590);
  EXPECT_DOUBLE_EQ(isidis->elevation_m, -4109.0);
  const Site* olympus = find_site("Olympus-East");
  ASSERT_NE(olympus, nullptr);
  EXPECT_DOUBLE_EQ(olympus->lon_deg, -128.19);
  EXPECT_DOUBLE_EQ(olympus->lat_deg, 17.61);
  EXPECT_DOUBLE_EQ(olympus->elevation_m, 0.0);
  const Site* orbiter_base = find_site("Mars Isidis Highlands");
  ASSERT_NE(orbiter_base, nullptr);
  EXPECT_DOUBLE_EQ(orbiter_base->lon_deg, 85.87);
  EXPECT_DOUBLE_EQ(orbiter_base->lat_deg, 3.3);
  EXPECT_DOUBLE_EQ(orbiter_base->elevation_m, -4109.0);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    EXPECT_EQ(find_site(sites[i].name), &sites[i]);
    // The terrain takes pads (2 km, blended out by 5 km) to be apart from one another.
    for (std::size_t j = 0; j < i; ++j) {
      const Vec3 a = up_at(sites[i].lon_deg * kDegToRad, sites[i].lat_deg * kDegToRad);
      const Vec3 b = up_at(sites[j].lon_deg * kDegToRad, sites[j].lat_deg * kDegToRad);
      EXPECT_GT((a - b).norm() * kReferenceRadiusM, 10000.0) << i << " " << j;
    }
  }
}

TEST(SitesLookup, AcceptsNameVariants) {
  const Site* isidis = find_site("Isidis Highlands DRM1 base");
  ASSERT_NE(isidis, nullptr);
  for (std::string_view v :
       {"Isidis-Highlands DRM1 base", "isidis_highlands_drm1_base", "ISIDIS HIGHLANDS DRM1 BASE",
        "Isidis  Highlands__DRM1-base", " isidis-highlands-drm1-base_"}) {
    EXPECT_EQ(find_site(v), isidis) << v;
  }
  const Site* olympus = find_site("Olympus-East");
  ASSERT_NE(olympus, nullptr);
  for (std::string_view v : {"olympus east", "Olympus_East", "OLYMPUS-EAST", "olympuseast"}) {
    if (v == "olympuseast") {
      // A missing separator is a different word, not a variant.
      EXPECT_EQ(find_site(v), nullptr) << v;
    } else {
      EXPECT_EQ(find_site(v), olympus) << v;
    }
  }
  EXPECT_EQ(find_site("mars-isidis-highlands"), find_site("Mars Isidis Highlands"));
  EXPECT_NE(find_site("mars-isidis-highlands"), isidis);
}

TEST(SitesLookup, RejectsOtherNames) {
  using namespace std::string_view_literals;
  for (std::string_view v : {""sv, "   "sv, "Isidis"sv, "Olympus-Eastern"sv, "Olympus East 2"sv,
                             "Isidis Highlands DRM1"sv, "Olympus East\0x"sv}) {
    EXPECT_EQ(find_site(v), nullptr) << v;
  }
}

TEST(TerrainSites, ExactElevationOnEveryPad) {
  for (const Site& site : known_sites()) {
    SCOPED_TRACE(site.name);
    const LonLat c = site_position(site);
    EXPECT_EQ(terrain_elevation_m(c.lon_rad, c.lat_rad), site.elevation_m);
    for (double r : {1.0, 100.0, 500.0, 1000.0, 1500.0, 1990.0}) {
      for (int k = 0; k < 24; ++k) {
        const LonLat p = destination(c.lon_rad, c.lat_rad, r, k * kTwoPi / 24.0);
        ASSERT_EQ(terrain_elevation_m(p.lon_rad, p.lat_rad), site.elevation_m) << r << " " << k;
      }
    }
  }
}

TEST(TerrainSites, PlainsStayLevelAroundSites) {
  for (const Site& site : known_sites()) {
    SCOPED_TRACE(site.name);
    const LonLat c = site_position(site);
    for (double r = 2000.0; r <= 30000.0; r += 500.0) {
      for (int k = 0; k < 36; ++k) {
        const LonLat p = destination(c.lon_rad, c.lat_rad, r, k * kTwoPi / 36.0);
        ASSERT_LE(std::abs(terrain_elevation_m(p.lon_rad, p.lat_rad) - site.elevation_m), 150.0)
            << r << " " << k;
      }
    }
  }
}

TEST(TerrainSites, IsidisWithin150mAt10To20km) {
  const Site* isidis = find_site("Isidis Highlands DRM1 base");
  ASSERT_NE(isidis, nullptr);
  const LonLat c = site_position(*isidis);
  Lcg rng{7};
  for (int i = 0; i < 5000; ++i) {
    const double r = 10000.0 + 10000.0 * rng.next();
    const LonLat p = destination(c.lon_rad, c.lat_rad, r, kTwoPi * rng.next());
    ASSERT_NEAR(terrain_elevation_m(p.lon_rad, p.lat_rad), -4109.0, 150.0) << r;
  }
}

TEST(TerrainSites, ReliefReturnsBeyondThePlains) {
  for (const Site& site : known_sites()) {
    SCOPED_TRACE(site.name);
    const LonLat c = site_position(site);
    double lo = 1e9;
    double hi = -1e9;
    for (int k = 0; k < 72; ++k) {
      const LonLat p = destination(c.lon_rad, c.lat_rad, 200000.0, k * kTwoPi / 72.0);
      const double h = terrain_elevation_m(p.lon_rad, p.lat_rad);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    EXPECT_GT(hi - lo, 500.0);
  }
}

TEST(TerrainElevation, Deterministic) {
  Lcg rng{11};
  for (int i = 0; i < 2000; ++i) {
    const double lon = kTwoPi * rng.next() - kPi;
    const double lat = std::asin(2.0 * rng.next() - 1.0);
    const double h = terrain_elevation_m(lon, lat);
    EXPECT_EQ(terrain_elevation_m(lon, lat), h);
    // Another name for the same longitude is the same ground.
    EXPECT_NEAR(terrain_elevation_m(lon + kTwoPi, lat), h, 1e-6);
  }
}

TEST(TerrainElevation, NonFiniteInputGivesNaN) {
  EXPECT_TRUE(std::isnan(terrain_elevation_m(std::nan(""), 0.1)));
  EXPECT_TRUE(std::isnan(terrain_elevation_m(Vec3(INFINITY, 0.0, 0.0))));
}

TEST(TerrainElevation, DirectionOverloadMatchesLonLat) {
  Lcg rng{13};
  for (int i = 0; i < 2000; ++i) {
    const double lon = kTwoPi * rng.next() - kPi;
    const double lat = std::asin(2.0 * rng.next() - 1.0);
    const double scale = 1.0 + 4.0e6 * rng.next();
    EXPECT_NEAR(terrain_elevation_m(scale * up_at(lon, lat)), terrain_elevation_m(lon, lat), 1e-6);
  }
}

TEST(TerrainContinuity, NoSeamAtAntimeridian) {
  for (double lat_deg : {-60.0, -20.0, 0.0, 17.61, 45.0, 80.0}) {
    const double lat = lat_deg * kDegToRad;
    const double dlon = 1.0 / (kReferenceRadiusM * std::cos(lat));  // 1 m of longitude
    // Walk 2 km eastward across +-180 deg in 1 m steps.
    double prev = terrain_elevation_m(kPi - 1000.0 * dlon, lat);
    for (int i = -999; i <= 1000; ++i) {
      double lon = kPi + i * dlon;
      if (lon >= kPi) lon -= kTwoPi;
      const double h = terrain_elevation_m(lon, lat);
      ASSERT_LT(std::abs(h - prev), 1.0) << lat_deg << " " << i;
      prev = h;
    }
  }
}

TEST(TerrainContinuity, NoSingularityAtPoles) {
  const double a = 1.0 / kReferenceRadiusM;  // 1 m of arc
  for (double pole : {1.0, -1.0}) {
    SCOPED_TRACE(pole);
    for (int k = 0; k < 36; ++k) {
      const double lon = -kPi + k * kTwoPi / 36.0;
      // Two points half a metre either side of the pole, on opposite meridians.
      const double lat = pole * (0.5 * kPi - 0.5 * a);
      const double h1 = terrain_elevation_m(lon, lat);
      const double h2 = terrain_elevation_m(lon + kPi, lat);
      EXPECT_LT(std::abs(h1 - h2), 1.0);
      // At the pole itself every longitude names the same point.
      EXPECT_NEAR(terrain_elevation_m(lon, pole * 0.5 * kPi),
                  terrain_elevation_m(0.0, pole * 0.5 * kPi), 1e-6);
      // Walking 1 m steps along a meridian over the pole.
      double prev = terrain_elevation_m(lon, pole * (0.5 * kPi - 200.0 * a));
      for (int i = 199; i >= -200; --i) {
        const double off = i * a;
        const double h = off >= 0.0 ? terrain_elevation_m(lon, pole * (0.5 * kPi - off))
                                    : terrain_elevation_m(lon + kPi, pole * (0.5 * kPi + off));
        ASSERT_LT(std::abs(h - prev), 1.0) << i;
        prev = h;
      }
    }
  }
}

TEST(TerrainContinuity, OneMetreNeighboursDifferByLessThanOneMetre) {
  Lcg rng{17};
  for (int i = 0; i < 20000; ++i) {
    const double lon = kTwoPi * rng.next() - kPi;
    const double lat = std::asin(2.0 * rng.next() - 1.0);
    const LonLat q = destination(lon, lat, 1.0, kTwoPi * rng.next());
    ASSERT_LT(std::abs(terrain_elevation_m(q.lon_rad, q.lat_rad) - terrain_elevation_m(lon, lat)),
              1.0);
  }
  // Also across each site's pad rim and plains edge, where the blends act.
  for (const Site& site : known_sites()) {
    const LonLat c = site_position(site);
    for (int k = 0; k < 8; ++k) {
      const double az = k * kTwoPi / 8.0;
      double prev = terrain_elevation_m(c.lon_rad, c.lat_rad);
      for (double r = 1.0; r <= 160000.0; r += (r < 6000.0 ? 1.0 : 97.0)) {
        const LonLat p = destination(c.lon_rad, c.lat_rad, r, az);
        const double h = terrain_elevation_m(p.lon_rad, p.lat_rad);
        const double step = r < 6000.0 ? 1.0 : 97.0;
        ASSERT_LT(std::abs(h - prev), step) << site.name << " " << r;
        prev = h;
      }
    }
  }
}

TEST(TerrainGlobal, RangeAndSpreadArePlausible) {
  // 100 x 100 samples, equal-area: uniform in longitude and in sin(latitude).
  double lo = 1e9;
  double hi = -1e9;
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      const double lon = -kPi + (i + 0.5) * kTwoPi / 100.0;
      const double lat = std::asin(-1.0 + (j + 0.5) * 2.0 / 100.0);
      const double h = terrain_elevation_m(lon, lat);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      sum += h;
      sum2 += h * h;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(lo, -9000.0);
  EXPECT_LT(hi, 22000.0);
  EXPECT_GT(sd, 500.0);
  EXPECT_GT(hi - lo, 10000.0);  // volcanoes and basins, not a gently rippled ball
  EXPECT_LT(std::abs(mean), 3000.0);
}

TEST(TerrainNormal, UnitAndConsistentWithSlope) {
  Lcg rng{19};
  for (int i = 0; i < 3000; ++i) {
    const double lon = kTwoPi * rng.next() - kPi;
    const double lat = std::asin(2.0 * rng.next() - 1.0);
    const Vec3 n = terrain_normal_fixed(lon, lat);
    const Vec3 up = up_at(lon, lat);
    ASSERT_NEAR(n.norm(), 1.0, 1e-12);
    const double cos_tilt = n.dot(up);
    ASSERT_GT(cos_tilt, std::cos(45.0 * kDegToRad));
    EXPECT_NEAR(std::acos(std::min(1.0, cos_tilt)), terrain_slope_rad(lon, lat), 1e-6);
  }
}

TEST(TerrainNormal, TiltsAwayFromUphill) {
  Lcg rng{23};
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const double lon = kTwoPi * rng.next() - kPi;
    const double lat = std::asin(1.8 * rng.next() - 0.9);
    const Vec3 up = up_at(lon, lat);
    const Vec3 n = terrain_normal_fixed(lon, lat);
    const Vec3 horizontal = n - n.dot(up) * up;
    if (horizontal.norm() < std::sin(0.5 * kDegToRad)) continue;
    // The normal leans downhill: the ground is lower a few metres that way.
    const Vec3 dir = horizontal.normalized();
    const double s = 3.0 / kReferenceRadiusM;
    const double ahead = terrain_elevation_m(up + s * dir);
    const double behind = terrain_elevation_m(up - s * dir);
    EXPECT_LT(ahead, behind);
    // And by the amount the slope says, over those 6 m.
    EXPECT_NEAR((behind - ahead) / 6.0, std::tan(terrain_slope_rad(lon, lat)), 2e-3);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(TerrainNormal, VerticalOnPads) {
  for (const Site& site : known_sites()) {
    SCOPED_TRACE(site.name);
    const LonLat c = site_position(site);
    for (double r : {0.0, 800.0, 1900.0}) {
      const LonLat p = destination(c.lon_rad, c.lat_rad, r, 1.0);
      const Vec3 n = terrain_normal_fixed(p.lon_rad, p.lat_rad);
      EXPECT_GT(n.dot(up_at(p.lon_rad, p.lat_rad)), 1.0 - 1e-12);
      EXPECT_LT(terrain_slope_rad(p.lon_rad, p.lat_rad), 1e-6);
    }
  }
}

}  // namespace
}  // namespace drm1::mars
