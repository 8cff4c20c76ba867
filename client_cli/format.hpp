// Server messages in readable form for people at a terminal: state, lists, keys, events.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace drm1::client {

/// One line per vessel: name, class, status, position, heights, speeds, masses.
std::string format_vessel_line(const nlohmann::json& vessel);

/// A `state` message or `snapshot` reply: a header line (tick, time, warp) and the vessels,
/// each with its events, target and touchdown when it has them.
std::string format_state(const nlohmann::json& state, bool details = true);

/// A `list` reply as a table.
std::string format_list(const nlohmann::json& reply);

/// A `help` reply: a vessel's keys, or the message types.
std::string format_help(const nlohmann::json& reply);

/// Any streamed message (event, key_applied, notice, disconnect, error, state) as one or more
/// lines, for the shell.
std::string format_message(const nlohmann::json& message);

}  // namespace drm1::client
