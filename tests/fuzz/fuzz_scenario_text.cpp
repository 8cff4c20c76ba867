// libFuzzer target: a scenario file's text. A refusal must be a ScenarioError (file, line, what
// was expected); a document that no scenario text can carry is refused by the writer with
// std::invalid_argument. An accepted document must write, read back the same, and write the same
// bytes again: saves are this writer's output, and a save that reads back differently is lost.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "world/scenario/scenario_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using drm1::scenario::ScenarioError;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  drm1::scenario::ScenarioDoc doc;
  try {
    doc = drm1::scenario::parse_scenario(text, "fuzz.scn");
  } catch (const ScenarioError&) {
    return 0;
  }
  std::string written;
  try {
    written = drm1::scenario::write_scenario(doc);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  drm1::scenario::ScenarioDoc reread;
  try {
    reread = drm1::scenario::parse_scenario(written, "written.scn");
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n--- written ---\n%s\n", e.what(), written.c_str());
    std::fputs("the writer's own output was refused by the reader\n", stderr);
    std::abort();
  }
  if (drm1::scenario::write_scenario(reread) != written) {
    std::fprintf(stderr, "--- written ---\n%s\n", written.c_str());
    std::fputs("written, read and written again, the text changed\n", stderr);
    std::abort();
  }
  return 0;
}
