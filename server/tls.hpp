// TLS on the protocol's TCP port (serve --tls-cert/--tls-key): Asio's SSL stream over OpenSSL.
// The SSL headers stay in tls.cpp; the server holds the context through this forward declaration.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>

#include "server/asio.hpp"
#include "server/transport.hpp"

namespace boost::asio::ssl {
class context;
}

namespace drm1::server {

/// A server context from a PEM certificate chain and its private key (TLS 1.2 or later).
/// Throws std::runtime_error naming the file that cannot be used and why.
std::shared_ptr<asio::ssl::context> make_tls_server_context(const std::filesystem::path& cert,
                                                            const std::filesystem::path& key);

/// The server's side of the handshake, given at most `timeout`; then lines over TLS, as
/// make_line_transport gives them over TCP. Null when the handshake fails or times out (a
/// plain-TCP client, a scanner, a client that does not trust the certificate).
asio::awaitable<std::unique_ptr<Transport>> accept_tls(tcp::socket socket,
                                                       std::shared_ptr<asio::ssl::context> context,
                                                       std::chrono::milliseconds timeout);

}  // namespace drm1::server
