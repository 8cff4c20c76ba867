// The bot runner against a scripted stand-in for the server: what it sends, how waits follow
// the stream, and the exit codes for success, refusal, failed assertions and timeouts.
#include <gtest/gtest.h>

#include <deque>
#include <sstream>

#include "client_cli/bot.hpp"
#include "client_cli/bot_runner.hpp"
#include "client_cli/errors.hpp"

using namespace drm1::client;
using namespace drm1::client::bot;

namespace {

// A mission in miniature: each state message advances mission time by `step_s`; the lander's
// latitude rises 0.01 deg/s and touches down when `touchdown_at` passes after q and u.
class FakeServer : public MessageLink {
 public:
  json request(json m) override {
    sent.push_back(m);
    const std::string type = m["type"];
    json reply = {{"type", "ok"}, {"id", m["id"]}};
    if (type == "subscribe") {
      subscribed = true;
      reply["rate"] = m["rate"];
    } else if (type == "key") {
      if (refuse_keys) {
        queue.push_back({{"type", "key_applied"}, {"ref", m["id"]}, {"vessel", m["vessel"]}, {"key", m["key"]},
                         {"tick", tick}, {"accepted", false}, {"message", "no such program"}});
      } else {
        keys += m["key"].get<std::string>();
        queue.push_back({{"type", "key_applied"}, {"ref", m["id"]}, {"vessel", m["vessel"]}, {"key", m["key"]},
                         {"tick", tick + 1}, {"accepted", true}, {"message", "ok"}});
      }
      reply["tick"] = tick + 1;
    } else if (type == "warp") {
      warp = m["factor"];
      reply["requested"] = warp;
      reply["effective"] = warp;
    } else if (type == "claim" && claim_error) {
      throw ServerError("claimed", "cargo_lander1 is claimed by someone");
    } else if (type == "hud") {
      reply["text"] = "Deorbit program";
    }
    return reply;
  }

  std::optional<json> next_message(Clock::time_point) override {
    if (!queue.empty()) {
      json m = queue.front();
      queue.pop_front();
      return m;
    }
    if (!subscribed || frozen) return std::nullopt;
    t += step_s;
    tick += 50;
    json v = {{"name", "cargo_lander1"}, {"lat_deg", -10.0 + 0.01 * t}, {"status", landed ? "landed" : "orbiting"}};
    if (keys == "qu" && !landed && t >= touchdown_at) {
      landed = true;
      // The event comes first; the record that carries the touchdown follows in the next state.
      queue.push_back({{"type", "event"}, {"vessel", "cargo_lander1"}, {"event", "touchdown"}, {"t", t}, {"tick", tick}});
      return json{{"type", "state"}, {"tick", tick}, {"t", t}, {"warp", warp}, {"vessels", {v}}};
    }
    if (landed) v["touchdown"] = {{"miss_m", miss_m}};
    return json{{"type", "state"}, {"tick", tick}, {"t", t}, {"warp", warp}, {"vessels", {v}}};
  }

  std::vector<json> sent;
  std::deque<json> queue;
  bool subscribed = false, refuse_keys = false, claim_error = false, landed = false, frozen = false;
  double t = 0, step_s = 10, touchdown_at = 7490, miss_m = 0.03;
  double warp = 1;
  std::int64_t tick = 0;
  std::string keys;
};

const char* kAutoland = R"(
timeout 9000
claim cargo_lander1
warp 100
wait cargo_lander1.lat_deg >= 2.59 timeout 7000
key cargo_lander1 q
key cargo_lander1 u
hud cargo_lander1
wait event cargo_lander1 touchdown timeout 8000
assert cargo_lander1.touchdown.miss_m < 100
log miss {cargo_lander1.touchdown.miss_m:2} m
)";

struct Outcome {
  int code;
  std::string out, err;
};

Outcome run_script(FakeServer& server, const std::string& script, RunnerOptions options = {}) {
  const Bot bot = parse(script, {}, "t.bot");
  std::ostringstream out, err;
  options.out = &out;
  options.err = &err;
  Telemetry tm;
  const int code = run(bot, server, tm, options);
  return {code, out.str(), err.str()};
}

}  // namespace

