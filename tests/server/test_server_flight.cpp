// Flying over TCP: the tutorial landing under time warp, warp by vote, pause, save and load,
// and a client that never reads leaving the tick alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <vector>

#include "server_fixture.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

TEST(ServerFlight, TheTutorialLandsOverTcpUnderTimeWarp) {
  TestServer server(test_options());
  LineClient pilot(server.port());
  pilot.hello("pilot", {{"token", kAdminToken}});
  ASSERT_EQ(pilot.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}})["type"],
            "ok");
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "u"}})["type"],
            "ok");
  const json w = pilot.request({{"type", "warp"}, {"factor", 100000}});
  ASSERT_EQ(w["type"], "ok") << w;
  pilot.request({{"type", "subscribe"},
                 {"vessels", {"cargo_lander1"}},
                 {"rate", 2},
                 {"fields", {"status", "alt_m"}}});
  std::vector<std::string> events;
  double max_warp_in_air = 0, min_warp_in_air = 1e9;
  const auto touchdown = pilot.wait_for(
      [&](const json& j) {
        if (j["type"] == "event" && j["vessel"] == "cargo_lander1") events.push_back(j["event"]);
        if (j["type"] == "state" && j["vessels"][0]["alt_m"].get<double>() < 50e3) {
          max_warp_in_air = std::max(max_warp_in_air, j["warp"].get<double>());
          min_warp_in_air = std::min(min_warp_in_air, j["warp"].get<double>());
        }
        return j["type"] == "event" && (j["event"] == "touchdown" || j["event"] == "crash");
      },
      240s);
  ASSERT_TRUE(touchdown) << "no touchdown";
  EXPECT_EQ((*touchdown)["event"], "touchdown");
  // Every step of the sequence reached every client, in order.
  const std::vector<std::string> expected = {"deorbit_burn_start", "entry_interface",
                                             "parachutes_deploy",  "lander_release",
                                             "engines_ignite",     "touchdown"};
  std::size_t k = 0;
  for (const auto& e : events)
    if (k < expected.size() && e == expected[k]) ++k;
  EXPECT_EQ(k, expected.size()) << ::testing::PrintToString(events);
  // In the air the server ran slower than asked: the warp it reports is what it could step.
  if (max_warp_in_air > 0) {
    EXPECT_LT(min_warp_in_air, 100000.0);
  }
  const json snap = pilot.request({{"type", "snapshot"}, {"vessels", {"cargo_lander1"}}});
  const json& v = snap["vessels"][0];
  EXPECT_EQ(v["status"], "landed");
  EXPECT_LT(v["touchdown"]["miss_m"].get<double>(), 100.0) << v;
  EXPECT_LT(v["touchdown"]["v_vertical_mps"].get<double>(), 2.0) << v;
}

TEST(ServerFlight, WarpByVoteAppliesWhenEveryPilotAsks) {
  auto options = test_options();
  options.warp_vote = true;
  TestServer server(options);
  LineClient a(server.port()), b(server.port()), obs(server.port());
  a.hello("alice");
  b.hello("bob");
  obs.hello("watcher", {{"role", "observer"}});
  subscribe_to_ticks(obs);
  const json first = a.request({{"type", "warp"}, {"factor", 50}});
  ASSERT_EQ(first["type"], "ok") << first;
  EXPECT_EQ(first["votes"], 1);
  EXPECT_EQ(first["voters"], 2);
  // A warp the lone vote set would apply at the latest two ticks after the one published now
  // (the next may be under way, its commands taken).
  wait_for_tick(obs, obs.request({{"type", "snapshot"}})["tick"].get<std::int64_t>() + 2);
  EXPECT_EQ(obs.request({{"type", "snapshot"}})["warp_requested"], 1.0);
  ASSERT_EQ(b.request({{"type", "warp"}, {"factor", 20}})["type"], "ok");
  const auto notice =
      obs.wait_for([](const json& j) { return j["type"] == "notice" && j.contains("warp"); }, 3s);
  ASSERT_TRUE(notice);
  EXPECT_EQ((*notice)["warp"], 20.0);  // the smallest vote wins
  // The notice carries the newest tick published when the warp was queued; it applies at the
  // latest two ticks after it.
  wait_for_tick(obs, (*notice)["tick"].get<std::int64_t>() + 2);
  const json snap = obs.request({{"type", "snapshot"}});
  EXPECT_EQ(snap["warp_requested"], 20.0);
  EXPECT_EQ(obs.request({{"type", "warp"}, {"factor", 5}})["code"], "forbidden");
}

