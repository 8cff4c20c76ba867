// Tests of the surface contact model: frames, the terrain heightfield, touchdown, rest, tip-over.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"
#include "world/mars/terrain.hpp"
#include "world/math.hpp"
#include "world/physics/surface_contact.hpp"

namespace drm1 {
namespace {

constexpr double kMarsG = 3.71;
constexpr double kIsidisLon = 85.891 * kDegToRad;
constexpr double kIsidisLat = 2.590 * kDegToRad;
// The west flank of Olympus Mons, far from every site's plains: a ~7 deg slope, so neither the
// heightfield nor a landing on it is flat.
constexpr double kRoughLon = -136.0 * kDegToRad;
constexpr double kRoughLat = 18.65 * kDegToRad;
constexpr double kDt = 0.02;

// The 72 t lander of the brief: four feet 2.5 m out on each axis and 3 m below the CoM, a hull
// box whose bottom clears the ground by 0.5 m when the legs stand.
ContactBodyShape lander() {
  ContactBodyShape s;
  s.mass_kg = 72000.0;
  s.inertia_B = Vec3(4.0e5, 4.0e5, 5.0e5).asDiagonal();
  s.feet_B = {{2.5, 2.5, 3.0}, {2.5, -2.5, 3.0}, {-2.5, 2.5, 3.0}, {-2.5, -2.5, 3.0}};
  s.foot_radius_m = 0.4;
  s.hull_half_extents_B = {2.0, 2.0, 2.5};
  return s;
}

// Body x forward along east, z down: a half turn about east.
Quat upright() {
  return Quat(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
}

struct Lcg {
  std::uint64_t s;
  double next() {  // uniform in [0, 1)
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// Gravity only, for every id handed out so far.
std::vector<std::pair<Vec3, Vec3>> gravity(const std::vector<double>& masses) {
  std::vector<std::pair<Vec3, Vec3>> f;
  for (double m : masses) f.emplace_back(Vec3(0.0, 0.0, -m * kMarsG), Vec3::Zero());
  return f;
}

void run(SurfaceContact& sc, double seconds, const std::vector<std::pair<Vec3, Vec3>>& f) {
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < steps; ++i) sc.step(kDt, f);
}

// The lander upright with its feet `clearance_m` above the ground at (x, y).
ContactBodyState above_ground(const SurfaceContact& sc, double x, double y, double clearance_m,
                              const Vec3& v_L) {
  ContactBodyState s;
  s.r_L = {x, y, sc.ground_height_L(x, y) + 3.0 + clearance_m};
  s.v_L = v_L;
  s.q_LB = upright();
  return s;
}

double height_above_ground(const SurfaceContact& sc, const Vec3& r_L) {
  return r_L.z() - sc.ground_height_L(r_L.x(), r_L.y());
}

TEST(SurfaceContact, IsidisAnchorElevation) {
  const SurfaceContact sc(kIsidisLon, kIsidisLat);
  EXPECT_NEAR(sc.anchor_elevation_m(), -4109.0, 1e-6);
  EXPECT_DOUBLE_EQ(sc.anchor_lon_rad(), kIsidisLon);
  EXPECT_DOUBLE_EQ(sc.anchor_lat_rad(), kIsidisLat);
  EXPECT_NEAR(sc.ground_height_L(0.0, 0.0), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(sc.half_size_m(), 150.0);
}

TEST(SurfaceContact, LocalFixedRoundTrip) {
  const SurfaceContact sc(kRoughLon, kRoughLat);
  const Mat3 R = sc.R_PL();
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  // x east, y north, z up at the anchor.
  const Mat3 H = mars::R_PH(kRoughLon, kRoughLat);
  EXPECT_LT((R.col(0) - H.col(1)).norm(), 1e-15);
  EXPECT_LT((R.col(1) - H.col(0)).norm(), 1e-15);
  EXPECT_LT((R.col(2) - H.col(2)).norm(), 1e-15);
  // The origin is the ground at the anchor.
  const mars::Geo g0 = mars::geo_from_fixed(sc.local_to_fixed(Vec3::Zero()));
  EXPECT_NEAR(g0.lon_rad, kRoughLon, 1e-12);
  EXPECT_NEAR(g0.lat_rad, kRoughLat, 1e-12);
  EXPECT_NEAR(g0.alt_m, sc.anchor_elevation_m(), 1e-6);
  EXPECT_NEAR(sc.anchor_elevation_m(), mars::terrain_elevation_m(kRoughLon, kRoughLat), 1e-9);

  Lcg rng{7};
  for (int i = 0; i < 100; ++i) {
    const Vec3 r_L(300.0 * rng.next() - 150.0, 300.0 * rng.next() - 150.0,
                   200.0 * rng.next() - 50.0);
    const Vec3 back = sc.fixed_to_local(sc.local_to_fixed(r_L));
    EXPECT_LT((back - r_L).norm(), 1e-8);
  }
  // 100 m east is 100 m of arc to the east, to the sphere's first order.
  const mars::Geo ge = mars::geo_from_fixed(sc.local_to_fixed({100.0, 0.0, 0.0}));
  const double r = mars::kReferenceRadiusM + sc.anchor_elevation_m();
  EXPECT_NEAR((ge.lon_rad - kRoughLon) * r * std::cos(kRoughLat), 100.0, 1e-3);
  EXPECT_NEAR(ge.lat_rad, kRoughLat, 1e-9);
}

// At grid points the heightfield is the terrain model's ground; between them, bilinear.
TEST(SurfaceContact, HeightfieldIsTheTerrain) {
  const SurfaceContact sc(kRoughLon, kRoughLat);
  double relief = 0.0;
  for (int j = -150; j <= 150; j += 10) {
    for (int i = -150; i <= 150; i += 10) {
      const Vec3 g_L(i, j, sc.ground_height_L(i, j));
      const mars::Geo g = mars::geo_from_fixed(sc.local_to_fixed(g_L));
      EXPECT_NEAR(g.alt_m, mars::terrain_elevation_m(g.lon_rad, g.lat_rad), 1e-3) << i << "," << j;
      relief = std::max(relief, std::abs(g_L.z()));
    }
  }
  // Not a flat pad: the test would prove nothing there.
  EXPECT_GT(relief, 10.0);
  Lcg rng{11};
  for (int k = 0; k < 500; ++k) {
    const double x = 299.0 * rng.next() - 149.5;
    const double y = 299.0 * rng.next() - 149.5;
    const Vec3 g_L(x, y, sc.ground_height_L(x, y));
    const mars::Geo g = mars::geo_from_fixed(sc.local_to_fixed(g_L));
    EXPECT_NEAR(g.alt_m, mars::terrain_elevation_m(g.lon_rad, g.lat_rad), 0.2) << x << "," << y;
  }
}

// The Isidis pad is level in altitude, so in L the ground falls away with the sphere's curvature:
// d^2 / 2R, 3.3 mm at 150 m.
TEST(SurfaceContact, HeightfieldFollowsTheCurvature) {
  const SurfaceContact sc(kIsidisLon, kIsidisLat);
  const double r = mars::kReferenceRadiusM + sc.anchor_elevation_m();
  for (const auto& [x, y] : {std::pair{150.0, 0.0}, {0.0, -150.0}, {100.0, 100.0}}) {
    const double d2 = x * x + y * y;
    EXPECT_NEAR(sc.ground_height_L(x, y), -d2 / (2.0 * r), 2e-5) << x << "," << y;
  }
  EXPECT_LT(sc.ground_height_L(150.0, 150.0), -0.006);
  EXPECT_NEAR(sc.up_L({0.0, 0.0, 10.0}).z(), 1.0, 1e-15);
  EXPECT_NEAR(sc.up_L({150.0, 0.0, 0.0}).x(), 150.0 / r, 1e-9);
}

TEST(SurfaceContact, Covers) {
  const SurfaceContact sc(kIsidisLon, kIsidisLat);
  EXPECT_TRUE(sc.covers({0.0, 0.0, 50.0}));
  EXPECT_TRUE(sc.covers({130.0, -130.0, 0.0}));
  EXPECT_FALSE(sc.covers({140.0, 0.0, 0.0}));
  EXPECT_FALSE(sc.covers({0.0, -200.0, 0.0}));
}

// Dropped upright from 1 m at 1 m/s down: it lands on four feet, settles and stays upright.
TEST(SurfaceContact, LanderSettlesUprightOnFourFeet) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  const ContactBodyShape shape = lander();
  const int id = sc.add_body(shape, above_ground(sc, 0.0, 0.0, 1.0, {0.0, 0.0, -1.0}));
  EXPECT_EQ(id, 0);
  const auto f = gravity({shape.mass_kg});
  run(sc, 0.2, f);
  EXPECT_EQ(sc.report(id).feet_in_contact, 0);
  run(sc, 4.8, f);

  const ContactReport rep = sc.report(id);
  const ContactBodyState s = sc.state(id);
  EXPECT_TRUE(rep.resting);
  EXPECT_EQ(rep.feet_in_contact, 4);
  EXPECT_FALSE(rep.hull_touched);
  EXPECT_NEAR(height_above_ground(sc, s.r_L), 3.0, 0.1);
  const double slope = mars::terrain_slope_rad(kIsidisLon, kIsidisLat);
  EXPECT_LT(rep.tilt_rad, slope + 2.0 * kDegToRad);
  EXPECT_LT(s.v_L.norm(), 0.01);
  EXPECT_LT(s.w_B.norm(), 0.5 * kDegToRad);
  const double arrival = std::sqrt(1.0 + 2.0 * kMarsG * 1.0);
  EXPECT_NEAR(rep.max_impact_speed_mps, arrival, 0.3);
  EXPECT_GT(rep.max_foot_load_n, shape.mass_kg * kMarsG / 4.0);

  // Standing, each foot carries a quarter of the weight.
  sc.reset_report(id);
  run(sc, 1.0, f);
  const ContactReport still = sc.report(id);
  EXPECT_NEAR(still.max_foot_load_n, shape.mass_kg * kMarsG / 4.0,
              0.1 * shape.mass_kg * kMarsG / 4.0);
  EXPECT_LT(still.max_impact_speed_mps, 0.05);
  EXPECT_TRUE(still.resting);
}

// A hard landing at 6 m/s: the impact is reported as such, and the legs' stroke takes it.
TEST(SurfaceContact, HardLandingReportsImpactSpeed) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  const ContactBodyShape shape = lander();
  const int id = sc.add_body(shape, above_ground(sc, 20.0, -10.0, 0.05, {0.0, 0.0, -6.0}));
  run(sc, 5.0, gravity({shape.mass_kg}));
  const ContactReport rep = sc.report(id);
  EXPECT_NEAR(rep.max_impact_speed_mps, std::sqrt(36.0 + 2.0 * kMarsG * 0.05), 0.3);
  EXPECT_FALSE(rep.hull_touched);
  EXPECT_EQ(rep.feet_in_contact, 4);
  EXPECT_TRUE(rep.resting);
  // Well above the weight: the stroke decelerates 72 t from 6 m/s.
  EXPECT_GT(rep.max_foot_load_n, 3.0 * shape.mass_kg * kMarsG / 4.0);
}

// Tilted 60 deg, past the 40 deg at which the CoM leaves the feet's base: it tips onto the hull.
TEST(SurfaceContact, TiltedDropTipsOntoHull) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  const ContactBodyShape shape = lander();
  ContactBodyState s0;
  s0.q_LB = Quat(Eigen::AngleAxisd(60.0 * kDegToRad, Vec3::UnitX())) * upright();
  // Lowest point of the feet' pads and the hull 0.5 m above the ground.
  double lowest = 0.0;  // z_L relative to the CoM
  for (const Vec3& foot : shape.feet_B) {
    const Vec3 centre_B = foot - Vec3(0.0, 0.0, shape.foot_radius_m);
    lowest = std::min(lowest, (s0.q_LB * centre_B).z() - shape.foot_radius_m);
  }
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner_B((c & 1) ? 2.0 : -2.0, (c & 2) ? 2.0 : -2.0, (c & 4) ? 2.5 : -2.5);
    lowest = std::min(lowest, (s0.q_LB * corner_B).z());
  }
  s0.r_L = {0.0, 0.0, sc.ground_height_L(0.0, 0.0) + 0.5 - lowest};
  s0.v_L = {0.0, 0.0, -1.0};
  const int id = sc.add_body(shape, s0);
  run(sc, 10.0, gravity({shape.mass_kg}));
  const ContactReport rep = sc.report(id);
  EXPECT_TRUE(rep.hull_touched);
  EXPECT_TRUE(rep.hull_in_contact);
  EXPECT_GT(rep.tilt_rad, 60.0 * kDegToRad);
  EXPECT_LT(rep.feet_in_contact, 4);
}

// A low sled (feet 1 m below the CoM, 2.5 m out) touching down at 10 m/s across the ground
// slides and friction stops it. (The lander of the brief, with friction 0.8 x 3 m of leg
// height against 2.5 m of half base, is within 4% of tipping while it slides, and a
// touchdown at 10 m/s does tip it: a crash, as it would be.)
TEST(SurfaceContact, SlidingTouchdownStopsByFriction) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  ContactBodyShape sled;
  sled.mass_kg = 72000.0;
  sled.inertia_B = Vec3(2.0e5, 2.0e5, 3.5e5).asDiagonal();
  sled.feet_B = {{2.5, 2.5, 1.0}, {2.5, -2.5, 1.0}, {-2.5, 2.5, 1.0}, {-2.5, -2.5, 1.0}};
  sled.hull_half_extents_B = {2.5, 2.5, 0.5};
  ContactBodyState s0;
  s0.r_L = {-60.0, 0.0, sc.ground_height_L(-60.0, 0.0) + 1.05};
  s0.v_L = {10.0, 0.0, -1.0};
  s0.q_LB = upright();
  const int id = sc.add_body(sled, s0);
  const auto f = gravity({sled.mass_kg});
  run(sc, 1.0, f);
  const ContactBodyState s1 = sc.state(id);
  EXPECT_GT(s1.v_L.x(), 5.0);  // still sliding
  EXPECT_EQ(sc.report(id).feet_in_contact, 4);
  // Sliding, friction decelerates it at 0.8 g.
  run(sc, 1.0, f);
  EXPECT_NEAR(s1.v_L.x() - sc.state(id).v_L.x(), 0.8 * kMarsG * 1.0, 0.05);
  run(sc, 8.0, f);
  const ContactBodyState s = sc.state(id);
  const ContactReport rep = sc.report(id);
  EXPECT_LT(s.v_L.norm(), 0.01);
  EXPECT_TRUE(rep.resting);
  EXPECT_FALSE(rep.hull_touched);
  EXPECT_LT(rep.tilt_rad, 1.0 * kDegToRad);
  // From 10 m/s at 0.8 g: 16.8 m, a little less for the extra friction of the touchdown.
  const double slide = s.r_L.x() + 60.0;
  EXPECT_GT(slide, 12.0);
  EXPECT_LT(slide, 17.0);
  EXPECT_NEAR(s.r_L.y(), 0.0, 0.01);
}

