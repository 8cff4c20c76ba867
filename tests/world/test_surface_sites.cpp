// Surface sites: one Bullet world per place, shared by what is there; landed vessels stand on
// their contacts, bodies at one site touch, and a quiet site sleeps.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/world/box_vessel.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/effector.hpp"
#include "world/scenario/scenario_world.hpp"

using namespace drm1;
using drm1::fixtures::BoxVessel;
using drm1::fixtures::drop_box;

namespace {

constexpr double kLon = 85.891 * kDegToRad;
constexpr double kLat = 2.59 * kDegToRad;
// The cargo lander's hull is a box of half height 1.8 m about its centre of mass.
constexpr double kHullHalfHeightM = 1.8;

std::unique_ptr<World> world_of(const std::string& ships) {
  return scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n" + ships +
          "END_SHIPS\n",
      "sites.scn");
}

// A cargo lander standing on its legs (aeroshell released) at the test site.
std::unique_ptr<World> landed_lander() {
  return world_of(
      "c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  HEADING 30\n  CARGO 1 1 1 "
      "0\nEND\n");
}

double alt(const Vessel& v) {
  return v.telemetry().geo.alt_m;
}

// Steps until every listed vessel is landed (or a limit), then a little more to settle.
void run_until_landed(World& w, std::initializer_list<const Vessel*> vs, double limit_s = 60.0) {
  for (int i = 0; i < static_cast<int>(limit_s / 0.02); ++i) {
    bool all = true;
    for (const Vessel* v : vs) all = all && v->landed();
    if (all) break;
    w.step();
  }
  w.advance(5.0);
}

// Planet-fixed position and attitude: what stays put for a vessel at rest on the ground.
Vec3 fixed_position(const World& w, const Vessel& v) {
  return w.frames().position_N_to_P(v.state().r_N, w.mjd());
}
Quat fixed_attitude(const World& w, const Vessel& v) {
  return Quat(w.frames().R_NP(w.mjd()).transpose() * v.state().q_NB.toRotationMatrix());
}

}  // namespace

TEST(SurfaceSites, ALandedLanderStandsOnItsLegsInASite) {
  auto w = landed_lander();
  const Vessel& c = *w->find_vessel("c");
  EXPECT_EQ(c.status(), FlightStatus::Landed);
  ASSERT_TRUE(w->site_of(c).has_value());
  EXPECT_EQ(w->site_count(), 1u);
  // On its legs' springs it sits a couple of centimetres below its nominal contact height.
  EXPECT_NEAR(c.telemetry().agl_m, c.contact_height_m(), 0.05);
  EXPECT_LT(c.telemetry().agl_m, c.contact_height_m());
  EXPECT_NEAR(c.telemetry().geo.lon_rad, kLon, 1e-12);
  EXPECT_NEAR(c.surface_fix()->heading_rad, 30.0 * kDegToRad, 0.05 * kDegToRad);
}

TEST(SurfaceSites, ABoxDroppedOnTheDeckRestsOnIt) {
  auto w = landed_lander();
  const Vessel& c = *w->find_vessel("c");
  const double deck = alt(c) + kHullHalfHeightM;
  BoxVessel& box = drop_box(*w, "box", kLon, kLat, deck + 2.0 + 0.5);
  run_until_landed(*w, {&box});
  ASSERT_EQ(box.status(), FlightStatus::Landed);
  EXPECT_EQ(w->site_of(box), w->site_of(c));
  // Its bottom rests on the deck (sunk a few centimetres into the contact), not in the hull.
  const double bottom = alt(box) - box.half_m().z();
  EXPECT_GT(bottom, alt(c) + kHullHalfHeightM - 0.1);
  EXPECT_LT(bottom, alt(c) + kHullHalfHeightM + 0.05);
  EXPECT_EQ(c.status(), FlightStatus::Landed);
  EXPECT_FALSE(c.crashed());
}

