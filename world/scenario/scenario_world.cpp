// Vessel keys in Orbiter's conventions: RPOS/RVEL/ELEMENTS in its left-handed J2000 ecliptic,
// body axes x right, y up, z forward; ours are right-handed (see world/mars/frames.hpp).
#include "world/scenario/scenario_world.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "world/mars/sites.hpp"
#include "world/physics/orbit.hpp"
#include "world/scenario/scenario_exact.hpp"
#include "world/scenario/scenario_wind.hpp"
#include "world/vessels/registry.hpp"

namespace drm1::scenario {
namespace {

// Orbiter vessel axes (x right, y up, z forward; left-handed) to ours (x forward, y right,
// z down). A polar vector maps by P; an axial one (angular rate) by -P, the map being improper.
Vec3 body_from_orbiter(const Vec3& o) {
  return {o.z(), o.x(), -o.y()};
}
Vec3 body_to_orbiter(const Vec3& b) {
  return {b.y(), -b.z(), b.x()};
}
Mat3 P_body() {
  Mat3 P;
  P << 0, 0, 1, 1, 0, 0, 0, -1, 0;
  return P;
}
Mat3 S_axes() {
  Mat3 S;
  S << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  return S;
}

// Orbiter's AROT (alpha, beta, gamma): R = Rx(alpha) Ry(beta) Rz(gamma) in its own axes, mapping
// vessel axes to ecliptic axes.
Mat3 orbiter_arot_matrix(const Vec3& arot_rad) {
  return rot_x(arot_rad.x()) * rot_y(arot_rad.y()) * rot_z(arot_rad.z());
}
Vec3 orbiter_arot_from_matrix(const Mat3& R) {
  // Inverse of Rx(a) Ry(b) Rz(g): R(0,2) = sin b.
  const double b = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  const double a = std::atan2(-R(1, 2), R(2, 2));
  const double g = std::atan2(-R(0, 1), R(0, 0));
  return {a, b, g};
}

std::string fmt(double v, int precision = 10) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}
std::string fmt3(const Vec3& v, int precision = 12) {
  return fmt(v.x(), precision) + " " + fmt(v.y(), precision) + " " + fmt(v.z(), precision);
}

// A loaded vessel and its block, for the references resolved once every vessel is in.
struct LoadedShip {
  Vessel* vessel;
  const ShipBlock* block;
  ExactLines exact;  // its telemetry goes back once the world's has been worked out
};

constexpr std::array<std::pair<int, NavMode>, 8> kOrbiterNavIds = {{
    {1, NavMode::KillRotation},
    {2, NavMode::HoldLevel},
    {3, NavMode::Prograde},
    {4, NavMode::Retrograde},
    {5, NavMode::NormalPlus},
    {6, NavMode::NormalMinus},
    {8, NavMode::RadialPlus},  // Orbiter has no radial modes; 8 and 9 are ours
    {9, NavMode::RadialMinus},
}};

[[noreturn]] void fail(std::string_view file, const Line& line, const std::string& message) {
  throw ScenarioError(std::string(file), line.line_no, message);
}

double single(const Line& line, std::string_view file) {
  return parse_numbers(line, 1, 1, file)[0];
}

// UMMu's crew in the vessel's block: CREW name age pulse weight_kg role (one a member),
// AIRLOCK 0|1, OXYGEN, WATER and FOOD kg aboard.
void load_cabin_line(Vessel& v, const Line& line, std::string_view file) {
  CrewCabin* c = v.cabin();
  if (!c) fail(file, line, line.key + ": a " + std::string(v.class_name()) + " carries no crew");
  if (key_equals(line.key, "AIRLOCK")) {
    const double open = single(line, file);
    if (open != 0.0 && open != 1.0) fail(file, line, "AIRLOCK: expected 0 (closed) or 1 (open)");
    c->airlock_open = open == 1.0;
  } else if (key_equals(line.key, "OXYGEN") || key_equals(line.key, "WATER") ||
             key_equals(line.key, "FOOD")) {
    const CargoResource r = key_equals(line.key, "OXYGEN")  ? CargoResource::Oxygen
                            : key_equals(line.key, "WATER") ? CargoResource::Water
                                                            : CargoResource::Food;
    // A vessel keeps a store it has a capacity for; oxygen, which suits are filled from, always.
    const double cap = c->capacity(r) > 0.0         ? c->capacity(r)
                       : r == CargoResource::Oxygen ? 1e6
                                                    : 0.0;
    if (cap <= 0.0)
      fail(file, line,
           line.key + ": a " + std::string(v.class_name()) + " keeps no " +
               std::string(to_string(r)));
    const double kg = single(line, file);
    if (!(kg >= 0.0) || kg > cap)
      fail(file, line,
           line.key + ": expected the " + std::string(to_string(r)) + " aboard in kg, 0 to " +
               fmt(cap, 6));
    c->store(r) = kg;
  } else {
    const CrewLine l = parse_crew_line(line.value);
    if (!l.member) fail(file, line, l.error);
    if (c->full())
      fail(file, line,
           "CREW: a " + std::string(v.class_name()) + " has " + std::to_string(c->seats) +
               " seats, all taken");
    if (c->find(l.member->name)) fail(file, line, "CREW: '" + l.member->name + "' is aboard twice");
    c->members.push_back(*l.member);
  }
}
Vec3 triple(const Line& line, std::string_view file) {
  const auto n = parse_numbers(line, 3, 3, file);
  return {n[0], n[1], n[2]};
}

/// An ATTACHED or DOCKINFO line, applied once every ship is loaded.
struct PendingJoint {
  Vessel* vessel;
  Line line;
  bool dock;
  int mine;
  int theirs;
  std::string other;
};

// "c:p,name" (ATTACHED: child point, parent point, parent; DOCKINFO: my port, their port, other).
PendingJoint parse_joint(Vessel& v, const Line& line, bool dock, std::string_view file) {
  const std::string& t = line.value;
  const auto colon = t.find(':'), comma = t.find(',');
  const auto expected = [&] {
    fail(file, line,
         std::string(dock ? "DOCKINFO" : "ATTACHED") + ": expected '" +
             (dock ? "MYPORT:THEIRPORT,VESSEL" : "CHILDPOINT:PARENTPOINT,PARENT") + "', got '" + t +
             "'");
  };
  if (colon == std::string::npos || comma == std::string::npos || comma < colon) expected();
  int a = -1, b = -1;
  const auto num = [&](std::string_view sv, int& out) {
    auto [ptr, ec] = std::from_chars(sv.data(), sv.data() + sv.size(), out);
    if (ec != std::errc() || ptr != sv.data() + sv.size() || out < 0) expected();
  };
  num(std::string_view(t).substr(0, colon), a);
  num(std::string_view(t).substr(colon + 1, comma - colon - 1), b);
  std::string other = t.substr(comma + 1);
  while (!other.empty() && other.back() == ' ') other.pop_back();
  if (other.empty()) expected();
  return {&v, line, dock, a, b, other};
}

void apply_joint(World& world, const PendingJoint& j, std::string_view file) {
  Vessel* other = world.find_vessel(j.other);
  if (!other)
    fail(file, j.line,
         std::string(j.dock ? "DOCKINFO" : "ATTACHED") + ": no vessel named '" + j.other +
             "' in this scenario");
  if (j.dock) {
    for (const auto& d : world.docks_of(*j.vessel))
      if (d.port == j.mine && d.other == other && d.their_port == j.theirs)
        return;  // its mate's line
    const auto r = world.dock(*j.vessel, j.mine, *other, j.theirs, false);
    if (!r.ok) fail(file, j.line, "DOCKINFO: " + r.message);
  } else {
    const auto r = world.attach(*j.vessel, j.mine, *other, j.theirs, false);
    if (!r.ok) fail(file, j.line, "ATTACHED: " + r.message);
  }
}

// Reads one ship block into a new vessel placed in `world`.
Vessel& load_ship(World& world, const ShipBlock& ship, std::string_view file,
                  std::vector<PendingJoint>& joints, ExactLines& exact) {
  if (ship.class_name.empty())
    throw ScenarioError(std::string(file), ship.line_no,
                        "vessel '" + ship.name + "' has no class: expected 'name:class'");
  auto vessel = create_vessel(ship.class_name, ship.name);
  if (!vessel) {
    std::string known;
    for (auto c : registered_classes()) known += (known.empty() ? "" : ", ") + std::string(c);
    throw ScenarioError(std::string(file), ship.line_no,
                        "unknown vessel class '" + ship.class_name + "': expected one of " + known);
  }
  Vessel& v = *vessel;
  const Line* status = nullptr;
  std::optional<std::pair<double, double>> pos;
  double heading_deg = 0.0;
  std::optional<Vec3> rpos, rvel, arot, vrot;
  std::optional<std::vector<double>> elements;
  std::vector<std::pair<int, double>> prplevel, thlevel;
  bool crashed = false;
  std::vector<PendingJoint> my_joints;

  for (const Line& line : ship.lines) {
    const std::string& k = line.key;
    if (key_equals(k, "ATTACHED") || key_equals(k, "DOCKINFO")) {
      my_joints.push_back(parse_joint(v, line, key_equals(k, "DOCKINFO"), file));
    } else if (key_equals(k, "STATUS")) {
      status = &line;
    } else if (key_equals(k, "POS")) {
      const auto n = parse_numbers(line, 2, 2, file);
      if (std::abs(n[1]) > 90.0) fail(file, line, "POS: latitude must be within -90..90 degrees");
      pos = {n[0], n[1]};
    } else if (key_equals(k, "HEADING")) {
      heading_deg = single(line, file);
    } else if (key_equals(k, "ALT")) {
      single(line, file);  // landed vessels stand on our terrain; ALT is rewritten on save
    } else if (key_equals(k, "RPOS")) {
      rpos = triple(line, file);
    } else if (key_equals(k, "RVEL")) {
      rvel = triple(line, file);
    } else if (key_equals(k, "ELEMENTS")) {
      elements = parse_numbers(line, 6, 7, file);
      if ((*elements)[0] == 0.0 || (*elements)[1] < 0.0)
        fail(file, line, "ELEMENTS: expected a (m, non-zero) e (>= 0) i LAN LPe MnL [epoch MJD]");
    } else if (key_equals(k, "AROT")) {
      arot = triple(line, file);
    } else if (key_equals(k, "VROT")) {
      vrot = triple(line, file);
    } else if (key_equals(k, "PRPLEVEL")) {
      prplevel = parse_indexed_pairs(line, file);
      for (auto [id, lvl] : prplevel)
        if (id >= static_cast<int>(v.tanks().size()) || lvl < 0.0 || lvl > 1.0)
          fail(file, line,
               "PRPLEVEL: a " + ship.class_name + " has tanks 0.." +
                   std::to_string(v.tanks().size() - 1) + " with levels 0..1");
    } else if (key_equals(k, "THLEVEL")) {
      thlevel = parse_indexed_pairs(line, file);
      for (auto [id, lvl] : thlevel)
        if (id >= static_cast<int>(v.thrusters().size()) || lvl < 0.0 || lvl > 1.0)
          fail(file, line,
               "THLEVEL: a " + ship.class_name + " has thrusters 0.." +
                   std::to_string(static_cast<int>(v.thrusters().size()) - 1) +
                   " with levels 0..1");
    } else if (key_equals(k, "AFCMODE")) {
      v.afc_mode = static_cast<int>(single(line, file));
    } else if (key_equals(k, "NAVFREQ")) {
      v.navfreq = line.value;
    } else if (key_equals(k, "RCSMODE")) {
      const double m = single(line, file);
      if (m != 0 && m != 1 && m != 2)
        fail(file, line, "RCSMODE: expected 0 (off), 1 (rotation) or 2 (translation)");
      v.set_rcs_mode(static_cast<int>(m));
    } else if (key_equals(k, "NAVMODE")) {
      const auto ids = parse_numbers(line, 1, kNoLimit, file);
      bool known = false;
      for (auto [id, mode] : kOrbiterNavIds)
        if (id == static_cast<int>(ids[0])) {
          v.set_nav_mode(mode);
          known = true;
        }
      if (!known) fail(file, line, "NAVMODE: expected Orbiter's mode ids 1-6 (or 8, 9 for radial)");
    } else if (key_equals(k, "CRASHED")) {
      crashed = single(line, file) != 0.0;
    } else if (read_exact_line(line, exact, file)) {
      // applied below, over what Orbiter's lines gave
    } else if (key_equals(k, "CREW") || key_equals(k, "AIRLOCK") || key_equals(k, "OXYGEN") ||
               key_equals(k, "WATER") || key_equals(k, "FOOD")) {
      load_cabin_line(v, line, file);
    } else {
      std::optional<StateLineError> err;
      const bool consumed = v.load_state_line(k, line.value, err);
      if (err) fail(file, line, err->message);
      if (!consumed) v.preserved_lines().emplace_back(k, line.value);
    }
  }
  v.finish_load();
  for (auto [id, lvl] : prplevel) v.set_propellant_level(id, lvl);
  for (auto [id, lvl] : thlevel) v.thrusters()[static_cast<std::size_t>(id)].level = lvl;
  apply_exact_contents(v, exact, file);

  if (!status)
    throw ScenarioError(
        std::string(file), ship.line_no,
        "vessel '" + ship.name + "': expected a STATUS line (Landed Mars or Orbiting Mars)");
  std::istringstream st(status->value);
  std::string word, planet, extra;
  st >> word >> planet >> extra;
  const bool landed = key_equals(word, "Landed");
  if ((!landed && !key_equals(word, "Orbiting")) || !extra.empty())
    fail(file, *status,
         "STATUS: expected 'Landed Mars' or 'Orbiting Mars', got '" + status->value + "'");
  if (!key_equals(planet, "Mars"))
    fail(file, *status, "STATUS: this world is Mars; got reference body '" + planet + "'");

  const mars::MarsFrames& frames = world.frames();
  Vessel& added = world.add_vessel(std::move(vessel));
  const bool attached = std::any_of(my_joints.begin(), my_joints.end(),
                                    [](const PendingJoint& j) { return !j.dock; });
  joints.insert(joints.end(), my_joints.begin(), my_joints.end());
  if (landed && attached) {
    // Stands wherever its parent holds it.
  } else if (landed) {
    if (!pos)
      throw ScenarioError(std::string(file), status->line_no,
                          "vessel '" + ship.name + "' is Landed: expected POS <lon> <lat>");
    const SurfaceFix fix = exact_fix(
        exact, {pos->first * kDegToRad, pos->second * kDegToRad, heading_deg * kDegToRad}, file);
    world.land_vessel(added, fix.lon_rad, fix.lat_rad, fix.heading_rad);
  } else {
    RigidState s;
    if (rpos && rvel) {
      s.r_N = frames.R_EN().transpose() * mars::from_orbiter_axes(*rpos);
      s.v_N = frames.R_EN().transpose() * mars::from_orbiter_axes(*rvel);
    } else if (elements) {
      const auto& e = *elements;
      OrbitalElements el;
      el.a_m = e[0];
      el.e = e[1];
      el.i_rad = e[2] * kDegToRad;
      el.node_rad = e[3] * kDegToRad;
      el.argp_rad = (e[4] - e[3]) * kDegToRad;
      const double mean_at_epoch = (e[5] - e[4]) * kDegToRad;
      el.true_anomaly_rad = true_from_mean(mean_at_epoch, el.e);
      Vec3 r_E, v_E;
      state_from_elements(el, r_E, v_E);
      const double epoch = e.size() > 6 ? e[6] : world.mjd();
      const KeplerState k = kepler_propagate(r_E, v_E, (world.mjd() - epoch) * 86400.0);
      s.r_N = frames.R_EN().transpose() * k.r;
      s.v_N = frames.R_EN().transpose() * k.v;
    } else if (!exact.state) {
      throw ScenarioError(
          std::string(file), status->line_no,
          "vessel '" + ship.name + "' is Orbiting: expected RPOS and RVEL, or ELEMENTS");
    }
    if (s.r_N.norm() < mars::kReferenceRadiusM * 0.5)
      fail(file, *status,
           "vessel '" + ship.name + "' would start deep inside Mars: check RPOS/ELEMENTS");
    if (arot) {
      const Mat3 R_orb = orbiter_arot_matrix(*arot * kDegToRad);
      const Mat3 R_EB = S_axes() * R_orb * P_body().transpose();
      s.q_NB = Quat(frames.R_EN().transpose() * R_EB).normalized();
    }
    if (vrot) s.w_B = -body_from_orbiter(*vrot * kDegToRad);
    s = exact_state(exact, s, rpos && rvel, arot && vrot, file);
    added.set_state(s);
    apply_exact_site(world, added, exact);
  }
  if (crashed) added.set_crashed();
  return added;
}

// The line a class's reference error is about: the last with its key, else the block's head.
int line_of(const ShipBlock& ship, std::string_view key) {
  int at = ship.line_no;
  for (const Line& line : ship.lines)
    if (key_equals(line.key, key)) at = line.line_no;
  return at;
}

}  // namespace

