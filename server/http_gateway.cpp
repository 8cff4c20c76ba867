// HTTP/1.1 with Boost.Beast on the server's io context: one coroutine per connection, keep-alive
// with an idle limit, and the WebSocket transport that makes a `/ws` client a session. With the
// TCP port's TLS context the same code runs over Beast's SSL stream (HTTPS and wss://).
#include "server/http_gateway.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <type_traits>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "protocol/base64.hpp"
#include "protocol/wire.hpp"
#include "server/log.hpp"
#include "server/server.hpp"
#include "server/transport.hpp"
#include "server/users.hpp"

namespace drm1::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;  // HTTPS; a wss:// client's next layer
using json = nlohmann::json;
using protocol::ErrorCode;

namespace {

constexpr auto kIdle = std::chrono::seconds(30);           // a keep-alive connection's silence
constexpr auto kAnswerTimeout = std::chrono::seconds(60);  // a picture or a history query
constexpr auto kHandshake = std::chrono::seconds(10);      // TLS's, as on the TCP port
constexpr const char* kServerName = "drm1-server";

std::string endpoint_text(const tcp::socket& s) {
  boost::system::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  return ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
}

tcp::socket& socket_of(tcp::socket& s) {
  return s;
}
tcp::socket& socket_of(beast::tcp_stream& s) {
  return s.socket();
}

/// One JSON message per text frame. Frames are read piece by piece so that an oversized one is
/// caught at the protocol's limit and answered, as an oversized line is. `Ws` is a WebSocket over
/// a plain socket or over TLS.
template <class Ws>
class WsTransport final : public Transport {
 public:
  WsTransport(Ws ws, std::string remote, int send_buffer_bytes)
      : ws_(std::move(ws)), remote_(std::move(remote)) {
    boost::system::error_code ec;
    socket().set_option(tcp::no_delay(true), ec);
    if (send_buffer_bytes > 0)
      socket().set_option(asio::socket_base::send_buffer_size(send_buffer_bytes), ec);
    ws_.text(true);
  }
  asio::any_io_executor executor() override { return ws_.get_executor(); }
  std::string remote() const override { return remote_; }
  std::string_view kind() const override {
    return std::is_same_v<Ws, websocket::stream<tcp::socket>> ? "ws" : "wss";
  }

  asio::awaitable<ReadStatus> read(std::string_view& out) override {
    buffer_.consume(buffer_.size());
    do {
      boost::system::error_code ec;
      const std::size_t room = protocol::kMaxLineBytes + 1 - buffer_.size();
      co_await ws_.async_read_some(buffer_, room, asio::redirect_error(asio::use_awaitable, ec));
      if (ec == websocket::error::closed) co_return ReadStatus::PeerDone;
      if (ec) co_return ReadStatus::Failed;
      if (buffer_.size() > protocol::kMaxLineBytes) co_return ReadStatus::TooLong;
    } while (!ws_.is_message_done());
    if (ws_.got_binary()) co_return ReadStatus::NotText;
    out = std::string_view(static_cast<const char*>(buffer_.data().data()), buffer_.size());
    co_return ReadStatus::Message;
  }

  asio::awaitable<bool> discard() override {
    beast::flat_buffer scratch;
    boost::system::error_code ec;
    co_await ws_.async_read_some(scratch, 65536, asio::redirect_error(asio::use_awaitable, ec));
    co_return !ec;
  }

  std::size_t write_now(const MessageQueue&, std::size_t, boost::system::error_code& ec) override {
    // A frame cannot be written in part from a handler: the writer sends each one.
    ec = asio::error::would_block;
    return 0;
  }

  asio::awaitable<std::size_t> write_later(const std::string& front, std::size_t offset,
                                           boost::system::error_code& ec) override {
    std::string_view text(front);
    text.remove_prefix(offset);
    if (!text.empty() && text.back() == '\n') text.remove_suffix(1);  // the frame is the message
    co_await ws_.async_write(asio::buffer(text.data(), text.size()),
                             asio::redirect_error(asio::use_awaitable, ec));
    co_return front.size() - offset;
  }

