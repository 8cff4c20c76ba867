// Client: request/reply matching over one connection, with every other message queued in order.
#include "client_cli/client.hpp"

#include "client_cli/errors.hpp"

namespace drm1::client {

Client::Client(ClientOptions options) : options_(std::move(options)) {}

void Client::connect() {
  connection_.connect(options_.host, options_.port, options_.timeout, options_.tls);
}

json Client::connect_and_hello() {
  connect();
  json hello = {{"type", "hello"}, {"protocol", 1}, {"name", options_.name}};
  if (!options_.mission.empty()) hello["mission"] = options_.mission;
  if (options_.observer) hello["role"] = "observer";
  if (!options_.token.empty()) hello["token"] = options_.token;
  welcome_ = request(std::move(hello));
  return welcome_;
}

std::optional<json> Client::read_message(Clock::time_point deadline) {
  for (;;) {
    std::optional<std::string> line;
    try {
      line = connection_.read_line(deadline);
    } catch (const ConnectionError& e) {
      if (!disconnect_reason_.empty())
        throw ConnectionError(std::string(e.what()) + " (" + disconnect_reason_ + ")");
      throw;
    }
    if (!line) return std::nullopt;
    if (line->empty()) continue;
    json message = json::parse(*line, nullptr, false);
    if (message.is_discarded() || !message.is_object())
      throw ConnectionError("the server sent a line that is not a JSON object: " +
                            line->substr(0, 200));
    if (message.value("type", std::string{}) == "disconnect")
      disconnect_reason_ = "server said disconnect " + message.value("reason", std::string{"?"}) +
                           ": " + message.value("message", std::string{});
    return message;
  }
}

json Client::request(json message) {
  return request(std::move(message), options_.timeout);
}

json Client::request(json message, std::chrono::milliseconds timeout) {
  const std::int64_t id = next_id_++;
  message["id"] = id;
  const std::string type = message.value("type", std::string{});
  connection_.write_line(message.dump(), timeout);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    auto reply = read_message(deadline);
    if (!reply)
      throw TimeoutError("no reply to '" + type + "' within " + std::to_string(timeout.count()) +
                         " ms");
    const auto it = reply->find("id");
    if (it != reply->end() && *it == id) {
      if (reply->value("type", std::string{}) == "error")
        throw ServerError(reply->value("code", std::string{"?"}),
                          reply->value("message", std::string{}));
      return std::move(*reply);
    }
    // An error without an id answers a message we sent without one.
    pending_.push_back(std::move(*reply));
  }
}

std::optional<json> Client::next_message(Clock::time_point deadline) {
  if (!pending_.empty()) {
    json m = std::move(pending_.front());
    pending_.pop_front();
    return m;
  }
  return read_message(deadline);
}

void Client::send(const json& message) {
  connection_.write_line(message.dump(), options_.timeout);
}

void Client::bye() {
  if (!connection_.is_open()) return;
  try {
    request(json{{"type", "bye"}}, std::chrono::milliseconds(2000));
  } catch (const std::exception&) {
    // The server closes after its `ok`; whatever went wrong, we are leaving.
  }
  connection_.close();
}

std::string describe_server_error(const std::string& code, const std::string& message) {
  return "error " + code + ": " + message;
}

}  // namespace drm1::client
