// Client and LineConnection over a real loopback socket against a scripted peer: replies
// matched by id among streamed messages, long lines, CRLF, errors, silence and closing.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "client_cli/cli.hpp"
#include "client_cli/client.hpp"
#include "client_cli/commands.hpp"
#include "client_cli/errors.hpp"

using namespace drm1::client;
using namespace std::chrono_literals;

namespace {

// What the peer writes back to one line (several lines, or nothing), and whether it then closes.
struct Reply {
  std::string text;
  bool close = false;
};

// Accepts one connection and answers each line it reads with `respond`.
class ScriptedPeer {
 public:
  using Respond = std::function<Reply(const json&)>;

  explicit ScriptedPeer(Respond respond) : respond_(std::move(respond)) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    socklen_t len = sizeof addr;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    ::listen(listen_fd_, 1);
    thread_ = std::thread([this] { serve(); });
  }

  ~ScriptedPeer() {
    ::shutdown(listen_fd_, SHUT_RDWR);
    ::close(listen_fd_);
    thread_.join();
  }

  std::uint16_t port() const { return port_; }

 private:
  void serve() {
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) return;
    std::string buffer;
    char chunk[4096];
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
      std::size_t nl;
      bool closed = false;
      while ((nl = buffer.find('\n')) != std::string::npos) {
        const json m = json::parse(buffer.substr(0, nl));
        buffer.erase(0, nl + 1);
        const Reply out = respond_(m);
        std::size_t sent = 0;
        while (sent < out.text.size()) {
          const ssize_t w = ::write(fd, out.text.data() + sent, out.text.size() - sent);
          if (w <= 0) break;
          sent += static_cast<std::size_t>(w);
        }
        if (out.close) {
          closed = true;
          break;
        }
      }
      if (closed) break;
    }
    ::close(fd);
  }

  Respond respond_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

ClientOptions options(std::uint16_t port) {
  ClientOptions o;
  o.port = port;
  o.timeout = 2000ms;
  return o;
}

std::string line(const json& j) { return j.dump() + "\n"; }

}  // namespace

TEST(ClientSocket, RepliesAreMatchedByIdAndStreamedMessagesKeepTheirOrder) {
  ScriptedPeer peer([](const json& m) -> Reply {
    if (m["type"] == "hello") {
      EXPECT_EQ(m["protocol"], 1);
      EXPECT_EQ(m["name"], "drm1-cli");
      EXPECT_FALSE(m.contains("role"));
      return {line({{"type", "welcome"}, {"id", m["id"]}, {"role", "pilot"}, {"tick", 1}, {"t", 0.02}})};
    }
    // Two streamed messages, then the reply (with CRLF, which the protocol allows).
    return {line({{"type", "event"}, {"vessel", "v"}, {"event", "claimed"}}) +
            line({{"type", "state"}, {"tick", 2}, {"t", 0.04}, {"vessels", json::array()}}) +
            json({{"type", "ok"}, {"id", m["id"]}, {"vessel", "v"}}).dump() + "\r\n"};
  });
  Client c(options(peer.port()));
  const json welcome = c.connect_and_hello();
  EXPECT_EQ(welcome["role"], "pilot");
  EXPECT_FALSE(c.is_admin());
  const json ok = c.request({{"type", "claim"}, {"vessel", "v"}});
  EXPECT_EQ(ok["vessel"], "v");
  auto first = c.next_message(Clock::now() + 1s);
  auto second = c.next_message(Clock::now() + 1s);
  ASSERT_TRUE(first && second);
  EXPECT_EQ((*first)["type"], "event");
  EXPECT_EQ((*second)["type"], "state");
  EXPECT_FALSE(c.next_message(Clock::now() + 50ms));
}

TEST(ClientSocket, ALineOfSeveralMegabytesArrivesWhole) {
  const std::string big(5u << 20, 'A');
  ScriptedPeer peer([&](const json& m) -> Reply {
    return {line({{"type", "ok"}, {"id", m["id"]}, {"png_base64", big}})};
  });
  Client c(options(peer.port()));
  c.connect();
  const json r = c.request({{"type", "render"}});
  EXPECT_EQ(r["png_base64"].get<std::string>().size(), big.size());
}

