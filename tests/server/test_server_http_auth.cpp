// The HTTP port under the TCP port's rules, over real sockets: with a users file /history and
// /render need HTTP Basic with a user's name and token (401 otherwise; the static files and the
// route index stay open); with --tls-cert/--tls-key it speaks HTTPS and wss://, trusted with the
// test's own CA; and serve's network rule (a non-loopback host needs a users file) covers it.
#include <gtest/gtest.h>

// GCC 12 with the sanitizers' -O2 reports Beast's response parser (its content length, an empty
// boost::optional) as maybe used uninitialized; it is not, and -Werror would stop the build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include "protocol/base64.hpp"
#include "server/users.hpp"
#include "server_fixture.hpp"
#include "server_process.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

namespace asio = boost::asio;
namespace ssl = asio::ssl;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
using namespace std::chrono_literals;

constexpr const char* kHistory = "/history?vessel=cargo_lander1&field=alt_m&start=0&end=1";

std::filesystem::path scratch_dir(const std::string& what) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("drm1-http-auth-" + what + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string basic(const std::string& name, const std::string& token) {
  const std::string pair = name + ":" + token;
  return "Basic " + protocol::base64_encode(
                        std::span(reinterpret_cast<const std::uint8_t*>(pair.data()), pair.size()));
}

struct Users {
  std::filesystem::path dir = scratch_dir("users");
  std::filesystem::path path = dir / "users";
  std::string alice = server::add_user(path, "alice", "pilot");
  std::string olga = server::add_user(path, "olga", "observer");
  ~Users() { std::filesystem::remove_all(dir); }
};

server::ServerOptions with_users(const Users& users) {
  auto o = http_test_options();
  o.users = std::make_shared<const server::UserTable>(server::UserTable::load(users.path));
  return o;
}

void expect_unauthorized(const HttpReply& r, const std::string& what) {
  EXPECT_EQ(r.status, 401) << what << " -> " << r.body;
  EXPECT_EQ(r.headers.count("www-authenticate") ? r.headers.at("www-authenticate") : "",
            "Basic realm=\"drm1\"")
      << what;
  const json body = json::parse(r.body, nullptr, false);
  EXPECT_EQ(body.value("type", ""), "error") << what << " -> " << r.body;
  EXPECT_EQ(body.value("code", ""), "bad_token") << what << " -> " << r.body;
  EXPECT_FALSE(body.value("message", "").empty()) << what;
}

TEST(ServerHttpAuth, HistoryAndRenderNeedAUsersNameAndToken) {
  Users users;
  const auto web = scratch_dir("web");
  std::ofstream(web / "index.html") << "<!doctype html><p>mission control</p>\n";
  auto o = with_users(users);
  o.web_root = web;
  TestServer server(o);
  const unsigned short port = server.http_port();
  for (const std::string& target :
       {std::string(kHistory), std::string("/render?vessel=cargo_lander1&width=64&height=48")}) {
    expect_unauthorized(http_get(port, target), target + " without credentials");
    for (const std::string& bad :
         {basic("alice", users.olga), basic("alice", users.alice + "x"),
          basic("mallory", users.alice), basic("alice", ""), std::string("Basic !!!not-base64"),
          std::string("Basic ") + "YWxpY2U=" /* "alice", no colon */,
          std::string("Bearer ") + users.alice, std::string("Basic"),
          basic(std::string("\xff\xfe", 2), users.alice)})
      expect_unauthorized(http_get(port, target, 60s, {{"Authorization", bad}}),
                          target + " with " + bad);
    // Any user, any role, and the operator's admin token under any name.
    for (const std::string& good :
         {basic("alice", users.alice), basic("olga", users.olga), basic("whoever", kAdminToken),
          "bAsIc " + basic("olga", users.olga).substr(6)}) {
      const HttpReply r = http_get(port, target, 60s, {{"Authorization", good}});
      EXPECT_EQ(r.status, 200) << target << " with " << good << " -> " << r.body.substr(0, 200);
    }
  }
  // Credentials come before the parameters: a stranger learns nothing about the vessels.
  expect_unauthorized(http_get(port, "/history?vessel=ghost&field=alt_m&start=0&end=1"), "a ghost");
  EXPECT_EQ(http_get(port, "/history?vessel=ghost&field=alt_m&start=0&end=1", 30s,
                     {{"Authorization", basic("alice", users.alice)}})
                .status,
            404);
  // What holds no mission data stays open: the application's files and the route index.
  const HttpReply page = http_get(port, "/index.html");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("mission control"), std::string::npos);
  EXPECT_EQ(http_get(port, "/routes").status, 200);
  // /ws runs hello, which needs the token as on TCP.
  WsClient ws(port);
  EXPECT_EQ(ws.hello("alice")["code"], "bad_token");
  EXPECT_EQ(ws.hello("alice", {{"token", users.alice}})["type"], "welcome");
  std::filesystem::remove_all(web);
}