  asio::awaitable<void> finish_sending() override {
    boost::system::error_code ec;
    co_await ws_.async_close(websocket::close_code::normal,
                             asio::redirect_error(asio::use_awaitable, ec));
  }

  void close() override {
    boost::system::error_code ec;
    socket().shutdown(tcp::socket::shutdown_both, ec);
    socket().close(ec);
  }

 private:
  tcp::socket& socket() { return socket_of(beast::get_lowest_layer(ws_)); }

  Ws ws_;
  std::string remote_;
  beast::flat_buffer buffer_;
};

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

Response make_response(const Request& req, http::status status, std::string body,
                       const char* content_type) {
  Response res(status, req.version());
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, content_type);
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

http::status status_of(std::string_view code) {
  if (code == "unknown_vessel" || code == "unknown_mission" || code == "not_found")
    return http::status::not_found;
  if (code == "busy" || code == "server_full") return http::status::service_unavailable;
  if (code == "internal") return http::status::internal_server_error;
  return http::status::bad_request;
}

/// An error as JSON: the protocol's error object, with the HTTP status that goes with its code.
Response error_response(const Request& req, const json& error) {
  return make_response(req, status_of(error.value("code", "")), error.dump() + "\n",
                       "application/json");
}

Response refusal(const Request& req, ErrorCode code, const std::string& message) {
  return error_response(req, protocol::error_reply(nullptr, code, message));
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

/// The name and token of `Authorization: Basic base64(name:token)`, or none when the header is
/// not that (another scheme, bad base64, no colon).
std::optional<std::pair<std::string, std::string>> basic_credentials(std::string_view header) {
  constexpr std::string_view kScheme = "basic ";
  if (header.size() < kScheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < kScheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(header[i])) != kScheme[i]) return std::nullopt;
  auto decoded = protocol::base64_decode(header.substr(kScheme.size()));
  if (!decoded) return std::nullopt;
  const auto colon = decoded->find(':');
  if (colon == std::string::npos) return std::nullopt;
  return std::pair(decoded->substr(0, colon), decoded->substr(colon + 1));
}

/// Ends a connection's sending side: a FIN, or TLS's close_notify (bounded: a peer that has gone
/// does not answer it).
asio::awaitable<void> end_stream(beast::tcp_stream& stream) {
  boost::system::error_code ec;
  stream.socket().shutdown(tcp::socket::shutdown_send, ec);
  co_return;
}
asio::awaitable<void> end_stream(TlsStream& stream) {
  boost::system::error_code ec;
  beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(5));
  co_await stream.async_shutdown(asio::redirect_error(asio::use_awaitable, ec));
  beast::get_lowest_layer(stream).socket().close(ec);
}

