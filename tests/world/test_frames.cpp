// Frame conversions: round trips, the local horizon, Orbiter's axis against the IAU pole.
#include <gtest/gtest.h>

#include <cmath>

#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"

using namespace drm1;
using namespace drm1::mars;

namespace {
constexpr double kTutorialMjd = 54613.125;
}

TEST(Frames, GeoRoundTrip) {
  for (double lon : {-179.0, -128.19, 0.0, 85.891, 179.5})
    for (double lat : {-89.0, -30.0, 0.0, 2.59, 60.0, 89.9})
      for (double alt : {-4109.0, 0.0, 200e3}) {
        const Geo g{lon * kDegToRad, lat * kDegToRad, alt};
        const Geo back = geo_from_fixed(fixed_from_geo(g));
        EXPECT_NEAR(wrap_pi(back.lon_rad - g.lon_rad), 0.0, 1e-12);
        EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-12);
        EXPECT_NEAR(back.alt_m, alt, 1e-6);
      }
}

TEST(Frames, InertialFixedRoundTripWithVelocity) {
  const MarsFrames f(kTutorialMjd);
  const Vec3 r_N(3.2e6, -1.1e6, 0.9e6), v_N(-800.0, 3100.0, 900.0);
  for (double dt_days : {0.0, 0.37, 12.5}) {
    const double mjd = kTutorialMjd + dt_days;
    const Vec3 r_P = f.position_N_to_P(r_N, mjd);
    const Vec3 v_P = f.velocity_N_to_P(r_N, v_N, mjd);
    EXPECT_LT((f.position_P_to_N(r_P, mjd) - r_N).norm(), 1e-6);
    EXPECT_LT((f.velocity_P_to_N(r_P, v_P, mjd) - v_N).norm(), 1e-9);
  }
}

TEST(Frames, SurfacePointCorotates) {
  // A point fixed on the ground has zero velocity in P and moves at omega x r in N.
  const MarsFrames f(kTutorialMjd);
  const Vec3 r_P = fixed_from_geo({85.891 * kDegToRad, 2.59 * kDegToRad, -4109.0});
  const Vec3 v_N = f.velocity_P_to_N(r_P, Vec3::Zero(), kTutorialMjd);
  EXPECT_NEAR(v_N.norm(), kSiderealRateRadS * r_P.head<2>().norm(), 1e-9);
  // One sidereal period later it is back where it was in N.
  const Vec3 a = f.position_P_to_N(r_P, kTutorialMjd);
  const Vec3 b = f.position_P_to_N(r_P, kTutorialMjd + kSiderealPeriodS / 86400.0);
  EXPECT_LT((a - b).norm(), 1e-3);
}

TEST(Frames, LocalHorizonIsOrthonormalNorthEastUp) {
  const Mat3 H = R_PH(0.7, 0.3);
  EXPECT_NEAR((H.transpose() * H - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_GT(H.col(0).z(), 0.0);                                      // north points to the pole
  EXPECT_NEAR(H.col(2).dot(fixed_from_geo({0.7, 0.3, 0}).normalized()), 1.0, 1e-12);
  // north x up = east: (north, east, up) is a left-handed triple, so R_PH is a basis, not a rotation
  EXPECT_LT((H.col(0).cross(H.col(2)) - H.col(1)).norm(), 1e-12);
}

TEST(Frames, SpinAxisMatchesIauPoleOfMars) {
  // IAU 2015: Mars's north pole at RA 317.681, Dec 52.887 (J2000 equator). Orbiter's elements
  // should put the axis within a degree or two of it.
  const double ra = 317.681 * kDegToRad, dec = 52.887 * kDegToRad, eps = 23.4392911 * kDegToRad;
  const Vec3 eq(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
  const Vec3 ecl = rot_x(-eps) * eq;
  const MarsFrames f(51544.5);
  const Vec3 axis_E = f.R_EN() * Vec3::UnitZ();
  EXPECT_LT(std::acos(axis_E.dot(ecl)) * kRadToDeg, 2.0);
}

TEST(Frames, RotationAngleAdvancesAtTheSiderealRate) {
  const MarsFrames f(kTutorialMjd);
  const double a0 = f.rotation_angle_rad(kTutorialMjd);
  const double a1 = f.rotation_angle_rad(kTutorialMjd + 1000.0 / 86400.0);
  EXPECT_NEAR(wrap_pi(a1 - a0), kSiderealRateRadS * 1000.0, 1e-9);
}

TEST(Frames, OrbiterAxesSwapIsAnInvolution) {
  const Vec3 v(1, 2, 3);
  EXPECT_EQ(from_orbiter_axes(v), Vec3(1, 3, 2));
  EXPECT_EQ(to_orbiter_axes(from_orbiter_axes(v)), v);
}

TEST(Frames, SurfaceDistanceAndBearing) {
  // A quarter of the equator.
  EXPECT_NEAR(surface_distance_m(0, 0, kPi / 2, 0), kPi / 2 * kReferenceRadiusM, 1e-6);
  EXPECT_NEAR(initial_bearing_rad(0, 0, 0.01, 0), kPi / 2, 1e-9);   // due east
  EXPECT_NEAR(initial_bearing_rad(0, 0, 0, 0.01), 0.0, 1e-9);       // due north
}
