// Applying world commands: one case per kind, dispatched on the variant.
#include "world/commands.hpp"

#include "world/gnc/nav_modes.hpp"
#include "world/scenario/spawn.hpp"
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
  if (!v) return {false, "no vessel named '" + c.vessel + "'", Refusal::UnknownVessel};
  if (c.main) v->set_group_level(ThrusterGroup::Main, *c.main);
  if (c.hover) v->set_group_level(ThrusterGroup::Hover, *c.hover);
  if (c.retro) v->set_group_level(ThrusterGroup::Retro, *c.retro);
  if (c.rcs_rot) v->controls().rcs_rotation = to_vec3(*c.rcs_rot);
  if (c.rcs_lin) v->controls().rcs_translation = to_vec3(*c.rcs_lin);
  if (c.rcs_mode) v->set_rcs_mode(*c.rcs_mode);
  if (c.nav) v->set_nav_mode(*c.nav);
  return {true, {}};
}

Refusal refusal_of(scenario::SpawnRefusal r) {
  switch (r) {
    case scenario::SpawnRefusal::UnknownClass:
      return Refusal::UnknownClass;
    case scenario::SpawnRefusal::BadName:
      return Refusal::BadName;
    case scenario::SpawnRefusal::NameTaken:
      return Refusal::NameTaken;
    case scenario::SpawnRefusal::BadConfig:
      return Refusal::BadConfig;
    case scenario::SpawnRefusal::BadPlace:
      return Refusal::BadPlace;
    case scenario::SpawnRefusal::UnknownVessel:
      return Refusal::UnknownVessel;
  }
  return Refusal::Refused;
}

CommandOutcome apply_one(World& world, const SpawnCommand& c) {
  scenario::SpawnRequest r{c.class_name, c.name, c.config, std::nullopt, std::nullopt};
  if (c.at) r.at = scenario::SpawnAt{c.at->lon_deg, c.at->lat_deg, c.at->heading_deg, c.at->agl_m};
  if (c.near) r.near = scenario::SpawnNear{c.near->vessel, to_vec3(c.near->offset_m)};
  const scenario::SpawnResult res = scenario::spawn_vessel(world, r);
  if (res.refusal) return {false, res.message, refusal_of(*res.refusal), 0};
  return {true, res.message, Refusal::Refused, res.vessel->id()};
}

CommandOutcome apply_one(World& world, const DeleteCommand& c) {
  if (!world.delete_vessel(c.vessel))
    return {false, "no vessel named '" + c.vessel + "'", Refusal::UnknownVessel, 0};
  return {true, "'" + c.vessel + "' deleted"};
}

}  // namespace

CommandOutcome apply_command(World& world, const WorldCommand& command) {
  return std::visit([&](const auto& c) { return apply_one(world, c); }, command);
}

}  // namespace drm1
