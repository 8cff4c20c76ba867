// The protocol over WebSocket (`/ws` on the HTTP port): the tutorial landing flown and watched
// through frames, the same session rules as TCP, and fifty clients that leave the tick alone.
#include <gtest/gtest.h>

#include <vector>

#include "server_fixture.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

TEST(ServerWebSocket, TheTutorialLandsAndEveryStateAndEventArrivesAsOneFrame) {
  TestServer server(http_test_options());
  WsClient pilot(server.http_port());
  const json welcome = pilot.hello("pilot", {{"token", kAdminToken}});
  ASSERT_EQ(welcome["type"], "welcome") << welcome;
  EXPECT_EQ(welcome["role"], "admin");
  ASSERT_EQ(pilot.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
  // A watcher over TCP sees the WebSocket pilot's claim: one mission, whatever the transport.
  LineClient watcher(server.port());
  watcher.hello("watcher", {{"role", "observer"}});
  const json list = watcher.request({{"type", "list"}});
  bool owned = false;
  for (const auto& v : list["vessels"])
    owned = owned || (v["name"] == "cargo_lander1" && v["owner"] == "pilot");
  EXPECT_TRUE(owned) << list;
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}})["type"],
            "ok");
  ASSERT_EQ(pilot.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "u"}})["type"],
            "ok");
  ASSERT_EQ(pilot.request({{"type", "warp"}, {"factor", 100000}})["type"], "ok");
  // 20 a second: at full warp the whole flight (its coast stepped in chunks) takes about a
  // second of wall time.
  const json sub = pilot.request({{"type", "subscribe"},
                                  {"vessels", {"cargo_lander1"}},
                                  {"rate", 20},
                                  {"fields", {"status", "alt_m"}}});
  ASSERT_EQ(sub["type"], "ok") << sub;
  std::vector<std::string> events;
  int states = 0;
  double highest = 0, last_t = -1;
  bool ordered = true;
  const auto touchdown = pilot.wait_for(
      [&](const json& j) {
        if (j["type"] == "event" && j["vessel"] == "cargo_lander1") events.push_back(j["event"]);
        if (j["type"] == "state") {
          ++states;
          EXPECT_EQ(j["vessels"].size(), 1u);
          highest = std::max(highest, j["vessels"][0]["alt_m"].get<double>());
          ordered = ordered && j["t"].get<double>() >= last_t;
          last_t = j["t"].get<double>();
        }
        return j["type"] == "event" && (j["event"] == "touchdown" || j["event"] == "crash");
      },
      240s);
  ASSERT_TRUE(touchdown) << "no touchdown; events " << ::testing::PrintToString(events);
  EXPECT_EQ((*touchdown)["event"], "touchdown");
  EXPECT_GT(states, 3);
  EXPECT_TRUE(ordered);
  EXPECT_GT(highest, 100e3);  // the states began in orbit
  const std::vector<std::string> expected = {"deorbit_burn_start", "entry_interface",
                                             "parachutes_deploy",  "lander_release",
                                             "engines_ignite",     "touchdown"};
  std::size_t k = 0;
  for (const auto& e : events)
    if (k < expected.size() && e == expected[k]) ++k;
  EXPECT_EQ(k, expected.size()) << ::testing::PrintToString(events);
  // The same landing, as the TCP watcher saw it.
  const auto td = watcher.wait_for(
      [](const json& j) { return j["type"] == "event" && j["event"] == "touchdown"; }, 10s);
  ASSERT_TRUE(td);
  EXPECT_EQ((*td)["tick"], (*touchdown)["tick"]);
  const json snap = pilot.request({{"type", "snapshot"}, {"vessels", {"cargo_lander1"}}});
  EXPECT_EQ(snap["vessels"][0]["status"], "landed");
  // bye over WebSocket: the goodbye, then the close frame.
  pilot.send({{"type", "bye"}});
  EXPECT_TRUE(pilot.closed_by_server(5s));
  EXPECT_EQ(pilot.close_code(), 1000);
}