TEST(ServerHttpAuth, WithoutAUsersFileNothingIsAsked) {
  TestServer server(http_test_options());
  EXPECT_EQ(http_get(server.http_port(), kHistory).status, 200);
  // Credentials a server without users does not need are not looked at.
  EXPECT_EQ(http_get(server.http_port(), kHistory, 30s, {{"Authorization", "Basic !!!"}}).status,
            200);
}

// --- HTTPS and wss:// --------------------------------------------------------------------

struct Certificate {
  std::filesystem::path dir = scratch_dir("tls");
  std::filesystem::path cert = dir / "server.pem";
  std::filesystem::path key = dir / "server.key";
  bool made = false;
  Certificate() {
    const ProcessRun r = run_to_end(
        "/usr/bin/env openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes "
        "-days 2 -subj /CN=drm1-test -addext subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " +
        key.string() + " -out " + cert.string());
    made = r.exit_code == 0;
    if (!made) ADD_FAILURE() << r.output;
  }
  ~Certificate() { std::filesystem::remove_all(dir); }
};

/// A client context that trusts `ca` only (or nothing, when empty) and checks the host's name.
ssl::context client_context(const std::filesystem::path& ca) {
  ssl::context ctx(ssl::context::tls_client);
  ctx.set_verify_mode(ssl::verify_peer);
  if (!ca.empty()) ctx.load_verify_file(ca.string());
  return ctx;
}

using TlsStream = beast::ssl_stream<beast::tcp_stream>;

/// Connects and shakes hands with 127.0.0.1:port; the error, if any.
boost::system::error_code tls_connect(TlsStream& stream, unsigned short port) {
  beast::get_lowest_layer(stream).expires_after(10s);
  beast::get_lowest_layer(stream).connect(tcp::endpoint(asio::ip::address_v4::loopback(), port));
  stream.set_verify_callback(ssl::host_name_verification("127.0.0.1"));
  boost::system::error_code ec;
  stream.handshake(ssl::stream_base::client, ec);
  return ec;
}

/// GET over HTTPS (blocking, bounded by the stream's timer).
HttpReply https_get(unsigned short port, const std::filesystem::path& ca, const std::string& target,
                    const std::string& authorization = "") {
  asio::io_context io;
  ssl::context ctx = client_context(ca);
  TlsStream stream(io, ctx);
  if (const auto ec = tls_connect(stream, port))
    throw std::runtime_error("TLS handshake failed: " + ec.message());
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  if (!authorization.empty()) req.set(http::field::authorization, authorization);
  beast::get_lowest_layer(stream).expires_after(60s);
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64u << 20);
  http::read(stream, buffer, parser);
  HttpReply out;
  out.status = static_cast<int>(parser.get().result_int());
  for (const auto& f : parser.get()) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out.headers[name] = std::string(f.value());
  }
  out.body = parser.get().body();
  boost::system::error_code ec;
  stream.shutdown(ec);  // close_notify; the server answers it
  return out;
}