// On a 7 deg slope the lander comes to rest on all four feet, tilted as the ground is, and
// friction holds it there.
TEST(SurfaceContact, SettlesOnSlopingGround) {
  SurfaceContact sc(kRoughLon, kRoughLat);
  const ContactBodyShape shape = lander();
  const int id = sc.add_body(shape, above_ground(sc, 30.0, 40.0, 0.5, {0.0, 0.0, -1.0}));
  run(sc, 6.0, gravity({shape.mass_kg}));
  const ContactReport rep = sc.report(id);
  const ContactBodyState s = sc.state(id);
  EXPECT_TRUE(rep.resting);
  EXPECT_EQ(rep.feet_in_contact, 4);
  EXPECT_FALSE(rep.hull_touched);
  const mars::Geo g = mars::geo_from_fixed(sc.local_to_fixed(s.r_L));
  const double slope = mars::terrain_slope_rad(g.lon_rad, g.lat_rad);
  ASSERT_GT(slope, 5.0 * kDegToRad);
  EXPECT_LT(rep.tilt_rad, slope + 2.0 * kDegToRad);
  EXPECT_GT(rep.tilt_rad, slope - 2.0 * kDegToRad);
  EXPECT_NEAR(height_above_ground(sc, s.r_L), 3.0, 0.5);
  EXPECT_LT(s.v_L.norm(), 0.01);
  // Held by friction, not creeping downhill.
  const Vec3 r0 = s.r_L;
  run(sc, 2.0, gravity({shape.mass_kg}));
  EXPECT_LT((sc.state(id).r_L - r0).norm(), 0.005);
}

