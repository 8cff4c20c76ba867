// Session I/O: lines in, lines out, never blocking the io thread and never trusting the peer.
#include "server/session.hpp"

#include <algorithm>
#include <array>
#include <span>

#include "protocol/wire.hpp"
#include "server/line_reading.hpp"
#include "server/log.hpp"
#include "server/server.hpp"

namespace drm1::server {

using Clock = std::chrono::steady_clock;

std::string_view to_string(Role r) {
  switch (r) {
    case Role::Observer:
      return "observer";
    case Role::Pilot:
      return "pilot";
    case Role::Admin:
      return "admin";
  }
  return "observer";
}

namespace {

/// JSON lines over TCP: written straight from the handlers while the kernel takes them.
class LineTransport final : public Transport {
 public:
  LineTransport(tcp::socket socket, int send_buffer_bytes) : socket_(std::move(socket)) {
    boost::system::error_code ec;
    const auto ep = socket_.remote_endpoint(ec);
    remote_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
    socket_.set_option(tcp::no_delay(true), ec);
    // Writes go straight from the io thread's handlers (a reply leaves as soon as it is made);
    // a full send buffer must return at once, never block.
    socket_.non_blocking(true, ec);
    if (send_buffer_bytes > 0)
      socket_.set_option(asio::socket_base::send_buffer_size(send_buffer_bytes), ec);
  }
  asio::any_io_executor executor() override { return socket_.get_executor(); }
  std::string remote() const override { return remote_; }
  std::string_view kind() const override { return "tcp"; }

  asio::awaitable<ReadStatus> read(std::string_view& out) override {
    boost::system::error_code ec;
    const ReadStatus r = co_await read_line(socket_, buffer_, consumed_, out, ec);
    co_return ec == asio::error::eof ? ReadStatus::PeerDone : r;
  }

  asio::awaitable<bool> discard() override { return discard_some(socket_); }

  std::size_t write_now(const MessageQueue& queue, std::size_t offset,
                        boost::system::error_code& ec) override {
    constexpr std::size_t kMaxBuffers = 32;
    std::array<asio::const_buffer, kMaxBuffers> buffers;
    std::size_t count = 0;
    for (const auto& line : queue) {
      if (count == kMaxBuffers) break;
      buffers[count] = count == 0 ? asio::buffer(line->data() + offset, line->size() - offset)
                                  : asio::buffer(*line);
      ++count;
    }
    const std::size_t n = socket_.write_some(std::span(buffers.data(), count), ec);
    if (ec == asio::error::try_again) ec = asio::error::would_block;
    return n;
  }

  asio::awaitable<std::size_t> write_later(const std::string&, std::size_t,
                                           boost::system::error_code& ec) override {
    co_await socket_.async_wait(tcp::socket::wait_write,
                                asio::redirect_error(asio::use_awaitable, ec));
    co_return 0;
  }

  asio::awaitable<void> finish_sending() override {
    boost::system::error_code ec;
    socket_.shutdown(tcp::socket::shutdown_send, ec);
    co_return;
  }

  void close() override {
    boost::system::error_code ec;
    socket_.shutdown(tcp::socket::shutdown_both, ec);
    socket_.close(ec);
  }

