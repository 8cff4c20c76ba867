// The test clients of the HTTP port, on a private io context run only while they wait.
#include "ws_client.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <gtest/gtest.h>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace drm1::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

/// Runs `io` until `done` or the deadline; false on timeout.
bool run_until(asio::io_context& io, const bool& done, Clock::time_point deadline) {
  io.restart();
  while (!done) {
    if (io.poll_one() > 0) continue;
    if (io.stopped()) io.restart();
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return false;
    if (io.run_one_for(left) == 0 && !done) {
      if (io.stopped()) io.restart();
      if (Clock::now() >= deadline) return false;
    }
  }
  return true;
}

tcp::endpoint loopback(unsigned short port) {
  return {asio::ip::address_v4::loopback(), port};
}

}  // namespace

struct WsClient::Impl {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  beast::flat_buffer buffer;
  bool reading = false;  // a read is under way (it outlives a timed-out wait)
  bool read_done = false;
  boost::system::error_code read_ec;
  bool over = false;

  void write(const std::string& bytes, bool binary) {
    if (over) throw std::runtime_error("send failed: the WebSocket is closed");
    ws.binary(binary);
    bool done = false;
    boost::system::error_code ec;
    ws.async_write(asio::buffer(bytes), [&](boost::system::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    if (!run_until(io, done, Clock::now() + std::chrono::seconds(10)) || ec) {
      over = over || ec;
      throw std::runtime_error("send failed: " + (ec ? ec.message() : std::string("timed out")));
    }
  }
};

WsClient::WsClient(unsigned short port, const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->ws.next_layer().connect(loopback(port));
  impl_->ws.handshake("127.0.0.1:" + std::to_string(port), path);
  impl_->ws.text(true);
}

WsClient::~WsClient() {
  close();
}

void WsClient::close() {
  if (impl_->over) return;
  impl_->over = true;
  boost::system::error_code ec;
  impl_->ws.next_layer().close(ec);
  impl_->io.restart();
  impl_->io.poll();  // let a pending read finish with its error
}

int WsClient::close_code() const {
  return static_cast<int>(impl_->ws.reason().code);
}

bool WsClient::eof() const {
  return impl_->over;
}

void WsClient::send_raw(const std::string& bytes) {
  std::size_t from = 0;
  while (from < bytes.size()) {
    const auto nl = bytes.find('\n', from);
    const std::string piece =
        bytes.substr(from, nl == std::string::npos ? std::string::npos : nl - from);
    if (!piece.empty()) impl_->write(piece, false);
    if (nl == std::string::npos) break;
    from = nl + 1;
  }
}

void WsClient::send_binary(const std::string& bytes) {
  impl_->write(bytes, true);
}
void WsClient::send_frame(const std::string& text) {
  impl_->write(text, false);
}

std::optional<std::string> WsClient::read_message(std::chrono::milliseconds timeout) {
  Impl& d = *impl_;
  if (d.over && !d.read_done) return std::nullopt;
  if (!d.reading && !d.read_done) {
    d.reading = true;
    d.ws.async_read(d.buffer, [&d](boost::system::error_code ec, std::size_t) {
      d.reading = false;
      d.read_done = true;
      d.read_ec = ec;
    });
  }
  if (!run_until(d.io, d.read_done, Clock::now() + timeout)) return std::nullopt;
  d.read_done = false;
  if (d.read_ec) {
    d.over = true;
    return std::nullopt;
  }
  std::string text = beast::buffers_to_string(d.buffer.data());
  d.buffer.consume(d.buffer.size());
  return text;
}

HttpReply http_get(unsigned short port, const std::string& target,
                   std::chrono::milliseconds timeout,
                   const std::map<std::string, std::string>& headers) {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(timeout);
  stream.connect(loopback(port));
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  for (const auto& [name, value] : headers) req.set(name, value);
  bool done = false;
  boost::system::error_code ec;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64u << 20);
  http::async_write(stream, req, [&](boost::system::error_code e, std::size_t) {
    if (e) {
      ec = e;
      done = true;
      return;
    }
    http::async_read(stream, buffer, parser, [&](boost::system::error_code e2, std::size_t) {
      ec = e2;
      done = true;
    });
  });
  if (!run_until(io, done, Clock::now() + timeout) || ec)
    throw std::runtime_error("GET " + target + " failed: " + (ec ? ec.message() : "timed out"));
  HttpReply out;
  const auto& res = parser.get();
  out.status = static_cast<int>(res.result_int());
  for (const auto& f : res) {
    std::string name(f.name_string());
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    out.headers[name] = std::string(f.value());
  }
  out.body = res.body();
  return out;
}

void expect_http_refusals(unsigned short port, const std::vector<HttpRefusal>& cases) {
  for (const auto& c : cases) {
    const HttpReply r = http_get(port, c.target);
    EXPECT_EQ(r.status, c.status) << c.target << " -> " << r.body;
    const auto body = nlohmann::json::parse(r.body, nullptr, false);
    EXPECT_EQ(body.value("code", ""), c.code) << c.target << " -> " << r.body;
    EXPECT_FALSE(body.value("message", "").empty()) << c.target;
  }
}

std::string http_raw(unsigned short port, const std::string& bytes,
                     std::chrono::milliseconds timeout) {
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(loopback(port));
  asio::write(socket, asio::buffer(bytes));
  std::string out;
  char chunk[4096];
  bool done = false;
  std::function<void()> read_more = [&] {
    socket.async_read_some(asio::buffer(chunk), [&](boost::system::error_code ec, std::size_t n) {
      out.append(chunk, n);
      if (ec)
        done = true;
      else
        read_more();
    });
  };
  read_more();
  run_until(io, done, Clock::now() + timeout);
  return out;
}

}  // namespace drm1::test