std::unique_ptr<World> build_world(const ScenarioDoc& doc, std::string_view file_name,
                                   const WorldOptions& options) {
  const WorldClock clock = clock_from_doc(doc, options, file_name);
  auto world = std::make_unique<World>(clock.epoch_mjd, options_from_doc(doc, options, file_name));
  world->resume_clock(clock.steps);
  apply_wind_line(*world, doc, file_name);
  std::vector<LoadedShip> loaded;
  std::vector<PendingJoint> joints;
  for (const ShipBlock& ship : doc.ships) {
    ExactLines exact;
    Vessel& v = load_ship(*world, ship, file_name, joints, exact);
    loaded.push_back({&v, &ship, std::move(exact)});
  }
  // Attachments first: a docked vessel may carry children.
  for (const PendingJoint& j : joints)
    if (!j.dock) apply_joint(*world, j, file_name);
  for (const PendingJoint& j : joints)
    if (j.dock) apply_joint(*world, j, file_name);
  for (const LoadedShip& l : loaded) l.vessel->populate(*world);
  for (const LoadedShip& l : loaded)
    if (auto err = l.vessel->resolve_references(*world))
      throw ScenarioError(std::string(file_name), line_of(*l.block, err->key), err->message);
  world->update_telemetry();
  for (const LoadedShip& l : loaded) apply_exact_telemetry(*l.vessel, l.exact);
  return world;
}

