// spawn: the request becomes a scenario ship block (so a spawned vessel reads its lines exactly
// as a loaded one does), placed where the request says.
#include "world/scenario/spawn.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "world/mars/terrain.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/registry.hpp"

namespace drm1::scenario {
namespace {

SpawnResult refuse(SpawnRefusal r, std::string message) {
  return {nullptr, r, std::move(message)};
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(15);
  o << v;
  return o.str();
}

// Placement belongs to `at` / `near`, not to the class's lines.
constexpr std::string_view kPlacementKeys[] = {"STATUS", "POS",      "HEADING",  "ALT",
                                               "RPOS",   "RVEL",     "ELEMENTS", "AROT",
                                               "VROT",   "ATTACHED", "DOCKINFO"};

struct Place {
  double lon_rad = 0, lat_rad = 0, heading_rad = 0;
  double agl_m = 0;  // of the centre of mass; 0: standing on the ground
};

}  // namespace

SpawnResult spawn_vessel(World& world, const SpawnRequest& req) {
  const auto classes = registered_classes();
  if (std::find(classes.begin(), classes.end(), req.class_name) == classes.end()) {
    std::string known;
    for (auto c : classes) known += (known.empty() ? "" : ", ") + std::string(c);
    return refuse(SpawnRefusal::UnknownClass,
                  "unknown vessel class '" + req.class_name + "': expected one of " + known);
  }
  if (!is_valid_vessel_name(req.name))
    return refuse(SpawnRefusal::BadName,
                  "vessel name '" + req.name +
                      "' must be 1-64 characters of letters, digits, '_', '-' and '.'");
  if (world.find_vessel(req.name))
    return refuse(SpawnRefusal::NameTaken, "a vessel named '" + req.name + "' exists");
  if (req.at.has_value() == req.near.has_value())
    return refuse(SpawnRefusal::BadPlace,
                  "give exactly one of 'at' {lon_deg, lat_deg, heading_deg, agl_m?} or "
                  "'near' {vessel, offset_m [east, north, up]}");

  ShipBlock ship;
  ship.name = req.name;
  ship.class_name = req.class_name;
  std::istringstream config(req.config);
  std::string text;
  int line_no = 0;
  while (std::getline(config, text)) {
    ++line_no;
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const auto space = text.find_first_of(" \t", first);
    std::string key =
        text.substr(first, space == std::string::npos ? std::string::npos : space - first);
    std::string value =
        space == std::string::npos ? "" : text.substr(text.find_first_not_of(" \t", space));
    while (!value.empty() && (value.back() == '\r' || value.back() == ' ')) value.pop_back();
    for (auto k : kPlacementKeys)
      if (key_equals(key, k))
        return refuse(SpawnRefusal::BadConfig, "config line " + std::to_string(line_no) + ": " +
                                                   key +
                                                   " is set by 'at' or 'near', not by the config");
    ship.lines.push_back({std::move(key), std::move(value), line_no});
  }

  Place place;
  if (req.at) {
    const SpawnAt& a = *req.at;
    if (!std::isfinite(a.lon_deg) || !std::isfinite(a.lat_deg) || std::abs(a.lat_deg) > 90.0 ||
        !std::isfinite(a.heading_deg) ||
        (a.agl_m && (!std::isfinite(*a.agl_m) || *a.agl_m < 0.0 || *a.agl_m > 100e3)))
      return refuse(SpawnRefusal::BadPlace,
                    "'at': latitude within -90..90 degrees, finite longitude and heading, "
                    "agl_m 0..100000");
    place = {a.lon_deg * kDegToRad, a.lat_deg * kDegToRad, a.heading_deg * kDegToRad,
             a.agl_m.value_or(0.0)};
  } else {
    const Vessel* ref = world.vessel_named(req.near->vessel);
    if (!ref)
      return refuse(SpawnRefusal::UnknownVessel,
                    "'near': no vessel named '" + req.near->vessel + "'");
    const Vec3& o = req.near->offset_ENU_m;
    if (!o.allFinite() || o.norm() > 10e3)
      return refuse(SpawnRefusal::BadPlace, "'near': offset_m must be finite and within 10 km");
    const mars::Geo& g = ref->telemetry().geo;
    const Vec3 r_P =
        mars::fixed_from_geo(g) + mars::R_PH(g.lon_rad, g.lat_rad) * Vec3(o.y(), o.x(), o.z());
    const mars::Geo at = mars::geo_from_fixed(r_P);
    place = {at.lon_rad, at.lat_rad, ref->surface_fix() ? ref->surface_fix()->heading_rad : 0.0,
             at.alt_m - mars::terrain_elevation_m(at.lon_rad, at.lat_rad)};
  }
  ship.lines.insert(
      ship.lines.begin(),
      {{"STATUS", "Landed Mars", 0},
       {"POS", fmt(place.lon_rad * kRadToDeg) + " " + fmt(place.lat_rad * kRadToDeg), 0},
       {"HEADING", fmt(place.heading_rad * kRadToDeg), 0}});
  std::vector<const Vessel*> before;
  for (const auto& v : world.vessels()) before.push_back(v.get());
  Vessel* added = nullptr;
  try {
    added = &add_ship(world, ship, "spawn config");
  } catch (const ScenarioError& e) {
    return refuse(SpawnRefusal::BadConfig, e.what());
  }
  if (!added->preserved_lines().empty()) {
    const std::string key = added->preserved_lines().front().first;
    for (const auto& n : vessels_added_since(world, before)) world.delete_vessel(n, false);
    return refuse(SpawnRefusal::BadConfig,
                  "a " + req.class_name + " has no scenario line '" + key + "'");
  }
  // In the air it is let go at rest over the ground, to fall where it falls.
  if (place.agl_m > added->contact_height_m() + 0.05)
    world.place_at_rest(*added, place.lon_rad, place.lat_rad, place.heading_rad, place.agl_m);
  for (const auto& n : vessels_added_since(world, before))
    world.emit_event(*world.find_vessel(n), "created");
  return {added, std::nullopt, "'" + req.name + "' spawned"};
}

}  // namespace drm1::scenario
