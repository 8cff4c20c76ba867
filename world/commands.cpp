// Applying world commands: one case per kind, dispatched on the variant.
#include "world/commands.hpp"

#include "world/gnc/nav_modes.hpp"
#include "world/world.hpp"

namespace drm1 {

namespace {

Vec3 to_vec3(const std::array<double, 3>& a) {
  return Vec3(a[0], a[1], a[2]);
}

CommandOutcome apply_one(World& world, const KeyCommand& c) {
  const KeyResult r = world.press_key(c.vessel, c.key);
  return {r.accepted, r.message};
}

CommandOutcome apply_one(World& world, const ControlCommand& c) {
  Vessel* v = world.find_vessel(c.vessel);
  if (!v) return {false, "no vessel named '" + c.vessel + "'"};
  if (c.main) v->set_group_level(ThrusterGroup::Main, *c.main);
  if (c.hover) v->set_group_level(ThrusterGroup::Hover, *c.hover);
  if (c.retro) v->set_group_level(ThrusterGroup::Retro, *c.retro);
  if (c.rcs_rot) v->controls().rcs_rotation = to_vec3(*c.rcs_rot);
  if (c.rcs_lin) v->controls().rcs_translation = to_vec3(*c.rcs_lin);
  if (c.rcs_mode) v->set_rcs_mode(*c.rcs_mode);
  if (c.nav) v->set_nav_mode(*c.nav);
  return {true, {}};
}

}  // namespace

CommandOutcome apply_command(World& world, const WorldCommand& command) {
  return std::visit([&](const auto& c) { return apply_one(world, c); }, command);
}

}  // namespace drm1
