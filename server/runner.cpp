// Headless run loop: advance to each key's time, apply it as a world command, stop on the goal,
// report.
#include "server/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "server/report.hpp"
#include "world/commands.hpp"
#include "world/scenario/scenario_world.hpp"

namespace drm1::server {

std::optional<KeySpec> parse_key_spec(std::string_view text, std::string& error) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    error = "--key '" + std::string(text) + "': expected VESSEL:KEY[@SIMTIME]";
    return std::nullopt;
  }
  KeySpec spec;
  spec.vessel = std::string(text.substr(0, colon));
  std::string_view key = text.substr(colon + 1);
  // '@' is also a key: only a trailing "@<number>" is a time.
  const auto at = key.rfind('@');
  if (at != std::string_view::npos && at > 0) {
    const std::string t(key.substr(at + 1));
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v) || v < 0) {
      error = "--key '" + std::string(text) + "': SIMTIME after '@' must be seconds >= 0";
      return std::nullopt;
    }
    spec.at_s = v;
    key = key.substr(0, at);
  }
  for (;;) {
    if (key.size() > 6 && key.substr(0, 6) == "shift+") {
      spec.key.shift = true;
      key.remove_prefix(6);
    } else if (key.size() > 5 && key.substr(0, 5) == "ctrl+") {
      spec.key.ctrl = true;
      key.remove_prefix(5);
    } else {
      break;
    }
  }
  spec.key.key = std::string(key);
  if (!is_valid_key_name(spec.key.key)) {
    error = "--key '" + std::string(text) + "': unknown key '" + spec.key.key +
            "' (single characters, up/down/left/right, num0..num9, num+ num- num* num/ num.)";
    return std::nullopt;
  }
  return spec;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text_file_atomic(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

namespace {

bool goal_vessels_down(const World& world, const std::vector<std::string>& names) {
  bool any = false;
  for (const auto& v : world.vessels()) {
    if (!names.empty() && std::find(names.begin(), names.end(), v->name()) == names.end()) continue;
    any = true;
    if (!v->landed() && !v->crashed()) return false;
  }
  return any;
}

}  // namespace

RunResult run_headless(const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  WorldOptions wopts;
  wopts.seed = options.seed;
  auto world = scenario::load_world(read_text_file(options.scenario_path), options.scenario_path, wopts);

  std::vector<KeySpec> keys = options.keys;
  std::stable_sort(keys.begin(), keys.end(),
                   [](const KeySpec& a, const KeySpec& b) { return a.at_s < b.at_s; });
  std::vector<std::string> goal;
  for (const auto& k : keys)
    if (std::find(goal.begin(), goal.end(), k.vessel) == goal.end()) goal.push_back(k.vessel);

  RunResult result;
  const double end_s = options.until_s ? *options.until_s
                                       : (options.until_landed ? options.max_mission_time_s : 0.0);
  std::size_t next_key = 0;
  constexpr double kGoalCheckS = 1.0;
  for (;;) {
    const double now = world->mission_time_s();
    while (next_key < keys.size() && keys[next_key].at_s <= now + 1e-9) {
      const KeySpec& k = keys[next_key++];
      // The value a client's `key` message becomes, applied the way the mission applies it.
      const CommandOutcome r = apply_command(*world, KeyCommand{k.vessel, k.key});
      if (!r.accepted) result.key_errors.push_back(k.vessel + ":" + k.key.key + ": " + r.message);
    }
    if (options.until_landed && goal_vessels_down(*world, goal)) break;
    if (now >= end_s - 1e-9) {
      result.reached_goal = !options.until_landed;
      break;
    }
    double slice = end_s - now;
    if (options.until_landed) slice = std::min(slice, kGoalCheckS);
    if (next_key < keys.size()) slice = std::min(slice, keys[next_key].at_s - now);
    world->advance(std::max(slice, world->options().dt_s));
  }

  protocol::RunReport& rep = result.report;
  rep.scenario = options.scenario_path;
  rep.seed = options.seed;
  rep.mission_time_s = world->mission_time_s();
  rep.mjd = world->mjd();
  rep.vessels = vessel_reports(*world);
  rep.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace drm1::server