/// The WebSocket that an upgraded connection becomes (the HTTP stream gives up its socket).
websocket::stream<tcp::socket> to_websocket(beast::tcp_stream& stream) {
  stream.expires_never();
  return websocket::stream<tcp::socket>(stream.release_socket());
}
websocket::stream<TlsStream> to_websocket(TlsStream& stream) {
  beast::get_lowest_layer(stream).expires_never();
  return websocket::stream<TlsStream>(std::move(stream));
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::string> percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hex_digit(s[i + 1]);
      const int lo = hex_digit(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

/// A route's query string: each parameter at most once, each one the route knows.
struct Query {
  std::map<std::string, std::string> values;
  std::string error;  // non-empty: a 400 with this message
};

Query parse_query(std::string_view text, std::initializer_list<std::string_view> allowed) {
  Query q;
  std::string names;
  for (const auto a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
  while (!text.empty()) {
    const auto amp = text.find('&');
    const std::string_view part = text.substr(0, amp);
    text = amp == std::string_view::npos ? std::string_view() : text.substr(amp + 1);
    if (part.empty()) continue;
    const auto eq = part.find('=');
    auto name = percent_decode(part.substr(0, eq));
    auto value = percent_decode(eq == std::string_view::npos ? "" : part.substr(eq + 1));
    if (!name || !value) {
      q.error = "a query parameter has a bad %-escape";
      return q;
    }
    if (std::find(allowed.begin(), allowed.end(), *name) == allowed.end()) {
      q.error = "unknown parameter '" + *name + "'; the parameters are " + names;
      return q;
    }
    if (!q.values.emplace(*name, std::move(*value)).second) {
      q.error = "parameter '" + *name + "' is given twice";
      return q;
    }
  }
  return q;
}

/// A whole-string number, or an error message naming the parameter.
std::optional<double> number_param(const std::string& name, const std::string& text,
                                   std::string& error) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    error = "parameter '" + name + "' must be a number, not '" + text + "'";
    return std::nullopt;
  }
  return v;
}

/// The content type a browser needs for a file of the web root, by its extension.
const char* content_type_of(const std::filesystem::path& file) {
  static const std::map<std::string, const char*, std::less<>> kTypes = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"}};
  const auto it = kTypes.find(file.extension().string());
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

/// The file under `root` that a request path names, or nothing. The path is %-decoded and each
/// segment must be a plain name: no `..`, no `.`, no hidden names, no NUL or backslash; a
/// folder answers its index.html; and the file's real path must still lie inside the root's,
/// so neither an escape nor a link out of the root reaches anything else.
std::optional<std::filesystem::path> web_file(const std::filesystem::path& root,
                                              std::string_view target_path) {
  namespace fs = std::filesystem;
  const auto decoded = percent_decode(target_path);
  if (!decoded || decoded->empty() || decoded->front() != '/') return std::nullopt;
  fs::path relative;
  std::string_view rest(*decoded);
  while (!rest.empty()) {
    const auto slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view() : rest.substr(slash + 1);
    if (segment.empty()) continue;
    if (segment.front() == '.' || segment.find('\\') != std::string_view::npos ||
        segment.find('\0') != std::string_view::npos)
      return std::nullopt;
    relative /= fs::path(segment);
  }
  std::error_code ec;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path file = fs::canonical(real_root / relative, ec);
  if (ec) return std::nullopt;
  if (fs::is_directory(file, ec)) file = fs::canonical(file / "index.html", ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  const auto [root_end, file_it] =
      std::mismatch(real_root.begin(), real_root.end(), file.begin(), file.end());
  if (root_end != real_root.end()) return std::nullopt;
  return file;
}

}  // namespace

struct HttpGateway::Impl : std::enable_shared_from_this<Impl> {
  Impl(asio::io_context& io_context, Server& owner, std::shared_ptr<ssl::context> tls_context)
      : io(io_context), server(owner), acceptor(io_context), tls(std::move(tls_context)) {}

  asio::io_context& io;
  Server& server;
  tcp::acceptor acceptor;
  std::shared_ptr<ssl::context> tls;  // set: HTTPS and wss:// (the TCP port's context)
  bool stopped = false;
  std::uint64_t next_id = 1;
  std::map<std::uint64_t, beast::tcp_stream*> open;  // connections, to close on stop

  asio::awaitable<void> accept_loop() {
    auto self = shared_from_this();
    for (;;) {
      boost::system::error_code ec;
      tcp::socket socket =
          co_await acceptor.async_accept(asio::redirect_error(asio::use_awaitable, ec));
      if (stopped || !acceptor.is_open()) co_return;
      if (ec) {
        log(LogLevel::Warn, "http: accept failed: ", ec.message());
        continue;
      }
      if (static_cast<int>(open.size()) >= server.options().max_clients) {
        // As many HTTP connections as clients at most: each holds a descriptor and a buffer.
        static constexpr char kFull[] =
            "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\nContent-Length: 0\r\n\r\n";
        socket.non_blocking(true, ec);
        socket.write_some(asio::buffer(kFull, sizeof kFull - 1), ec);
        socket.close(ec);
        continue;
      }
      asio::co_spawn(io, connection(std::move(socket)), asio::detached);
    }
  }

  asio::awaitable<void> connection(tcp::socket socket) {
    auto self = shared_from_this();
    const std::string remote = endpoint_text(socket);
    const std::uint64_t id = next_id++;
    struct Forget {
      Impl& impl;
      std::uint64_t id;
      ~Forget() { impl.open.erase(id); }
    } forget{*this, id};
    if (!tls) {
      beast::tcp_stream stream(std::move(socket));
      open[id] = &stream;
      co_await requests(stream, remote, id);
      co_return;
    }
    TlsStream stream(std::move(socket), *tls);
    open[id] = &beast::get_lowest_layer(stream);
    beast::get_lowest_layer(stream).expires_after(kHandshake);
    boost::system::error_code ec;
    co_await stream.async_handshake(ssl::stream_base::server,
                                    asio::redirect_error(asio::use_awaitable, ec));
    if (ec || stopped) {
      // Plain HTTP to the HTTPS port, a scanner, a client that does not trust the certificate.
      log(LogLevel::Debug, "http: ", remote, ": no TLS handshake (", ec.message(), "); closed");
      beast::get_lowest_layer(stream).socket().close(ec);
      co_return;
    }
    co_await requests(stream, remote, id);
  }

  /// A connection's requests, one after another (keep-alive), until it closes or upgrades.
  template <class Stream>
  asio::awaitable<void> requests(Stream& stream, const std::string& remote, std::uint64_t id) {
    beast::flat_buffer buffer;
    for (;;) {
      http::request_parser<http::string_body> parser;
      parser.header_limit(16 * 1024);
      parser.body_limit(16 * 1024);
      beast::get_lowest_layer(stream).expires_after(kIdle);
      boost::system::error_code ec;
      co_await http::async_read(stream, buffer, parser,
                                asio::redirect_error(asio::use_awaitable, ec));
      // A TLS peer may close without close_notify (stream_truncated): done all the same.
      if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
          ec == asio::error::operation_aborted || ec == asio::error::eof ||
          ec == ssl::error::stream_truncated || stopped) {
        co_await end_stream(stream);
        co_return;
      }
      if (ec) {
        // Not HTTP, or too big: say so once and hang up (the stream's framing is lost).
        Request bad;
        bad.version(11);
        Response res =
            refusal(bad, ErrorCode::BadValue, "not an HTTP/1.1 request: " + ec.message());
        res.keep_alive(false);
        co_await http::async_write(stream, res, asio::redirect_error(asio::use_awaitable, ec));
        co_await end_stream(stream);
        co_return;
      }
      Request req = parser.release();
      if (websocket::is_upgrade(req)) {
        co_await upgrade(stream, req, remote, id);
        co_return;
      }
      bool keep_alive = req.keep_alive();
      if (const auto file = static_file(req)) {
        keep_alive = co_await send_file(stream, req, *file, ec);
      } else {
        Response res = co_await route(req);
        beast::get_lowest_layer(stream).expires_after(kIdle);
        co_await http::async_write(stream, res, asio::redirect_error(asio::use_awaitable, ec));
        keep_alive = res.keep_alive();
      }
      if (ec || !keep_alive || stopped) {
        co_await end_stream(stream);
        co_return;
      }
    }
  }

  /// The connection becomes a session, or is refused and closed.
  template <class Stream>
  asio::awaitable<void> upgrade(Stream& stream, Request& req, const std::string& remote,
                                std::uint64_t id) {
    boost::system::error_code ec;
    const std::string_view path = split_target(req).first;
    std::optional<Response> refused;
    if (path != "/ws")
      refused = refusal(req, ErrorCode::NotFound, "WebSocket clients connect to /ws");
    else if (stopped)
      refused = refusal(req, ErrorCode::Busy, "the server is shutting down");
    else if (const json full = server.refusal_if_full(); !full.is_null())
      refused = error_response(req, full);
    if (refused) {
      // A client refused its upgrade would not send another request on this connection.
      refused->keep_alive(false);
      co_await http::async_write(stream, *refused, asio::redirect_error(asio::use_awaitable, ec));
      co_await end_stream(stream);
      co_return;
    }
    open.erase(id);  // the WebSocket takes the stream: a session, closed by the server's goodbye
    auto ws = to_websocket(stream);
    ws.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, kServerName); }));
    ws.auto_fragment(false);
    // Frames are read in pieces up to the protocol's limit (WsTransport); this only bounds
    // what Beast buffers of a frame the session no longer reads.
    ws.read_message_max(16 * protocol::kMaxLineBytes);
    co_await ws.async_accept(req, asio::redirect_error(asio::use_awaitable, ec));
    if (ec || stopped) co_return;
    if (const json full = server.refusal_if_full(); !full.is_null()) {
      // It filled while the handshake went on: the refusal as a frame, as TCP writes a line.
      ws.text(true);
      co_await ws.async_write(asio::buffer(full.dump()),
                              asio::redirect_error(asio::use_awaitable, ec));
      co_await ws.async_close(websocket::close_code::try_again_later,
                              asio::redirect_error(asio::use_awaitable, ec));
      co_return;
    }
    server.adopt(std::make_unique<WsTransport<decltype(ws)>>(
        std::move(ws), remote, server.options().limits.send_buffer_bytes));
  }

  /// The web root's file a GET asks for, if the web root is served and the path is none of the
  /// routes'.
  std::optional<std::filesystem::path> static_file(const Request& req) const {
    const auto& root = server.options().web_root;
    if (req.method() != http::verb::get || root.empty()) return std::nullopt;
    const std::string_view path = split_target(req).first;
    if (path == "/ws" || path == "/history" || path == "/render" || path == "/routes")
      return std::nullopt;
    return web_file(root, path);
  }

  /// Streams a file from the disk (Beast's file body, a piece at a time); false when the
  /// connection should close after it.
  template <class Stream>
  asio::awaitable<bool> send_file(Stream& stream, const Request& req,
                                  const std::filesystem::path& file,
                                  boost::system::error_code& ec) {
    http::file_body::value_type body;
    body.open(file.c_str(), beast::file_mode::scan, ec);
    if (ec) {
      Response res = refusal(req, ErrorCode::NotFound, "the file cannot be read");
      co_await http::async_write(stream, res, asio::redirect_error(asio::use_awaitable, ec));
      co_return res.keep_alive();
    }
    http::response<http::file_body> res(http::status::ok, req.version());
    res.set(http::field::server, kServerName);
    res.set(http::field::content_type, content_type_of(file));
    res.set(http::field::cache_control, "no-cache");
    res.set("X-Content-Type-Options", "nosniff");
    res.keep_alive(req.keep_alive());
    res.body() = std::move(body);
    res.prepare_payload();
    beast::get_lowest_layer(stream).expires_after(kAnswerTimeout);
    co_await http::async_write(stream, res, asio::redirect_error(asio::use_awaitable, ec));
    co_return res.keep_alive();
  }

  static std::pair<std::string_view, std::string_view> split_target(const Request& req) {
    const std::string_view target(req.target().data(), req.target().size());
    const auto q = target.find('?');
    if (q == std::string_view::npos) return {target, {}};
    return {target.substr(0, q), target.substr(q + 1)};
  }

  /// Asks the server and waits (on a timer, not the thread) for its answer from any thread.
  asio::awaitable<json> ask(const json& m) {
    struct Pending {
      explicit Pending(asio::io_context& io) : timer(io) {}
      asio::steady_timer timer;
      std::optional<json> reply;
    };
    auto p = std::make_shared<Pending>(io);
    p->timer.expires_after(kAnswerTimeout);
    auto* ctx = &io;
    server.answer_request(m, [p, ctx](json r) {
      asio::post(*ctx, [p, r = std::move(r)]() mutable {
        p->reply = std::move(r);
        p->timer.cancel();
      });
    });
    while (!p->reply) {
      boost::system::error_code ec;
      co_await p->timer.async_wait(asio::redirect_error(asio::use_awaitable, ec));
      if (!ec || stopped) break;  // the timer ran out, or the server is going
    }
    if (!p->reply)
      co_return protocol::error_reply(nullptr, ErrorCode::Busy, "no answer in time: ask again");
    co_return std::move(*p->reply);
  }

  /// With a users file, the mission's data is for its users: HTTP Basic with a user's name and
  /// token (the admin token under any name, as in `hello`). Nothing when the request may go on;
  /// otherwise the 401 that asks for credentials.
  std::optional<Response> unauthorized(const Request& req) const {
    const ServerOptions& options = server.options();
    if (!options.users) return std::nullopt;
    const auto header = req.find(http::field::authorization);
    std::string why;
    if (header == req.end()) {
      why =
          "this server admits its users only: give HTTP Basic credentials (Authorization: "
          "Basic base64(name:token))";
    } else if (const auto given = basic_credentials(
                   std::string_view(header->value().data(), header->value().size()));
               !given) {
      why = "the Authorization header is not Basic base64(name:token)";
    } else if (options.users->verify(given->first, given->second) ||
               (!options.admin_token.empty() &&
                constant_time_equal(given->second, options.admin_token))) {
      return std::nullopt;
    } else {
      why = "no user with that name and token on this server";  // the name may not be UTF-8
    }
    Response res = refusal(req, ErrorCode::BadToken, why);
    res.result(http::status::unauthorized);
    res.set(http::field::www_authenticate, "Basic realm=\"drm1\"");
    return res;
  }

  asio::awaitable<Response> route(const Request& req) {
    const auto [path, query_text] = split_target(req);
    if (req.method() != http::verb::get) {
      Response res = refusal(req, ErrorCode::BadValue, "only GET is served here");
      res.result(http::status::method_not_allowed);
      res.set(http::field::allow, "GET");
      co_return res;
    }
    if (path == "/history" || path == "/render") {
      if (auto refused = unauthorized(req)) co_return std::move(*refused);
      if (path == "/history") co_return co_await history(req, query_text);
      co_return co_await render(req, query_text);
    }
    if (path == "/ws") {
      Response res =
          refusal(req, ErrorCode::BadValue, "/ws is a WebSocket: send an upgrade request");
      res.result(http::status::upgrade_required);
      res.set(http::field::upgrade, "websocket");
      co_return res;
    }
    if (path == "/" || path == "/routes") {
      const json index = {{"server", kServerName},
                          {"routes",
                           {"/ws (WebSocket: the TCP protocol, one JSON message per text frame)",
                            "/history?vessel=&field=&start=&end=[&mission=]",
                            "/render?vessel=&camera=&width=&height=[&mission=]",
                            "/routes (this index; / serves the web application when --web-root "
                            "holds one)"}}};
      co_return make_response(req, http::status::ok, index.dump(1) + "\n", "application/json");
    }
    co_return refusal(req, ErrorCode::NotFound,
                      "no route or file " + std::string(path) +
                          "; the routes are /, /ws, /history, /render, /routes");
  }

  asio::awaitable<Response> history(const Request& req, std::string_view query_text) {
    const Query q = parse_query(query_text, {"vessel", "field", "start", "end", "mission"});
    if (!q.error.empty()) co_return refusal(req, ErrorCode::BadValue, q.error);
    json m = {{"type", "history"}};
    for (const char* name : {"vessel", "field", "start", "end"}) {
      auto it = q.values.find(name);
      if (it == q.values.end())
        co_return refusal(req, ErrorCode::MissingField,
                          std::string("missing parameter '") + name +
                              "'; /history needs vessel, field, start and end (history seconds)");
      m[name] = it->second;
    }
    std::string error;
    for (const char* name : {"start", "end"}) {
      const auto v = number_param(name, q.values.at(name), error);
      if (!v) co_return refusal(req, ErrorCode::BadNumber, error);
      m[name] = *v;
    }
    if (auto it = q.values.find("mission"); it != q.values.end()) m["mission"] = it->second;
    json answer = co_await ask(m);
    if (answer.value("type", "") == "error") co_return error_response(req, answer);
    Response res =
        make_response(req, http::status::ok, answer["samples"].dump() + "\n", "application/json");
    res.set("X-DRM1-Stride", std::to_string(answer.value("stride", 1)));
    res.set("X-DRM1-Epoch-MJD", json(answer.value("epoch_mjd", 0.0)).dump());
    co_return res;
  }

  asio::awaitable<Response> render(const Request& req, std::string_view query_text) {
    const Query q = parse_query(query_text, {"vessel", "camera", "width", "height", "mission"});
    if (!q.error.empty()) co_return refusal(req, ErrorCode::BadValue, q.error);
    auto vessel = q.values.find("vessel");
    if (vessel == q.values.end())
      co_return refusal(req, ErrorCode::MissingField, "missing parameter 'vessel'");
    const auto camera = q.values.find("camera");
    json m = {{"type", "render"},
              {"camera",
               {{"mode", camera == q.values.end() ? std::string("chase") : camera->second},
                {"vessel", vessel->second}}}};
    std::string error;
    for (const char* name : {"width", "height"}) {
      auto it = q.values.find(name);
      if (it == q.values.end()) continue;
      const auto v = number_param(name, it->second, error);
      if (!v) co_return refusal(req, ErrorCode::BadNumber, error);
      if (*v != static_cast<double>(static_cast<long long>(*v)))
        co_return refusal(req, ErrorCode::BadValue,
                          std::string("parameter '") + name + "' must be a whole number of pixels");
      m[name] = static_cast<long long>(*v);
    }
    if (auto it = q.values.find("mission"); it != q.values.end()) m["mission"] = it->second;
    json answer = co_await ask(m);
    if (answer.value("type", "") == "error") co_return error_response(req, answer);
    auto png = protocol::base64_decode(answer.value("png_base64", ""));
    if (!png) co_return refusal(req, ErrorCode::Internal, "the renderer's picture did not decode");
    Response res = make_response(req, http::status::ok, std::move(*png), "image/png");
    res.set("X-DRM1-Tick", std::to_string(answer.value("tick", 0)));
    co_return res;
  }
};

