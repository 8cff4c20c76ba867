// The drm1-server process: serve is the default command, SIGTERM saves and exits cleanly,
// SIGKILL leaves a save that --resume continues from.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "server_fixture.hpp"
#include "server_process.hpp"
#include "world/scenario/scenario_text.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The server under test, with the state directory and admin token of `dir` and `extra` flags.
ServerProcess serve(const fs::path& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {
      "--state-dir",        (dir / "state").string(),
      "--admin-token-file", (dir / "token").string(),
      "--scenario",         source_path("scenarios/deorbit-autopilot.scn"),
      "--log-level",        "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  return ServerProcess(DRM1_SERVER_BINARY, dir / "port", args);
}

fs::path fresh_dir(const std::string& name) {
  return fresh_test_dir(name, kAdminToken);
}

// Sets warp 2000 until the mission is 2500 s past where `admin` (subscribed to the ticks)
// found it; returns the mjd then.
double mjd_after_some_warp(LineClient& admin) {
  const double start = admin.request({{"type", "snapshot"}})["mjd"];
  admin.request({{"type", "warp"}, {"factor", 2000}});
  const auto far = admin.wait_for(
      [&](const json& j) {
        return j["type"] == "state" && j["mjd"].get<double>() > start + 2500.0 / 86400.0;
      },
      30s);
  if (!far) throw std::runtime_error("the mission did not get 2500 s ahead");
  return admin.request({{"type", "snapshot"}})["mjd"];
}

// An admin of the server at `port`, subscribed to its ticks.
std::unique_ptr<LineClient> admin_watching_ticks(unsigned short port) {
  auto admin = std::make_unique<LineClient>(port);
  admin->hello("root", {{"token", kAdminToken}});
  subscribe_to_ticks(*admin);
  return admin;
}

TEST(ServeProcess, SigtermSavesAndResumeContinuesFromTheSave) {
  const auto dir = fresh_dir("drm1-serve");
  double mjd_before_stop = 0;
  {
    ServerProcess server = serve(dir, {"--autosave", "0"});
    const auto port = server.port();
    ASSERT_NE(port, 0) << "the server did not start";
    mjd_before_stop = mjd_after_some_warp(*admin_watching_ticks(port));
    EXPECT_EQ(server.stop(SIGTERM, 10s), 0);
  }
  const auto save = dir / "state" / "main" / "autosave.scn";
  ASSERT_TRUE(fs::exists(save));
  std::ifstream in(save);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NO_THROW(scenario::parse_scenario(text, save.string()));

  ServerProcess resumed = serve(dir, {"--resume"});
  const auto port = resumed.port();
  ASSERT_NE(port, 0);
  LineClient c(port);
  const json w = c.hello("alice");
  EXPECT_GE(w["mjd"].get<double>(), mjd_before_stop - 1e-6);
  EXPECT_GT(w["mjd"].get<double>(),
            54613.125 + 2000.0 / 86400.0);  // well past the scenario's epoch
  EXPECT_EQ(resumed.stop(SIGINT, 10s), 0);
  fs::remove_all(dir);
}

TEST(ServeProcess, AKilledServerLeavesASaveToResumeFrom) {
  const auto dir = fresh_dir("drm1-kill");
  {
    ServerProcess server = serve(dir, {"--autosave", "0.2"});
    const auto port = server.port();
    ASSERT_NE(port, 0);
    const auto admin = admin_watching_ticks(port);
    mjd_after_some_warp(*admin);
    // An autosave well past the epoch is written (looked for once a tick) before the kill.
    const double past_epoch = 54613.125 + 1000.0 / 86400.0;
    const auto autosave = dir / "state" / "main" / "autosave.scn";
    const auto autosave_mjd = [&] {
      if (!fs::exists(autosave)) return 0.0;
      std::ifstream in(autosave);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      return scenario::parse_scenario(text, autosave.string()).mjd;
    };
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    for (std::int64_t tick = admin->request({{"type", "stats"}})["tick"];
         autosave_mjd() <= past_epoch && std::chrono::steady_clock::now() < deadline;)
      tick = wait_for_tick(*admin, tick + 1)["tick"];
    ASSERT_GT(autosave_mjd(), past_epoch) << "no autosave 1000 s past the epoch";
    EXPECT_EQ(server.stop(SIGKILL, 5s), 128 + SIGKILL);
  }
  // Saves are atomic: whatever the kill interrupted, what is there is whole.
  for (const auto& e : fs::directory_iterator(dir / "state" / "main")) {
    if (e.path().extension() != ".scn") continue;  // a temporary the kill interrupted
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(scenario::parse_scenario(text, e.path().string())) << e.path();
  }
  ServerProcess resumed = serve(dir, {"--resume"});
  const auto port = resumed.port();
  ASSERT_NE(port, 0) << "could not resume from the killed server's save";
  LineClient c(port);
  EXPECT_GT(c.hello("alice")["mjd"].get<double>(), 54613.125 + 1000.0 / 86400.0);
  fs::remove_all(dir);
}

TEST(ServeProcess, ServeIsTheDefaultCommandAndRefusesBadOptions) {
  const auto dir = fresh_dir("drm1-default");
  ServerProcess server = serve(dir, {});
  ASSERT_NE(server.port(), 0);
  LineClient c(server.port());
  EXPECT_EQ(c.request({{"type", "ping"}})["type"], "pong");
  EXPECT_EQ(server.stop(SIGTERM, 10s), 0);
  ServerProcess bad = serve(dir, {"--tick-hz", "0"});
  EXPECT_EQ(bad.stop(0, 5s), 2);  // signal 0 only waits: it exits by itself, as bad usage
  fs::remove_all(dir);
}

TEST(ServeProcess, HttpPortServesWebSocketAndHistoryAndKeepsItInTheStateDirectory) {
  const auto dir = fresh_dir("drm1-http");
  const unsigned short http = free_port();
  {
    ServerProcess server = serve(dir, {"--http-port", std::to_string(http)});
    ASSERT_NE(server.port(), 0);
    WsClient ws(http);
    EXPECT_EQ(ws.hello("browser", {{"role", "observer"}})["type"], "welcome");
    EXPECT_EQ(ws.request({{"type", "ping"}})["type"], "pong");
    const HttpReply h = http_get(http, "/history?vessel=cargo_lander1&field=alt_m&start=0&end=1e9");
    EXPECT_EQ(h.status, 200) << h.body;
    EXPECT_TRUE(json::parse(h.body).is_array());
    EXPECT_EQ(server.stop(SIGTERM, 10s), 0);
  }
  EXPECT_TRUE(fs::exists(dir / "state" / "main" / "history.sqlite"));
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--http-port", "70000"}, {"--history-retention-s", "0"}, {"--history-max-rows", "0"}}) {
    ServerProcess refused = serve(dir, bad);
    EXPECT_EQ(refused.stop(0, 5s), 2) << bad[0];
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
