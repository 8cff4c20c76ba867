// A server with a users file, over real sockets: hello needs the user's token, roles come from
// the file, claims follow the user across reconnects; the file itself: salted hashes only, and
// every mistake refused with its line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "server/users.hpp"
#include "server_fixture.hpp"
#include "server_process.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

struct UsersFile {
  std::filesystem::path path;
  std::string alice, olga, ada;  // tokens of a pilot, an observer, an admin
  UsersFile() {
    path = std::filesystem::temp_directory_path() /
           ("drm1-users-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove(path);
    alice = server::add_user(path, "alice", "pilot");
    olga = server::add_user(path, "olga", "observer");
    ada = server::add_user(path, "ada", "admin");
  }
  ~UsersFile() { std::filesystem::remove(path); }
  std::string text() const {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

server::ServerOptions options_with(const UsersFile& users) {
  auto options = test_options();
  options.users = std::make_shared<const server::UserTable>(server::UserTable::load(users.path));
  return options;
}

TEST(ServerUsers, HelloNeedsTheUsersTokenAndTheRoleComesFromTheFile) {
  UsersFile users;
  TestServer server(options_with(users));
  LineClient c(server.port());
  EXPECT_EQ(c.hello("alice")["code"], "bad_token");
  EXPECT_EQ(c.hello("alice", {{"token", users.olga}})["code"], "bad_token");  // olga's token
  EXPECT_EQ(c.hello("mallory", {{"token", users.alice}})["code"], "bad_token");
  EXPECT_EQ(c.hello("olga", {{"token", users.olga}, {"role", "pilot"}})["code"], "forbidden");
  const json w = c.hello("alice", {{"token", users.alice}});
  ASSERT_EQ(w["type"], "welcome") << w;
  EXPECT_EQ(w["role"], "pilot");

  LineClient o(server.port());
  EXPECT_EQ(o.hello("olga", {{"token", users.olga}})["role"], "observer");
  EXPECT_EQ(o.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["code"], "forbidden");
  LineClient a(server.port());
  EXPECT_EQ(a.hello("ada", {{"token", users.ada}, {"role", "observer"}})["role"], "observer");
  LineClient a2(server.port());
  EXPECT_EQ(a2.hello("ada", {{"token", users.ada}})["role"], "admin");
  // The operator's admin token still opens the server, under any name.
  LineClient op(server.port());
  EXPECT_EQ(op.hello("operator", {{"token", kAdminToken}})["role"], "admin");
}

TEST(ServerUsers, ClaimsFollowTheUserAcrossReconnects) {
  UsersFile users;
  const std::string bob = server::add_user(users.path, "bob", "pilot");
  TestServer server(options_with(users));
  LineClient watcher(server.port());
  watcher.hello("olga", {{"token", users.olga}});
  {
    LineClient a(server.port());
    ASSERT_EQ(a.hello("alice", {{"token", users.alice}})["type"], "welcome");
    ASSERT_EQ(a.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["type"], "ok");
    a.close();  // dropped without a bye: the claim is held for alice
  }
  subscribe_to_ticks(watcher);
  const json stats = ask_each_tick_until(watcher, {{"type", "stats"}},
                                         [](const json& r) { return r["clients"] == 1; });
  ASSERT_EQ(stats["clients"], 1) << "the server did not see alice go: " << stats;
  LineClient b(server.port());
  b.hello("bob", {{"token", bob}});
  EXPECT_EQ(b.request({{"type", "claim"}, {"vessel", "cargo_lander1"}})["code"], "claimed");
  // Alice comes back on a new connection, with her token and no session to resume.
  LineClient a(server.port());
  const json w = a.hello("alice", {{"token", users.alice}});
  ASSERT_EQ(w["type"], "welcome") << w;
  EXPECT_EQ(w["claims"], json::array({"cargo_lander1"}));
  EXPECT_EQ(a.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}})["type"], "ok");
  EXPECT_EQ(b.request({{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}})["code"],
            "not_owner");
}

TEST(ServerUsers, TheFileHoldsSaltedHashesAndEveryMistakeIsRefusedWithItsLine) {
  UsersFile users;
  const std::string text = users.text();
  EXPECT_EQ(text.find(users.alice), std::string::npos) << "a token was stored as it is";
  const server::UserTable table = server::UserTable::load(users.path);
  EXPECT_EQ(table.size(), 3u);
  ASSERT_NE(table.verify("alice", users.alice), nullptr);
  EXPECT_EQ(table.verify("alice", users.alice + "x"), nullptr);
  EXPECT_EQ(table.verify("olga", users.alice), nullptr);
  // Two users given the same token by chance would still have different hashes (the salt).
  EXPECT_THROW(server::add_user(users.path, "alice", "pilot"), server::UsersFileError);
  EXPECT_THROW(server::add_user(users.path, "bad name", "pilot"), server::UsersFileError);
  EXPECT_THROW(server::add_user(users.path, "carol", "captain"), server::UsersFileError);

  const auto refused = [&](const std::string& body) -> std::string {
    std::ofstream(users.path) << body;
    try {
      server::UserTable::load(users.path);
    } catch (const server::UsersFileError& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string good = text.substr(0, text.find('\n') + 1);
  EXPECT_NE(refused("# users\n" + good + "bob pilot\n").find(":3:"), std::string::npos);
  EXPECT_NE(refused(good + "bob captain " + good.substr(good.find(' ', 7) + 1)).find("role"),
            std::string::npos);
  EXPECT_NE(refused(good + good).find("twice"), std::string::npos);
  EXPECT_NE(refused("bob pilot 00 11\n").find("salt"), std::string::npos);
  EXPECT_NE(refused("# nobody\n").find("no users"), std::string::npos);
}

TEST(ServerUsers, ServeRefusesANetworkAddressWithoutAUsersFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drm1-users-serve-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = std::string(DRM1_SERVER_BINARY) + " serve --state-dir '' --scenario " +
                           source_path("scenarios/deorbit-autopilot.scn") + " --port 0";
  const ProcessRun refused = run_to_end(base + " --host 0.0.0.0");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--users-file"), std::string::npos) << refused.output;
  // user-add makes the file and prints the token once; a bad role is refused.
  const auto users = dir / "users";
  std::filesystem::remove(users);
  const ProcessRun added = run_to_end(std::string(DRM1_SERVER_BINARY) + " user-add --users-file " +
                                      users.string() + " --name alice --role pilot");
  ASSERT_EQ(added.exit_code, 0) << added.output;
  const std::string token = added.output.substr(0, added.output.find('\n'));
  EXPECT_EQ(token.size(), 32u);
  ASSERT_NE(server::UserTable::load(users).verify("alice", token), nullptr);
  // (The HTTP port follows the same rule: test_server_http_auth.cpp.)
  EXPECT_EQ(run_to_end(std::string(DRM1_SERVER_BINARY) + " user-add --users-file " +
                       users.string() + " --name bob --role captain")
                .exit_code,
            2);
  // A broken users file stops the server before it listens, naming the line.
  std::ofstream(dir / "broken") << "alice pilot\n";
  const ProcessRun broken = run_to_end(base + " --users-file " + (dir / "broken").string());
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.output.find("broken:1:"), std::string::npos) << broken.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
