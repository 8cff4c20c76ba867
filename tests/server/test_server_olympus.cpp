// The manual's Olympus-East base over TCP: the habitat is flown down by its autopilot beside
// the three cargo landers of section 6, which must neither be hit nor moved, then a whole sol
// runs at the highest warp the server allows and the base must stay where it is.
#include <gtest/gtest.h>

#include <future>
#include <map>
#include <string>
#include <vector>

#include "server_fixture.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"
#include "world/world.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

const std::vector<std::string> kCargo = {"cargo_lander1", "cargo_lander2", "cargo_lander3"};

struct Where {
  double lon_rad = 0, lat_rad = 0, alt_m = 0;
};

/// Where each named vessel is, from one snapshot record (over TCP).
std::map<std::string, Where> positions(LineClient& c, const std::vector<std::string>& names) {
  json vessels = json::array();
  for (const auto& n : names) vessels.push_back(n);
  const json snap = c.request({{"type", "snapshot"}, {"vessels", vessels}});
  std::map<std::string, Where> out;
  for (const json& v : snap["vessels"])
    out[v["name"]] = {v["lon_deg"].get<double>() * kDegToRad,
                      v["lat_deg"].get<double>() * kDegToRad, v["alt_m"].get<double>()};
  return out;
}

double moved_m(const Where& a, const Where& b) {
  return std::hypot(mars::surface_distance_m(a.lon_rad, a.lat_rad, b.lon_rad, b.lat_rad),
                    b.alt_m - a.alt_m);
}

/// The cargo landers' attitudes against their local horizon, from the vessel records.
std::map<std::string, Quat> attitudes_H(LineClient& c) {
  const json snap = c.request({{"type", "snapshot"}, {"vessels", kCargo}});
  std::map<std::string, Quat> out;
  for (const json& v : snap["vessels"]) {
    const json& a = v["attitude"];
    out[v["name"]] =
        Quat(Eigen::AngleAxisd(a["heading_deg"].get<double>() * kDegToRad, Vec3::UnitZ()) *
             Eigen::AngleAxisd(a["pitch_deg"].get<double>() * kDegToRad, Vec3::UnitY()) *
             Eigen::AngleAxisd(a["bank_deg"].get<double>() * kDegToRad, Vec3::UnitX()));
  }
  return out;
}

TEST(ServerOlympus, TheBaseStaysWhereItIsThroughASolAtWarp) {
  TestServer server(test_options(), source_path("scenarios/olympus-base.scn"));
  LineClient admin(server.port());
  admin.hello("admin", {{"token", kAdminToken}});
  const auto before = positions(admin, kCargo);
  const auto turned_before = attitudes_H(admin);
  ASSERT_EQ(before.size(), 3u);
  const json w = admin.request({{"type", "warp"}, {"factor", test_options().mission.max_warp}});
  ASSERT_EQ(w["type"], "ok") << w;
  admin.request({{"type", "subscribe"}, {"vessels", kCargo}, {"rate", 2}, {"fields", {"status"}}});
  std::vector<std::string> crashes;
  const auto sol = admin.wait_for(
      [&](const json& j) {
        if (j["type"] == "event" && j["event"] == "crash") crashes.push_back(j["vessel"]);
        return j["type"] == "state" && j["t"].get<double>() > 88775.0;
      },
      120s);
  ASSERT_TRUE(sol) << "a sol did not pass";
  admin.request({{"type", "warp"}, {"factor", 1}});
  const auto after = positions(admin, kCargo);
  const auto turned_after = attitudes_H(admin);
  for (const auto& n : kCargo) {
    SCOPED_TRACE(n);
    EXPECT_LT(moved_m(before.at(n), after.at(n)), 0.01);
    EXPECT_LT(turned_before.at(n).angularDistance(turned_after.at(n)) * kRadToDeg, 0.1);
  }
  for (const json& v : (*sol)["vessels"]) EXPECT_EQ(v["status"], "landed") << v;
  EXPECT_TRUE(crashes.empty()) << ::testing::PrintToString(crashes);
}

