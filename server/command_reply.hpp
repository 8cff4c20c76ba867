// The reply a session gets once the tick thread has applied a world command that names a vessel.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "server/mission_commands.hpp"

namespace drm1::server {

/// A refusal's error code, or `ok` {vessel, tick} plus what `extend` adds from the outcome. A
/// crew refusal is `refused` with its `reason` (UMMu's return codes: PROTOCOL.md, Crew).
std::function<void(AppliedCommand)> vessel_reply(
    std::function<void(nlohmann::json)> reply, nlohmann::json id, std::string vessel,
    void (*extend)(nlohmann::json&, const CommandOutcome&, const nlohmann::json&));

}  // namespace drm1::server
