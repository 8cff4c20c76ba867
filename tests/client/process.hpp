// Child processes for the integration tests: drm1-server in the background (killed when the
// test ends, however it ends) and drm1-cli runs with their output, exit code and a time limit.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace drm1::client::testing {

struct ProcessResult {
  int exit_code = -1;  // -1 when killed (by a signal or the time limit)
  bool timed_out = false;
  std::string output;  // stdout and stderr together
};

/// Runs argv[0] with argv, stdin from `input` (a pipe that is then closed), until it exits or
/// `limit` passes (then SIGKILL).
ProcessResult run_process(const std::vector<std::string>& argv, std::chrono::milliseconds limit,
                          const std::string& input = "");

/// A free TCP port on 127.0.0.1 (bound and released; good enough for a test).
int free_port();

/// A drm1-server serve child on 127.0.0.1. Its output goes to a log file, shown on failure.
class ServerProcess {
 public:
  ServerProcess() = default;
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  /// Starts the server and waits (up to 20 s) until it accepts connections. False, with
  /// why() saying so, when it exits first or never listens.
  bool start(const std::vector<std::string>& extra_args);
  void stop();

  int port() const { return port_; }
  const std::string& why() const { return why_; }
  std::string log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string log_path_;
  std::string why_;
};

}  // namespace drm1::client::testing
