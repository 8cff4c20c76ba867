// Over real sockets: hello and roles, two pilots and an observer, claims and their rights,
// keys stamped with the tick they apply at, resume after a disconnect.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <vector>

#include "server/session.hpp"
#include "server/transport.hpp"
#include "server_fixture.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

bool is_event(const json& j, const std::string& event) {
  return j.value("type", "") == "event" && j.value("event", "") == event;
}

TEST(ServerSessions, HelloIsRequiredAndWelcomeDescribesTheMission) {
  TestServer server(test_options());
  LineClient c(server.port());
  EXPECT_EQ(c.request({{"type", "list"}})["code"], "hello_required");
  EXPECT_EQ(c.request({{"type", "ping"}})["type"], "pong");  // allowed before hello
  const json w = c.hello("alice");
  EXPECT_EQ(w["type"], "welcome");
  EXPECT_EQ(w["protocol"], 1);
  EXPECT_EQ(w["role"], "pilot");
  EXPECT_EQ(w["mission"], "main");
  EXPECT_EQ(w["vessels"],
            json::array({"cargo_lander1", "cargo_lander1_MAV", "cargo_lander1_rover"}));
  EXPECT_FALSE(w["session"].get<std::string>().empty());
  EXPECT_GE(w["mjd"].get<double>(), 54613.125);
  EXPECT_EQ(c.hello("again")["code"], "already_welcomed");
}

TEST(ServerSessions, RolesAndTokens) {
  TestServer server(test_options());
  LineClient bad(server.port());
  EXPECT_EQ(bad.hello("mallory", {{"token", "wrong"}})["code"], "bad_token");
  EXPECT_EQ(bad.hello("mallory", {{"role", "admin"}})["code"], "bad_token");
  EXPECT_EQ(bad.hello("mallory", {{"protocol", 2}})["code"], "bad_protocol");
  EXPECT_EQ(bad.hello("mallory", {{"mission", "nope"}})["code"], "unknown_mission");
  LineClient admin(server.port());
  EXPECT_EQ(admin.hello("root", {{"token", kAdminToken}})["role"], "admin");
  LineClient obs(server.port());
  EXPECT_EQ(obs.hello("watcher", {{"role", "observer"}})["role"], "observer");
  EXPECT_EQ(obs.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["code"], "forbidden");
  EXPECT_EQ(obs.request({{"type", "warp"}, {"factor", 10}})["code"], "forbidden");
  EXPECT_EQ(obs.request({{"type", "pause"}})["code"], "forbidden");
}

TEST(ServerSessions, TwoPilotsAndAnObserverShareOneMission) {
  TestServer server(test_options());
  LineClient a(server.port()), b(server.port()), obs(server.port());
  a.hello("alice");
  b.hello("bob");
  obs.hello("watcher", {{"role", "observer"}});

  const json claim = a.request({{"type", "claim"}, {"vessel", "cargo_lander1"}});
  ASSERT_EQ(claim["type"], "ok") << claim;
  EXPECT_EQ(claim["owner"], "alice");
  // Everyone in the mission hears of the claim.
  const auto seen = obs.wait_for([](const json& j) { return is_event(j, "claimed"); }, 3s);
  ASSERT_TRUE(seen);
  EXPECT_EQ((*seen)["owner"], "alice");

  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["code"], "claimed");
  const json refused = b.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}});
  EXPECT_EQ(refused["code"], "not_owner");
  EXPECT_NE(refused["message"].get<std::string>().find("alice"), std::string::npos);
  EXPECT_EQ(b.request({{"type", "release"}, {"vessel", "cargo_lander1"}})["code"], "not_owner");

  const json list = obs.request({{"type", "list"}});
  ASSERT_EQ(list["vessels"].size(), 3u);  // the lander, its MAV and its rover
  EXPECT_EQ(list["vessels"][0]["owner"], "alice");
  EXPECT_EQ(list["vessels"][0]["class"], "DRM1_cargo");
  EXPECT_FALSE(list["bases"].empty());

  // The owner's key is accepted, stamped with a future tick, and applied at that tick.
  const json ok = a.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}});
  ASSERT_EQ(ok["type"], "ok") << ok;
  const auto applied =
      a.wait_for([](const json& j) { return j.value("type", "") == "key_applied"; }, 3s);
  ASSERT_TRUE(applied);
  EXPECT_TRUE((*applied)["accepted"].get<bool>()) << *applied;
  EXPECT_EQ((*applied)["tick"], ok["tick"]);
  EXPECT_EQ((*applied)["ref"], ok["id"]);

  // The admin commands any vessel without claiming it.
  LineClient admin(server.port());
  admin.hello("root", {{"token", kAdminToken}});
  EXPECT_EQ(admin.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "e"}})["type"],
            "ok");

  // Release: bob may claim it now.
  EXPECT_EQ(a.request({{"type", "release"}, {"vessel", "cargo_lander1"}})["type"], "ok");
  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
}

