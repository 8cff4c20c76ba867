// Protocol error codes and the field readers every message decoder shares.
#include "protocol/wire.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace drm1::protocol {

namespace {

constexpr std::array kCodes = {
    std::pair{ErrorCode::BadJson, "bad_json"},
    std::pair{ErrorCode::NotObject, "not_object"},
    std::pair{ErrorCode::MissingField, "missing_field"},
    std::pair{ErrorCode::BadType, "bad_type"},
    std::pair{ErrorCode::BadNumber, "bad_number"},
    std::pair{ErrorCode::BadValue, "bad_value"},
    std::pair{ErrorCode::UnknownType, "unknown_type"},
    std::pair{ErrorCode::HelloRequired, "hello_required"},
    std::pair{ErrorCode::AlreadyWelcomed, "already_welcomed"},
    std::pair{ErrorCode::BadProtocol, "bad_protocol"},
    std::pair{ErrorCode::UnknownMission, "unknown_mission"},
    std::pair{ErrorCode::BadToken, "bad_token"},
    std::pair{ErrorCode::UnknownSession, "unknown_session"},
    std::pair{ErrorCode::UnknownVessel, "unknown_vessel"},
    std::pair{ErrorCode::UnknownKey, "unknown_key"},
    std::pair{ErrorCode::Forbidden, "forbidden"},
    std::pair{ErrorCode::NotOwner, "not_owner"},
    std::pair{ErrorCode::Claimed, "claimed"},
    std::pair{ErrorCode::NotFound, "not_found"},
    std::pair{ErrorCode::BadName, "bad_name"},
    std::pair{ErrorCode::LineTooLong, "line_too_long"},
    std::pair{ErrorCode::RateLimited, "rate_limited"},
    std::pair{ErrorCode::Busy, "busy"},
    std::pair{ErrorCode::ServerFull, "server_full"},
    std::pair{ErrorCode::ScenarioError, "scenario_error"},
    std::pair{ErrorCode::UnknownClass, "unknown_class"},
    std::pair{ErrorCode::NameTaken, "name_taken"},
    std::pair{ErrorCode::BadConfig, "bad_config"},
    std::pair{ErrorCode::BadPlace, "bad_place"},
    std::pair{ErrorCode::Refused, "refused"},
    std::pair{ErrorCode::Internal, "internal"},
};

constexpr std::array<ErrorCode, kCodes.size()> code_list() {
  std::array<ErrorCode, kCodes.size()> out{};
  for (std::size_t i = 0; i < kCodes.size(); ++i) out[i] = kCodes[i].first;
  return out;
}
constexpr auto kCodeList = code_list();

// nlohmann turns 1e999 into infinity; JSON has no such number, so a peer that sends one is
// refused rather than letting an infinity reach the world.
bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& e : j)
      if (!all_finite(e)) return false;
  return true;
}

const nlohmann::json& field(const nlohmann::json& m, const char* name) {
  auto it = m.find(name);
  if (it == m.end())
    throw ProtocolError(ErrorCode::MissingField, std::string("missing field '") + name + "'");
  return *it;
}

std::string type_error(const char* name, const char* expected, const nlohmann::json& got) {
  return std::string("field '") + name + "' must be " + expected + ", got " + got.type_name();
}

std::string range_text(double lo, double hi) {
  auto fmt = [](double x) {
    nlohmann::json j = x;
    return j.dump();
  };
  return "[" + fmt(lo) + ", " + fmt(hi) + "]";
}

}  // namespace

std::string_view to_string(ErrorCode c) {
  for (auto [code, name] : kCodes)
    if (code == c) return name;
  return "internal";
}

std::span<const ErrorCode> all_error_codes() {
  return kCodeList;
}

// Python's json.dumps writes NaN and Infinity, JSON has neither: name that mistake exactly.
static bool has_non_finite_literal(std::string_view line) {
  bool in_string = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (line.substr(i, 3) == "NaN" || line.substr(i, 8) == "Infinity")
      return true;
  }
  return false;
}

nlohmann::json parse_line(std::string_view line) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::out_of_range&) {
    // 1e999: a number no double holds.
    throw ProtocolError(ErrorCode::BadNumber,
                        "numbers must be finite (that one overflows a double)");
  } catch (const nlohmann::json::exception&) {
    if (has_non_finite_literal(line))
      throw ProtocolError(ErrorCode::BadNumber,
                          "numbers must be finite (JSON has no NaN or Infinity)");
    throw ProtocolError(ErrorCode::BadJson,
                        "the line is not valid JSON (one UTF-8 JSON object per line)");
  }
  if (!j.is_object())
    throw ProtocolError(ErrorCode::NotObject,
                        std::string("expected a JSON object, got ") + j.type_name());
  if (!all_finite(j)) throw ProtocolError(ErrorCode::BadNumber, "numbers must be finite");
  return j;
}

std::string require_string(const nlohmann::json& m, const char* name, std::size_t max_len) {
  const auto& f = field(m, name);
  if (!f.is_string()) throw ProtocolError(ErrorCode::BadType, type_error(name, "a string", f));
  const auto& s = f.get_ref<const std::string&>();
  if (s.empty() || s.size() > max_len)
    throw ProtocolError(ErrorCode::BadValue, std::string("field '") + name + "' must have 1.." +
                                                 std::to_string(max_len) + " characters");
  return s;
}