std::vector<std::string> vessels_added_since(const World& world,
                                             const std::vector<const Vessel*>& before) {
  std::vector<std::string> out;
  for (const auto& v : world.vessels())
    if (std::find(before.begin(), before.end(), v.get()) == before.end()) out.push_back(v->name());
  return out;
}

Vessel& add_ship(World& world, const ShipBlock& ship, std::string_view file_name) {
  std::vector<PendingJoint> joints;
  std::vector<const Vessel*> before;
  for (const auto& v : world.vessels()) before.push_back(v.get());
  ExactLines exact;
  Vessel& added = load_ship(world, ship, file_name, joints, exact);
  try {
    for (const PendingJoint& j : joints)
      if (!j.dock) apply_joint(world, j, file_name);
    for (const PendingJoint& j : joints)
      if (j.dock) apply_joint(world, j, file_name);
    added.populate(world);
    if (auto err = added.resolve_references(world))
      throw ScenarioError(std::string(file_name), line_of(ship, err->key), err->message);
  } catch (...) {
    // Nothing half-made stays: what this ship brought with it goes too.
    for (const auto& n : vessels_added_since(world, before)) world.delete_vessel(n, false);
    throw;
  }
  world.update_telemetry();
  apply_exact_telemetry(added, exact);
  return added;
}