TEST(ServerFlight, PauseStopsMissionTimeAndResumeRestartsIt) {
  TestServer server(test_options());
  LineClient admin(server.port());
  admin.hello("root", {{"token", kAdminToken}});
  subscribe_to_ticks(admin);
  // The pause applies at the tick its `ok` names; from then on, ten ticks (200 ms at 50 Hz)
  // leave mission time where it was, and ten after the resume move it on by 0.2 s at warp 1.
  const std::int64_t paused_at = admin.request({{"type", "pause"}})["tick"];
  wait_for_tick(admin, paused_at);
  const double t0 = admin.request({{"type", "snapshot"}})["t"];
  wait_for_tick(admin, paused_at + 10);
  const json paused = admin.request({{"type", "snapshot"}});
  EXPECT_EQ(paused["t"].get<double>(), t0);
  EXPECT_TRUE(paused["paused"].get<bool>());
  const std::int64_t resumed_at = admin.request({{"type", "resume"}})["tick"];
  wait_for_tick(admin, resumed_at + 10);
  EXPECT_GT(admin.request({{"type", "snapshot"}})["t"].get<double>(), t0 + 0.1);
}

TEST(ServerFlight, SaveAndLoadStayInsideTheStateDirectory) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drm1-save-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  auto options = test_options();
  options.state_dir = dir;
  {
    TestServer server(options);
    LineClient admin(server.port());
    admin.hello("root", {{"token", kAdminToken}});
    subscribe_to_ticks(admin);
    const json saved = admin.request({{"type", "save"}, {"name", "before_deorbit"}});
    ASSERT_EQ(saved["type"], "ok") << saved;
    EXPECT_TRUE(std::filesystem::exists(dir / "main" / "before_deorbit.scn"));
    // The save holds the world of its tick; at warp 1000 the mission goes 100 s past it.
    const double saved_mjd = wait_for_tick(admin, saved["tick"])["mjd"];
    admin.request({{"type", "warp"}, {"factor", 1000}});
    ASSERT_TRUE(admin.wait_for(
        [&](const json& j) {
          return j["type"] == "state" && j["mjd"].get<double>() > saved_mjd + 100.0 / 86400.0;
        },
        10s));
    const double later = admin.request({{"type", "snapshot"}})["mjd"];
    // Back to warp 1 first, so that the loaded world does not race past `later` again.
    admin.request({{"type", "warp"}, {"factor", 1}});
    const json loaded = admin.request({{"type", "load"}, {"name", "before_deorbit"}});
    ASSERT_EQ(loaded["type"], "ok") << loaded;
    wait_for_tick(admin, loaded["tick"]);
    EXPECT_LT(admin.request({{"type", "snapshot"}})["mjd"].get<double>(), later);
    // A save that is not a scenario is refused whole.
    std::ofstream(dir / "main" / "broken.scn") << "BEGIN_SHIPS\nx:NoSuchClass\nEND\n";
    EXPECT_EQ(admin.request({{"type", "load"}, {"name", "broken"}})["code"], "scenario_error");
  }
  // Shutting down writes the autosave.
  EXPECT_TRUE(std::filesystem::exists(dir / "main" / "autosave.scn"));
  std::filesystem::remove_all(dir);
}

TEST(ServerFlight, ASlowReaderGetsWholeLinesInOrderAndOnlyTheNewestStates) {
  // Tiny buffers at both ends and a reader that takes one line every second tick (40 ms at
  // 50 Hz, told by a second client's state stream): the server's writes are partial and often
  // blocked. Replies must arrive whole and in order, and the state stream must skip to the
  // newest snapshot instead of queueing every tick.
  auto options = test_options();
  options.limits.send_buffer_bytes = 4096;
  TestServer server(options);
  LineClient clock(server.port());
  clock.hello("clock", {{"role", "observer"}});
  subscribe_to_ticks(clock);
  LineClient slow(server.port(), 4096);
  slow.hello("slow", {{"role", "observer"}});
  slow.send({{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 50}, {"id", "sub"}});
  for (int i = 1; i <= 20; ++i)
    slow.send({{"type", "help"}, {"vessel", "cargo_lander1"}, {"id", i}});
  std::vector<int> ids;
  std::vector<std::int64_t> ticks;
  const auto take = [&](const json& m) {
    if (m["type"] == "state") ticks.push_back(m["tick"].get<std::int64_t>());
    if (m["type"] == "ok" && m["id"].is_number_integer()) ids.push_back(m["id"].get<int>());
  };
  std::int64_t tick = clock.request({{"type", "stats"}})["tick"];
  const std::int64_t end = tick + 100;
  while (tick < end) {
    if (auto m = slow.next(100ms)) take(*m);
    tick = wait_for_tick(clock, tick + 2)["tick"];
  }
  const std::size_t slow_states = ticks.size();
  while (ids.size() < 20)
    if (auto m = slow.next(2s))
      take(*m);
    else
      break;
  std::vector<int> expected(20);
  std::iota(expected.begin(), expected.end(), 1);
  EXPECT_EQ(ids, expected);
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_GT(ticks[i], ticks[i - 1]);
  ASSERT_GE(ticks.size(), 2u);
  // The reader took a line every second tick of the 100, far fewer than the states, so states
  // were skipped, and those it got span most of the ticks (the kernel's buffers hold a few old
  // ones).
  EXPECT_LT(slow_states, 50u);
  EXPECT_GT(ticks.back() - ticks.front(), 40);
  EXPECT_EQ(slow.request({{"type", "ping"}})["type"], "pong");
}