// Same inputs, same bits: two worlds, two bodies each (one with a torque), compared exactly.
TEST(SurfaceContact, SameInputsSameBits) {
  const auto simulate = [] {
    SurfaceContact sc(kRoughLon, kRoughLat);
    const ContactBodyShape shape = lander();
    ContactBodyState a = above_ground(sc, -20.0, 5.0, 0.3, {2.0, -1.0, -2.5});
    a.q_LB = Quat(Eigen::AngleAxisd(0.1, Vec3(1.0, 2.0, 0.5).normalized())) * upright();
    a.w_B = {0.02, -0.05, 0.1};
    sc.add_body(shape, a);
    sc.add_body(shape, above_ground(sc, 25.0, -30.0, 2.0, {0.0, 0.0, 0.0}));
    auto f = gravity({shape.mass_kg, shape.mass_kg});
    f[0].second = {2.0e4, -1.0e4, 5.0e3};
    run(sc, 4.0, f);
    return std::pair{std::pair{sc.state(0), sc.state(1)}, std::pair{sc.report(0), sc.report(1)}};
  };
  const auto one = simulate();
  const auto two = simulate();
  const auto same_state = [](const ContactBodyState& x, const ContactBodyState& y) {
    EXPECT_EQ(x.r_L, y.r_L);
    EXPECT_EQ(x.v_L, y.v_L);
    EXPECT_EQ(x.q_LB.coeffs(), y.q_LB.coeffs());
    EXPECT_EQ(x.w_B, y.w_B);
  };
  same_state(one.first.first, two.first.first);
  same_state(one.first.second, two.first.second);
  EXPECT_EQ(one.second.first.max_impact_speed_mps, two.second.first.max_impact_speed_mps);
  EXPECT_EQ(one.second.first.max_foot_load_n, two.second.first.max_foot_load_n);
  EXPECT_EQ(one.second.second.max_foot_load_n, two.second.second.max_foot_load_n);
  // The first body moved on from where it started: the comparison is of a real trajectory.
  EXPECT_GT(one.second.first.max_impact_speed_mps, 2.0);
}

