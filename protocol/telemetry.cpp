// JSON encoding of telemetry and run reports.
#include "protocol/telemetry.hpp"

#include <nlohmann/json.hpp>

namespace drm1::protocol {

const std::vector<std::string>& vessel_field_names() {
  static const std::vector<std::string> kNames = {"name",
                                                  "id",
                                                  "class",
                                                  "status",
                                                  "owner",
                                                  "attitude",
                                                  "attached_to",
                                                  "docked",
                                                  "site",
                                                  "lon_deg",
                                                  "lat_deg",
                                                  "alt_m",
                                                  "agl_m",
                                                  "v_vertical_mps",
                                                  "v_horizontal_mps",
                                                  "mass_kg",
                                                  "propellant_kg",
                                                  "peak_g",
                                                  "events",
                                                  "elements",
                                                  "target",
                                                  "release_miss_m",
                                                  "touchdown",
                                                  "crew",
                                                  "consumables",
                                                  "cargo",
                                                  "extras"};
  return kNames;
}

void to_json(nlohmann::json& j, const ElementsReport& r) {
  j = {{"a_m", r.a_m},
       {"e", r.e},
       {"i_deg", r.i_deg},
       {"node_deg", r.node_deg},
       {"argp_deg", r.argp_deg}};
}

void to_json(nlohmann::json& j, const EventReport& r) {
  j = {{"t_s", r.t_s},
       {"event", r.event},
       {"alt_m", r.alt_m},
       {"agl_m", r.agl_m},
       {"speed_mps", r.speed_mps}};
  if (!r.other.empty()) j["other"] = r.other;
  if (!r.crew.empty()) j["crew"] = r.crew;
  if (!r.reason.empty()) j["reason"] = r.reason;
}

void to_json(nlohmann::json& j, const ConsumablesReport& r) {
  j = {{"o2_kg", r.o2_kg},
       {"water_kg", r.water_kg},
       {"food_kg", r.food_kg},
       {"days_left", r.days_left ? nlohmann::json(*r.days_left) : nlohmann::json(nullptr)}};
}

void to_json(nlohmann::json& j, const CargoReport& r) {
  nlohmann::json items = nlohmann::json::array();
  for (const CargoSlotReport& s : r.items)
    items.push_back({{"slot", s.slot},
                     {"item", s.item ? nlohmann::json(*s.item) : nlohmann::json(nullptr)},
                     {"class", s.class_name},
                     {"mass_kg", s.mass_kg}});
  j = {{"slots", r.slots},
       {"max_kg", r.max_kg},
       {"carried_kg", r.carried_kg},
       {"selected", r.selected},
       {"items", std::move(items)}};
}

void to_json(nlohmann::json& j, const CrewReport& r) {
  nlohmann::json members = nlohmann::json::array();
  for (const CrewMemberReport& m : r.members)
    members.push_back({{"name", m.name},
                       {"age", m.age},
                       {"pulse", m.pulse},
                       {"weight_kg", m.weight_kg},
                       {"role", m.role}});
  j = {{"seats", r.seats},
       {"airlock_open", r.airlock_open},
       {"selected", r.selected ? nlohmann::json(*r.selected) : nlohmann::json(nullptr)},
       {"members", std::move(members)},
       {"oxygen_kg", r.oxygen_kg},
       {"airlock", {{"lon_deg", r.airlock_lon_deg}, {"lat_deg", r.airlock_lat_deg}}}};
}

void to_json(nlohmann::json& j, const TargetReport& r) {
  j = {{"name", r.name}, {"lon_deg", r.lon_deg}, {"lat_deg", r.lat_deg}};
}

void to_json(nlohmann::json& j, const TouchdownReport& r) {
  j = {{"miss_m", r.miss_m},
       {"v_vertical_mps", r.v_vertical_mps},
       {"v_horizontal_mps", r.v_horizontal_mps}};
}

void to_json(nlohmann::json& j, const VesselReport& r) {
  nlohmann::json docked = nlohmann::json::array();
  for (const DockedReport& d : r.docked)
    docked.push_back({{"port", d.port}, {"vessel", d.vessel}, {"their_port", d.their_port}});
  j = {{"name", r.name},
       {"id", r.id},
       {"class", r.class_name},
       {"attached_to", r.attached_to ? nlohmann::json{{"vessel", r.attached_to->vessel},
                                                      {"point", r.attached_to->point}}
                                     : nlohmann::json(nullptr)},
       {"attitude",
        {{"heading_deg", r.attitude.heading_deg},
         {"pitch_deg", r.attitude.pitch_deg},
         {"bank_deg", r.attitude.bank_deg}}},
       {"docked", std::move(docked)},
       {"site", r.site ? nlohmann::json(*r.site) : nlohmann::json(nullptr)},
       {"status", r.status},
       {"lon_deg", r.lon_deg},
       {"lat_deg", r.lat_deg},
       {"alt_m", r.alt_m},
       {"agl_m", r.agl_m},
       {"v_vertical_mps", r.v_vertical_mps},
       {"v_horizontal_mps", r.v_horizontal_mps},
       {"mass_kg", r.mass_kg},
       {"propellant_kg", r.propellant_kg},
       {"events", r.events},
       {"peak_g", r.peak_g}};
  if (r.elements) j["elements"] = *r.elements;
  if (r.target) j["target"] = *r.target;
  if (r.release_miss_m) j["release_miss_m"] = *r.release_miss_m;
  if (r.touchdown) j["touchdown"] = *r.touchdown;
  if (r.crew) j["crew"] = *r.crew;
  if (r.consumables) j["consumables"] = *r.consumables;
  if (r.cargo) j["cargo"] = *r.cargo;
  if (!r.extras.empty()) {
    nlohmann::json extras = nlohmann::json::object();
    for (const auto& [name, value] : r.extras) {
      const std::string& field = name;  // clang 14 lambdas cannot capture a structured binding
      std::visit([&](const auto& x) { extras[field] = x; }, value);
    }
    j["extras"] = std::move(extras);
  }
}

void to_json(nlohmann::json& j, const RunReport& r) {
  j = {{"scenario", r.scenario},       {"seed", r.seed}, {"mission_time_s", r.mission_time_s},
       {"wall_time_s", r.wall_time_s}, {"mjd", r.mjd},   {"vessels", r.vessels}};
}

}  // namespace drm1::protocol