TEST(ServerFlight, AClientThatNeverReadsDoesNotSlowTheTick) {
  auto options = test_options();
  options.limits.stall_timeout_s = 1.0;
  options.limits.send_buffer_bytes = 8192;
  TestServer server(options);
  // The stalled client: a tiny receive window, subscribed at the full rate, never reading.
  LineClient stalled(server.port(), 4096);
  stalled.hello("sleeper", {{"role", "observer"}});
  stalled.send({{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 50}});
  // Events and replies pile up behind it too.
  for (int i = 0; i < 50; ++i) stalled.send({{"type", "help"}, {"vessel", "cargo_lander1"}});

  LineClient reader(server.port());
  reader.hello("reader", {{"role", "observer"}});
  reader.request({{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 20}});
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t tick0 = reader.request({{"type", "stats"}})["ticks"];
  int states = 0;
  while (std::chrono::steady_clock::now() - t0 < 3s)
    if (auto m = reader.next(500ms); m && (*m)["type"] == "state") ++states;
  const json stats = reader.request({{"type", "stats"}});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ticks = static_cast<double>(stats["ticks"].get<std::int64_t>() - tick0);
  EXPECT_GT(ticks, 0.8 * 50 * wall) << stats;  // the tick kept its 50 Hz
  EXPECT_GE(states, 40);                       // the other client kept its 20 Hz
  // And the sleeper was disconnected for stalling.
  EXPECT_LE(stats["clients"].get<int>(), 1) << stats;
}

}  // namespace
}  // namespace drm1::test

namespace drm1::test {
namespace {

TEST(ServerMissions, AnAdminOpensASecondMissionThatKeepsToItself) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drm1-open-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "scenarios");
  std::filesystem::copy_file(source_path("scenarios/lander-configurations.scn"),
                             dir / "scenarios" / "configs.scn");
  auto options = test_options();
  options.state_dir = dir;
  {
    TestServer server(options);
    LineClient admin(server.port());
    admin.hello("root", {{"token", kAdminToken}});
    EXPECT_EQ(
        admin.request({{"type", "open"}, {"mission", "second"}, {"scenario", "missing"}})["code"],
        "not_found");
    const json opened =
        admin.request({{"type", "open"}, {"mission", "second"}, {"scenario", "configs.scn"}});
    ASSERT_EQ(opened["type"], "ok") << opened;
    EXPECT_EQ(
        admin.request({{"type", "open"}, {"mission", "second"}, {"scenario", "configs"}})["code"],
        "bad_value");

    LineClient b(server.port());
    const json w = b.hello("bob", {{"mission", "second"}});
    ASSERT_EQ(w["type"], "welcome") << w;
    EXPECT_EQ(w["mission"], "second");
    EXPECT_NE(std::find(w["vessels"].begin(), w["vessels"].end(), "cargo_lander3"),
              w["vessels"].end())
        << w;
    // A claim in the default mission is not heard in the second one. Its event goes out as the
    // claim is answered, so one meant for bob would reach him before his answer to a request
    // sent after that (a session's messages keep their order): none is kept before it.
    ASSERT_EQ(admin.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
    const json list = b.request({{"type", "list"}});
    EXPECT_FALSE(b.wait_for([](const json& j) { return j["type"] == "event"; },
                            std::chrono::milliseconds(0)));
    EXPECT_EQ(list["missions"], json::array({"main", "second"}));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
