// Telemetry history: a sample per vessel per mission second, read back by range over HTTP and
// as the `history` message, kept across a restart, trimmed at its retention and its row cap.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "server_fixture.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

/// Warps the mission and waits (on its states) until its clock passes `t_s`.
void fly_until(MessageClient& admin, double warp, double t_s) {
  ASSERT_EQ(admin.request({{"type", "warp"}, {"factor", warp}})["type"], "ok");
  admin.request(
      {{"type", "subscribe"}, {"vessels", {"cargo_lander1"}}, {"rate", 10}, {"fields", {"alt_m"}}});
  ASSERT_TRUE(
      admin.wait_for([&](const json& j) { return j["type"] == "state" && j["t"] >= t_s; }, 60s));
  admin.request({{"type", "unsubscribe"}});
}

json history(MessageClient& c, const std::string& vessel, const std::string& field, double start,
             double end) {
  return c.request(
      {{"type", "history"}, {"vessel", vessel}, {"field", field}, {"start", start}, {"end", end}});
}

std::filesystem::path temp_state_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(ServerHistory, OneSamplePerVesselPerSecondReadBackByRangeOverHttpAndTheMessage) {
  TestServer server(http_test_options());
  LineClient admin(server.port());
  const json welcome = admin.hello("root", {{"token", kAdminToken}});
  fly_until(admin, 10, 30.0);  // 0.2 mission seconds a tick: every second gets its sample
  const json all = history(admin, "cargo_lander1", "alt_m", 0, 30);
  ASSERT_EQ(all["type"], "ok") << all;
  EXPECT_EQ(all["vessel"], "cargo_lander1");
  EXPECT_EQ(all["field"], "alt_m");
  EXPECT_EQ(all["stride"], 1);
  const json& samples = all["samples"];
  // One sample in each mission second, the first at the first tick.
  std::set<long> seconds;
  double last = -1;
  for (const auto& s : samples) {
    const double t = s["t"].get<double>();
    EXPECT_TRUE(seconds.insert(static_cast<long>(std::floor(t))).second)
        << "two samples in second " << t;
    EXPECT_GT(t, last);
    EXPECT_GT(s["value"].get<double>(), 100e3);  // in orbit
    last = t;
  }
  EXPECT_GE(samples.size(), 30u);
  EXPECT_LE(samples.size(), 31u);
  for (long k = 0; k < 30; ++k) EXPECT_TRUE(seconds.count(k)) << "no sample in second " << k;
  // Every numeric field of the record, and a class's numeric extras; and every vessel.
  for (const char* field : {"agl_m", "v_vertical_mps", "v_horizontal_mps", "lat_deg", "lon_deg",
                            "mass_kg", "propellant_kg", "peak_g", "extras.com_offset_m"}) {
    const json r = history(admin, "cargo_lander1", field, 0, 30);
    ASSERT_EQ(r["type"], "ok") << r;
    EXPECT_EQ(r["samples"].size(), samples.size()) << field;
  }
  ASSERT_GE(welcome["vessels"].size(), 2u);
  for (const auto& vessel : welcome["vessels"])
    EXPECT_EQ(history(admin, vessel, "mass_kg", 0, 30)["samples"].size(), samples.size()) << vessel;
  // A range is inclusive at both ends.
  const double t5 = samples[5]["t"], t9 = samples[9]["t"];
  const json some = history(admin, "cargo_lander1", "alt_m", t5, t9);
  ASSERT_EQ(some["samples"].size(), 5u) << some;
  EXPECT_EQ(some["samples"][0], samples[5]);
  EXPECT_EQ(some["samples"][4], samples[9]);
  EXPECT_TRUE(history(admin, "cargo_lander1", "alt_m", 1e6, 2e6)["samples"].empty());

  // Over HTTP: the same samples, as a bare array.
  const HttpReply r = http_get(
      server.http_port(), "/history?vessel=cargo_lander1&field=alt_m&start=" + json(t5).dump() +
                              "&end=" + json(t9).dump());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.headers.at("content-type"), "application/json");
  EXPECT_EQ(json::parse(r.body), some["samples"]);
  // And over WebSocket, as the message.
  WsClient ws(server.http_port());
  ws.hello("browser", {{"role", "observer"}});
  EXPECT_EQ(history(ws, "cargo_lander1", "alt_m", t5, t9)["samples"], some["samples"]);
}

TEST(ServerHistory, EventsAreKeptWithTheLanding) {
  TestServer server(http_test_options());
  LineClient pilot(server.port());
  pilot.hello("pilot", {{"token", kAdminToken}});
  pilot.request({{"type", "claim"}, {"vessel", "cargo_lander1"}});
  pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}});
  pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "u"}});
  pilot.request({{"type", "warp"}, {"factor", 100000}});
  const auto td = pilot.wait_for(
      [](const json& j) { return j["type"] == "event" && j["event"] == "touchdown"; }, 240s);
  ASSERT_TRUE(td);
  const double t_td = (*td)["t"];
  const json events = history(pilot, "cargo_lander1", "events", 0, t_td);
  ASSERT_EQ(events["type"], "ok") << events;
  std::vector<std::string> names;
  for (const auto& e : events["samples"]) {
    names.push_back(e["value"]["event"]);
    EXPECT_EQ(e["t"], e["value"]["t"]);  // one world: history seconds are its seconds
  }
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "deorbit_burn_start");
  EXPECT_EQ(names.back(), "touchdown");
  // The altitude fell from orbit to the ground, sample by sample (one per tick at this warp).
  const json alt = history(pilot, "cargo_lander1", "alt_m", 0, t_td);
  ASSERT_GT(alt["samples"].size(), 10u);
  EXPECT_GT(alt["samples"].front()["value"].get<double>(), 100e3);
  EXPECT_LT(alt["samples"].back()["value"].get<double>(), 5e3);
}