TEST(ServerSessions, CommandsApplyInArrivalOrderAtTickBoundaries) {
  TestServer server(test_options());
  LineClient a(server.port());
  a.hello("alice", {{"token", kAdminToken}});
  // Sent back to back: they arrive in one read and may share a tick, but keep their order.
  const std::vector<std::string> keys = {"[", "]", "[", "num5", "num5"};
  std::string burst;
  for (std::size_t i = 0; i < keys.size(); ++i)
    burst += json({{"type", "key"},
                   {"id", static_cast<int>(i)},
                   {"vessel", "cargo_lander1"},
                   {"key", keys[i]}})
                 .dump() +
             "\n";
  a.send_raw(burst);
  std::vector<json> applied;
  while (applied.size() < keys.size()) {
    auto m = a.wait_for([](const json& j) { return j.value("type", "") == "key_applied"; }, 3s);
    ASSERT_TRUE(m);
    applied.push_back(*m);
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(applied[i]["ref"], static_cast<int>(i));
    if (i > 0) {
      EXPECT_GE(applied[i]["tick"].get<std::int64_t>(), applied[i - 1]["tick"].get<std::int64_t>());
    }
  }
  // "[" toggles prograde on, "]" switches to retrograde, "[" back to prograde.
  EXPECT_NE(applied[2]["message"].get<std::string>().find("prograde"), std::string::npos)
      << applied[2];
}

TEST(ServerSessions, ADisconnectedOwnerResumesItsClaim) {
  TestServer server(test_options());
  std::string session;
  {
    LineClient a(server.port());
    session = a.hello("alice")["session"];
    ASSERT_EQ(a.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
    a.close();  // dropped, no bye
  }
  LineClient b(server.port());
  b.hello("bob");
  // The claim is held for alice during the grace period, once the server has seen her go: she
  // is no longer counted among the clients.
  subscribe_to_ticks(b);
  const json stats =
      ask_each_tick_until(b, {{"type", "stats"}}, [](const json& r) { return r["clients"] == 1; });
  ASSERT_EQ(stats["clients"], 1) << "the server did not see alice go: " << stats;
  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["code"], "claimed");

  LineClient a2(server.port());
  EXPECT_EQ(a2.hello("alice", {{"resume", "no-such-session"}})["code"], "unknown_session");
  LineClient a3(server.port());
  const json w = a3.hello("alice", {{"resume", session}});
  ASSERT_EQ(w["type"], "welcome") << w;
  EXPECT_EQ(w["claims"], json::array({"cargo_lander1"}));
  EXPECT_EQ(a3.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}})["type"], "ok");
}

TEST(ServerSessions, HeldClaimsExpireAfterTheGracePeriod) {
  auto options = test_options();
  options.claim_grace_s = 0.5;
  TestServer server(options);
  LineClient obs(server.port());
  obs.hello("watcher", {{"role", "observer"}});
  {
    LineClient a(server.port());
    a.hello("alice");
    a.request({{"type", "claim"}, {"vessel", "cargo_lander1"}});
  }
  EXPECT_TRUE(obs.wait_for([](const json& j) { return is_event(j, "claim_expired"); }, 5s));
  LineClient b(server.port());
  b.hello("bob");
  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
}

TEST(ServerSessions, ByeReleasesClaimsAtOnce) {
  TestServer server(test_options());
  LineClient a(server.port());
  a.hello("alice");
  a.request({{"type", "claim"}, {"vessel", "cargo_lander1"}});
  EXPECT_EQ(a.request({{"type", "bye"}})["type"], "ok");
  EXPECT_TRUE(a.closed_by_server(3s));
  LineClient b(server.port());
  b.hello("bob");
  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
}

TEST(ServerSessions, SubscribersGetStateAtTheirRateWithTheFieldsTheyAsked) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("alice", {{"role", "observer"}});
  const json ok = c.request(
      {{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 10}, {"fields", {"alt_m", "status"}}});
  ASSERT_EQ(ok["type"], "ok") << ok;
  int states = 0;
  std::int64_t last_tick = -1;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 2s) {
    auto m = c.next(1s);
    ASSERT_TRUE(m);
    if ((*m)["type"] != "state") continue;
    ++states;
    EXPECT_GT((*m)["tick"].get<std::int64_t>(), last_tick);
    last_tick = (*m)["tick"];
    const json& v = (*m)["vessels"][0];
    EXPECT_EQ(v["name"], "cargo_lander1");
    EXPECT_TRUE(v.contains("alt_m"));
    EXPECT_EQ(v["status"], "orbiting");
    EXPECT_FALSE(v.contains("lat_deg"));  // not asked for
  }
  EXPECT_GE(states, 15);  // 10 Hz for 2 s
  EXPECT_LE(states, 25);
  EXPECT_EQ(c.request({{"type", "unsubscribe"}})["type"], "ok");
}

