// The network protocol's fixed points: version, line limit, error codes, and the typed field
// readers that turn a decoded JSON line into a ProtocolError naming what was wrong.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace drm1::protocol {

inline constexpr int kProtocolVersion = 1;
/// Longest line a peer may send, newline included.
inline constexpr std::size_t kMaxLineBytes = 65536;

enum class ErrorCode {
  BadJson,
  NotObject,
  MissingField,
  BadType,
  BadNumber,
  BadValue,
  UnknownType,
  HelloRequired,
  AlreadyWelcomed,
  BadProtocol,
  UnknownMission,
  BadToken,
  UnknownSession,
  UnknownVessel,
  UnknownKey,
  Forbidden,
  NotOwner,
  Claimed,
  NotFound,
  BadName,
  LineTooLong,
  RateLimited,
  Busy,
  ServerFull,
  ScenarioError,
  UnknownClass,
  NameTaken,
  BadConfig,
  BadPlace,
  Refused,
  Internal,
};

std::string_view to_string(ErrorCode c);
/// Every code, in the order PROTOCOL.md lists them (tests check the document against this).
std::span<const ErrorCode> all_error_codes();

/// A refusal: becomes {"type":"error","code":..,"message":..}.
struct ProtocolError : std::runtime_error {
  ProtocolError(ErrorCode c, std::string message)
      : std::runtime_error(std::move(message)), code(c) {}
  ErrorCode code;
};

/// Decodes one line. Throws ProtocolError(BadJson / NotObject / BadNumber).
nlohmann::json parse_line(std::string_view line);

/// Typed access to a message's fields; each throws ProtocolError naming the field.
std::string require_string(const nlohmann::json& m, const char* field, std::size_t max_len = 256);
std::optional<std::string> optional_string(const nlohmann::json& m, const char* field,
                                           std::size_t max_len = 256);
double require_number(const nlohmann::json& m, const char* field, double lo, double hi);
std::optional<double> optional_number(const nlohmann::json& m, const char* field, double lo,
                                      double hi);
std::int64_t require_integer(const nlohmann::json& m, const char* field, std::int64_t lo,
                             std::int64_t hi);
bool optional_bool(const nlohmann::json& m, const char* field, bool fallback);
/// A fixed-length array of numbers, each in [lo, hi].
std::optional<std::vector<double>> optional_vector(const nlohmann::json& m, const char* field,
                                                   std::size_t length, double lo, double hi);
/// An array of strings (each at most max_len), at most max_items.
std::optional<std::vector<std::string>> optional_string_list(const nlohmann::json& m,
                                                             const char* field,
                                                             std::size_t max_items,
                                                             std::size_t max_len = 128);
/// The message's `id`: absent, a string (at most 128 chars) or an integer.
nlohmann::json message_id(const nlohmann::json& m);

/// Save, mission and scenario names: [A-Za-z0-9_-], 1..64 characters.
bool is_safe_name(std::string_view name);

/// Reply builders.
nlohmann::json ok_reply(const nlohmann::json& id);
nlohmann::json error_reply(const nlohmann::json& id, ErrorCode code, std::string_view message);

/// One line to send: compact JSON and a newline. Invalid UTF-8 is replaced, never thrown.
std::string to_line(const nlohmann::json& message);

}  // namespace drm1::protocol
