// The drm1-server process: serve is the default command, SIGTERM saves and exits cleanly,
// SIGKILL leaves a save that --resume continues from.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "server_fixture.hpp"
#include "world/scenario/scenario_text.hpp"

extern char** environ;

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

class ServerProcess {
 public:
  ServerProcess(const fs::path& dir, std::vector<std::string> extra) : port_file_(dir / "port") {
    fs::remove(port_file_);
    std::vector<std::string> args = {DRM1_SERVER_BINARY, "--port", "0", "--port-file", port_file_.string(),
                                     "--state-dir", (dir / "state").string(), "--admin-token-file",
                                     (dir / "token").string(), "--scenario",
                                     source_path("scenarios/deorbit-autopilot.scn"), "--log-level", "warn"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  /// Waits for the port file; 0 when the server did not come up.
  unsigned short port() {
    for (int i = 0; i < 200 && pid_ > 0; ++i) {
      std::ifstream in(port_file_);
      int p = 0;
      if (in >> p && p > 0) return static_cast<unsigned short>(p);
      std::this_thread::sleep_for(50ms);
    }
    return 0;
  }
  /// Sends `sig` and returns the exit status (or -1 when it did not exit within `timeout`).
  int stop(int sig, std::chrono::milliseconds timeout) {
    ::kill(pid_, sig);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }

 private:
  fs::path port_file_;
  pid_t pid_ = -1;
};

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "token") << kAdminToken << "\n";
  return dir;
}

double mjd_after_some_warp(unsigned short port) {
  LineClient admin(port);
  admin.hello("root", {{"token", kAdminToken}});
  admin.request({{"type", "warp"}, {"factor", 2000}});
  std::this_thread::sleep_for(1500ms);
  return admin.request({{"type", "snapshot"}})["mjd"];
}

TEST(ServeProcess, SigtermSavesAndResumeContinuesFromTheSave) {
  const auto dir = fresh_dir("drm1-serve");
  double mjd_before_stop = 0;
  {
    ServerProcess server(dir, {"--autosave", "0"});
    const auto port = server.port();
    ASSERT_NE(port, 0) << "the server did not start";
    mjd_before_stop = mjd_after_some_warp(port);
    EXPECT_EQ(server.stop(SIGTERM, 10s), 0);
  }
  const auto save = dir / "state" / "main" / "autosave.scn";
  ASSERT_TRUE(fs::exists(save));
  std::ifstream in(save);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NO_THROW(scenario::parse_scenario(text, save.string()));

  ServerProcess resumed(dir, {"--resume"});
  const auto port = resumed.port();
  ASSERT_NE(port, 0);
  LineClient c(port);
  const json w = c.hello("alice");
  EXPECT_GE(w["mjd"].get<double>(), mjd_before_stop - 1e-6);
  EXPECT_GT(w["mjd"].get<double>(), 54613.125 + 2000.0 / 86400.0);  // well past the scenario's epoch
  EXPECT_EQ(resumed.stop(SIGINT, 10s), 0);
  fs::remove_all(dir);
}

TEST(ServeProcess, AKilledServerLeavesASaveToResumeFrom) {
  const auto dir = fresh_dir("drm1-kill");
  {
    ServerProcess server(dir, {"--autosave", "0.2"});
    const auto port = server.port();
    ASSERT_NE(port, 0);
    mjd_after_some_warp(port);
    EXPECT_EQ(server.stop(SIGKILL, 5s), 128 + SIGKILL);
  }
  // Saves are atomic: whatever the kill interrupted, what is there is whole.
  for (const auto& e : fs::directory_iterator(dir / "state" / "main")) {
    if (e.path().extension() != ".scn") continue;  // a temporary the kill interrupted
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NO_THROW(scenario::parse_scenario(text, e.path().string())) << e.path();
  }
  ServerProcess resumed(dir, {"--resume"});
  const auto port = resumed.port();
  ASSERT_NE(port, 0) << "could not resume from the killed server's save";
  LineClient c(port);
  EXPECT_GT(c.hello("alice")["mjd"].get<double>(), 54613.125 + 1000.0 / 86400.0);
  fs::remove_all(dir);
}

TEST(ServeProcess, ServeIsTheDefaultCommandAndRefusesBadOptions) {
  const auto dir = fresh_dir("drm1-default");
  ServerProcess server(dir, {});
  ASSERT_NE(server.port(), 0);
  LineClient c(server.port());
  EXPECT_EQ(c.request({{"type", "ping"}})["type"], "pong");
  EXPECT_EQ(server.stop(SIGTERM, 10s), 0);
  ServerProcess bad(dir, {"--tick-hz", "0"});
  EXPECT_EQ(bad.stop(0, 5s), 2);  // signal 0 only waits: it exits by itself, as bad usage
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