// A principal frame that is not B's: the same lander with its inertia rotated about z_B falls
// and stands the same way, and its state comes back in B's axes.
TEST(SurfaceContact, NonDiagonalInertiaUsesPrincipalAxes) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  ContactBodyShape shape = lander();
  const Mat3 R = Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix();
  shape.inertia_B = R * Vec3(3.0e5, 4.0e5, 5.0e5).asDiagonal() * R.transpose();
  ContactBodyState s0 = above_ground(sc, 0.0, 0.0, 0.5, Vec3::Zero());
  s0.w_B = {0.0, 0.0, 0.01};
  const int id = sc.add_body(shape, s0);
  const ContactBodyState back = sc.state(id);
  EXPECT_LT((back.r_L - s0.r_L).norm(), 1e-12);
  EXPECT_LT(back.q_LB.angularDistance(s0.q_LB), 1e-12);
  EXPECT_LT((back.w_B - s0.w_B).norm(), 1e-15);
  run(sc, 5.0, gravity({shape.mass_kg}));
  const ContactReport rep = sc.report(id);
  EXPECT_EQ(rep.feet_in_contact, 4);
  EXPECT_FALSE(rep.hull_touched);
  EXPECT_LT(rep.tilt_rad, 2.0 * kDegToRad);
  EXPECT_NEAR(height_above_ground(sc, sc.state(id).r_L), 3.0, 0.1);
}

