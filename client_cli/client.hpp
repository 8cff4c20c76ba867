// A session with a DRM1 server over the line protocol: hello, requests matched to their replies
// by id, and the streamed messages (state, event, key_applied, notice) that arrive in between.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "client_cli/connection.hpp"

namespace drm1::client {

using nlohmann::json;

/// What the bot runner and the commands need from a server; tests fake it.
class MessageLink {
 public:
  virtual ~MessageLink() = default;
  /// Sends `message` with a fresh `id` and returns its reply (`ok`, `welcome`, `pong`); an
  /// `error` reply throws ServerError, no reply in time throws TimeoutError.
  virtual json request(json message) = 0;
  /// The next streamed message (one without an `id`, or one no request waits for), or nullopt
  /// when none arrived by the deadline.
  virtual std::optional<json> next_message(Clock::time_point deadline) = 0;
};

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 7777;
  std::string name = "drm1-cli";
  std::string token;    // admin token, empty for none
  std::string mission;  // empty: the server's default mission
  bool observer = false;
  std::chrono::milliseconds timeout{10000};  // connect and each reply
  TlsOptions tls;
};

class Client : public MessageLink {
 public:
  explicit Client(ClientOptions options);

  /// TCP connect only (ping and bye need no hello).
  void connect();
  /// connect() then `hello`; returns the `welcome` (also kept, see welcome()).
  json connect_and_hello();

  json request(json message) override;
  json request(json message, std::chrono::milliseconds timeout);
  std::optional<json> next_message(Clock::time_point deadline) override;

  /// Sends without an id (no reply unless it fails).
  void send(const json& message);

  /// `bye`, waiting briefly for its `ok`; never throws (the connection may be gone already).
  void bye();

  const json& welcome() const { return welcome_; }
  bool is_admin() const { return welcome_.value("role", std::string{}) == "admin"; }
  const ClientOptions& options() const { return options_; }

  /// The reason of the `disconnect` message the server sent before closing, if it sent one.
  const std::string& disconnect_reason() const { return disconnect_reason_; }

 private:
  std::optional<json> read_message(Clock::time_point deadline);

  ClientOptions options_;
  LineConnection connection_;
  std::deque<json> pending_;  // streamed messages read while a request waited for its reply
  json welcome_ = json::object();
  std::int64_t next_id_ = 1;
  std::string disconnect_reason_;
};

/// `error CODE: message`, as drm1-cli prints a server's refusal.
std::string describe_server_error(const std::string& code, const std::string& message);

}  // namespace drm1::client