TEST(ServerSessions, SubscribersAtOneRateAreSpreadOverTheTicks) {
  // Ten clients subscribe at once at 10 Hz (a state every fifth tick at 50 Hz). Sent on the
  // same ticks, each tick would write to all ten sockets together and hold back commands.
  TestServer server(test_options());
  std::vector<std::unique_ptr<LineClient>> clients;
  for (int i = 0; i < 10; ++i) {
    clients.push_back(std::make_unique<LineClient>(server.port()));
    clients.back()->hello("sub" + std::to_string(i), {{"role", "observer"}});
  }
  for (auto& c : clients)
    ASSERT_EQ(c->request({{"type", "subscribe"},
                          {"vessels", {"*"}},
                          {"rate", 10},
                          {"fields", {"alt_m"}}})["type"],
              "ok");
  std::map<std::int64_t, int> clients_per_tick;
  for (auto& c : clients) {
    for (int got = 0; got < 6;) {
      auto m = c->next(2s);
      ASSERT_TRUE(m);
      if ((*m)["type"] != "state") continue;
      ++got;
      ++clients_per_tick[(*m)["tick"].get<std::int64_t>()];
    }
  }
  int busiest = 0;
  for (const auto& [tick, n] : clients_per_tick) busiest = std::max(busiest, n);
  EXPECT_LE(busiest, 4) << "states on " << clients_per_tick.size() << " distinct ticks";
}

TEST(ServerSessions, HudAndHelpDescribeTheLander) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("alice");
  c.request({{"type", "claim"}, {"vessel", "cargo_lander1"}});
  c.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}});  // the deorbit page
  const json hud = c.request({{"type", "hud"}, {"vessel", "cargo_lander1"}});
  ASSERT_EQ(hud["type"], "ok") << hud;
  EXPECT_NE(hud["text"].get<std::string>().find("Deorbit program"), std::string::npos);
  EXPECT_FALSE(hud["panels"].empty());
  const json help = c.request({{"type", "help"}, {"vessel", "cargo_lander1"}});
  bool has_u = false;
  for (const auto& k : help["keys"]) has_u = has_u || k["key"] == "u";
  EXPECT_TRUE(has_u) << help;
  const json types = c.request({{"type", "help"}});
  EXPECT_NE(std::find(types["messages"].begin(), types["messages"].end(), "subscribe"),
            types["messages"].end());
}

}  // namespace
}  // namespace drm1::test

namespace drm1::test {
namespace {

// A transport whose peer reads when the test says so: write_now takes everything while
// `reading`, and would block otherwise. The session is never started, so no coroutine runs and
// the stall rule is checked at instants the test chooses, not after waits.
class ScriptedTransport final : public server::Transport {
 public:
  explicit ScriptedTransport(bool& reading) : reading_(reading) {}
  server::asio::any_io_executor executor() override { return io_.get_executor(); }
  std::string remote() const override { return "scripted"; }
  std::string_view kind() const override { return "tcp"; }
  server::asio::awaitable<server::ReadStatus> read(std::string_view&) override {
    co_return server::ReadStatus::PeerDone;
  }
  server::asio::awaitable<bool> discard() override { co_return false; }
  std::size_t write_now(const server::MessageQueue& queue, std::size_t offset,
                        boost::system::error_code& ec) override {
    if (!reading_) {
      ec = server::asio::error::would_block;
      return 0;
    }
    std::size_t n = 0;
    for (const auto& line : queue) n += line->size();
    return n - offset;
  }
  server::asio::awaitable<std::size_t> write_later(const std::string&, std::size_t,
                                                   boost::system::error_code&) override {
    co_return 0;
  }
  server::asio::awaitable<void> finish_sending() override { co_return; }
  void close() override {}

 private:
  server::asio::io_context io_;
  bool& reading_;
};

TEST(ServerSessions, AQuietClientIsNotMistakenForAStalledOne) {
  using Clock = std::chrono::steady_clock;
  TestServer server(test_options());
  server::SessionLimits limits;
  limits.stall_timeout_s = 0.05;
  bool reading = true;
  auto session = std::make_shared<server::Session>(std::make_unique<ScriptedTransport>(reading),
                                                   server.server(), 1, limits);
  const auto limit = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(limits.stall_timeout_s));
  // Quiet: nothing to write, for an hour. Then a message the peer takes at once: still quiet.
  EXPECT_FALSE(session->stalled(Clock::now() + std::chrono::hours(1)));
  session->send({{"type", "pong"}});
  const auto last_written = Clock::now();
  EXPECT_FALSE(session->stalled(last_written + std::chrono::hours(1)));
  // Twice the limit passes with nothing to write (the clock is this case's input, not a wait
  // for something to happen elsewhere).
  while (Clock::now() < last_written + 2 * limit) std::this_thread::sleep_for(1ms);
  // The peer stops reading: the stall clock starts when the data starts to wait, not before.
  reading = false;
  const auto before_send = Clock::now();
  session->send({{"type", "pong"}});
  const auto after_send = Clock::now();
  EXPECT_FALSE(session->stalled(before_send + limit - 1ms));
  EXPECT_TRUE(session->stalled(after_send + limit + 1ms));
  // It reads again: the waiting data goes, and with nothing waiting it is quiet once more.
  reading = true;
  session->send({{"type", "pong"}});
  EXPECT_FALSE(session->stalled(Clock::now() + std::chrono::hours(1)));
  EXPECT_TRUE(session->open());
}

}  // namespace
}  // namespace drm1::test
