// Reading '\n'-ended messages from a byte stream: what the plain TCP transport and the TLS one
// share (only their streams and their ends of stream differ).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "protocol/wire.hpp"
#include "server/asio.hpp"
#include "server/transport.hpp"

namespace drm1::server {

/// The next line from `stream` into `out` (without its "\n" or "\r\n"), kept in `buffer` until
/// the next call; `consumed` is the line's length on the buffer, dropped first next time.
/// Message, TooLong, or Failed with `ec` set: the caller tells its end of stream from a failure.
template <class Stream>
asio::awaitable<ReadStatus> read_line(Stream& stream, std::string& buffer, std::size_t& consumed,
                                      std::string_view& out, boost::system::error_code& ec) {
  buffer.erase(0, consumed);
  consumed = 0;
  const std::size_t n =
      co_await asio::async_read_until(stream, asio::dynamic_buffer(buffer, protocol::kMaxLineBytes),
                                      '\n', asio::redirect_error(asio::use_awaitable, ec));
  if (ec == asio::error::not_found) co_return ReadStatus::TooLong;
  if (ec) co_return ReadStatus::Failed;
  consumed = n;
  out = std::string_view(buffer.data(), n - 1);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  co_return ReadStatus::Message;
}

/// Reads and drops what the peer still sends; false once it is done.
template <class Stream>
asio::awaitable<bool> discard_some(Stream& stream) {
  char scratch[4096];
  boost::system::error_code ec;
  co_await stream.async_read_some(asio::buffer(scratch),
                                  asio::redirect_error(asio::use_awaitable, ec));
  co_return !ec;
}

}  // namespace drm1::server
