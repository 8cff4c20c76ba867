// libFuzzer target: a bot script. A refusal must be a ParseError naming the line; anything else
// escaping the parser (an exception of another kind, a crash, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "client_cli/bot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::map<std::string, std::string> vars{{"vessel", "cargo_lander1"}};
  try {
    drm1::client::bot::parse(text, vars, "fuzz.bot");
  } catch (const drm1::client::bot::ParseError&) {
  }
  return 0;
}
