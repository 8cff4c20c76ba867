// Blocking test clients of the HTTP port: a WebSocket client of `/ws` that speaks the protocol
// as LineClient does over TCP, and one-shot HTTP GETs. Beast stays in ws_client.cpp.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server_fixture.hpp"

namespace drm1::test {

class WsClient final : public MessageClient {
 public:
  /// Connects to 127.0.0.1:`port` and upgrades `path`; throws if the handshake is refused.
  explicit WsClient(unsigned short port, const std::string& path = "/ws");
  ~WsClient() override;
  void send_raw(const std::string& bytes) override;
  /// One binary frame.
  void send_binary(const std::string& bytes);
  /// One text frame holding exactly `text` (no splitting at newlines).
  void send_frame(const std::string& text);
  void close() override;
  /// The close code the server sent, once the connection is over (0: none seen).
  int close_code() const;

 protected:
  std::optional<std::string> read_message(std::chrono::milliseconds timeout) override;
  bool eof() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
};
/// GET http://127.0.0.1:`port``target`, waiting at most `timeout` for the whole reply; `headers`
/// go with the request (an Authorization, say).
HttpReply http_get(unsigned short port, const std::string& target,
                   std::chrono::milliseconds timeout = std::chrono::seconds(30),
                   const std::map<std::string, std::string>& headers = {});
/// A GET that must be refused: `status`, and the protocol's error object with `code` and a
/// message as the body (gtest expectations).
struct HttpRefusal {
  std::string target;
  int status;
  std::string code;
};
void expect_http_refusals(unsigned short port, const std::vector<HttpRefusal>& cases);
/// The raw bytes of a request, and every byte the server answers until it closes or times out.
std::string http_raw(unsigned short port, const std::string& bytes,
                     std::chrono::milliseconds timeout = std::chrono::seconds(5));

}  // namespace drm1::test
