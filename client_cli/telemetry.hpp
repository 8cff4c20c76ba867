// The client's view of a mission, fed by the server's messages: the newest vessel records, the
// mission clock and the events seen, addressed by the names bots and `record` use.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace drm1::client {

using nlohmann::json;

/// Mission-wide values a reference may name without a vessel: `t`, `tick`, `mjd`, `warp`,
/// `warp_requested`, `paused`.
bool is_global_name(std::string_view name);

/// Follows a dotted path ("touchdown.miss_m", "events.0.event") into a JSON value; numeric
/// segments index arrays. nullptr when any step is missing.
const json* lookup_path(const json& root, std::string_view path);

/// Splits a reference "VESSEL.path" at its first dot; a global name has an empty vessel.
std::pair<std::string, std::string> split_reference(std::string_view ref);

class Telemetry {
 public:
  /// Takes in any server message: `state` replaces the vessel records it carries, `event`
  /// adds to the events seen, and anything with `tick`/`t` moves the clock forward.
  void update(const json& message);

  /// Mission time of the newest message, once one has arrived.
  std::optional<double> time() const;

  /// The newest record of a vessel, or nullptr.
  const json* vessel(std::string_view name) const;

  /// A reference as bots write it: "t", "warp", "cargo_lander1.touchdown.miss_m".
  const json* lookup(std::string_view ref) const;

  /// Has the vessel had this event, by an `event` message or in its record's `events`?
  bool has_event(std::string_view vessel, std::string_view event) const;

 private:
  json globals_ = json::object();
  std::map<std::string, json, std::less<>> vessels_;
  std::map<std::string, std::set<std::string, std::less<>>, std::less<>> events_;
};

}  // namespace drm1::client