// Propellant burns (mass only: the contacts carry on) and legs deploy (new feet: rebuilt).
TEST(SurfaceContact, ShapeChanges) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  ContactBodyShape stowed = lander();
  for (Vec3& foot : stowed.feet_B) foot = {foot.x() * 0.6, foot.y() * 0.6, 2.6};
  const int id = sc.add_body(stowed, above_ground(sc, 0.0, 0.0, 3.0, {0.0, 0.0, -0.5}));
  run(sc, 0.2, gravity({stowed.mass_kg}));
  const ContactBodyShape deployed = lander();
  sc.set_body_shape(id, deployed);
  run(sc, 5.0, gravity({deployed.mass_kg}));
  EXPECT_EQ(sc.report(id).feet_in_contact, 4);
  EXPECT_NEAR(height_above_ground(sc, sc.state(id).r_L), 3.0, 0.1);
  EXPECT_TRUE(sc.report(id).resting);

  sc.reset_report(id);
  ContactBodyShape lighter = deployed;
  lighter.mass_kg = 60000.0;
  lighter.inertia_B *= 60.0 / 72.0;
  sc.set_body_shape(id, lighter);
  run(sc, 1.0, gravity({lighter.mass_kg}));
  const ContactReport rep = sc.report(id);
  EXPECT_TRUE(rep.resting);
  EXPECT_LT(rep.max_impact_speed_mps, 0.05);
  EXPECT_NEAR(rep.max_foot_load_n, lighter.mass_kg * kMarsG / 4.0,
              0.1 * lighter.mass_kg * kMarsG / 4.0);
}

