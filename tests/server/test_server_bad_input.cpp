// Everything a client may get wrong gets its own error code, and none of it changes the mission
// or takes the server down.
#include <gtest/gtest.h>

#include "server_fixture.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

struct BadLine {
  std::string line;
  std::string code;
};

// What a vessel command could change, as the protocol shows it.
json vessel_view(LineClient& c) {
  json snap = c.request({{"type", "snapshot"}});
  json list = c.request({{"type", "list"}});
  return {{"vessels", snap["vessels"]}, {"t", snap["t"]}, {"owners", list["vessels"]}};
}

TEST(ServerBadInput, EveryMistakeHasItsCodeAndLeavesTheMissionUntouched) {
  TestServer server(test_options());
  LineClient admin(server.port());
  admin.hello("root", {{"token", kAdminToken}});
  ASSERT_EQ(admin.request({{"type", "pause"}})["type"], "ok");
  std::this_thread::sleep_for(100ms);  // the pause applies at the next tick
  const json before = vessel_view(admin);

  LineClient c(server.port());
  c.hello("mallory");
  const std::vector<BadLine> cases = {
      {"this is not json", "bad_json"},
      {"{\"type\": \"ping\"", "bad_json"},
      {"[1, 2, 3]", "not_object"},
      {"\"hello\"", "not_object"},
      {"{}", "missing_field"},
      {"{\"type\": 7}", "bad_type"},
      {"{\"type\": \"teleport\"}", "unknown_type"},
      {"{\"type\": \"key\", \"key\": \"q\"}", "missing_field"},
      {"{\"type\": \"key\", \"vessel\": 12, \"key\": \"q\"}", "bad_type"},
      {"{\"type\": \"key\", \"vessel\": \"ghost\", \"key\": \"q\"}", "unknown_vessel"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"F13\"}", "unknown_key"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"z\", \"ctrl\": true}", "unknown_key"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"q\", \"shift\": \"yes\"}", "bad_type"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"q\"}", "not_owner"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": 1e999}", "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": 2.5}", "bad_value"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": NaN}", "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"rcs_rot\": [-Infinity, 0, 0]}", "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": \"full\"}", "bad_type"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"rcs_rot\": [1, 0]}", "bad_type"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"nav\": \"sideways\"}", "bad_value"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\"}", "missing_field"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"hover\": -1e-300}", "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"*\"], \"rate\": -1}", "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"*\"], \"rate\": 5, \"fields\": [\"soul\"]}", "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"ghost\"], \"rate\": 5}", "unknown_vessel"},
      {"{\"type\": \"subscribe\", \"vessels\": \"*\", \"rate\": 5}", "bad_type"},
      {"{\"type\": \"hud\", \"vessel\": \"\"}", "bad_value"},
      {"{\"type\": \"ping\", \"id\": {\"a\": 1}}", "bad_type"},
      {"{\"type\": \"save\", \"name\": \"x\"}", "forbidden"},
      {"{\"type\": \"warp\", \"factor\": 100}", "forbidden"},
      {"{\"type\": \"hello\", \"protocol\": 1, \"name\": \"again\"}", "already_welcomed"},
      {std::string("{\"type\": \"ping\", \"id\": \"\xff\xfe\"}"), "bad_json"},  // not UTF-8
      {std::string("\x00\x01\x02\x7f\x80garbage", 13), "bad_json"},
  };
  for (const auto& bad : cases) {
    c.send_raw(bad.line + "\n");
    const auto reply = c.wait_for([](const json& j) { return j.value("type", "") == "error"; }, 3s);
    ASSERT_TRUE(reply) << "no error for: " << bad.line;
    EXPECT_EQ((*reply)["code"], bad.code) << bad.line << " -> " << *reply;
    EXPECT_FALSE((*reply)["message"].get<std::string>().empty());
  }
  // Admin-only mistakes, with the rights to try them.
  const std::vector<std::pair<json, std::string>> admin_cases = {
      {{{"type", "save"}, {"name", "../../etc/passwd"}}, "bad_name"},
      {{{"type", "load"}, {"name", "nosuch"}}, "not_found"},
      {{{"type", "open"}, {"mission", "m2"}, {"scenario", "../x"}}, "bad_name"},
      {{{"type", "warp"}, {"factor", 1e9}}, "bad_value"},
      {{{"type", "warp"}, {"factor", 0}}, "bad_value"},
  };
  for (const auto& [msg, code] : admin_cases) EXPECT_EQ(admin.request(msg)["code"], code) << msg;

  // The connection is still good, and nothing moved.
  EXPECT_EQ(c.request({{"type", "ping"}})["type"], "pong");
  EXPECT_EQ(vessel_view(admin), before);
}

TEST(ServerBadInput, AnOversizedLineGetsItsErrorAndTheConnectionCloses) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("mallory");
  c.send_raw(std::string(70000, 'x'));  // no newline: the server must not wait for one
  const auto err = c.wait_for([](const json& j) { return j.value("type", "") == "error"; }, 3s);
  ASSERT_TRUE(err);
  EXPECT_EQ((*err)["code"], "line_too_long");
  EXPECT_TRUE(c.closed_by_server(4s));
  LineClient other(server.port());
  EXPECT_EQ(other.hello("alice")["type"], "welcome");
}

TEST(ServerBadInput, AFloodIsLimitedThenDisconnected) {
  auto options = test_options();
  options.limits.rate_per_s = 50;
  options.limits.burst = 100;
  options.limits.flood_strikes = 100;
  TestServer server(options);
  LineClient c(server.port());
  c.hello("flooder");
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += "{\"type\":\"ping\"}\n";
  try {
    c.send_raw(burst);
  } catch (const std::exception&) {
    // The server may close before every byte is sent.
  }
  bool limited = false, disconnected = false;
  while (auto m = c.next(3s)) {
    if ((*m)["type"] == "error" && (*m)["code"] == "rate_limited") limited = true;
    if ((*m)["type"] == "disconnect" && (*m)["reason"] == "flood") disconnected = true;
  }
  EXPECT_TRUE(limited);
  EXPECT_TRUE(disconnected);
  LineClient other(server.port());
  EXPECT_EQ(other.hello("alice")["type"], "welcome");
}

TEST(ServerBadInput, ClientsThatVanishMidLineLeaveNoTrace) {
  TestServer server(test_options());
  for (int i = 0; i < 20; ++i) {
    LineClient c(server.port());
    c.send_raw("{\"type\":\"hello\",\"protocol\":1,\"na");
  }
  std::this_thread::sleep_for(300ms);  // let the server see them go
  LineClient ok(server.port());
  EXPECT_EQ(ok.hello("alice")["type"], "welcome");
  EXPECT_EQ(ok.request({{"type", "stats"}})["clients"], 1);
}

TEST(ServerBadInput, TheServerRefusesClientsBeyondItsLimit) {
  auto options = test_options();
  options.max_clients = 2;
  TestServer server(options);
  LineClient a(server.port()), b(server.port());
  a.hello("a");
  b.hello("b");
  LineClient c(server.port());
  const auto m = c.next(3s);
  ASSERT_TRUE(m);
  EXPECT_EQ((*m)["code"], "server_full");
}

}  // namespace
}  // namespace drm1::test