TEST(SurfaceSites, BoxesRestOnTheGroundAndStack) {
  auto w = landed_lander();
  // 30 m east of the lander: inside its site. 2 km away: a site of its own.
  const double east = 30.0 / (mars::kReferenceRadiusM * std::cos(kLat));
  const double far = 2000.0 / mars::kReferenceRadiusM;
  const double g_near = mars::terrain_elevation_m(kLon + east, kLat);
  const double g_far = mars::terrain_elevation_m(kLon + far, kLat);
  BoxVessel& a = drop_box(*w, "a", kLon + east, kLat, g_near + 2.5);
  BoxVessel& b = drop_box(*w, "b", kLon + east, kLat, g_near + 4.0);  // lands under 5 m/s
  BoxVessel& lone = drop_box(*w, "lone", kLon + far, kLat, g_far + 2.5);
  run_until_landed(*w, {&b, &lone});
  // The bottom box of a stack on the heightfield rocks by a degree a second on its corners (a
  // known limit of box-on-terrain contact), so Bullet never declares it at rest.
  EXPECT_FALSE(a.crashed());
  ASSERT_EQ(b.status(), FlightStatus::Landed);
  ASSERT_EQ(lone.status(), FlightStatus::Landed);
  EXPECT_EQ(w->site_of(a), w->site_of(*w->find_vessel("c")));
  EXPECT_EQ(w->site_of(b), w->site_of(a));
  ASSERT_TRUE(w->site_of(lone).has_value());
  EXPECT_NE(w->site_of(lone), w->site_of(a));
  EXPECT_EQ(w->site_count(), 2u);
  // On the ground the box's centre is its half height up; b sits on a, one box height higher.
  EXPECT_NEAR(a.telemetry().agl_m, 0.5, 0.06);
  EXPECT_NEAR(lone.telemetry().agl_m, 0.5, 0.06);
  EXPECT_NEAR(alt(b) - alt(a), 1.0, 0.08);
  EXPECT_LT((fixed_position(*w, b) - fixed_position(*w, a)).norm(), 1.1);

  // Every touchdown ends: upright and barely moving 30 s after its first contact, the rocking
  // box is judged landed where it stands, and 10 s of nothing but jitter later the site sleeps.
  EXPECT_FALSE(w->sites_at_rest());
  w->advance(40.0);
  EXPECT_EQ(a.status(), FlightStatus::Landed);
  EXPECT_TRUE(w->sites_at_rest());
  EXPECT_NEAR(alt(b) - alt(a), 1.0, 0.08);
}

namespace {

/// A steady push along a planet-fixed direction, as a rope or a shove would give.
class Shove final : public Effector {
 public:
  Shove(const World& w, Vec3 force_P) : world_(w), force_P_(force_P) {}
  std::string_view name() const override { return "shove"; }
  void accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& wr) const override {
    wr.force_B += s.q_NB.conjugate() * (world_.frames().R_NP(ctx.mjd) * force_P_);
  }

 private:
  const World& world_;
  Vec3 force_P_;
};

}  // namespace

TEST(SurfaceSites, ABoxThatKeepsSlidingIsACrashWithinTheBound) {
  auto w = landed_lander();
  const double east = 40.0 / (mars::kReferenceRadiusM * std::cos(kLat));
  BoxVessel& box =
      drop_box(*w, "box", kLon + east, kLat, mars::terrain_elevation_m(kLon + east, kLat) + 1.0);
  // Sideways, north, a little more than the ground's friction (0.8) holds: it slides on.
  const Vec3 north_P = mars::R_PH(kLon + east, kLat).col(0);
  box.effectors().push_back(std::make_unique<Shove>(*w, 0.85 * 500.0 * 3.71 * north_P));
  const double t0 = w->mission_time_s();
  const Vec3 start_P = fixed_position(*w, box);
  while (!box.landed() && !box.crashed() && w->mission_time_s() < t0 + 120.0) w->advance(1.0);
  EXPECT_TRUE(box.crashed());
  EXPECT_LT(w->mission_time_s() - t0, 35.0) << "not judged within the bound";
  EXPECT_GT(w->mission_time_s() - t0, 29.0) << "a sliding box is not at rest";
  EXPECT_GT((fixed_position(*w, box) - start_P).dot(north_P), 5.0) << "it did not slide north";
  EXPECT_LT(box.telemetry().agl_m, 1.0) << "it slid on the ground, not off it";
}

