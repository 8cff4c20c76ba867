// Session I/O: lines in, lines out, never blocking the io thread and never trusting the peer.
#include "server/session.hpp"

#include <algorithm>
#include <array>
#include <span>

#include "protocol/wire.hpp"
#include "server/log.hpp"
#include "server/server.hpp"

namespace drm1::server {

using Clock = std::chrono::steady_clock;

std::string_view to_string(Role r) {
  switch (r) {
    case Role::Observer: return "observer";
    case Role::Pilot: return "pilot";
    case Role::Admin: return "admin";
  }
  return "observer";
}

Session::Session(tcp::socket socket, Server& server, std::uint64_t serial, SessionLimits limits)
    : socket_(std::move(socket)),
      server_(server),
      serial_(serial),
      limits_(limits),
      wake_(socket_.get_executor()),
      linger_(socket_.get_executor()),
      last_progress_(Clock::now()),
      tokens_(limits.burst),
      tokens_at_(Clock::now()) {
  boost::system::error_code ec;
  const auto ep = socket_.remote_endpoint(ec);
  remote_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  socket_.set_option(tcp::no_delay(true), ec);
  // Writes go straight from the io thread's handlers (a reply leaves as soon as it is made);
  // a full send buffer must return at once, never block.
  socket_.non_blocking(true, ec);
  if (limits_.send_buffer_bytes > 0) socket_.set_option(asio::socket_base::send_buffer_size(limits_.send_buffer_bytes), ec);
  wake_.expires_at(Clock::time_point::max());
}

void Session::start() {
  auto self = shared_from_this();
  asio::co_spawn(socket_.get_executor(), [self] { return self->reader(); }, asio::detached);
  asio::co_spawn(socket_.get_executor(), [self] { return self->writer(); }, asio::detached);
}

void Session::send(const nlohmann::json& message) { send_line(protocol::to_line(message)); }

void Session::mark_busy_from_now() {
  // Time with nothing to write is not time stalled: the stall clock starts when data waits.
  if (queue_.empty() && !pending_state_) last_progress_ = Clock::now();
}

void Session::send_line(std::string line) { send_line(std::make_shared<const std::string>(std::move(line))); }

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
  constexpr std::size_t kMaxBuffers = 32;
  while (open_) {
    if (pending_state_) {
      // Committed from here on: part of it may be written, so it can no longer be replaced.
      queued_bytes_ += pending_state_->size();
      queue_.push_back(std::move(pending_state_));
      pending_state_.reset();
    }
    if (queue_.empty()) return true;
    std::array<asio::const_buffer, kMaxBuffers> buffers;
    std::size_t count = 0;
    for (const auto& line : queue_) {
      if (count == kMaxBuffers) break;
      buffers[count] = count == 0 ? asio::buffer(line->data() + front_written_, line->size() - front_written_)
                                  : asio::buffer(*line);
      ++count;
    }
    boost::system::error_code ec;
    std::size_t n = socket_.write_some(std::span(buffers.data(), count), ec);
    if (ec == asio::error::would_block || ec == asio::error::try_again) return false;
    if (ec) {
      close_now();
      return true;
    }
    bytes_sent_ += n;
    last_progress_ = Clock::now();
    while (n > 0) {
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
  return true;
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
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  wake_.cancel();
  linger_.cancel();
  queue_.clear();
  front_written_ = 0;
  queued_bytes_ = 0;
  pending_state_.reset();
}

void Session::wake_writer() { wake_.cancel_one(); }

bool Session::admit_message() {
  const auto now = Clock::now();
  tokens_ = std::min(limits_.burst,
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
  std::string buffer;
  while (open_ && !closing_) {
    boost::system::error_code ec;
    const std::size_t n = co_await asio::async_read_until(
        socket_, asio::dynamic_buffer(buffer, protocol::kMaxLineBytes), '\n',
        asio::redirect_error(asio::use_awaitable, ec));
    if (!open_) break;
    if (ec == asio::error::not_found) {
      send(protocol::error_reply(nullptr, protocol::ErrorCode::LineTooLong,
                                 "a line may hold at most 65536 bytes; closing the connection"));
      disconnect("line_too_long", "a line was longer than 65536 bytes");
      break;
    }
    if (ec == asio::error::eof) {
      // The peer has finished sending (`printf ... | nc`): answer what it sent, then close.
      peer_done_ = true;
      finish();
      break;
    }
    if (ec) {
      close_now();
      break;
    }
    std::string_view line(buffer.data(), n - 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++messages_received_;
    if (!admit_message()) {
      if (strikes_ > limits_.flood_strikes) {
        send(protocol::error_reply(nullptr, protocol::ErrorCode::RateLimited, "flooding: closing the connection"));
        disconnect("flood", "more messages than the rate limit allows, for too long");
        break;
      }
      // One error per refused message would feed the flood; say it now and then.
      if (strikes_ == 1 || strikes_ % 50 == 0)
        send(protocol::error_reply(nullptr, protocol::ErrorCode::RateLimited,
                                   "more than " + std::to_string(static_cast<int>(limits_.rate_per_s)) +
                                       " messages a second: messages are being dropped"));
    } else if (!line.empty()) {
      server_.on_line(*this, line);
    }
    buffer.erase(0, n);
  }
  server_.on_closed(*this);
  // Closing with unread input would reset the connection and lose the goodbye on its way:
  // read and drop what the peer still sends until it closes or the linger timer fires.
  char scratch[4096];
  while (open_ && !peer_done_) {
    boost::system::error_code ec;
    co_await socket_.async_read_some(asio::buffer(scratch), asio::redirect_error(asio::use_awaitable, ec));
    if (ec) peer_done_ = true;
  }
  if (write_done_) close_now();
}

asio::awaitable<void> Session::writer() {
  // Most lines leave from the handler that made them (write_soon); the writer takes over when
  // the kernel's buffer is full, and closes the connection once a finish() has drained it.
  auto self = shared_from_this();
  while (open_) {
    if (queue_.empty() && !pending_state_) {
      if (closing_) {
        boost::system::error_code ec;
        socket_.shutdown(tcp::socket::shutdown_send, ec);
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
    co_await socket_.async_wait(tcp::socket::wait_write, asio::redirect_error(asio::use_awaitable, ec));
    blocked_ = false;
    if (ec) break;
  }
  close_now();
}

}  // namespace drm1::server
