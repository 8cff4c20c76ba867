// Everything a client may get wrong gets its own error code, and none of it changes the mission
// or takes the server down: over TCP lines and over WebSocket frames alike.
#include <gtest/gtest.h>

#include "server_fixture.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

struct BadLine {
  std::string line;
  std::string code;
};

/// Both transports of the protocol: the test runs once over each.
class ServerBadInput : public ::testing::TestWithParam<std::string> {
 protected:
  static server::ServerOptions options() { return http_test_options(); }
  std::unique_ptr<MessageClient> connect(const TestServer& server) {
    if (GetParam() == "ws") return std::make_unique<WsClient>(server.http_port());
    return std::make_unique<LineClient>(server.port());
  }
};

// What a vessel command could change, as the protocol shows it.
json vessel_view(MessageClient& c) {
  json snap = c.request({{"type", "snapshot"}});
  json list = c.request({{"type", "list"}});
  return {{"vessels", snap["vessels"]}, {"t", snap["t"]}, {"owners", list["vessels"]}};
}

TEST_P(ServerBadInput, EveryMistakeHasItsCodeAndLeavesTheMissionUntouched) {
  TestServer server(options());
  LineClient admin(server.port());
  admin.hello("root", {{"token", kAdminToken}});
  subscribe_to_ticks(admin);
  const json paused = admin.request({{"type", "pause"}});
  ASSERT_EQ(paused["type"], "ok") << paused;
  wait_for_tick(admin, paused["tick"]);  // the pause applies at the tick its `ok` names
  const json before = vessel_view(admin);

  auto client = connect(server);
  MessageClient& c = *client;
  c.hello("mallory");
  std::vector<BadLine> cases = {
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
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"z\", \"ctrl\": true}",
       "unknown_key"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"q\", \"shift\": \"yes\"}",
       "bad_type"},
      {"{\"type\": \"key\", \"vessel\": \"cargo_lander1\", \"key\": \"q\"}", "not_owner"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": 1e999}", "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": 2.5}", "bad_value"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": NaN}", "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"rcs_rot\": [-Infinity, 0, 0]}",
       "bad_number"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"main\": \"full\"}", "bad_type"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"rcs_rot\": [1, 0]}", "bad_type"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"nav\": \"sideways\"}",
       "bad_value"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\"}", "missing_field"},
      {"{\"type\": \"control\", \"vessel\": \"cargo_lander1\", \"hover\": -1e-300}", "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"*\"], \"rate\": -1}", "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"*\"], \"rate\": 5, \"fields\": [\"soul\"]}",
       "bad_value"},
      {"{\"type\": \"subscribe\", \"vessels\": [\"ghost\"], \"rate\": 5}", "unknown_vessel"},
      {"{\"type\": \"subscribe\", \"vessels\": \"*\", \"rate\": 5}", "bad_type"},
      {"{\"type\": \"hud\", \"vessel\": \"\"}", "bad_value"},
      {"{\"type\": \"ping\", \"id\": {\"a\": 1}}", "bad_type"},
      {"{\"type\": \"save\", \"name\": \"x\"}", "forbidden"},
      {"{\"type\": \"warp\", \"factor\": 100}", "forbidden"},
      {"{\"type\": \"hello\", \"protocol\": 1, \"name\": \"again\"}", "already_welcomed"},
      {"{\"type\": \"history\", \"vessel\": \"cargo_lander1\", \"field\": \"alt_m\"}",
       "missing_field"},
      {"{\"type\": \"history\", \"vessel\": \"cargo_lander1\", \"field\": \"soul\", \"start\": 0, "
       "\"end\": 1}",
       "bad_value"},
      {"{\"type\": \"history\", \"vessel\": \"cargo_lander1\", \"field\": \"alt_m\", \"start\": 5, "
       "\"end\": 1}",
       "bad_value"},
      {"{\"type\": \"history\", \"vessel\": \"cargo_lander1\", \"field\": \"alt_m\", \"start\": "
       "\"0\", "
       "\"end\": 1}",
       "bad_type"},
      {"{\"type\": \"history\", \"vessel\": \"ghost\", \"field\": \"alt_m\", \"start\": 0, "
       "\"end\": 1}",
       "unknown_vessel"},
  };
  // Not UTF-8: a line's error over TCP. A WebSocket text frame must be UTF-8 (RFC 6455 8.1), so
  // there it is the WebSocket's own failure, tried below on a connection of its own.
  const std::vector<BadLine> not_utf8 = {
      {std::string("{\"type\": \"ping\", \"id\": \"\xff\xfe\"}"), "bad_json"},
      {std::string("\x00\x01\x02\x7f\x80garbage", 13), "bad_json"},
  };
  if (GetParam() == "tcp") cases.insert(cases.end(), not_utf8.begin(), not_utf8.end());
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
  if (GetParam() == "ws") {
    // A binary frame is not a message; the connection carries on.
    auto& ws = dynamic_cast<WsClient&>(c);
    ws.send_binary("{\"type\": \"ping\"}");
    const auto err = c.wait_for([](const json& j) { return j.value("type", "") == "error"; }, 3s);
    ASSERT_TRUE(err);
    EXPECT_EQ((*err)["code"], "bad_json");
    EXPECT_EQ(c.request({{"type", "ping"}})["type"], "pong");
    for (const auto& bad : not_utf8) {
      WsClient broken(server.http_port());
      broken.hello("mallory2");
      broken.send_frame(bad.line);
      EXPECT_TRUE(broken.closed_by_server(4s));
      EXPECT_EQ(broken.close_code(), 1007) << "invalid frame payload data";
    }
  }
  EXPECT_EQ(vessel_view(admin), before);
}