TEST(SurfaceSites, TheDeckLoadRidesWithAPushedLander) {
  auto w = landed_lander();
  Vessel& c = *w->find_vessel("c");
  BoxVessel& box = drop_box(*w, "box", kLon, kLat, alt(c) + kHullHalfHeightM + 2.5);
  run_until_landed(*w, {&box});
  ASSERT_EQ(box.status(), FlightStatus::Landed);
  const Vec3 c0 = fixed_position(*w, c);
  const Vec3 offset0 = fixed_position(*w, box) - c0;
  // A push along the lander's nose at the height of its feet (no tipping moment): enough to
  // beat the feet's friction (0.8 g) by 0.5 m/s^2, for two seconds.
  const double g = 3.71;
  Thruster push{"push",        ThrusterGroup::Retro,          0,     Vec3(0, 0, 3.0),
                Vec3::UnitX(), c.mass_kg() * (0.8 * g + 0.5), 300.0, 1.0};
  c.thrusters().push_back(push);
  for (int i = 0; i < 100; ++i) w->step();
  c.thrusters().back().level = 0.0;
  w->advance(10.0);
  const Vec3 c1 = fixed_position(*w, c);
  EXPECT_GT((c1 - c0).norm(), 0.5);
  EXPECT_EQ(c.status(), FlightStatus::Landed);
  EXPECT_EQ(box.status(), FlightStatus::Landed);
  // The box went along: where it sits on the deck hardly changed.
  EXPECT_LT((fixed_position(*w, box) - c1 - offset0).norm(), 0.15);
  // The lander's fix follows its body, for the save.
  const mars::Geo g1 = mars::geo_from_fixed(c1);
  EXPECT_NEAR(c.surface_fix()->lon_rad, g1.lon_rad, 1e-12);
}

TEST(SurfaceSites, TwoLandedLandersShareASiteAndStayPutForASol) {
  auto w = world_of(
      "cargo_lander1:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1892067 17.6125798\n"
      "  HEADING 46.31\n  PRPLEVEL 0:0.949199\n  CARGO 1 0 1 0\nEND\n"
      "cargo_lander2:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1882067 17.6125798\n"
      "  HEADING 46.31\n  PRPLEVEL 0:0.949199\n  CARGO 1 0 1 0\nEND\n");
  const Vessel& a = *w->find_vessel("cargo_lander1");
  const Vessel& b = *w->find_vessel("cargo_lander2");
  ASSERT_TRUE(w->site_of(a).has_value());
  EXPECT_EQ(w->site_of(a), w->site_of(b));
  EXPECT_EQ(w->site_count(), 1u);
  const Vec3 ra = fixed_position(*w, a), rb = fixed_position(*w, b);
  const Quat qa = fixed_attitude(*w, a), qb = fixed_attitude(*w, b);
  EXPECT_NEAR((ra - rb).norm(), 56.5, 1.0);
  w->advance(88775.0);  // a sol
  EXPECT_LT((fixed_position(*w, a) - ra).norm(), 0.01);
  EXPECT_LT((fixed_position(*w, b) - rb).norm(), 0.01);
  EXPECT_LT(qa.angularDistance(fixed_attitude(*w, a)) * kRadToDeg, 0.1);
  EXPECT_LT(qb.angularDistance(fixed_attitude(*w, b)) * kRadToDeg, 0.1);
  EXPECT_EQ(a.status(), FlightStatus::Landed);
  EXPECT_EQ(b.status(), FlightStatus::Landed);
}

TEST(SurfaceSites, AFallingBoxWakesTheSleepingLanderItHits) {
  // A box thrown against the lander's side: the lander, asleep since it was placed, takes the
  // blow (it moves), and both come to rest again.
  auto w = landed_lander();
  Vessel& c = *w->find_vessel("c");
  const Vec3 c0 = fixed_position(*w, c);
  const double east = 6.0 / (mars::kReferenceRadiusM * std::cos(kLat));
  auto heavy = std::make_unique<BoxVessel>("heavy", 20000.0, Vec3(1.0, 1.0, 1.0));
  RigidState s = fixtures::resting_over(*w, kLon + east, kLat, alt(c));
  const Vec3 west_N = -(w->frames().R_NP(w->mjd()) * mars::R_PH(kLon + east, kLat).col(1));
  s.v_N += 4.0 * west_N;
  heavy->set_state(s);
  Vessel& h = w->add_vessel(std::move(heavy));
  run_until_landed(*w, {&h}, 30.0);
  w->advance(20.0);
  EXPECT_EQ(w->site_of(h), w->site_of(c));
  EXPECT_GT((fixed_position(*w, c) - c0).norm(), 0.005);
  // The box did not pass through the hull: its centre is still east of the lander's side.
  const Vec3 east_P = mars::R_PH(kLon, kLat).col(1);
  EXPECT_GT((fixed_position(*w, h) - fixed_position(*w, c)).dot(east_P), 3.0 + 1.0 - 0.2);
}
