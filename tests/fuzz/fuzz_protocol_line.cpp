// libFuzzer target: one line from a client, through the decoder, the typed field readers and
// the world-command validation every key/control/spawn/crew/cargo handler uses. A refusal must be
// a ProtocolError; anything else escaping is a finding. Accepted input must also round-trip:
// a decoded message re-encodes to a line that decodes to the same JSON, and an accepted world
// command written as data (the journal's and the bots' form) decodes to the same command.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "protocol/wire.hpp"
#include "server/command_json.hpp"

namespace {

using drm1::protocol::ProtocolError;
using nlohmann::json;

[[noreturn]] void finding(const char* what) {
  std::fputs(what, stderr);
  std::fputc('\n', stderr);
  std::abort();
}

void read_every_field_kind(const json& m) {
  namespace p = drm1::protocol;
  try {
    p::message_id(m);
  } catch (const ProtocolError&) {
  }
  try {
    p::require_string(m, "type", 32);
  } catch (const ProtocolError&) {
  }
  try {
    p::optional_string(m, "vessel");
  } catch (const ProtocolError&) {
  }
  try {
    p::require_number(m, "warp", 0.0, 1e5);
  } catch (const ProtocolError&) {
  }
  try {
    p::require_integer(m, "version", 0, 1000);
  } catch (const ProtocolError&) {
  }
  try {
    p::optional_bool(m, "shift", false);
  } catch (const ProtocolError&) {
  }
  try {
    p::optional_vector(m, "at", 3, -1e7, 1e7);
  } catch (const ProtocolError&) {
  }
  try {
    p::optional_string_list(m, "vessels", 64);
  } catch (const ProtocolError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  json m;
  try {
    m = drm1::protocol::parse_line(line);
  } catch (const ProtocolError&) {
    return 0;
  }
  if (drm1::protocol::parse_line(drm1::protocol::to_line(m)) != m)
    finding("a decoded line did not survive being written and read again");
  if (!m.is_object()) return 0;
  read_every_field_kind(m);
  drm1::WorldCommand command;
  try {
    command = drm1::server::world_command_from_json(m);
  } catch (const ProtocolError&) {
    return 0;
  }
  const json written = drm1::server::to_json(command);
  json again;
  try {
    again = drm1::server::to_json(drm1::server::world_command_from_json(written));
  } catch (const ProtocolError& e) {
    std::fprintf(stderr, "%s\n%s\n", written.dump().c_str(), e.what());
    finding("an accepted command, written as data, was refused when read back");
  }
  if (again != written) {
    std::fprintf(stderr, "%s\n%s\n", written.dump().c_str(), again.dump().c_str());
    finding("an accepted command, written as data, read back as another command");
  }
  return 0;
}