TEST(ClientSocket, AnErrorReplyThrowsItsCode) {
  ScriptedPeer peer([](const json& m) -> Reply {
    return {line({{"type", "error"}, {"id", m["id"]}, {"code", "unknown_key"}, {"message", "no key 'z'"}})};
  });
  Client c(options(peer.port()));
  c.connect();
  try {
    c.request({{"type", "key"}});
    FAIL() << "no ServerError";
  } catch (const ServerError& e) {
    EXPECT_EQ(e.code, "unknown_key");
    EXPECT_STREQ(e.what(), "no key 'z'");
    EXPECT_EQ(describe_server_error(e.code, e.what()), "error unknown_key: no key 'z'");
  }
}

TEST(ClientSocket, SilenceIsATimeout) {
  ScriptedPeer peer([](const json&) -> Reply { return {}; });
  ClientOptions o = options(peer.port());
  o.timeout = 300ms;
  Client c(o);
  c.connect();
  const auto t0 = Clock::now();
  EXPECT_THROW(c.request({{"type", "ping"}}), TimeoutError);
  EXPECT_LT(Clock::now() - t0, 2s);
}

TEST(ClientSocket, AClosedConnectionIsAConnectionErrorWithTheServersReason) {
  ScriptedPeer peer([](const json&) -> Reply {
    return {line({{"type", "disconnect"}, {"reason", "flood"}, {"message", "too many messages"}}), true};
  });
  Client c(options(peer.port()));
  c.connect();
  c.send({{"type", "ping"}});
  auto m = c.next_message(Clock::now() + 1s);
  ASSERT_TRUE(m);
  EXPECT_EQ((*m)["type"], "disconnect");
  try {
    c.next_message(Clock::now() + 1s);
    FAIL() << "the connection did not close";
  } catch (const ConnectionError& e) {
    EXPECT_NE(std::string(e.what()).find("disconnect flood: too many messages"), std::string::npos) << e.what();
  }
}

TEST(ClientSocket, ThePeerClosingMidRequestIsAConnectionError) {
  ScriptedPeer peer([](const json& m) -> Reply { return {"", m["type"] == "ping"}; });
  Client c(options(peer.port()));
  c.connect();
  EXPECT_THROW(c.request({{"type", "ping"}}), ConnectionError);
}

TEST(ClientSocket, ConnectingWhereNobodyListensIsAConnectionError) {
  std::uint16_t port = 0;
  {
    ScriptedPeer peer([](const json&) -> Reply { return {"", true}; });
    port = peer.port();
    // Connect once so the peer's thread ends, then the port is closed.
    Client c(options(port));
    c.connect();
  }
  Client c(options(port));
  EXPECT_THROW(c.connect(), ConnectionError);
}

