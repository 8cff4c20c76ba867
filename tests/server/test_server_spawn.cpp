// Building a scene over TCP: an admin spawns and deletes vessels; list and state show ids and
// relations; every bad spawn gets its own code and the mission is unchanged.
#include <gtest/gtest.h>

#include "server_fixture.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

json vessel_named(const json& list, const std::string& name) {
  for (const json& v : list["vessels"])
    if (v["name"] == name) return v;
  return nullptr;
}

TEST(ServerSpawn, ACrateSpawnedAboveADeckComesToRestOnItAndIsDeletedAgain) {
  TestServer server(test_options(), source_path("scenarios/olympus-base.scn"));
  LineClient admin(server.port());
  admin.hello("admin", {{"token", kAdminToken}});
  const json list = admin.request({{"type", "list"}});
  const json mav = vessel_named(list, "cargo_lander3_MAV");
  ASSERT_TRUE(mav.is_object()) << list;
  EXPECT_GT(mav["id"].get<int>(), 0);
  EXPECT_EQ(mav["attached_to"]["vessel"], "cargo_lander3");
  EXPECT_EQ(mav["attached_to"]["point"], 1);
  EXPECT_TRUE(vessel_named(list, "cargo_lander3")["site"].is_string());

  // 2 m above the deck (the hull's top is 1.8 m above the lander's centre of mass).
  const json ok =
      admin.request({{"type", "spawn"},
                     {"class", "DRM1_crate"},
                     {"name", "crate1"},
                     {"config", "MASS 400\nSIZE 1 1 0.5"},
                     {"near", {{"vessel", "cargo_lander3"}, {"offset_m", {0.0, 0.0, 4.05}}}}});
  ASSERT_EQ(ok["type"], "ok") << ok;
  EXPECT_EQ(ok["vessel"], "crate1");
  EXPECT_GT(ok["vessel_id"].get<int>(), mav["id"].get<int>());
  admin.request(
      {{"type", "subscribe"}, {"vessels", {"crate1"}}, {"rate", 10}, {"fields", {"status"}}});
  const auto rest = admin.wait_for(
      [](const json& j) {
        return j["type"] == "event" && j["vessel"] == "crate1" &&
               (j["event"] == "touchdown" || j["event"] == "crash");
      },
      60s);
  ASSERT_TRUE(rest);
  EXPECT_EQ((*rest)["event"], "touchdown");
  const json snap = admin.request({{"type", "snapshot"}, {"vessels", {"crate1", "cargo_lander3"}}});
  const json crate = vessel_named(snap, "crate1");
  EXPECT_EQ(crate["status"], "landed");
  // On the deck, not on the ground beside it: 3 m of legs, 1.8 m of hull, half the crate.
  EXPECT_NEAR(crate["agl_m"].get<double>(), 3.0 + 1.8 + 0.25, 0.3) << crate;
  EXPECT_EQ(crate["site"], vessel_named(snap, "cargo_lander3")["site"]);

  const json del = admin.request({{"type", "delete"}, {"vessel", "crate1"}});
  ASSERT_EQ(del["type"], "ok") << del;
  const auto gone = admin.wait_for(
      [](const json& j) { return j["type"] == "event" && j["event"] == "deleted"; }, 10s);
  ASSERT_TRUE(gone);
  EXPECT_TRUE(vessel_named(admin.request({{"type", "list"}}), "crate1").is_null());
}

TEST(ServerSpawn, BadSpawnsAreRefusedWithTheirOwnCodesAndPilotsMayNotSpawn) {
  TestServer server(test_options(), source_path("scenarios/olympus-base.scn"));
  LineClient admin(server.port());
  admin.hello("admin", {{"token", kAdminToken}});
  const std::size_t vessels = admin.request({{"type", "list"}})["vessels"].size();
  const json at = {{"lon_deg", -128.18}, {"lat_deg", 17.61}};
  const auto code = [&](json m) {
    m["type"] = "spawn";
    return admin.request(m)["code"];
  };
  EXPECT_EQ(code({{"class", "DRM1_teapot"}, {"name", "t"}, {"at", at}}), "unknown_class");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "cargo_lander1"}, {"at", at}}), "name_taken");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "bad name"}, {"at", at}}), "bad_name");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "c"}, {"config", "MASS -1"}, {"at", at}}),
            "bad_config");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "c"}, {"config", "POS 1 2"}, {"at", at}}),
            "bad_config");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "c"}}), "bad_place");
  EXPECT_EQ(code({{"class", "DRM1_crate"}, {"name", "c"}, {"near", {{"vessel", "nobody"}}}}),
            "unknown_vessel");
  EXPECT_EQ(
      code({{"class", "DRM1_crate"}, {"name", "c"}, {"at", {{"lon_deg", 0}, {"lat_deg", 95}}}}),
      "bad_value");
  EXPECT_EQ(admin.request({{"type", "delete"}, {"vessel", "nobody"}})["code"], "unknown_vessel");
  LineClient pilot(server.port());
  pilot.hello("pilot");
  EXPECT_EQ(pilot.request(
                {{"type", "spawn"}, {"class", "DRM1_crate"}, {"name", "c"}, {"at", at}})["code"],
            "forbidden");
  EXPECT_EQ(pilot.request({{"type", "delete"}, {"vessel", "cargo_lander1"}})["code"], "forbidden");
  EXPECT_EQ(admin.request({{"type", "list"}})["vessels"].size(), vessels);
}

}  // namespace
}  // namespace drm1::test