TEST(ServerOlympus, TheHabitatLandsBesideTheCargoLandersWithoutTouchingThem) {
  TestServer server(test_options(), source_path("scenarios/olympus-base.scn"));
  LineClient pilot(server.port());
  pilot.hello("pilot", {{"token", kAdminToken}});
  const auto before = positions(pilot, kCargo);
  const auto turned_before = attitudes_H(pilot);
  ASSERT_EQ(before.size(), 3u);

  ASSERT_EQ(pilot.request({{"type", "claim"}, {"vessel", "habitat1"}})["type"], "ok");
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "habitat1"}, {"key", "q"}})["type"], "ok");
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "habitat1"}, {"key", "u"}})["type"], "ok");
  const json w = pilot.request({{"type", "warp"}, {"factor", 100000}});
  ASSERT_EQ(w["type"], "ok") << w;
  pilot.request(
      {{"type", "subscribe"}, {"vessels", {"habitat1"}}, {"rate", 2}, {"fields", {"status"}}});
  // The backplate the habitat jettisons at 9 km falls unbraked and crashes by design, kilometres
  // short: only the base (the landers and their MAVs and rovers) and the habitat must not.
  const auto counts = [](const std::string& v) {
    return v == "habitat1" || v.starts_with("cargo_lander");
  };
  std::vector<std::string> crashes;
  const auto down = pilot.wait_for(
      [&](const json& j) {
        if (j["type"] != "event") return false;
        if (j["event"] == "crash" && counts(j["vessel"])) crashes.push_back(j["vessel"]);
        return j["vessel"] == "habitat1" && (j["event"] == "touchdown" || j["event"] == "crash");
      },
      300s);
  ASSERT_TRUE(down) << "no touchdown";
  EXPECT_EQ((*down)["event"], "touchdown");

  const json snap = pilot.request({{"type", "snapshot"}, {"vessels", {"habitat1"}}});
  const json& h = snap["vessels"][0];
  EXPECT_EQ(h["status"], "landed") << h;
  EXPECT_LT(h["touchdown"]["miss_m"].get<double>(), 5.0) << h;
  const Where hab{h["lon_deg"].get<double>() * kDegToRad, h["lat_deg"].get<double>() * kDegToRad,
                  h["alt_m"]};
  const auto after = positions(pilot, kCargo);
  const auto turned_after = attitudes_H(pilot);
  for (const auto& n : kCargo) {
    SCOPED_TRACE(n);
    EXPECT_GT(mars::surface_distance_m(hab.lon_rad, hab.lat_rad, after.at(n).lon_rad,
                                       after.at(n).lat_rad),
              10.0);
    EXPECT_LT(moved_m(before.at(n), after.at(n)), 0.01);
    EXPECT_LT(turned_before.at(n).angularDistance(turned_after.at(n)) * kRadToDeg, 0.1);
  }

  // A whole sol at the highest warp the server allows: the base stays put.
  const json sol = pilot.request({{"type", "warp"}, {"factor", test_options().mission.max_warp}});
  ASSERT_EQ(sol["type"], "ok") << sol;
  const double t_landed = pilot.request({{"type", "snapshot"}, {"vessels", {"habitat1"}}})["t"];
  const auto sol_state = pilot.wait_for(
      [&](const json& j) {
        if (j["type"] == "event" && j["event"] == "crash" && counts(j["vessel"]))
          crashes.push_back(j["vessel"]);
        return j["type"] == "state" && j["t"].get<double>() > t_landed + 88775.0;
      },
      120s);
  ASSERT_TRUE(sol_state) << "a sol did not pass";
  pilot.request({{"type", "warp"}, {"factor", 1}});
  const auto a_sol_later = positions(pilot, kCargo);
  const auto turned_sol_later = attitudes_H(pilot);
  for (const auto& n : kCargo) {
    SCOPED_TRACE(n);
    EXPECT_LT(moved_m(before.at(n), a_sol_later.at(n)), 0.01);
    EXPECT_LT(turned_before.at(n).angularDistance(turned_sol_later.at(n)) * kRadToDeg, 0.1);
  }
  EXPECT_TRUE(crashes.empty()) << ::testing::PrintToString(crashes);
  EXPECT_EQ(
      pilot.request({{"type", "snapshot"}, {"vessels", {"habitat1"}}})["vessels"][0]["status"],
      "landed");
}

}  // namespace
}  // namespace drm1::test