TEST(ServerWebSocket, AClientThatStopsReadingIsDisconnectedAndTheOthersCarryOn) {
  auto o = http_test_options();
  o.limits.stall_timeout_s = 1.0;
  o.limits.max_queue_bytes = 256 << 10;
  o.limits.send_buffer_bytes = 4096;
  TestServer server(o);
  WsClient stalled(server.http_port());
  stalled.hello("sleeper");
  stalled.request({{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 50}});
  WsClient reader(server.http_port());
  reader.hello("reader");
  reader.request({{"type", "subscribe"}, {"vessels", {"cargo_lander1"}}, {"rate", 10}});
  // The stalled client reads nothing from here on; the reader, paced by its own states, asks
  // until the stall is noticed (the stalled queue holds the newest state only: what ends it is
  // the stall clock, once the kernel's buffers are full).
  bool gone = false;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!gone && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(reader.wait_for([](const json& j) { return j["type"] == "state"; }, 5s));
    gone = reader.request({{"type", "stats"}})["clients"] == 1;
  }
  EXPECT_TRUE(gone) << "the stalled WebSocket client was never disconnected";
  EXPECT_EQ(reader.request({{"type", "ping"}})["type"], "pong");
}

TEST(ServerWebSocket, FiftyClientsAtTwentyHertzLeaveTheTickAlone) {
  TestServer server(http_test_options());
  LineClient probe(server.port());
  probe.hello("probe", {{"role", "observer"}});
  // Unloaded: three seconds of ticks, counted by a probe's own 50 Hz subscription.
  probe.request(
      {{"type", "subscribe"}, {"vessels", {"cargo_lander1"}}, {"rate", 50}, {"fields", {"alt_m"}}});
  for (int i = 0; i < 150; ++i)
    ASSERT_TRUE(probe.wait_for([](const json& j) { return j["type"] == "state"; }, 5s));
  const json before = probe.request({{"type", "stats"}, {"window", 150}});
  probe.request({{"type", "unsubscribe"}});

  constexpr int kClients = 50;
  std::vector<std::unique_ptr<WsClient>> clients;
  for (int i = 0; i < kClients; ++i) {
    clients.push_back(std::make_unique<WsClient>(server.http_port()));
    clients.back()->hello("ws" + std::to_string(i), {{"role", "observer"}});
    ASSERT_EQ(
        clients.back()->request({{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 20}})["type"],
        "ok");
  }
  // Loaded: every client reads sixty states (three seconds at 20 Hz).
  std::vector<int> states(kClients, 0);
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  bool all = false;
  while (!all && std::chrono::steady_clock::now() < deadline) {
    all = true;
    for (int i = 0; i < kClients; ++i) {
      while (auto m = clients[i]->next(0ms))
        if ((*m)["type"] == "state") ++states[i];
      all = all && states[i] >= 60;
    }
  }
  ASSERT_TRUE(all) << "fewer than 60 states reached some client";
  const json during = probe.request({{"type", "stats"}, {"window", 150}});
  EXPECT_EQ(during["clients"], kClients + 1);
  // The tick's CPU time (what it cost, whoever else ran on the two cores): fan-out is the io
  // thread's work, so fifty subscribers add nothing to it beyond noise.
  EXPECT_LT(during["tick_cpu_ms"]["p99"].get<double>(),
            before["tick_cpu_ms"]["p99"].get<double>() + 2.0)
      << "before " << before["tick_cpu_ms"] << " " << before["tick_ms"] << ", during "
      << during["tick_cpu_ms"] << " " << during["tick_ms"];
  std::cout << "tick unloaded " << before["tick_ms"] << " cpu " << before["tick_cpu_ms"] << "\n"
            << "tick with " << kClients << " WebSocket clients at 20 Hz " << during["tick_ms"]
            << " cpu " << during["tick_cpu_ms"] << "\n";
}

}  // namespace
}  // namespace drm1::test