TEST_P(ServerBadInput, AnOversizedLineGetsItsErrorAndTheConnectionCloses) {
  TestServer server(options());
  auto client = connect(server);
  MessageClient& c = *client;
  c.hello("mallory");
  c.send_raw(std::string(70000, 'x'));  // no newline: the server must not wait for one
  const auto err = c.wait_for([](const json& j) { return j.value("type", "") == "error"; }, 3s);
  ASSERT_TRUE(err);
  EXPECT_EQ((*err)["code"], "line_too_long");
  EXPECT_TRUE(c.closed_by_server(4s));
  auto other = connect(server);
  EXPECT_EQ(other->hello("alice")["type"], "welcome");
}

TEST_P(ServerBadInput, AFloodIsLimitedThenDisconnected) {
  auto o = options();
  o.limits.rate_per_s = 50;
  o.limits.burst = 100;
  o.limits.flood_strikes = 100;
  TestServer server(o);
  auto client = connect(server);
  MessageClient& c = *client;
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
  auto other = connect(server);
  EXPECT_EQ(other->hello("alice")["type"], "welcome");
}

TEST_P(ServerBadInput, ClientsThatVanishMidLineLeaveNoTrace) {
  TestServer server(options());
  for (int i = 0; i < 20; ++i) {
    auto c = connect(server);
    c->send_raw("{\"type\":\"hello\",\"protocol\":1,\"na");
  }
  auto ok = connect(server);
  EXPECT_EQ(ok->hello("alice")["type"], "welcome");
  // Once the server has seen them go, alice is its only client.
  subscribe_to_ticks(*ok);
  EXPECT_EQ(ask_each_tick_until(*ok, {{"type", "stats"}},
                                [](const json& r) { return r["clients"] == 1; })["clients"],
            1);
}

TEST_P(ServerBadInput, TheServerRefusesClientsBeyondItsLimit) {
  auto o = options();
  o.max_clients = 2;
  TestServer server(o);
  auto a = connect(server), b = connect(server);
  a->hello("a");
  b->hello("b");
  if (GetParam() == "ws") {
    // Refused at the upgrade, with the protocol's error as the body.
    const std::string reply = http_raw(
        server.http_port(),
        "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    EXPECT_EQ(reply.rfind("HTTP/1.1 503", 0), 0u) << reply;
    EXPECT_NE(reply.find("\"server_full\""), std::string::npos) << reply;
    return;
  }
  LineClient c(server.port());
  const auto m = c.next(3s);
  ASSERT_TRUE(m);
  EXPECT_EQ((*m)["code"], "server_full");
}

INSTANTIATE_TEST_SUITE_P(Transports, ServerBadInput, ::testing::Values("tcp", "ws"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace drm1::test
