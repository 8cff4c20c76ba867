// LineConnection over Boost.Asio: asynchronous operations run for a bounded time on a private
// io_context, so a silent server can never hang the client.
#include <utility>  // Boost 1.74's Asio needs it before its headers

#include "client_cli/connection.hpp"

#include <array>
#include <optional>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/write.hpp>

#include "client_cli/errors.hpp"

namespace drm1::client {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace ssl = asio::ssl;

struct LineConnection::Impl {
  asio::io_context io;
  tcp::socket socket{io};
  std::optional<ssl::context> tls_context;
  std::optional<ssl::stream<tcp::socket&>> tls;  // over `socket` once the handshake is done

  template <class Buffers, class Handler>
  void async_write_all(const Buffers& buffers, Handler&& handler) {
    if (tls)
      asio::async_write(*tls, buffers, std::forward<Handler>(handler));
    else
      asio::async_write(socket, buffers, std::forward<Handler>(handler));
  }
  template <class Buffers, class Handler>
  void async_read_some(const Buffers& buffers, Handler&& handler) {
    if (tls)
      tls->async_read_some(buffers, std::forward<Handler>(handler));
    else
      socket.async_read_some(buffers, std::forward<Handler>(handler));
  }
  std::string buffer;       // bytes read but not yet returned as lines
  std::size_t scanned = 0;  // buffer[0, scanned) holds no newline
  bool eof = false;

  // Runs the io_context until the pending operation completes or the deadline passes; in the
  // latter case cancels it and lets its handler run, so nothing outlives this call.
  // Returns true when the operation completed.
  bool run_until(const bool& done, Clock::time_point deadline) {
    io.restart();
    while (!done) {
      const auto now = Clock::now();
      if (now >= deadline) break;
      io.run_one_for(deadline - now);
    }
    if (done) return true;
    boost::system::error_code ignored;
    socket.cancel(ignored);
    io.restart();
    while (!done) io.run_one();
    return false;
  }
};

LineConnection::LineConnection() : impl_(std::make_unique<Impl>()) {}
LineConnection::~LineConnection() {
  close();
}

void LineConnection::connect(const std::string& host, std::uint16_t port, Clock::duration timeout,
                             const TlsOptions& tls) {
  const auto deadline = Clock::now() + timeout;
  boost::system::error_code ec;
  tcp::resolver resolver(impl_->io);
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (ec) throw ConnectionError("cannot resolve host '" + host + "': " + ec.message());
  bool done = false;
  boost::system::error_code result;
  asio::async_connect(impl_->socket, endpoints,
                      [&](const boost::system::error_code& e, const tcp::endpoint&) {
                        result = e;
                        done = true;
                      });
  if (!impl_->run_until(done, deadline)) {
    close();
    throw TimeoutError("no answer from " + host + ":" + std::to_string(port) +
                       " (connect timed out)");
  }
  if (result) {
    close();
    if (result == asio::error::connection_refused)
      throw ConnectionError("cannot connect to " + host + ":" + std::to_string(port) +
                            ": connection refused (is drm1-server serve running there?)");
    throw ConnectionError("cannot connect to " + host + ":" + std::to_string(port) + ": " +
                          result.message());
  }
  impl_->socket.set_option(tcp::no_delay(true), ec);
  impl_->tls.reset();
  if (tls.enabled) handshake(host, port, tls, deadline);
  impl_->buffer.clear();
  impl_->scanned = 0;
  impl_->eof = false;
}

void LineConnection::handshake(const std::string& host, std::uint16_t port, const TlsOptions& tls,
                               Clock::time_point deadline) {
  const std::string where = host + ":" + std::to_string(port);
  auto& context = impl_->tls_context.emplace(ssl::context::tls_client);
  context.set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                      ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1);
  boost::system::error_code ec;
  if (tls.ca_file.empty())
    context.set_default_verify_paths(ec);
  else
    context.load_verify_file(tls.ca_file, ec);
  if (ec) {
    close();
    throw ConnectionError("--ca " + tls.ca_file + ": not a readable PEM certificate (" +
                          ec.message() + ")");
  }
  context.set_verify_mode(ssl::verify_peer);
  auto& stream = impl_->tls.emplace(impl_->socket, context);
  stream.set_verify_callback(ssl::host_name_verification(host));
  SSL_set_tlsext_host_name(stream.native_handle(), host.c_str());
  bool done = false;
  boost::system::error_code result;
  stream.async_handshake(ssl::stream_base::client, [&](const boost::system::error_code& e) {
    result = e;
    done = true;
  });
  if (!impl_->run_until(done, deadline)) {
    close();
    throw TimeoutError("no TLS handshake from " + where + " (is it serving TLS?)");
  }
  if (result) {
    close();
    throw ConnectionError("TLS handshake with " + where + " failed: " + result.message() +
                          " (a server without --tls-cert, or a certificate not signed by the CA "
                          "given or not for '" +
                          host + "')");
  }
}

void LineConnection::write_line(std::string_view line, Clock::duration timeout) {
  if (!is_open()) throw ConnectionError("not connected");
  std::string data(line);
  data += '\n';
  bool done = false;
  boost::system::error_code result;
  impl_->async_write_all(asio::buffer(data), [&](const boost::system::error_code& e, std::size_t) {
    result = e;
    done = true;
  });
  if (!impl_->run_until(done, Clock::now() + timeout))
    throw TimeoutError("the server did not take our message in time");
  if (result) throw ConnectionError("connection lost while sending: " + result.message());
}

bool LineConnection::has_buffered_line() const {
  return impl_->buffer.find('\n', impl_->scanned) != std::string::npos;
}

std::optional<std::string> LineConnection::read_line(Clock::time_point deadline) {
  auto& b = impl_->buffer;
  for (;;) {
    const auto nl = b.find('\n', impl_->scanned);
    if (nl != std::string::npos) {
      std::string line = b.substr(0, nl);
      b.erase(0, nl + 1);
      impl_->scanned = 0;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    impl_->scanned = b.size();
    if (impl_->eof || !is_open()) throw ConnectionError("the server closed the connection");
    if (b.size() > kMaxLine) throw ConnectionError("the server sent a line longer than 64 MiB");
    std::array<char, 65536> chunk;
    bool done = false;
    boost::system::error_code result;
    std::size_t got = 0;
    impl_->async_read_some(asio::buffer(chunk),
                           [&](const boost::system::error_code& e, std::size_t n) {
                             result = e;
                             got = n;
                             done = true;
                           });
    const bool completed = impl_->run_until(done, deadline);
    // A read cancelled at the deadline may still have delivered bytes.
    b.append(chunk.data(), got);
    if (!completed && got == 0) return std::nullopt;
    if (result == asio::error::eof || result == ssl::error::stream_truncated) {
      impl_->eof = true;
    } else if (result && result != asio::error::operation_aborted) {
      throw ConnectionError("connection lost: " + result.message());
    }
  }
}

void LineConnection::close() {
  if (!impl_ || !impl_->socket.is_open()) return;
  boost::system::error_code ignored;
  impl_->socket.shutdown(tcp::socket::shutdown_both, ignored);
  impl_->socket.close(ignored);
  impl_->tls.reset();
}

bool LineConnection::is_open() const {
  return impl_->socket.is_open();
}

}  // namespace drm1::client
