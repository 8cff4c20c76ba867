// spawn and delete at run time: placed by coordinates or beside a vessel, with the class's
// scenario lines; every bad request refused with its reason and the world left as it was.
#include <gtest/gtest.h>

#include "flight_fixtures.hpp"
#include "world/mars/terrain.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/scenario/spawn.hpp"

using namespace drm1;
using scenario::SpawnRefusal;

namespace {

std::unique_ptr<World> base() {
  return scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n"
      "c:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1872067 17.6125798\n  HEADING 46.31\n  CARGO "
      "1 1 1 0\nEND\n"
      "END_SHIPS\n",
      "base.scn");
}

scenario::SpawnRequest crate(std::string name) {
  scenario::SpawnRequest r;
  r.class_name = "DRM1_crate";
  r.name = std::move(name);
  r.config = "MASS 400\nSIZE 2 1 0.5\n";
  return r;
}

}  // namespace

TEST(Spawn, ACrateAtCoordinatesStandsOnTheGround) {
  auto w = base();
  auto r = crate("box1");
  r.at = scenario::SpawnAt{-128.18, 17.61, 90.0, std::nullopt};
  const auto res = scenario::spawn_vessel(*w, r);
  ASSERT_FALSE(res.refusal) << res.message;
  ASSERT_NE(res.vessel, nullptr);
  EXPECT_GT(res.vessel->id(), 0);
  EXPECT_DOUBLE_EQ(res.vessel->mass_kg(), 400.0);
  EXPECT_EQ(res.vessel->status(), FlightStatus::Landed);
  // Standing on its hull in a site: half its height up, less the contact's give.
  EXPECT_NEAR(res.vessel->telemetry().agl_m, 0.25, 0.05);
  EXPECT_TRUE(w->site_of(*res.vessel));
  EXPECT_EQ(w->events().back().event, "created");
  EXPECT_EQ(w->events().back().vessel, "box1");
}

TEST(Spawn, NearAVesselIsOffsetInItsLocalFrame) {
  auto w = base();
  auto r = crate("box2");
  r.near = scenario::SpawnNear{"c", Vec3(20.0, -5.0, 0.0)};
  const auto res = scenario::spawn_vessel(*w, r);
  ASSERT_FALSE(res.refusal) << res.message;
  const mars::Geo& c = w->find_vessel("c")->telemetry().geo;
  const mars::Geo& b = res.vessel->telemetry().geo;
  EXPECT_NEAR(mars::surface_distance_m(c.lon_rad, c.lat_rad, b.lon_rad, b.lat_rad),
              std::hypot(20.0, 5.0), 0.05);
  EXPECT_GT(b.lon_rad, c.lon_rad);  // east
  EXPECT_LT(b.lat_rad, c.lat_rad);  // south
  // High above: let go at rest, falling.
  auto high = crate("box3");
  high.near = scenario::SpawnNear{"c", Vec3(30.0, 0.0, 20.0)};
  const auto up = scenario::spawn_vessel(*w, high);
  ASSERT_FALSE(up.refusal) << up.message;
  EXPECT_NE(up.vessel->status(), FlightStatus::Landed);
  EXPECT_GT(up.vessel->telemetry().agl_m, 15.0);
}

TEST(Spawn, ACargoLanderSpawnedBringsItsPayload) {
  auto w = base();
  auto r = crate("c2");
  r.class_name = "DRM1_cargo";
  r.config = "CARGO 1 1 1 0\nPRPLEVEL 0:0.5";
  r.near = scenario::SpawnNear{"c", Vec3(0.0, 60.0, 0.0)};
  const auto res = scenario::spawn_vessel(*w, r);
  ASSERT_FALSE(res.refusal) << res.message;
  ASSERT_NE(w->find_vessel("c2_MAV"), nullptr);
  EXPECT_TRUE(w->attachment_of(*w->find_vessel("c2_MAV")));
  EXPECT_TRUE(w->delete_vessel("c2"));
  EXPECT_EQ(w->find_vessel("c2"), nullptr);
  EXPECT_FALSE(w->attachment_of(*w->find_vessel("c2_MAV")));  // its children stay, let go
}

TEST(Spawn, BadRequestsAreRefusedAndChangeNothing) {
  auto w = base();
  const std::size_t vessels = w->vessels().size(), events = w->events().size();
  const auto expect_refused = [&](scenario::SpawnRequest r, SpawnRefusal why) {
    const auto res = scenario::spawn_vessel(*w, r);
    ASSERT_TRUE(res.refusal) << r.name;
    EXPECT_EQ(*res.refusal, why) << res.message;
    EXPECT_FALSE(res.message.empty());
    EXPECT_EQ(w->vessels().size(), vessels) << res.message;
    EXPECT_EQ(w->events().size(), events) << res.message;
  };
  auto r = crate("ok_name");
  r.at = scenario::SpawnAt{0, 0, 0, std::nullopt};
  auto bad_class = r;
  bad_class.class_name = "DRM1_teapot";
  expect_refused(bad_class, SpawnRefusal::UnknownClass);
  auto bad_name = r;
  bad_name.name = "no spaces";
  expect_refused(bad_name, SpawnRefusal::BadName);
  auto taken = r;
  taken.name = "c";
  expect_refused(taken, SpawnRefusal::NameTaken);
  auto both = r;
  both.near = scenario::SpawnNear{"c", Vec3::Zero()};
  expect_refused(both, SpawnRefusal::BadPlace);
  auto pole = r;
  pole.at->lat_deg = 95;
  expect_refused(pole, SpawnRefusal::BadPlace);
  auto nobody = crate("x");
  nobody.near = scenario::SpawnNear{"nobody", Vec3::Zero()};
  expect_refused(nobody, SpawnRefusal::UnknownVessel);
  for (const char* config : {"MASS -3", "SIZE 1 1", "POS 1 2", "TEAPOT 1", "CARGO 1 1 1 7"}) {
    auto c = r;
    c.class_name = std::string(config) == "CARGO 1 1 1 7" ? "DRM1_cargo" : "DRM1_crate";
    c.config = config;
    expect_refused(c, SpawnRefusal::BadConfig);
  }
}

TEST(Spawn, ACrateSpawnedBesideAFlightLeavesItsAccelerometerReadingAlone) {
  auto w = fixtures::lander_in_flight(30e3, 3000.0, -10.0);
  w->advance(2.0);  // in the air: drag on the accelerometer
  const Vec3 sensed = w->find_vessel("lander")->telemetry().accel_nongrav_N;
  ASSERT_GT(sensed.norm(), 1.0);
  auto r = crate("box3");
  r.at = scenario::SpawnAt{-128.18, 17.61, 90.0, std::nullopt};
  ASSERT_FALSE(scenario::spawn_vessel(*w, r).refusal);
  EXPECT_EQ(w->find_vessel("lander")->telemetry().accel_nongrav_N, sensed);
}