namespace {

// A PNG signature and 40 more bytes (0, 1, ... 39), in base64.
const char* kPngBase64 = "iVBORw0KGgoAAQIDBAUGBwgJCgsMDQ4PEBESExQVFhcYGRobHB0eHyAhIiMkJSYn";

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(ClientSocket, RenderAsksAgainWhileBusyAndWritesTheDecodedPng) {
  int renders = 0;
  json asked;
  ScriptedPeer peer([&](const json& m) -> Reply {
    const std::string type = m["type"];
    if (type == "hello") return {line({{"type", "welcome"}, {"id", m["id"]}, {"role", "pilot"}, {"tick", 1}, {"t", 0.0}})};
    if (type == "render") {
      asked = m;
      if (++renders < 3) return {line({{"type", "error"}, {"id", m["id"]}, {"code", "busy"}, {"message", "later"}})};
      return {line({{"type", "ok"}, {"id", m["id"]}, {"png_base64", kPngBase64}, {"width", 320}, {"height", 200},
                    {"tick", 7}, {"t", 0.14}})};
    }
    return {line({{"type", "ok"}, {"id", m["id"]}}), type == "bye"};
  });
  const auto png = std::filesystem::temp_directory_path() / ("drm1_client_render_" + std::to_string(getpid()) + ".png");
  const Invocation inv = parse_command_line({"--port", std::to_string(peer.port()), "render", "cargo_lander1",
                                             "--camera", "chase", "--size", "320x200", "--hud", "-o", png.string()});
  std::ostringstream out, err;
  EXPECT_EQ(execute(inv, out, err), 0) << err.str();
  EXPECT_EQ(renders, 3);
  EXPECT_EQ(asked["width"], 320);
  EXPECT_EQ(asked["height"], 200);
  EXPECT_EQ(asked["hud"], true);
  EXPECT_EQ(asked["camera"], (json{{"mode", "chase"}, {"vessel", "cargo_lander1"}}));
  std::string expected("\x89PNG\r\n\x1a\n", 8);
  for (char c = 0; c < 40; ++c) expected += c;
  EXPECT_EQ(read_all(png), expected);
  std::filesystem::remove(png);
}

TEST(ClientSocket, RenderRefusesAReplyThatIsNotAPng) {
  ScriptedPeer peer([&](const json& m) -> Reply {
    const std::string type = m["type"];
    if (type == "hello") return {line({{"type", "welcome"}, {"id", m["id"]}, {"role", "pilot"}})};
    if (type == "render") return {line({{"type", "ok"}, {"id", m["id"]}, {"png_base64", "aGVsbG8="}})};
    return {line({{"type", "ok"}, {"id", m["id"]}}), type == "bye"};
  });
  const auto png = std::filesystem::temp_directory_path() / ("drm1_client_notpng_" + std::to_string(getpid()) + ".png");
  const Invocation inv = parse_command_line({"--port", std::to_string(peer.port()), "render", "v", "-o", png.string()});
  std::ostringstream out, err;
  EXPECT_EQ(execute(inv, out, err), 1);
  EXPECT_NE(err.str().find("holds no PNG"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(ClientSocket, CaptureWritesAFrameEachIntervalAndStopsOnceLanded) {
  double render_t = 0;
  ScriptedPeer peer([&](const json& m) -> Reply {
    const std::string type = m["type"];
    if (type == "hello") return {line({{"type", "welcome"}, {"id", m["id"]}, {"role", "pilot"}, {"tick", 0}, {"t", 0.0}})};
    if (type == "subscribe") {
      EXPECT_EQ(m["vessels"], json::array({"cargo_lander1"}));
      // Mission seconds 0..4, one state each; the lander is down at 4.
      std::string text = line({{"type", "ok"}, {"id", m["id"]}, {"rate", m["rate"]}});
      for (int t = 0; t <= 4; ++t)
        text += line({{"type", "state"}, {"tick", t * 50}, {"t", double(t)},
                      {"vessels", {{{"name", "cargo_lander1"}, {"status", t < 4 ? "flying" : "landed"}}}}});
      return {text};
    }
    if (type == "render") {
      const double t = render_t;
      render_t += 2;
      return {line({{"type", "ok"}, {"id", m["id"]}, {"png_base64", kPngBase64}, {"t", t}, {"tick", 0}})};
    }
    return {line({{"type", "ok"}, {"id", m["id"]}}), type == "bye"};
  });
  const auto dir = std::filesystem::temp_directory_path() / ("drm1_client_capture_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const Invocation inv = parse_command_line({"--port", std::to_string(peer.port()), "capture", "cargo_lander1",
                                             "--every", "2", "--out", dir.string()});
  std::ostringstream out, err;
  EXPECT_EQ(execute(inv, out, err), 0) << err.str();
  std::vector<std::string> frames;
  for (const auto& e : std::filesystem::directory_iterator(dir)) frames.push_back(e.path().filename().string());
  std::sort(frames.begin(), frames.end());
  EXPECT_EQ(frames, (std::vector<std::string>{"frame_00000.png", "frame_00001.png", "frame_00002.png"})) << out.str();
  EXPECT_EQ(read_all(dir / "frame_00002.png").substr(1, 3), "PNG");
  std::filesystem::remove_all(dir);
}
