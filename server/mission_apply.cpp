// The tick thread's side of mission commands: each kind applied by its own overload, chosen by
// std::visit on the queued value, so what runs is always one of these and never a closure.
#include <algorithm>

#include "render/capture_scene.hpp"
#include "server/mission.hpp"
#include "world/world.hpp"

namespace drm1::server {

CommandResult Mission::apply(MissionCommand& c, std::int64_t tick) {
  return std::visit([&](auto& command) { return apply(command, tick); }, c);
}

CommandResult Mission::apply(const WorldCommand& c, std::int64_t) {
  return apply_command(*world_, c);
}

CommandResult Mission::apply(const SetWarp& c, std::int64_t) {
  warp_requested_ = std::clamp(c.factor, 0.0, options_.max_warp);
  return {};
}

CommandResult Mission::apply(const SetPaused& c, std::int64_t) {
  paused_ = c.paused;
  sim_owed_s_ = 0.0;
  return {};
}

CommandResult Mission::apply(const SaveMission& c, std::int64_t) {
  // A failed save is the sender's to hear about, not a failed command.
  try {
    return SaveResult{write_save(c.name), {}};
  } catch (const std::exception& e) {
    return SaveResult{{}, e.what()};
  }
}

CommandResult Mission::apply(LoadWorld& c, std::int64_t) {
  replace_world(std::move(c.world), std::move(c.original));
  return {};
}

CommandResult Mission::apply(const HudRequest& c, std::int64_t) {
  HudResult r;
  const Vessel* v = world_->vessel_named(c.vessel);
  if (!v) return r;
  r.vessel_found = true;
  r.class_name = std::string(v->class_name());
  r.panels = v->hud(*world_);
  r.has_hud = !r.panels.empty();
  return r;
}

CommandResult Mission::apply(const RenderRequest& c, std::int64_t tick) {
  // Capturing costs microseconds; requests of one tick share one capture (the HUD text, when
  // asked for, is per vessel). Drawing happens on the render thread, after the reply sink.
  if (!capture_ || capture_tick_ != tick || capture_hud_for_ != c.hud_for) {
    auto fresh =
        std::make_shared<render::SceneSnapshot>(render::capture_scene(*world_, {c.hud_for}));
    fresh->tick = tick;
    capture_ = std::move(fresh);
    capture_tick_ = tick;
    capture_hud_for_ = c.hud_for;
  }
  return RenderCapture{capture_, c.job};
}

}  // namespace drm1::server
