// The HTTP port: `/ws` (the TCP protocol over WebSocket, one message per text frame),
// `GET /history` and `GET /render`; HTTPS and wss:// with the TCP port's TLS context, and HTTP
// Basic auth on /history and /render with a users file. Beast and the SSL headers stay inside
// http_gateway.cpp.
#pragma once

#include <memory>
#include <string>

#include "server/asio.hpp"
#include "server/tls.hpp"

namespace drm1::server {

class Server;

class HttpGateway {
 public:
  /// Binds `host:port` (0: any free port) and starts accepting; with `tls`, every connection
  /// is HTTPS (and a WebSocket wss://). Throws boost::system::system_error when it cannot bind.
  HttpGateway(asio::io_context& io, Server& server, const std::string& host, unsigned short port,
              std::shared_ptr<asio::ssl::context> tls = nullptr);
  ~HttpGateway();
  HttpGateway(const HttpGateway&) = delete;
  HttpGateway& operator=(const HttpGateway&) = delete;

  unsigned short port() const { return port_; }
  /// Stops accepting and closes the HTTP connections (WebSocket clients are the server's
  /// sessions and get its goodbye).
  void stop();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  unsigned short port_ = 0;
};

}  // namespace drm1::server