TEST(SurfaceContact, BodiesComeAndGo) {
  SurfaceContact sc(kIsidisLon, kIsidisLat);
  const ContactBodyShape shape = lander();
  const int a = sc.add_body(shape, above_ground(sc, -30.0, 0.0, 0.0, Vec3::Zero()));
  const int b = sc.add_body(shape, above_ground(sc, 30.0, 0.0, 0.0, Vec3::Zero()));
  EXPECT_EQ(b, a + 1);
  sc.remove_body(a);
  sc.remove_body(a);  // twice is harmless
  EXPECT_FALSE(sc.has_body(a));
  EXPECT_TRUE(sc.has_body(b));
  EXPECT_THROW(sc.state(a), std::out_of_range);
  EXPECT_THROW(sc.report(7), std::out_of_range);
  // Entries for every id handed out, the removed one included.
  EXPECT_THROW(sc.step(kDt, gravity({shape.mass_kg})), std::invalid_argument);
  run(sc, 2.0, gravity({shape.mass_kg, shape.mass_kg}));
  EXPECT_EQ(sc.report(b).feet_in_contact, 4);
  const int c = sc.add_body(shape, above_ground(sc, 0.0, 60.0, 0.0, Vec3::Zero()));
  EXPECT_EQ(c, b + 1);
}

TEST(SurfaceContact, RejectsBadInput) {
  EXPECT_THROW(SurfaceContact(0.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(SurfaceContact(0.0, 0.0, 150.0, 0.0), std::invalid_argument);
  EXPECT_THROW(SurfaceContact(0.0, 0.0, 5000.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SurfaceContact(std::nan(""), 0.0), std::invalid_argument);
  SurfaceContact sc(kIsidisLon, kIsidisLat, 50.0, 2.0);
  ContactBodyShape shape = lander();
  shape.mass_kg = 0.0;
  EXPECT_THROW(sc.add_body(shape, {}), std::invalid_argument);
  shape = lander();
  shape.inertia_B(0, 0) = -1.0;
  EXPECT_THROW(sc.add_body(shape, {}), std::invalid_argument);
  shape = lander();
  shape.feet_B.clear();
  shape.hull_half_extents_B.setZero();
  EXPECT_THROW(sc.add_body(shape, {}), std::invalid_argument);
  EXPECT_THROW(sc.step(0.0, {}), std::invalid_argument);
  ContactBodyState bad;
  bad.v_L.x() = std::nan("");
  EXPECT_THROW(sc.add_body(lander(), bad), std::invalid_argument);
  const int id = sc.add_body(lander(), {});
  EXPECT_THROW(sc.set_body_state(id, bad), std::invalid_argument);
  auto f = gravity({lander().mass_kg});
  f[0].second.y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sc.step(kDt, f), std::invalid_argument);
  EXPECT_TRUE(sc.state(id).r_L.allFinite());
}

}  // namespace
}  // namespace drm1