TEST(ServerHttpAuth, TlsMakesTheHttpPortHttpsAndWss) {
  Certificate c;
  ASSERT_TRUE(c.made);
  Users users;
  auto o = with_users(users);
  o.tls_cert = c.cert;
  o.tls_key = c.key;
  TestServer server(o);
  const unsigned short port = server.http_port();

  // HTTPS with the test's CA: the index, then /history with and without a user's credentials.
  EXPECT_EQ(https_get(port, c.cert, "/routes").status, 200);
  expect_unauthorized(https_get(port, c.cert, kHistory), "/history over HTTPS, no credentials");
  const HttpReply h = https_get(port, c.cert, kHistory, basic("alice", users.alice));
  EXPECT_EQ(h.status, 200) << h.body;
  EXPECT_TRUE(json::parse(h.body, nullptr, false).is_array()) << h.body;
  const HttpReply r = https_get(port, c.cert, "/render?vessel=cargo_lander1&width=64&height=48",
                                basic("olga", users.olga));
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.headers.at("content-type"), "image/png");

  // A client that does not trust the certificate fails its handshake; plain HTTP to the HTTPS
  // port gets no answer; and neither harms the port.
  {
    asio::io_context io;
    ssl::context untrusting = client_context({});
    TlsStream stream(io, untrusting);
    EXPECT_TRUE(tls_connect(stream, port));
  }
  EXPECT_ANY_THROW(http_get(port, "/routes", 5s));
  EXPECT_EQ(http_raw(port, "GET /routes HTTP/1.1\r\nHost: x\r\n\r\n", 5s).find("HTTP/1.1"),
            std::string::npos);

  // Not HTTP inside TLS: a 400 saying so, as in the clear, and the connection closes.
  {
    asio::io_context io;
    ssl::context ctx = client_context(c.cert);
    TlsStream stream(io, ctx);
    ASSERT_FALSE(tls_connect(stream, port));
    asio::write(stream, asio::buffer(std::string("HELLO\r\n\r\n")));
    std::string reply;
    boost::system::error_code ec;
    asio::read(stream, asio::dynamic_buffer(reply), ec);  // to the server's close
    EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << reply;
  }

  // wss://: the protocol's hello with the user's token, then a request, then a clean close.
  asio::io_context io;
  ssl::context ctx = client_context(c.cert);
  websocket::stream<TlsStream> ws(io, ctx);
  ASSERT_FALSE(tls_connect(ws.next_layer(), port));
  beast::get_lowest_layer(ws).expires_never();
  ws.handshake("127.0.0.1:" + std::to_string(port), "/ws");
  ws.text(true);
  const auto exchange = [&](const json& m) {
    ws.write(asio::buffer(m.dump()));
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  EXPECT_EQ(exchange({{"type", "hello"}, {"protocol", 1}, {"name", "alice"}, {"id", 1}})["code"],
            "bad_token");
  const json welcome = exchange(
      {{"type", "hello"}, {"protocol", 1}, {"name", "alice"}, {"token", users.alice}, {"id", 2}});
  ASSERT_EQ(welcome["type"], "welcome") << welcome;
  const json list = exchange({{"type", "list"}, {"id", 3}});
  EXPECT_EQ(list["type"], "ok") << list;
  ws.close(websocket::close_code::normal);

  // And after all that the port still answers.
  EXPECT_EQ(https_get(port, c.cert, "/routes").status, 200);
}

// --- serve's network rule ----------------------------------------------------------------

TEST(ServerHttpAuth, ServeHoldsTheHttpPortToTheTcpPortsNetworkRule) {
  const auto dir = scratch_dir("serve");
  const std::string base = std::string(DRM1_SERVER_BINARY) + " serve --state-dir '' --scenario " +
                           source_path("scenarios/deorbit-autopilot.scn") + " --port 0" +
                           " --http-port " + std::to_string(free_port());
  // No users file: a network address is refused, whichever port would carry it.
  const ProcessRun refused = run_to_end(base + " --host 0.0.0.0");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--users-file"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--http-port"), std::string::npos) << refused.output;
  // With one, the HTTP port is no longer a reason to refuse. (The test never listens beyond
  // loopback: a certificate that is not one stops the server just before it would listen, after
  // every option has been accepted.)
  const auto users = dir / "users";
  server::add_user(users, "alice", "pilot");
  std::ofstream(dir / "not.pem") << "not a certificate\n";
  const ProcessRun accepted =
      run_to_end(base + " --host 0.0.0.0 --users-file " + users.string() + " --tls-cert " +
                 (dir / "not.pem").string() + " --tls-key " + (dir / "not.pem").string());
  EXPECT_EQ(accepted.exit_code, 1) << accepted.output;
  EXPECT_NE(accepted.output.find("--tls-cert"), std::string::npos) << accepted.output;
  EXPECT_EQ(accepted.output.find("loopback"), std::string::npos) << accepted.output;
  EXPECT_EQ(accepted.output.find("--users-file"), std::string::npos) << accepted.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