HttpGateway::HttpGateway(asio::io_context& io, Server& server, const std::string& host,
                         unsigned short port, std::shared_ptr<asio::ssl::context> tls)
    : impl_(std::make_shared<Impl>(io, server, std::move(tls))) {
  const tcp::endpoint ep(asio::ip::make_address(host), port);
  impl_->acceptor.open(ep.protocol());
  impl_->acceptor.set_option(tcp::acceptor::reuse_address(true));
  impl_->acceptor.bind(ep);
  impl_->acceptor.listen();
  port_ = impl_->acceptor.local_endpoint().port();
  asio::co_spawn(io, impl_->accept_loop(), asio::detached);
  log(LogLevel::Info, impl_->tls ? "https on " : "http on ", host, ":", port_,
      " (/ws, /history, /render", server.options().users ? ", for the users file's users)" : ")");
  const auto& root = server.options().web_root;
  std::error_code ec;
  if (!root.empty() && std::filesystem::is_regular_file(root / "index.html", ec))
    log(LogLevel::Info, "http: the web application from ", root.string(), " at /");
  else if (!root.empty())
    log(LogLevel::Warn, "http: no index.html in ", root.string(),
        ", so / is the index of the routes (make web builds the application)");
}

HttpGateway::~HttpGateway() {
  stop();
}

void HttpGateway::stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  boost::system::error_code ec;
  impl_->acceptor.close(ec);
  for (auto& [id, stream] : impl_->open) stream->socket().close(ec);
}

}  // namespace drm1::server
