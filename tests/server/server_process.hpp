// A drm1-server child process on a free loopback port, for the process tests and the load
// driver: spawned with its arguments, found through its port file, stopped by a signal, killed
// if still running when it goes out of scope.
#pragma once

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace drm1::test {

/// What a command that ran to its end said (stdout and stderr together) and its exit code.
struct ProcessRun {
  int exit_code = -1;
  std::string output;
};

/// A loopback port nothing listens on now (the kernel's pick, released again: a
/// port for an option that takes no 0, such as `--http-port`).
inline unsigned short free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

/// Runs the shell command line `command` to its end.
inline ProcessRun run_to_end(const std::string& command) {
  ProcessRun r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// An empty folder of the temporary directory for one test (by name and process id), holding
/// the file `token` with `admin_token` for --admin-token-file.
inline std::filesystem::path fresh_test_dir(const std::string& name,
                                            const std::string& admin_token) {
  const auto dir =
      std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "token") << admin_token << "\n";
  return dir;
}

class ServerProcess {
 public:
  /// Runs `binary` with `args` and `--port 0 --port-file PORT_FILE` added in front; its stdout
  /// and stderr go to `output` when one is given.
  ServerProcess(const std::string& binary, const std::filesystem::path& port_file,
                std::vector<std::string> args, const std::filesystem::path& output = {})
      : port_file_(port_file) {
    std::filesystem::remove(port_file_);
    args.insert(args.begin(), {binary, "--port", "0", "--port-file", port_file_.string()});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!output.empty()) {
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    }
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  /// Waits up to 10 s for the port file; 0 when the server did not come up.
  unsigned short port() {
    for (int i = 0; i < 200 && pid_ > 0 && port_ == 0; ++i) {
      std::ifstream in(port_file_);
      int p = 0;
      if (in >> p && p > 0)
        port_ = static_cast<unsigned short>(p);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return port_;
  }

  /// Sends `sig` and returns the exit status, 128 + the signal when one ended it, or -1 when
  /// it did not exit within `timeout`.
  int stop(int sig, std::chrono::milliseconds timeout) {
    ::kill(pid_, sig);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

  /// User plus system CPU time so far, seconds (from /proc).
  double cpu_s() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
    std::string line;
    std::getline(in, line);
    std::istringstream s(line.substr(line.rfind(')') + 2));
    std::string field;
    double ut = 0, st = 0;
    for (int i = 3; i <= 15 && s >> field; ++i) {
      if (i == 14) ut = std::stod(field);
      if (i == 15) st = std::stod(field);
    }
    return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }

  /// Resident memory, MiB (from /proc).
  double rss_mib() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string key;
    while (in >> key) {
      if (key == "VmRSS:") {
        double kb = 0;
        in >> kb;
        return kb / 1024.0;
      }
      in.ignore(1 << 20, '\n');
    }
    return 0;
  }

 private:
  std::filesystem::path port_file_;
  pid_t pid_ = -1;
  unsigned short port_ = 0;
};

}  // namespace drm1::test
