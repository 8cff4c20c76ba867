// The manual's crew keys (section 2: UMMu's m b 7 8 9 p), shared by every vessel with a cabin.
#include <array>
#include <utility>

#include "world/vessels/vessel.hpp"

namespace drm1 {
namespace {

KeyResult add_from_roster(Vessel& v, StepContext& ctx) {
  const auto m = std::as_const(v).cabin()->next_from_roster();
  if (!m) return KeyResult::refused("the whole roster is aboard");
  return ctx.world.crew_add(v, *m).key_result();
}

KeyResult select(Vessel& v, int direction) {
  CrewCabin& c = *v.cabin();
  if (c.members.empty()) return KeyResult::refused("nobody aboard");
  c.select_next(direction);
  const CrewMember& m = *c.selected_member();
  return KeyResult::ok("selected " + m.name + " (" + std::string(to_string(m.role)) + ")");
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
     [](Vessel& v, StepContext& c) {
       return c.world.set_airlock(v, !std::as_const(v).cabin()->airlock_open).key_result();
     }},
    {"7", false, false,
     "the selected member goes out (EVA), or across to a docked vessel with its airlock open",
     [](Vessel& v, StepContext& c) {
       const CrewMember* m = std::as_const(v).cabin()->selected_member();
       if (!m) return KeyResult::refused("nobody aboard");
       const std::string name = m->name;  // the EVA takes the member out of the cabin
       return c.world.crew_eva(v, name).key_result();
     }},
}};

}  // namespace

std::span<const KeyBinding> Vessel::cabin_keys() {
  return kCabinKeys;
}

}  // namespace drm1
