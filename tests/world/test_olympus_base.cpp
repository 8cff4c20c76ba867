// scenarios/olympus-base.scn: the manual's section 6 cargo landers at Olympus-East as printed,
// and a habitat in orbit whose ground track passes over its target 40 m east of cargo_lander3.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/world/shipped_scenario.hpp"
#include "world/mars/constants.hpp"
#include "world/physics/orbit.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_lander.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> olympus_base() {
  return fixtures::shipped_scenario("olympus-base.scn");
}

struct ManualLander {
  const char* name;
  double lon_deg, lat_deg;
};
// Manual section 6, "04. Examples of lander configurations".
constexpr ManualLander kManual[] = {{"cargo_lander1", -128.1892067, 17.6125798},
                                    {"cargo_lander2", -128.1882067, 17.6125798},
                                    {"cargo_lander3", -128.1872067, 17.6125798}};

}  // namespace

TEST(OlympusBase, TheManualsThreeCargoLandersStandWhereItPutsThem) {
  auto w = olympus_base();
  int cargo = 0, habitats = 0;
  for (const auto& v : w->vessels()) {
    cargo += v->class_name() == "DRM1_cargo";
    habitats += v->class_name() == "DRM1_habitat";
  }
  EXPECT_EQ(cargo, 3);
  EXPECT_EQ(habitats, 1);
  for (const ManualLander& m : kManual) {
    SCOPED_TRACE(m.name);
    const Vessel* v = w->find_vessel(m.name);
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->class_name(), "DRM1_cargo");
    EXPECT_EQ(v->status(), FlightStatus::Landed);
    ASSERT_TRUE(v->surface_fix());
    EXPECT_NEAR(v->surface_fix()->lon_rad * kRadToDeg, m.lon_deg, 1e-9);
    EXPECT_NEAR(v->surface_fix()->lat_rad * kRadToDeg, m.lat_deg, 1e-9);
    EXPECT_NEAR(v->surface_fix()->heading_rad * kRadToDeg, 46.31, 1e-9);
    EXPECT_LT(mars::surface_distance_m(v->telemetry().geo.lon_rad, v->telemetry().geo.lat_rad,
                                       m.lon_deg * kDegToRad, m.lat_deg * kDegToRad),
              0.01);
  }
}

TEST(OlympusBase, TheHabitatOrbitsAndItsTrackPassesOverATarget40mEastOfCargoLander3) {
  auto w = olympus_base();
  auto& h = dynamic_cast<Drm1Lander&>(*w->find_vessel("habitat1"));
  EXPECT_EQ(h.class_name(), "DRM1_habitat");
  EXPECT_EQ(h.status(), FlightStatus::Orbiting);
  ASSERT_TRUE(h.target());
  const LandingTarget t = *h.target();
  ASSERT_TRUE(t.resolved);
  const SurfaceFix& c3 = *w->find_vessel("cargo_lander3")->surface_fix();
  EXPECT_NEAR(mars::surface_distance_m(c3.lon_rad, c3.lat_rad, t.lon_rad, t.lat_rad), 40.0, 0.01);
  EXPECT_NEAR(mars::initial_bearing_rad(c3.lon_rad, c3.lat_rad, t.lon_rad, t.lat_rad) * kRadToDeg,
              90.0, 0.01);

  // Near circular, 200 km up, inclined a few degrees above the target's latitude.
  const OrbitalElements el = elements_from_state(h.state().r_N, h.state().v_N);
  EXPECT_LT(el.e, 0.005);
  EXPECT_GT(periapsis_radius(el) - mars::kReferenceRadiusM, 190e3);
  EXPECT_GT(el.i_rad, t.lat_rad + 1.0 * kDegToRad);
  EXPECT_LT(el.i_rad, t.lat_rad + 6.0 * kDegToRad);

  // The ground track passes over the target within two orbits (one orbit is ~6530 s): find
  // the pass on a coarse scan, then fly up to it again in fine steps.
  const auto distance = [&](const World& world) {
    const auto& g = world.vessel_named("habitat1")->telemetry().geo;
    return mars::surface_distance_m(g.lon_rad, g.lat_rad, t.lon_rad, t.lat_rad);
  };
  double best = 1e30, best_t = 0;
  while (w->mission_time_s() < 2 * 6530.0) {
    w->advance(10.0);
    if (distance(*w) < best) best = distance(*w), best_t = w->mission_time_s();
  }
  ASSERT_LT(best, 30e3);
  EXPECT_GT(best_t, 6530.0 * 0.5);  // not before the deorbit program has time to plan and burn
  auto again = olympus_base();
  again->advance(best_t - 20.0);
  double fine = 1e30;
  while (again->mission_time_s() < best_t + 20.0) {
    again->advance(0.1);
    fine = std::min(fine, distance(*again));
  }
  EXPECT_LT(fine, 500.0);
}
