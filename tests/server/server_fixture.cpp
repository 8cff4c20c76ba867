// The in-process test server and the blocking line client.
#include "server_fixture.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <future>
#include <stdexcept>

namespace drm1::test {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

server::ServerOptions test_options() {
  server::ServerOptions o;
  o.host = "127.0.0.1";
  o.port = 0;
  o.admin_token = kAdminToken;
  o.mission.autosave_period_s = 0;
  return o;
}

server::ServerOptions http_test_options() {
  auto o = test_options();
  o.http = true;
  return o;
}

TestServer::TestServer(server::ServerOptions options, const std::string& scenario, bool resume) {
  server_ = std::make_unique<server::Server>(io_, std::move(options));
  server_->add_mission(server_->make_mission("main", scenario, resume));
  server_->listen();
  port_ = server_->port();
  thread_ = std::thread([this] { io_.run(); });
}

TestServer::~TestServer() {
  server::asio::post(io_, [this] { server_->shutdown("test over"); });
  thread_.join();
  server_.reset();
}

server::Mission& TestServer::mission() {
  return *server_->find_mission("main");
}

void TestServer::on_io(const std::function<void()>& f) {
  std::promise<void> done;
  server::asio::post(io_, [&] {
    f();
    done.set_value();
  });
  done.get_future().wait();
}

LineClient::LineClient(unsigned short port, int receive_buffer_bytes) {
  fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd_ < 0) throw std::runtime_error("socket() failed");
  if (receive_buffer_bytes > 0)
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd_);
    throw std::runtime_error("connect() to 127.0.0.1 failed");
  }
}

LineClient::~LineClient() {
  close();
}

void LineClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void LineClient::send_raw(const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error("send() failed: the server closed the connection");
    sent += static_cast<std::size_t>(n);
  }
}

std::optional<std::string> LineClient::read_message(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (auto nl = buffer_.find('\n'); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (eof_ || fd_ < 0) return std::nullopt;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
      continue;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

std::optional<json> MessageClient::next(std::chrono::milliseconds timeout) {
  if (!kept_.empty()) {
    json j = std::move(kept_.front());
    kept_.pop_front();
    return j;
  }
  auto line = read_message(timeout);
  if (!line) return std::nullopt;
  return json::parse(*line);
}

json MessageClient::request(json m, std::chrono::milliseconds timeout) {
  const int id = next_id_++;
  m["id"] = id;
  send(m);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) break;
    auto line = read_message(left);
    if (!line) break;
    json j = json::parse(*line);
    if (j.contains("id") && j["id"] == id) return j;
    kept_.push_back(std::move(j));
  }
  throw std::runtime_error("no reply to " + m.dump());
}

std::optional<json> MessageClient::wait_for(const std::function<bool(const json&)>& pred,
                                            std::chrono::milliseconds timeout) {
  while (!kept_.empty()) {
    json j = std::move(kept_.front());
    kept_.pop_front();
    if (pred(j)) return j;
  }
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    auto line = read_message(left);
    if (!line) return std::nullopt;
    json j = json::parse(*line);
    if (pred(j)) return j;
  }
}

json MessageClient::hello(const std::string& name, const json& extra) {
  json m = {{"type", "hello"}, {"protocol", 1}, {"name", name}};
  m.update(extra);
  return request(m);
}

void subscribe_to_ticks(MessageClient& c) {
  // Asked above the tick rate, the server streams every tick.
  const json ok = c.request(
      {{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", 1000}, {"fields", {"status"}}});
  if (ok.value("type", "") != "ok") throw std::runtime_error("subscribe refused: " + ok.dump());
}

json wait_for_tick(MessageClient& c, std::int64_t tick, std::chrono::milliseconds timeout) {
  const auto state = c.wait_for(
      [tick](const json& j) {
        return j.value("type", "") == "state" && j["tick"].get<std::int64_t>() >= tick;
      },
      timeout);
  if (!state) throw std::runtime_error("no state of tick " + std::to_string(tick) + " or later");
  return *state;
}

json ask_each_tick_until(MessageClient& c, const json& m,
                         const std::function<bool(const json&)>& pred,
                         std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    json reply = c.request(m);
    if (pred(reply) || Clock::now() >= deadline) return reply;
    if (!reply.contains("tick"))
      throw std::runtime_error("a reply without its tick: " + reply.dump());
    wait_for_tick(c, reply["tick"].get<std::int64_t>() + 1);
  }
}

bool MessageClient::closed_by_server(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (!read_message(std::chrono::milliseconds(50)) && eof()) return true;
  }
  return eof();
}

}  // namespace drm1::test