ScenarioDoc capture_world(const World& world, const ScenarioDoc* original) {
  ScenarioDoc doc;
  if (original) {
    doc = *original;
    doc.ships.clear();
  }
  doc.mjd = world.mjd();
  capture_clock_and_atmosphere(world, doc);
  capture_wind_line(world, doc);
  const mars::MarsFrames& frames = world.frames();
  for (const auto& vp : world.vessels()) {
    const Vessel& v = *vp;
    ShipBlock ship;
    ship.name = v.name();
    ship.class_name = std::string(v.class_name());
    auto add = [&](std::string k, std::string val) {
      ship.lines.push_back({std::move(k), std::move(val), 0});
    };
    const RigidState& s = v.state();
    if (v.landed() || v.crashed()) {
      add("STATUS", "Landed Mars");
      const mars::Geo g = v.telemetry().geo;
      const double lon = v.surface_fix() ? v.surface_fix()->lon_rad : g.lon_rad;
      const double lat = v.surface_fix() ? v.surface_fix()->lat_rad : g.lat_rad;
      add("POS", fmt(lon * kRadToDeg, 15) + " " + fmt(lat * kRadToDeg, 15));
      add("HEADING", fmt((v.surface_fix() ? v.surface_fix()->heading_rad : 0.0) * kRadToDeg, 12));
      add("ALT", fmt(g.alt_m, 8));
      if (v.crashed()) add("CRASHED", "1");
    } else {
      add("STATUS", "Orbiting Mars");
      add("RPOS", fmt3(mars::to_orbiter_axes(frames.R_EN() * s.r_N), 17));
      add("RVEL", fmt3(mars::to_orbiter_axes(frames.R_EN() * s.v_N), 17));
      const Mat3 R_EB = frames.R_EN() * s.q_NB.toRotationMatrix();
      const Mat3 R_orb = S_axes() * R_EB * P_body();
      add("AROT", fmt3(orbiter_arot_from_matrix(R_orb) * kRadToDeg, 15));
      add("VROT", fmt3(body_to_orbiter(-s.w_B) * kRadToDeg, 15));
    }
    add("AFCMODE", std::to_string(v.afc_mode));
    std::string prp;
    for (std::size_t i = 0; i < v.tanks().size(); ++i) {
      if (!prp.empty()) prp += ' ';
      prp += std::to_string(i) + ":" + fmt(v.tanks()[i].level(), 15);
    }
    if (!prp.empty()) add("PRPLEVEL", prp);
    std::string thl;
    for (std::size_t i = 0; i < v.thrusters().size(); ++i) {
      if (v.thrusters()[i].level <= 0.0) continue;
      if (!thl.empty()) thl += ' ';
      thl += std::to_string(i) + ":" + fmt(v.thrusters()[i].level, 17);
    }
    if (!thl.empty()) add("THLEVEL", thl);
    for (auto [id, mode] : kOrbiterNavIds)
      if (mode == v.nav_mode()) add("NAVMODE", std::to_string(id));
    if (v.rcs_mode() != 0) add("RCSMODE", std::to_string(v.rcs_mode()));
    add("NAVFREQ", v.navfreq);
    std::vector<std::pair<std::string, std::string>> class_lines;
    v.save_state(class_lines);
    for (auto& [k, val] : class_lines) add(k, val);
    if (const CrewCabin* c = v.cabin()) {
      add("AIRLOCK", c->airlock_open ? "1" : "0");
      add("OXYGEN", fmt(c->oxygen_kg, 17));
      if (c->water_capacity_kg > 0.0) add("WATER", fmt(c->water_kg, 17));
      if (c->food_capacity_kg > 0.0) add("FOOD", fmt(c->food_kg, 17));
      for (const CrewMember& m : c->members) add("CREW", format_crew_line(m));
    }
    std::vector<std::pair<std::string, std::string>> exact_lines;
    write_exact_lines(world, v, exact_lines);
    for (auto& [k, val] : exact_lines) add(k, val);
    for (const auto& [k, val] : v.preserved_lines()) add(k, val);
    if (const auto a = world.attachment_of(v))
      add("ATTACHED", std::to_string(a->child_point) + ":" + std::to_string(a->parent_point) + "," +
                          a->parent->name());
    for (const auto& d : world.docks_of(v))
      add("DOCKINFO",
          std::to_string(d.port) + ":" + std::to_string(d.their_port) + "," + d.other->name());
    doc.ships.push_back(std::move(ship));
  }
  return doc;
}

std::unique_ptr<World> load_world(std::string_view text, std::string_view file_name,
                                  const WorldOptions& options) {
  return build_world(parse_scenario(text, file_name), file_name, options);
}

}  // namespace drm1::scenario