TEST(ServerHistory, KeptAcrossARestartAndAResumeAndCountedFromTheMissionsStart) {
  const auto dir = temp_state_dir("drm1-history");
  auto o = http_test_options();
  o.state_dir = dir;
  double first_end = 0;
  {
    TestServer server(o);
    LineClient admin(server.port());
    admin.hello("root", {{"token", kAdminToken}});
    fly_until(admin, 10, 20.0);
    const json h = history(admin, "cargo_lander1", "alt_m", 0, 1e9);
    ASSERT_GE(h["samples"].size(), 20u);
    first_end = h["samples"].back()["t"];
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "main" / "history.sqlite"));
  {
    // --resume: the world continues from the save, its clock too (MissionClock); history seconds
    // go on.
    TestServer server(o, source_path("scenarios/deorbit-autopilot.scn"), true);
    LineClient admin(server.port());
    admin.hello("root", {{"token", kAdminToken}});
    fly_until(admin, 10, first_end + 10.0);
    const json h = history(admin, "cargo_lander1", "alt_m", 0, 1e9);
    ASSERT_EQ(h["type"], "ok") << h;
    const auto& s = h["samples"];
    ASSERT_GE(s.size(), 30u);
    EXPECT_LT(s[0]["t"].get<double>(), 1.0);
    double last = -1;
    for (const auto& x : s) {
      EXPECT_GT(x["t"].get<double>(), last);  // no second counted twice
      last = x["t"];
    }
    EXPECT_GE(last, first_end + 9.0);
    // History second t is epoch_mjd + t / 86400 in the world's MJD.
    const double now_mjd = admin.request({{"type", "snapshot"}})["mjd"];
    const double behind_s = (now_mjd - (h["epoch_mjd"].get<double>() + last / 86400.0)) * 86400.0;
    EXPECT_GE(behind_s, -0.01);
    EXPECT_LT(behind_s, 10.0);
  }
  {
    // A plain restart on the same state folder keeps what was stored.
    TestServer server(o);
    LineClient admin(server.port());
    admin.hello("root", {{"token", kAdminToken}});
    const json h = history(admin, "cargo_lander1", "alt_m", first_end, 1e9);
    ASSERT_EQ(h["type"], "ok") << h;
    EXPECT_GE(h["samples"].size(), 10u);
  }
  std::filesystem::remove_all(dir);
}

/// The lander's altitude history after a server with `o` has flown 40 s at warp 10.
json altitude_after_40_s(const server::ServerOptions& o, std::int64_t* rows = nullptr) {
  TestServer server(o);
  LineClient admin(server.port());
  admin.hello("root", {{"token", kAdminToken}});
  fly_until(admin, 10, 40.0);
  const json h = history(admin, "cargo_lander1", "alt_m", 0, 1e9);
  if (rows) *rows = server.server().history_of("main")->sample_rows();
  return h;
}

TEST(ServerHistory, TrimmedAtTheRetentionAndTheRowCap) {
  auto o = http_test_options();
  o.history.retention_s = 10;
  const json h = altitude_after_40_s(o);
  const auto& s = h["samples"];
  ASSERT_GE(s.size(), 5u) << h;
  const double newest = s.back()["t"], oldest = s.front()["t"];
  EXPECT_GE(oldest, newest - 10.0) << "kept beyond the retention";
  EXPECT_GE(newest - oldest, 8.0) << "trimmed inside the retention";

  auto capped = http_test_options();
  capped.history.max_rows = 600;
  std::int64_t rows = 0;
  const json all = altitude_after_40_s(capped, &rows);
  EXPECT_LE(rows, 600);
  ASSERT_FALSE(all["samples"].empty());
  EXPECT_GT(all["samples"].front()["t"].get<double>(), 5.0) << "the oldest rows went first";
}

TEST(ServerHistory, HttpRefusesWhatItCannotAnswerWithTheProtocolsCodes) {
  TestServer server(http_test_options());
  expect_http_refusals(
      server.http_port(),
      {
          {"/history", 400, "missing_field"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=0", 400, "missing_field"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=zero&end=1", 400, "bad_number"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=0&end=1e999", 400, "bad_number"},
          {"/history?vessel=cargo_lander1&field=soul&start=0&end=1", 400, "bad_value"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=5&end=1", 400, "bad_value"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=0&end=1&colour=red", 400, "bad_value"},
          {"/history?vessel=cargo_lander1&vessel=x&field=alt_m&start=0&end=1", 400, "bad_value"},
          {"/history?vessel=%zz&field=alt_m&start=0&end=1", 400, "bad_value"},
          {"/history?vessel=ghost&field=alt_m&start=0&end=1", 404, "unknown_vessel"},
          {"/history?vessel=cargo_lander1&field=alt_m&start=0&end=1&mission=nope", 404,
           "unknown_mission"},
          {"/nowhere", 404, "not_found"},
          {"/ws", 426, "bad_value"},
      });
  // A percent-escaped name reads as the name.
  EXPECT_EQ(
      http_get(server.http_port(), "/history?vessel=cargo%5Flander1&field=alt%5Fm&start=0&end=1")
          .status,
      200);
  // Not HTTP at all, and not GET.
  EXPECT_EQ(http_raw(server.http_port(), "HELLO\r\n\r\n").rfind("HTTP/1.1 400", 0), 0u);
  EXPECT_EQ(
      http_raw(
          server.http_port(),
          "POST /history HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: 0\r\n\r\n")
          .rfind("HTTP/1.1 405", 0),
      0u);
  // And the protocol port is untouched by all that.
  LineClient c(server.port());
  EXPECT_EQ(c.hello("after")["type"], "welcome");
}

}  // namespace
}  // namespace drm1::test