std::optional<std::string> optional_string(const nlohmann::json& m, const char* name,
                                           std::size_t max_len) {
  if (!m.contains(name)) return std::nullopt;
  return require_string(m, name, max_len);
}

double require_number(const nlohmann::json& m, const char* name, double lo, double hi) {
  const auto& f = field(m, name);
  if (!f.is_number()) throw ProtocolError(ErrorCode::BadType, type_error(name, "a number", f));
  const double v = f.get<double>();
  if (!std::isfinite(v))
    throw ProtocolError(ErrorCode::BadNumber, std::string("field '") + name + "' must be finite");
  if (v < lo || v > hi)
    throw ProtocolError(ErrorCode::BadValue,
                        std::string("field '") + name + "' must be in " + range_text(lo, hi));
  return v;
}

std::optional<double> optional_number(const nlohmann::json& m, const char* name, double lo,
                                      double hi) {
  if (!m.contains(name)) return std::nullopt;
  return require_number(m, name, lo, hi);
}

std::int64_t require_integer(const nlohmann::json& m, const char* name, std::int64_t lo,
                             std::int64_t hi) {
  const auto& f = field(m, name);
  if (!f.is_number_integer())
    throw ProtocolError(ErrorCode::BadType, type_error(name, "an integer", f));
  if (f.is_number_unsigned() && f.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    throw ProtocolError(ErrorCode::BadValue, std::string("field '") + name + "' is too large");
  const auto v = f.get<std::int64_t>();
  if (v < lo || v > hi)
    throw ProtocolError(ErrorCode::BadValue, std::string("field '") + name + "' must be in [" +
                                                 std::to_string(lo) + ", " + std::to_string(hi) +
                                                 "]");
  return v;
}

bool optional_bool(const nlohmann::json& m, const char* name, bool fallback) {
  auto it = m.find(name);
  if (it == m.end()) return fallback;
  if (!it->is_boolean())
    throw ProtocolError(ErrorCode::BadType, type_error(name, "true or false", *it));
  return it->get<bool>();
}

std::optional<std::vector<double>> optional_vector(const nlohmann::json& m, const char* name,
                                                   std::size_t length, double lo, double hi) {
  auto it = m.find(name);
  if (it == m.end()) return std::nullopt;
  if (!it->is_array() || it->size() != length)
    throw ProtocolError(ErrorCode::BadType, std::string("field '") + name +
                                                "' must be an array of " + std::to_string(length) +
                                                " numbers");
  std::vector<double> out;
  for (const auto& e : *it) {
    if (!e.is_number())
      throw ProtocolError(ErrorCode::BadType,
                          std::string("field '") + name + "' must hold numbers");
    const double v = e.get<double>();
    if (!std::isfinite(v))
      throw ProtocolError(ErrorCode::BadNumber, std::string("field '") + name + "' must be finite");
    if (v < lo || v > hi)
      throw ProtocolError(ErrorCode::BadValue, std::string("field '") + name +
                                                   "' values must be in " + range_text(lo, hi));
    out.push_back(v);
  }
  return out;
}

std::optional<std::vector<std::string>> optional_string_list(const nlohmann::json& m,
                                                             const char* name,
                                                             std::size_t max_items,
                                                             std::size_t max_len) {
  auto it = m.find(name);
  if (it == m.end()) return std::nullopt;
  if (!it->is_array())
    throw ProtocolError(ErrorCode::BadType, type_error(name, "an array of strings", *it));
  if (it->size() > max_items)
    throw ProtocolError(ErrorCode::BadValue, std::string("field '") + name + "' holds at most " +
                                                 std::to_string(max_items) + " names");
  std::vector<std::string> out;
  for (const auto& e : *it) {
    if (!e.is_string())
      throw ProtocolError(ErrorCode::BadType,
                          std::string("field '") + name + "' must hold strings");
    const auto& s = e.get_ref<const std::string&>();
    if (s.empty() || s.size() > max_len)
      throw ProtocolError(ErrorCode::BadValue, std::string("names in '") + name +
                                                   "' must have 1.." + std::to_string(max_len) +
                                                   " characters");
    out.push_back(s);
  }
  return out;
}

nlohmann::json message_id(const nlohmann::json& m) {
  auto it = m.find("id");
  if (it == m.end()) return nullptr;
  if (it->is_number_integer()) return *it;
  if (it->is_string() && it->get_ref<const std::string&>().size() <= 128) return *it;
  throw ProtocolError(ErrorCode::BadType,
                      "field 'id' must be an integer or a string of at most 128 characters");
}

bool is_safe_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

nlohmann::json ok_reply(const nlohmann::json& id) {
  nlohmann::json j = {{"type", "ok"}};
  if (!id.is_null()) j["id"] = id;
  return j;
}

nlohmann::json error_reply(const nlohmann::json& id, ErrorCode code, std::string_view message) {
  nlohmann::json j = {{"type", "error"}, {"code", to_string(code)}, {"message", message}};
  if (!id.is_null()) j["id"] = id;
  return j;
}

std::string to_line(const nlohmann::json& message) {
  std::string s = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  s.push_back('\n');
  return s;
}

}  // namespace drm1::protocol