 private:
  tcp::socket socket_;
  std::string remote_;
  std::string buffer_;
  std::size_t consumed_ = 0;
};

}  // namespace

std::unique_ptr<Transport> make_line_transport(tcp::socket socket, int send_buffer_bytes) {
  return std::make_unique<LineTransport>(std::move(socket), send_buffer_bytes);
}

Session::Session(std::unique_ptr<Transport> transport, Server& server, std::uint64_t serial,
                 SessionLimits limits)
    : transport_(std::move(transport)),
      server_(server),
      serial_(serial),
      limits_(limits),
      remote_(transport_->remote()),
      wake_(transport_->executor()),
      linger_(transport_->executor()),
      last_progress_(Clock::now()),
      tokens_(limits.burst),
      tokens_at_(Clock::now()) {
  wake_.expires_at(Clock::time_point::max());
}

void Session::start() {
  auto self = shared_from_this();
  asio::co_spawn(
      transport_->executor(), [self] { return self->reader(); }, asio::detached);
  asio::co_spawn(
      transport_->executor(), [self] { return self->writer(); }, asio::detached);
}

void Session::send(const nlohmann::json& message) {
  send_line(protocol::to_line(message));
}

void Session::mark_busy_from_now() {
  // Time with nothing to write is not time stalled: the stall clock starts when data waits.
  if (queue_.empty() && !pending_state_) last_progress_ = Clock::now();
}

void Session::send_line(std::string line) {
  send_line(std::make_shared<const std::string>(std::move(line)));
}

void Session::send_line(std::shared_ptr<const std::string> line) {
  if (!open_ || closing_) return;
  mark_busy_from_now();
  queued_bytes_ += line->size();
  queue_.push_back(std::move(line));
  if (queued_bytes_ > limits_.max_queue_bytes) {
    log(LogLevel::Warn, "client ", remote_, " (", name, "): write queue over ",
        limits_.max_queue_bytes, " bytes, disconnecting");
    close_now();
    return;
  }
  write_soon();
}

void Session::send_state(std::shared_ptr<const std::string> line) {
  if (!open_ || closing_) return;
  mark_busy_from_now();
  pending_state_ = std::move(line);
  write_soon();
}

void Session::write_soon() {
  // While blocked the writer owns the socket and the state slot keeps only the newest.
  if (blocked_) return;
  if (!flush()) wake_writer();
}

bool Session::flush() {
  while (open_) {
    if (pending_state_) {
      // Committed from here on: part of it may be written, so it can no longer be replaced.
      queued_bytes_ += pending_state_->size();
      queue_.push_back(std::move(pending_state_));
      pending_state_.reset();
    }
    if (queue_.empty()) return true;
    boost::system::error_code ec;
    const std::size_t n = transport_->write_now(queue_, front_written_, ec);
    if (ec == asio::error::would_block) return false;
    if (ec) {
      close_now();
      return true;
    }
    consume(n);
  }
  return true;
}

void Session::consume(std::size_t n) {
  bytes_sent_ += n;
  last_progress_ = Clock::now();
  while (n > 0 && !queue_.empty()) {
    const std::size_t left = queue_.front()->size() - front_written_;
    if (n < left) {
      front_written_ += n;
      break;
    }
    n -= left;
    queued_bytes_ -= queue_.front()->size();
    queue_.pop_front();
    front_written_ = 0;
  }
}

void Session::disconnect(std::string_view reason, std::string_view message) {
  if (!open_ || closing_) return;
  send({{"type", "disconnect"}, {"reason", reason}, {"message", message}});
  pending_state_.reset();
  finish();
}

void Session::drop(std::string_view reason) {
  log(LogLevel::Warn, "client ", remote_, " (", name, ") dropped: ", reason);
  close_now();
}

void Session::finish() {
  if (!open_ || closing_) return;
  closing_ = true;
  wake_writer();
  // A peer that will not read what is left must not hold the connection open.
  auto self = shared_from_this();
  linger_.expires_after(std::chrono::seconds(2));
  linger_.async_wait([self](const boost::system::error_code& ec) {
    if (!ec) self->close_now();
  });
}

bool Session::stalled(Clock::time_point now) const {
  const bool waiting = !queue_.empty() || pending_state_;
  return open_ && waiting &&
         std::chrono::duration<double>(now - last_progress_).count() > limits_.stall_timeout_s;
}

void Session::close_now() {
  if (!open_) return;
  open_ = false;
  transport_->close();
  wake_.cancel();
  linger_.cancel();
  queue_.clear();
  front_written_ = 0;
  queued_bytes_ = 0;
  pending_state_.reset();
}

void Session::wake_writer() {
  wake_.cancel_one();
}

bool Session::admit_message() {
  const auto now = Clock::now();
  tokens_ = std::min(
      limits_.burst,
      tokens_ + limits_.rate_per_s * std::chrono::duration<double>(now - tokens_at_).count());
  tokens_at_ = now;
  if (tokens_ >= 1.0) {
    tokens_ -= 1.0;
    strikes_ = std::max(0, strikes_ - 1);
    return true;
  }
  ++strikes_;
  return false;
}

asio::awaitable<void> Session::reader() {
  auto self = shared_from_this();
  while (open_ && !closing_) {
    std::string_view line;
    const ReadStatus status = co_await transport_->read(line);
    if (!open_) break;
    if (status == ReadStatus::TooLong) {
      send(protocol::error_reply(nullptr, protocol::ErrorCode::LineTooLong,
                                 "a message may hold at most 65536 bytes; closing the connection"));
      disconnect("line_too_long", "a message was longer than 65536 bytes");
      break;
    }
    if (status == ReadStatus::PeerDone) {
      // The peer has finished sending (`printf ... | nc`): answer what it sent, then close.
      peer_done_ = true;
      finish();
      break;
    }
    if (status == ReadStatus::Failed) {
      close_now();
      break;
    }
    ++messages_received_;
    if (!admit_message()) {
      if (strikes_ > limits_.flood_strikes) {
        send(protocol::error_reply(nullptr, protocol::ErrorCode::RateLimited,
                                   "flooding: closing the connection"));
        disconnect("flood", "more messages than the rate limit allows, for too long");
        break;
      }
      // One error per refused message would feed the flood; say it now and then.
      if (strikes_ == 1 || strikes_ % 50 == 0)
        send(protocol::error_reply(nullptr, protocol::ErrorCode::RateLimited,
                                   "more than " +
                                       std::to_string(static_cast<int>(limits_.rate_per_s)) +
                                       " messages a second: messages are being dropped"));
    } else if (status == ReadStatus::NotText) {
      send(protocol::error_reply(nullptr, protocol::ErrorCode::BadJson,
                                 "a binary frame holds no message: send each JSON message as one "
                                 "text frame"));
    } else if (!line.empty()) {
      server_.on_line(*this, line);
    }
  }
  server_.on_closed(*this);
  // Closing with unread input would reset the connection and lose the goodbye on its way:
  // read and drop what the peer still sends until it closes or the linger timer fires.
  while (open_ && !peer_done_)
    if (!co_await transport_->discard()) peer_done_ = true;
  if (write_done_) close_now();
}

asio::awaitable<void> Session::writer() {
  // Most lines leave from the handler that made them (write_soon); the writer takes over when
  // the kernel's buffer is full (or the transport writes only from here, as WebSocket does),
  // and closes the connection once a finish() has drained it.
  auto self = shared_from_this();
  while (open_) {
    if (queue_.empty() && !pending_state_) {
      if (closing_) {
        co_await transport_->finish_sending();
        write_done_ = true;
        if (peer_done_) close_now();
        co_return;
      }
      boost::system::error_code ec;
      co_await wake_.async_wait(asio::redirect_error(asio::use_awaitable, ec));
      continue;
    }
    if (flush()) continue;
    blocked_ = true;
    boost::system::error_code ec;
    const auto front = queue_.front();  // alive while it is written, whatever close_now clears
    const std::size_t n = co_await transport_->write_later(*front, front_written_, ec);
    blocked_ = false;
    if (ec || !open_) break;
    consume(n);
  }
  close_now();
}

}  // namespace drm1::server