TEST(BotRunner, FliesTheTutorialScriptInOrder) {
  FakeServer s;
  const Outcome o = run_script(s, kAutoland);
  EXPECT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_EQ(s.keys, "qu");
  std::vector<std::string> types;
  for (const auto& m : s.sent) types.push_back(m["type"]);
  EXPECT_EQ(types, (std::vector<std::string>{"subscribe", "claim", "warp", "key", "key", "hud"}));
  EXPECT_EQ(s.sent[0]["vessels"], json::array({"*"}));
  EXPECT_EQ(s.sent[0]["fields"], json({"events", "lat_deg", "status", "touchdown"}));
  EXPECT_EQ(s.sent[2]["factor"], 100.0);
  // q pressed at the first state at or past 2.59 deg (t = 1260 s).
  EXPECT_NE(o.out.find("[t=1260.0] key cargo_lander1 q"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("miss 0.03 m"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("event cargo_lander1 touchdown"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("Deorbit program"), std::string::npos) << o.out;
}

TEST(BotRunner, AFailedAssertionExitsOneNamingTheLineAndValue) {
  FakeServer s;
  s.miss_m = 153.25;
  const Outcome o = run_script(s, kAutoland);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("t.bot:10: assertion failed: cargo_lander1.touchdown.miss_m < 100 "
                       "(cargo_lander1.touchdown.miss_m = 153.25)"),
            std::string::npos)
      << o.err;
}

TEST(BotRunner, ARefusedKeyExitsOne) {
  FakeServer s;
  s.refuse_keys = true;
  const Outcome o = run_script(s, "key cargo_lander1 x\nlog never\n");
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("t.bot:1: key x refused by cargo_lander1: no such program"), std::string::npos) << o.err;
  EXPECT_EQ(o.out.find("never"), std::string::npos);
}

TEST(BotRunner, AServerErrorExitsOneWithItsCode) {
  FakeServer s;
  s.claim_error = true;
  const Outcome o = run_script(s, "\nclaim cargo_lander1\n");
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("t.bot:2: error claimed: cargo_lander1 is claimed by someone"), std::string::npos) << o.err;
}

TEST(BotRunner, AWaitThatTimesOutExitsFour) {
  FakeServer s;
  const Outcome o = run_script(s, "wait cargo_lander1.lat_deg >= 80 timeout 100\n");
  EXPECT_EQ(o.code, 4);
  EXPECT_NE(o.err.find("t.bot:1: timed out after 100 mission seconds waiting for cargo_lander1.lat_deg >= 80"),
            std::string::npos)
      << o.err;
}

TEST(BotRunner, TheOverallTimeoutExitsFour) {
  FakeServer s;
  const Outcome o = run_script(s, "timeout 500\nwait cargo_lander1.lat_deg >= 80\n");
  EXPECT_EQ(o.code, 4);
  EXPECT_NE(o.err.find("the bot's time ran out"), std::string::npos) << o.err;
  EXPECT_LE(s.t, 520);
}

TEST(BotRunner, AWallClockTimeoutWhenTheMissionStandsStill) {
  FakeServer s;
  RunnerOptions ro;
  ro.wall_timeout_s = 0.3;
  // One state message, then nothing: the mission time never reaches the condition.
  const Outcome first = run_script(s, "sleep 10\n");
  ASSERT_EQ(first.code, 0) << first.err;
  s.frozen = true;
  const Outcome o = run_script(s, "wait cargo_lander1.lat_deg >= 80\n", ro);
  EXPECT_EQ(o.code, 4) << o.err;
}

TEST(BotRunner, SleepCountsMissionSeconds) {
  FakeServer s;
  const Outcome o = run_script(s, "sleep 100\nlog at {t}\n");
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("at 110"), std::string::npos) << o.out;
}

TEST(BotRunner, StopsWhenAskedTo) {
  FakeServer s;
  RunnerOptions ro;
  int polls = 0;
  ro.stop_requested = [&] { return ++polls > 20; };
  const Outcome o = run_script(s, "wait cargo_lander1.lat_deg >= 80\n", ro);
  EXPECT_EQ(o.code, kExitInterrupted);
}
