// The manual's crew keys (section 2: UMMu's m b 7 8 9 p), shared by every vessel with a cabin.
#include <array>
#include <utility>

#include "world/vessels/vessel.hpp"

namespace drm1 {
namespace {

KeyResult as_key(const CrewResult& r) {
  return {r.ok, r.message};
}

KeyResult add_from_roster(Vessel& v, StepContext& ctx) {
  CrewCabin& c = *v.cabin();
  if (c.full()) return KeyResult::refused("every seat is taken (" + std::to_string(c.seats) + ")");
  auto m = c.next_from_roster();
  if (!m) return KeyResult::refused("the whole roster is aboard");
  if (ctx.world.vessel_named(m->name))
    return KeyResult::refused("'" + m->name + "' is outside as a vessel of that name");
  c.members.push_back(*m);
  ctx.world.emit_crew_event(v, "crew_added", m->name);
  return KeyResult::ok(m->name + " (" + std::string(to_string(m->role)) + ") aboard");
}

KeyResult select(Vessel& v, int direction) {
  CrewCabin& c = *v.cabin();
  if (c.members.empty()) return KeyResult::refused("nobody aboard");
  c.select_next(direction);
  const CrewMember& m = *c.selected_member();
  return KeyResult::ok("selected " + m.name + " (" + std::string(to_string(m.role)) + ")");
}

KeyResult toggle_airlock(Vessel& v, StepContext& ctx) {
  CrewCabin& c = *v.cabin();
  c.airlock_open = !c.airlock_open;
  ctx.world.emit_event(v, c.airlock_open ? "airlock_opened" : "airlock_closed");
  return KeyResult::ok(c.airlock_open ? "airlock open" : "airlock closed");
}

const std::array<KeyBinding, 6> kCabinKeys = {{
    {"m", false, false, "add a crew member (the next of the roster)",
     [](Vessel& v, StepContext& c) { return add_from_roster(v, c); }},
    {"b", false, false, "crew information on the HUD (toggle)",
     [](Vessel& v, StepContext&) {
       CrewCabin& c = *v.cabin();
       c.show_info = !c.show_info;
       return KeyResult::ok(c.show_info ? "crew page on" : "crew page off");
     }},
    {"8", false, false, "select the next crew member",
     [](Vessel& v, StepContext&) { return select(v, +1); }},
    {"9", false, false, "select the previous crew member",
     [](Vessel& v, StepContext&) { return select(v, -1); }},
    {"p", false, false, "open / close the airlock",
     [](Vessel& v, StepContext& c) { return toggle_airlock(v, c); }},
    {"7", false, false,
     "the selected member goes out (EVA), or across to a docked vessel with its airlock open",
     [](Vessel& v, StepContext& c) {
       const CrewMember* m = std::as_const(v).cabin()->selected_member();
       if (!m) return KeyResult::refused("nobody aboard");
       const std::string name = m->name;  // the EVA takes the member out of the cabin
       return as_key(c.world.crew_eva(v, name));
     }},
}};

}  // namespace

std::span<const KeyBinding> Vessel::cabin_keys() {
  return kCabinKeys;
}

}  // namespace drm1
