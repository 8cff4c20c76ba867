// A mission server in the test process, listening on 127.0.0.1, and blocking clients that talk
// to it over real sockets: JSON lines over TCP here, WebSocket frames in ws_client.hpp.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "server/server.hpp"

namespace drm1::test {

inline std::string source_path(const std::string& rel) {
  return std::string(DRM1_SOURCE_DIR) + "/" + rel;
}

/// Runs a Server on its own io thread; the destructor shuts it down and joins.
class TestServer {
 public:
  explicit TestServer(server::ServerOptions options,
                      const std::string& scenario = source_path("scenarios/deorbit-autopilot.scn"),
                      bool resume = false);
  ~TestServer();
  unsigned short port() const { return port_; }
  /// The HTTP port (options.http set), else 0.
  unsigned short http_port() const { return server_->http_port(); }
  server::Mission& mission();
  server::Server& server() { return *server_; }
  /// Runs `f` on the io thread and waits for it.
  void on_io(const std::function<void()>& f);

 private:
  server::asio::io_context io_;
  std::unique_ptr<server::Server> server_;
  std::thread thread_;
  unsigned short port_ = 0;
};

/// Default options for tests: loopback, any port, an admin token, no state directory.
server::ServerOptions test_options();
/// test_options() with the HTTP port open (any free port): /ws, /history, /render.
server::ServerOptions http_test_options();
inline constexpr const char* kAdminToken = "test-admin-token";

/// A blocking client of the protocol: messages out, messages in, whatever carries them.
class MessageClient {
 public:
  virtual ~MessageClient() = default;
  MessageClient() = default;
  MessageClient(const MessageClient&) = delete;
  MessageClient& operator=(const MessageClient&) = delete;

  /// Bytes as a line client writes them: each '\n'-ended piece is one message (a WebSocket
  /// client sends each piece, and a trailing one without '\n', as one text frame).
  virtual void send_raw(const std::string& bytes) = 0;
  void send(const nlohmann::json& m) { send_raw(m.dump() + "\n"); }
  /// The next message (from what was read ahead first); nullopt on timeout or close.
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// Sends `m` with a fresh id and returns the reply carrying it; other messages are kept for
  /// next()/wait_for(). Fails the test (throws) on timeout.
  nlohmann::json request(nlohmann::json m,
                         std::chrono::milliseconds timeout = std::chrono::seconds(10));
  /// The first message (kept or new) for which `pred` holds, skipping (and dropping) others.
  std::optional<nlohmann::json> wait_for(const std::function<bool(const nlohmann::json&)>& pred,
                                         std::chrono::milliseconds timeout);
  nlohmann::json hello(const std::string& name,
                       const nlohmann::json& extra = nlohmann::json::object());
  /// True once the server has closed the connection (reads EOF within the timeout).
  bool closed_by_server(std::chrono::milliseconds timeout);
  virtual void close() = 0;

 protected:
  /// One message's text; nullopt on timeout or once the connection is over (eof()).
  virtual std::optional<std::string> read_message(std::chrono::milliseconds timeout) = 0;
  virtual bool eof() const = 0;

 private:
  std::deque<nlohmann::json> kept_;
  int next_id_ = 1000;
};

/// Subscribes `c` to the state of every tick (each vessel's name and status only): the mission's
/// clock, for a test that waits on ticks rather than on the wall clock.
void subscribe_to_ticks(MessageClient& c);
/// The first `state` of tick `tick` or later; other messages before it are dropped. A state
/// already read ahead counts, so count ticks from a reply's "tick", never from an old state.
/// `c` must be subscribed with subscribe_to_ticks(). Fails the test (throws) on timeout.
nlohmann::json wait_for_tick(MessageClient& c, std::int64_t tick,
                             std::chrono::milliseconds timeout = std::chrono::seconds(10));
/// Sends `m` (a request answered with its "tick": stats, snapshot, list) once a tick until `pred`
/// holds of its reply, and returns the last reply (one `pred` does not hold of at the timeout).
/// `c` must be subscribed with subscribe_to_ticks().
nlohmann::json ask_each_tick_until(MessageClient& c, const nlohmann::json& m,
                                   const std::function<bool(const nlohmann::json&)>& pred,
                                   std::chrono::milliseconds timeout = std::chrono::seconds(10));

/// One JSON object per line over TCP.
class LineClient final : public MessageClient {
 public:
  explicit LineClient(unsigned short port, int receive_buffer_bytes = 0);
  ~LineClient() override;
  void send_raw(const std::string& bytes) override;
  void close() override;

 protected:
  std::optional<std::string> read_message(std::chrono::milliseconds timeout) override;
  bool eof() const override { return eof_ || fd_ < 0; }

 private:
  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
};

}  // namespace drm1::test
