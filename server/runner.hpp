// The headless runner (`drm1-server run`): steps a scenario as fast as the machine allows,
// presses keys at given mission times, and reports.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/telemetry.hpp"
#include "world/vessels/keys.hpp"

namespace drm1::server {

/// --key VESSEL:KEY[@SIMTIME]; KEY may carry modifiers: "shift+c", "ctrl+num8".
struct KeySpec {
  std::string vessel;
  KeyPress key;
  double at_s = 0.0;
};

/// Parses a --key argument; nullopt with `error` set when it is malformed.
std::optional<KeySpec> parse_key_spec(std::string_view text, std::string& error);

struct RunOptions {
  std::string scenario_path;
  std::optional<double> until_s;  // stop at this mission time
  bool until_landed = false;      // stop once the keyed vessels (or all) are down
  /// Safety cap for --until landed: two sols is ample for any descent from orbit.
  double max_mission_time_s = 2 * 88775.244;
  std::vector<KeySpec> keys;
  std::uint64_t seed = 1;
};

struct RunResult {
  protocol::RunReport report;
  bool reached_goal = true;             // false when --until landed hit the cap
  std::vector<std::string> key_errors;  // keys a vessel refused, with the reason
};

/// Loads the scenario and runs it. Throws std::runtime_error (or ScenarioError) with a message
/// for the user when the scenario cannot be read or loaded.
RunResult run_headless(const RunOptions& options);

/// Reads a whole file; throws std::runtime_error naming the file when it cannot.
std::string read_text_file(const std::string& path);
/// Writes `text` to `path` atomically (temporary file, then rename).
void write_text_file_atomic(const std::string& path, std::string_view text);

}  // namespace drm1::server
