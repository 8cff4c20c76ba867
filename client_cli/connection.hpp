// One TCP connection to a DRM1 server, read and written as lines with deadlines (blocking calls
// that never wait past the time they are given).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace drm1::client {

using Clock = std::chrono::steady_clock;

/// TLS to the server (drm1-cli --tls [--ca FILE]): the server's certificate must be signed by
/// `ca_file` (PEM), or by the system's authorities when it is empty, and name the host.
struct TlsOptions {
  bool enabled = false;
  std::string ca_file;
};

class LineConnection {
 public:
  /// Longest line accepted from the server: `render` replies carry whole PNGs, far past the
  /// 64 KiB limit on what clients send.
  static constexpr std::size_t kMaxLine = 64u << 20;

  LineConnection();
  ~LineConnection();
  LineConnection(const LineConnection&) = delete;
  LineConnection& operator=(const LineConnection&) = delete;

  /// Throws ConnectionError (refused, unreachable, bad host, a TLS handshake that failed:
  /// a server without TLS, a certificate not trusted or not for `host`) or TimeoutError.
  void connect(const std::string& host, std::uint16_t port, Clock::duration timeout,
               const TlsOptions& tls = {});

  /// Writes `line` and a newline. Throws ConnectionError or TimeoutError.
  void write_line(std::string_view line, Clock::duration timeout);

  /// The next line without its newline (and without a `\r` before it), or nullopt when the
  /// deadline passed first. Throws ConnectionError when the server closed the connection.
  std::optional<std::string> read_line(Clock::time_point deadline);

  /// A complete line is already buffered (read_line would not block).
  bool has_buffered_line() const;

  void close();
  bool is_open() const;

 private:
  void handshake(const std::string& host, std::uint16_t port, const TlsOptions& tls,
                 Clock::time_point deadline);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drm1::client
