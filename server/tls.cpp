// Lines over TLS. Unlike plain TCP, an SSL stream cannot be written in part from a handler
// without blocking (a record is all or nothing), so every message goes through the session's
// writer coroutine, as WebSocket frames do.
#include "server/tls.hpp"

#include <boost/asio/ssl.hpp>

#include <stdexcept>
#include <string>

#include "protocol/wire.hpp"
#include "server/line_reading.hpp"

namespace drm1::server {
namespace {

namespace ssl = asio::ssl;
using TlsStream = ssl::stream<tcp::socket>;

class TlsLineTransport final : public Transport {
 public:
  TlsLineTransport(std::unique_ptr<TlsStream> stream, std::shared_ptr<ssl::context> context)
      : context_(std::move(context)), stream_(std::move(stream)) {
    boost::system::error_code ec;
    const auto ep = stream_->lowest_layer().remote_endpoint(ec);
    remote_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  }
  asio::any_io_executor executor() override { return stream_->get_executor(); }
  std::string remote() const override { return remote_; }
  std::string_view kind() const override { return "tls"; }

  asio::awaitable<ReadStatus> read(std::string_view& out) override {
    boost::system::error_code ec;
    const ReadStatus r = co_await read_line(*stream_, buffer_, consumed_, out, ec);
    // A peer that closes without TLS's close_notify ends its stream as well as one that sends it.
    if (ec == asio::error::eof || ec == ssl::error::stream_truncated)
      co_return ReadStatus::PeerDone;
    co_return r;
  }

  asio::awaitable<bool> discard() override { return discard_some(*stream_); }

  std::size_t write_now(const MessageQueue&, std::size_t, boost::system::error_code& ec) override {
    ec = asio::error::would_block;
    return 0;
  }

  asio::awaitable<std::size_t> write_later(const std::string& front, std::size_t offset,
                                           boost::system::error_code& ec) override {
    co_await asio::async_write(*stream_, asio::buffer(front.data() + offset, front.size() - offset),
                               asio::redirect_error(asio::use_awaitable, ec));
    co_return ec ? 0 : front.size() - offset;
  }

  asio::awaitable<void> finish_sending() override {
    // close_notify; the session's linger closes a peer that never answers it.
    boost::system::error_code ec;
    co_await stream_->async_shutdown(asio::redirect_error(asio::use_awaitable, ec));
  }

  void close() override {
    boost::system::error_code ec;
    stream_->lowest_layer().shutdown(tcp::socket::shutdown_both, ec);
    stream_->lowest_layer().close(ec);
  }

 private:
  std::shared_ptr<ssl::context> context_;  // outlives the stream made from it
  std::unique_ptr<TlsStream> stream_;
  std::string remote_;
  std::string buffer_;
  std::size_t consumed_ = 0;
};

}  // namespace

std::shared_ptr<ssl::context> make_tls_server_context(const std::filesystem::path& cert,
                                                      const std::filesystem::path& key) {
  auto context = std::make_shared<ssl::context>(ssl::context::tls_server);
  context->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                       ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                       ssl::context::single_dh_use);
  boost::system::error_code ec;
  context->use_certificate_chain_file(cert.string(), ec);
  if (ec)
    throw std::runtime_error("--tls-cert " + cert.string() +
                             ": not a readable PEM certificate chain (" + ec.message() + ")");
  context->use_private_key_file(key.string(), ssl::context::pem, ec);
  if (ec || SSL_CTX_check_private_key(context->native_handle()) != 1)
    throw std::runtime_error("--tls-key " + key.string() +
                             ": not a PEM private key of --tls-cert " + cert.string() + " (" +
                             (ec ? ec.message() : "another key's") + ")");
  return context;
}

asio::awaitable<std::unique_ptr<Transport>> accept_tls(tcp::socket socket,
                                                       std::shared_ptr<ssl::context> context,
                                                       std::chrono::milliseconds timeout) {
  boost::system::error_code ec;
  socket.set_option(tcp::no_delay(true), ec);
  auto stream = std::make_unique<TlsStream>(std::move(socket), *context);
  asio::steady_timer deadline(stream->get_executor(), timeout);
  TlsStream* raw = stream.get();
  deadline.async_wait([raw](const boost::system::error_code& e) {
    boost::system::error_code ignored;
    if (!e) raw->lowest_layer().close(ignored);
  });
  co_await stream->async_handshake(ssl::stream_base::server,
                                   asio::redirect_error(asio::use_awaitable, ec));
  deadline.cancel();
  if (ec) co_return nullptr;
  co_return std::make_unique<TlsLineTransport>(std::move(stream), std::move(context));
}

}  // namespace drm1::server
