// DRM1 landers: what they are made of, how CARGO/CONFIG and TARGET configure them, their keys.
#include "world/vessels/drm1_lander.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "world/gnc/edl_autopilot.hpp"
#include "world/gnc/flight_software_state.hpp"
#include "world/mars/constants.hpp"
#include "world/physics/biconic_aero.hpp"
#include "world/physics/gravity.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/vessels/drm1_mass_budget.hpp"
#include "world/vessels/drm1_surface_vessels.hpp"
#include "world/vessels/registry.hpp"
#include "world/world.hpp"

namespace drm1 {
namespace {

// Body axes: x toward the aeroshell's nose, y right, z toward the heat shield (down in entry).
constexpr double kRetroThrustN = 15000.0;  // each of four; ~80 s for the tutorial's deorbit burn
constexpr double kRetroIsp = 320.0;
constexpr double kHoverThrustN = 150e3;  // section 4: four hover engines of 150 kN at 380 s
constexpr double kHoverIsp = 380.0;
constexpr double kRcsJetN = 4000.0;
constexpr double kRcsIsp = 280.0;
/// What the habitat's four deck slots take together (ours; the manual gives none).
constexpr double kHabitatCargoKg = 8000.0;

bool parse_ints(std::string_view text, std::vector<int>& out) {
  std::istringstream in{std::string(text)};
  std::string tok;
  while (in >> tok) {
    int v = 0;
    auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size()) return false;
    out.push_back(v);
  }
  return true;
}

MassPart* find_part(std::vector<MassPart>& parts, std::string_view name) {
  for (auto& p : parts)
    if (p.name == name) return &p;
  return nullptr;
}

constexpr std::string_view kEdlStateKey = "EDL_STATE";
constexpr std::string_view kDispersionKey = "DISPERSION";

}  // namespace

// Outside the unnamed namespace, so that the optional record (flight_software_state.hpp) finds it.
void exchange(scenario::StateIo& io, TouchdownRecord& r);
void exchange(scenario::StateIo& io, TouchdownRecord& r) {
  io.values(r.miss_m, r.v_vertical_mps, r.v_horizontal_mps, r.crashed);
}

namespace {
void exchange(scenario::StateIo& io, VehicleDispersion& d) {
  io.values(d.lift_scale, d.drag_scale, d.chute_drag_scale, d.mass_scale, d.thrust_scale,
            d.isp_scale);
}
}  // namespace

void Drm1Lander::set_class_caps() {
  auto& p = parts();
  p.push_back({"aeroshell", budget::kAeroshellKg, Vec3(0, 0, 0.3), Vec3(3.5, 4.5, 4.5)});
  p.push_back({"backplate", budget::kBackplateKg, Vec3(-6.0, 0, 0), Vec3(3.5, 2.5, 2.5)});
  p.push_back({"parachutes", budget::kParachutesKg, Vec3(-6.5, 0, 0), Vec3(0.5, 0.5, 0.5)});
  p.push_back({"connector", budget::kConnectorKg, Vec3(-7.0, 0, 0), Vec3(3.0, 2.0, 2.0), false});
  add_payload_parts();

  auto& t = tanks();
  // Lander parts sit on the composite's x axis, which is the lander's vertical (its engines'
  // axis): the hover engines' thrust then passes through the lander's centre of mass.
  t.push_back({"lander propellant", lander_tank_capacity_kg(), lander_tank_capacity_kg(),
               Vec3(-0.5, 0, 0)});
  t.push_back({"aeroshell propellant", budget::kAeroshellPropellantKg,
               budget::kAeroshellPropellantKg, Vec3(-4.0, 0, 0)});

  auto& th = thrusters();
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4 + i * kPi / 2;
    th.push_back({"retro " + std::to_string(i + 1), ThrusterGroup::Main, kAeroshellTank,
                  Vec3(-7.0, 2.5 * std::cos(a), 2.5 * std::sin(a)), Vec3::UnitX(), kRetroThrustN,
                  kRetroIsp});
  }
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4 + i * kPi / 2;
    th.push_back({"hover " + std::to_string(i + 1), ThrusterGroup::Hover, kLanderTank,
                  Vec3(3.0 * std::cos(a), 3.0 * std::sin(a), 2.0), -Vec3::UnitZ(), kHoverThrustN,
                  kHoverIsp});
  }
  rcs().present = true;
  rcs().jet_thrust_n = kRcsJetN;
  rcs().isp_s = kRcsIsp;
  rcs().moment_arm_m = Vec3(4.5, 6.0, 6.0);
  set_aeroshell(AeroshellState::Attached);
}

void Drm1Lander::set_aeroshell(AeroshellState s) {
  aeroshell_ = s;
  const bool shell = s != AeroshellState::Released;
  for (const char* n : {"aeroshell", "backplate", "parachutes"})
    if (MassPart* part = find_part(parts(), n)) part->present = shell;
  if (MassPart* c = find_part(parts(), "connector"))
    c->present = s == AeroshellState::WithConnector;
  tanks()[kAeroshellTank].present = shell;
  rcs().tank = shell ? kAeroshellTank : kLanderTank;
  set_engine_doors(doors_open_);
}

void Drm1Lander::set_engine_doors(bool open) {
  doors_open_ = open;
  const bool shell = aeroshell_ != AeroshellState::Released;
  for (auto& t : thrusters()) {
    if (t.group == ThrusterGroup::Main) t.enabled = shell && open;
    if (t.group == ThrusterGroup::Hover) t.enabled = !shell;
  }
}

void Drm1Lander::refill_tanks() {
  for (auto& t : tanks()) t.mass_kg = t.capacity_kg;
}

bool Drm1Lander::load_state_line(std::string_view key, std::string_view value,
                                 std::optional<StateLineError>& error) {
  if (scenario::key_equals(key, "CARGO") || scenario::key_equals(key, "CONFIG")) {
    config_keyword_ = std::string(key);
    std::vector<int> v;
    const int n = config_value_count();
    if (!parse_ints(value, v) || static_cast<int>(v.size()) != n) {
      error = StateLineError{std::string(key) + ": expected " + std::to_string(n) + " integers (" +
                             (n == 4 ? "fuel rover MAV aeroshell" : "wheels passageway aeroshell") +
                             "), got '" + std::string(value) + "'"};
      return true;
    }
    for (int i = 0; i < n; ++i) {
      const int max = config_value_max(i);
      if (v[static_cast<std::size_t>(i)] < 0 || v[static_cast<std::size_t>(i)] > max) {
        error = StateLineError{std::string(key) + ": value " + std::to_string(i + 1) +
                               " must be 0.." + std::to_string(max) + ", got " +
                               std::to_string(v[static_cast<std::size_t>(i)])};
        return true;
      }
    }
    std::array<int, 4> vals{};
    for (int i = 0; i < n; ++i) vals[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i)];
    apply_config(vals);
    const auto shell = static_cast<AeroshellState>(vals[static_cast<std::size_t>(n - 1)]);
    if (shell == AeroshellState::Released && aeroshell() != AeroshellState::Released) {
      set_aeroshell(shell);
      rebase_to_lander_axes(false);
      legs_deployed_on_load();
    } else {
      set_aeroshell(shell);
    }
    return true;
  }
  if (scenario::key_equals(key, "TARGET")) {
    std::istringstream in{std::string(value)};
    double lon = 0, lat = 0;
    LandingTarget t;
    if ((in >> lon >> lat) && in.eof() && std::isfinite(lon) && std::isfinite(lat)) {
      if (std::abs(lat) > 90.0) {
        error = StateLineError{"TARGET: latitude must be within -90..90 degrees"};
        return true;
      }
      t.lon_rad = lon * kDegToRad;
      t.lat_rad = lat * kDegToRad;
      t.resolved = true;
    } else if (!value.empty()) {
      t.name = std::string(value);
    } else {
      error = StateLineError{"TARGET: expected a base or vessel name, or <lon> <lat> in degrees"};
      return true;
    }
    target_ = t;
    return true;
  }
  if (scenario::key_equals(key, "DOORS")) {
    set_engine_doors(value == "1");
    return true;
  }
  if (scenario::key_equals(key, "CHUTE_WIND")) {
    if (value != "0" && value != "1") {
      error = StateLineError{"CHUTE_WIND: expected 1 (wind forces on the parachutes) or 0, got '" +
                             std::string(value) + "'"};
      return true;
    }
    chute_wind_ = value == "1";
    return true;
  }
  if (scenario::key_equals(key, "WIND_PROFILE")) {
    const auto n = scenario::exact_numbers(value, 3);
    if (!n) {
      error = StateLineError{"WIND_PROFILE: expected ALT_M WIND_EAST_MPS WIND_NORTH_MPS, got '" +
                             std::string(value) + "'"};
      return true;
    }
    const WindProfileSample s{(*n)[0], (*n)[1], (*n)[2]};
    if (std::string why = WindProfile::sample_error(s); !why.empty()) {
      error = StateLineError{"WIND_PROFILE: " + why};
      return true;
    }
    loaded_profile_.push_back(s);
    return true;
  }
  if (scenario::key_equals(key, kEdlStateKey)) {
    if (auto e = scenario::read_record(kEdlStateKey, value,
                                       [&](scenario::StateIo& io) { exchange_edl_state(io); }))
      error = StateLineError{*e};
    return true;
  }
  if (scenario::key_equals(key, kDispersionKey)) {
    VehicleDispersion d;
    auto e = scenario::read_record(kDispersionKey, value,
                                   [&](scenario::StateIo& io) { exchange(io, d); });
    if (!e && !(d.lift_scale > 0.0 && d.drag_scale > 0.0 && d.chute_drag_scale > 0.0 &&
                d.mass_scale > 0.0 && d.thrust_scale > 0.0 && d.isp_scale > 0.0))
      e = std::string(kDispersionKey) +
          ": expected six positive scales (lift drag chute mass "
          "thrust isp)";
    if (e)
      error = StateLineError{*e};
    else
      loaded_dispersion_ = d;
    return true;
  }
  std::optional<std::string> autopilot_error;
  if (autopilot_->load_state_line(key, value, autopilot_error)) {
    if (autopilot_error) error = StateLineError{*autopilot_error};
    return true;
  }
  return false;
}

void Drm1Lander::exchange_edl_state(scenario::StateIo& io) {
  bool backplate = backplate_attached();
  io.values(com_offset_m_, flip_started_s_, flipped_, chute_deployed_s_, now_s_, legs_deployed_,
            bank_command_, attitude_command_, lateral_rcs_, arrow_function_, hud_page_,
            release_miss_m_, backplate);
  drm1::exchange(io, release_geo_);
  drm1::exchange(io, touchdown_);
  // A target given by coordinates, exactly (TARGET's degrees are rounded); an edited TARGET wins.
  bool by_coordinates = target_ && target_->name.empty();
  double lon = by_coordinates ? target_->lon_rad : 0.0;
  double lat = by_coordinates ? target_->lat_rad : 0.0;
  io.values(by_coordinates, lon, lat);
  if (io.reading() && by_coordinates && target_ && target_->name.empty() &&
      std::abs(lon - target_->lon_rad) < 1e-9 && std::abs(lat - target_->lat_rad) < 1e-9) {
    target_->lon_rad = lon;
    target_->lat_rad = lat;
  }
  if (io.reading() && !backplate)
    if (MassPart* part = find_part(parts(), "backplate")) part->present = false;
  if (io.reading() &&
      (arrow_function_ < ArrowFunction::Camera || arrow_function_ > ArrowFunction::TargetVessel))
    arrow_function_ = ArrowFunction::Camera;
}

void Drm1Lander::finish_load() {
  if (!loaded_profile_.empty()) {
    if (auto p = WindProfile::from_samples(std::move(loaded_profile_), wind_profile_error_))
      set_wind_profile(&*p);
    loaded_profile_.clear();
  }
  if (loaded_dispersion_) {
    apply_dispersion(*loaded_dispersion_);
    loaded_dispersion_.reset();
  }
  auto& lander_tank = tanks()[kLanderTank];
  const double before = lander_tank.capacity_kg;
  lander_tank.capacity_kg = lander_tank_capacity_kg();
  if (before != lander_tank.capacity_kg || lander_tank.mass_kg > lander_tank.capacity_kg)
    lander_tank.mass_kg = lander_tank.capacity_kg;
}

void Drm1Lander::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  const auto cfg = current_config();
  std::string v;
  for (int i = 0; i < config_value_count(); ++i) {
    if (i) v += ' ';
    v += std::to_string(cfg[static_cast<std::size_t>(i)]);
  }
  lines.emplace_back(config_keyword_, v);
  if (doors_open_) lines.emplace_back("DOORS", "1");
  if (!chute_wind_) lines.emplace_back("CHUTE_WIND", "0");
  if (const WindProfile* p = wind_profile())
    for (const WindProfileSample& s : p->samples())
      lines.emplace_back("WIND_PROFILE", scenario::number_text(s.alt_m) + ' ' +
                                             scenario::number_text(s.east_mps) + ' ' +
                                             scenario::number_text(s.north_mps));
  if (target_) {
    if (!target_->name.empty()) {
      lines.emplace_back("TARGET", target_->name);
    } else {
      std::ostringstream o;
      o.precision(10);
      o << target_->lon_rad * kRadToDeg << ' ' << target_->lat_rad * kRadToDeg;
      lines.emplace_back("TARGET", o.str());
    }
  }
  auto& self = const_cast<Drm1Lander&>(*this);  // the writer only reads the fields
  lines.emplace_back(kEdlStateKey, scenario::record_text([&](scenario::StateIo& io) {
                       self.exchange_edl_state(io);
                     }));
  if (dispersion_ != VehicleDispersion{})
    lines.emplace_back(kDispersionKey, scenario::record_text([&](scenario::StateIo& io) {
                         exchange(io, self.dispersion_);
                       }));
  autopilot_->save_state(lines);
}

namespace {

Drm1Lander& lander(Vessel& v) {
  return static_cast<Drm1Lander&>(v);
}

// The manual's lander keys (section 1) that this lander has. The crew (p b m 7 8 9) and cargo
// (8 9 c) keys are every cabin's and cargo bay's (Vessel::key_layers).
const std::array<KeyBinding, 22> kLanderKeys = {{
    {"o", false, false, "perform the aeroshell back-flip",
     [](Vessel& v, StepContext& c) { return lander(v).start_backflip(c); }},
    {"k", false, false, "deploy the parachutes",
     [](Vessel& v, StepContext& c) { return lander(v).deploy_chutes(c); }},
    {"k", true, false, "parachutes' wind option: wind forces on the canopies on/off (HUD wind)",
     [](Vessel& v, StepContext&) { return lander(v).toggle_chute_wind(); }},
    {"j", false, false,
     "jettison connector, backplate, aeroshell (release the lander), deploy legs",
     [](Vessel& v, StepContext& c) { return lander(v).jettison_next(c); }},
    {"u", false, false, "deorbit burn, entry, descent and landing autopilot on/off",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().toggle(c); }},
    {"e", false, false, "entry / powered-descent flight computer on the HUD",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().show_entry_hud(c); }},
    {"q", false, false, "deorbit flight computer: set the target and start the program",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().activate_deorbit_program(c); }},
    {"w", false, false, "cycle what the arrow keys do",
     [](Vessel& v, StepContext&) {
       lander(v).cycle_arrow_function();
       return KeyResult::ok("arrow keys: " + std::string(to_string(lander(v).arrow_function())));
     }},
    {"s", false, false, "magic fuel tank refill",
     [](Vessel& v, StepContext&) {
       lander(v).refill_tanks();
       return KeyResult::ok("tanks refilled");
     }},
    {"6", false, false, "deploy the pressurised rover (cargo lander), the wheels (habitat)",
     [](Vessel& v, StepContext& c) { return lander(v).surface_deploy(c); }},
    {"0", false, false, "extend/retract the passageway (habitat); the MAV's launch comes later",
     [](Vessel& v, StepContext& c) { return lander(v).toggle_passage(c); }},
    {"n", false, false, "open/close the engine doors",
     [](Vessel& v, StepContext&) {
       auto& l = lander(v);
       l.set_engine_doors(!l.engine_doors_open());
       return KeyResult::ok(l.engine_doors_open() ? "engine doors open" : "engine doors closed");
     }},
    {"up", false, false, "increase what w selected (CoM, chute altitude, descent rate, target)",
     [](Vessel& v, StepContext& c) { return lander(v).arrow(+1, false, c); }},
    {"down", false, false, "decrease what w selected",
     [](Vessel& v, StepContext& c) { return lander(v).arrow(-1, false, c); }},
    {"right", false, false, "next target / larger step of what w selected",
     [](Vessel& v, StepContext& c) { return lander(v).arrow(+1, true, c); }},
    {"left", false, false, "previous target / smaller step of what w selected",
     [](Vessel& v, StepContext& c) { return lander(v).arrow(-1, true, c); }},
    {"1", false, false, "entry: null down-range with the CoM; descent: P1 descent rate",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().toggle_programme(1, c); }},
    {"2", false, false, "entry: null cross-range with bank; descent: P2 null translation",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().toggle_programme(2, c); }},
    {"3", false, false, "entry: null cross-range with RCS; descent: P3 heading to target",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().toggle_programme(3, c); }},
    {"4", false, false, "descent: P4 fly the glide path to the landing point",
     [](Vessel& v, StepContext& c) { return lander(v).autopilot().toggle_programme(4, c); }},
    {"num2", false, false, "pitch down (RCS pulse) / trim angle of attack -1 deg",
     [](Vessel& v, StepContext&) {
       auto& l = lander(v);
       l.set_com_offset(l.com_offset_m() - 1.0 * kDegToRad / (30.0 * kDegToRad));
       return KeyResult::ok();
     }},
    {"num8", false, false, "pitch up (RCS pulse) / trim angle of attack +1 deg",
     [](Vessel& v, StepContext&) {
       auto& l = lander(v);
       l.set_com_offset(l.com_offset_m() + 1.0 * kDegToRad / (30.0 * kDegToRad));
       return KeyResult::ok();
     }},
}};

}  // namespace

std::span<const KeyBinding> Drm1Lander::class_keys() const {
  return kLanderKeys;
}

// ---- cargo lander --------------------------------------------------------------------------

void Drm1CargoLander::add_payload_parts() {
  auto& p = parts();
  p.push_back({"lander", budget::kCargoLanderDryKg, Vec3(-1.0, 0, 0), Vec3(2.5, 3.0, 3.0)});
  p.push_back({"cargo", 0.0, Vec3(0, 0, 0), Vec3(1.5, 1.5, 1.5)});
  // The rover and the MAV are vessels of their own, attached here (aeroshell axes, the lander's
  // vertical along x): the rover level (its z along the lander's down, -x), the MAV nose up.
  auto& a = attachment_points();
  a.push_back({std::string(kRoverPointId), Vec3(0.8, 0, 0), -Vec3::UnitX(), Vec3::UnitY(), false});
  a.push_back({std::string(kMavPointId), Vec3(1.5, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), false});
  // The manual's cargo (up to 32.7 t) in ten slots on a ring round the rover and the MAV.
  std::vector<Vec3> slots;
  for (int i = 0; i < 10; ++i) {
    const double angle = i * kPi / 5;
    slots.emplace_back(-1.0, 3.4 * std::cos(angle), 3.4 * std::sin(angle));
  }
  enable_cargo_bay(slots, -Vec3::UnitX(), Vec3::UnitZ(), budget::kCargoMaxKg, 8.0, kPi / 2);
}

void Drm1CargoLander::attachment_event(int point, Vessel* child) {
  if (point == kRoverPoint) rover_stowed_ = child != nullptr;
  if (point == kMavPoint) mav_stowed_ = child != nullptr;
}

void Drm1CargoLander::populate(World& world) {
  const auto held_at = [&](int point) {
    for (const Child& c : children())
      if (!c.docked && c.my_index == point) return true;
    return false;
  };
  const auto carry = [&](std::unique_ptr<Vessel> v, int point) {
    Vessel& added = world.add_vessel(std::move(v));
    world.attach(added, 0, *this, point, false);
  };
  if (mav_stowed_ && !held_at(kMavPoint) && !world.find_vessel(name() + "_MAV"))
    carry(create_vessel("DRM1_MAV", name() + "_MAV"), kMavPoint);
  if (rover_stowed_ && !held_at(kRoverPoint) && !world.find_vessel(name() + "_rover")) {
    carry(create_vessel("DRM1_rover", name() + "_rover"), kRoverPoint);
  } else if (!rover_stowed_ && landed() && !world.find_vessel(name() + "_rover")) {
    const SurfaceFix p = rover_parking();
    Vessel& rover = world.add_vessel(create_vessel("DRM1_rover", name() + "_rover"));
    world.land_vessel(rover, p.lon_rad, p.lat_rad, p.heading_rad);
  }
}

SurfaceFix Drm1CargoLander::rover_parking() const {
  const SurfaceFix& fix = *surface_fix();
  const double east = std::sin(fix.heading_rad + kPi / 2) * kRoverParkingM;
  const double north = std::cos(fix.heading_rad + kPi / 2) * kRoverParkingM;
  const double r = mars::kReferenceRadiusM;
  return {fix.lon_rad + east / (r * std::cos(fix.lat_rad)), fix.lat_rad + north / r,
          fix.heading_rad};
}

KeyResult Drm1CargoLander::surface_deploy(StepContext& ctx) {
  if (!landed()) return KeyResult::refused("the rover deploys once the lander is on the ground");
  for (const Child& c : std::as_const(*this).children())
    if (!c.docked && c.my_index == kRoverPoint) {
      const SurfaceFix p = rover_parking();
      Vessel& rover = *c.vessel;  // the set-down changes this list
      return ctx.world.set_down(rover, p.lon_rad, p.lat_rad, p.heading_rad).key_result();
    }
  return KeyResult::refused("no rover stowed on '" + name() + "'");
}

void Drm1CargoLander::apply_config(const std::array<int, 4>& v) {
  fuel_flag_ = v[0] == 1;
  rover_stowed_ = v[1] == 1;
  mav_stowed_ = v[2] == 1;
}

std::array<int, 4> Drm1CargoLander::current_config() const {
  return {tanks()[kLanderTank].mass_kg > 0.0 ? 1 : 0, rover_stowed_ ? 1 : 0, mav_stowed_ ? 1 : 0,
          static_cast<int>(aeroshell())};
}

void Drm1CargoLander::finish_load() {
  Drm1Lander::finish_load();
  if (!fuel_flag_) tanks()[kLanderTank].mass_kg = 0.0;
}

void Drm1CargoLander::set_propellant_level(int tank, double level) {
  if (tank == kLanderTank && !fuel_flag_) return;
  Drm1Lander::set_propellant_level(tank, level);
}

double Drm1CargoLander::lander_tank_capacity_kg() const {
  return budget::cargo_lander_fuel_kg(cargo_kg_, rover_stowed_, mav_stowed_);
}

// ---- habitat lander ------------------------------------------------------------------------

void Drm1Habitat::add_payload_parts() {
  parts().push_back(
      {"habitat lander", budget::kHabitatDryKg, Vec3(0.5, 0, 0), Vec3(3.2, 3.2, 2.8)});
  // Six seats (section 2). Aeroshell axes (the lander's vertical along x): the airlock's door
  // is 4 m out along the lander's nose, 2 m below its centre of mass, 1 m over the ground once
  // it stands on its legs.
  CrewCabin cabin;
  cabin.seats = 6;
  cabin.airlock_B = Vec3(-2.0, 0, 4.0);
  cabin.cabin_B = Vec3(0.5, 0, 0);
  cabin.oxygen_kg = budget::kHabitatOxygenKg;
  cabin.water_kg = budget::kHabitatWaterKg;
  cabin.food_kg = budget::kHabitatFoodKg;
  cabin.oxygen_capacity_kg = budget::kHabitatOxygenCapacityKg;
  cabin.water_capacity_kg = budget::kHabitatWaterCapacityKg;
  cabin.food_capacity_kg = budget::kHabitatFoodCapacityKg;
  enable_cabin(std::move(cabin));
  // Four slots around the lower deck, clear of the airlock on the nose side (aeroshell axes):
  // items stand on them upright once the lander stands on its legs.
  std::vector<Vec3> slots;
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4 + i * kPi / 2;
    slots.emplace_back(-2.5, 3.2 * std::cos(a), 3.2 * std::sin(a));
  }
  enable_cargo_bay(slots, -Vec3::UnitX(), Vec3::UnitZ(), kHabitatCargoKg, 8.0, kPi / 2);
}

void Drm1Habitat::apply_config(const std::array<int, 4>& v) {
  wheels_stowed_ = v[0] == 1;
  wheels_released_ = v[0] == 2;
  set_passage(v[1] == 1);
  // The frame is part of the dry mass until it drives off on its own.
  for (MassPart& p : parts())
    if (p.name == "habitat lander")
      p.mass_kg = budget::kHabitatDryKg - (wheels_released_ ? kWheelsKg : 0.0);
}

std::array<int, 4> Drm1Habitat::current_config() const {
  return {wheels_released_ ? 2
          : wheels_stowed_ ? 1
                           : 0,
          passage_stowed_ ? 1 : 0, static_cast<int>(aeroshell()), 0};
}

double Drm1Habitat::weight_n() const {
  return mass_kg() * gravity_accel(state_.r_N).norm();
}

std::optional<ContactBodyShape> Drm1Habitat::contact_shape() const {
  auto s = Drm1Lander::contact_shape();
  if (!s || !wheels_down()) return s;
  // Six wheels of 0.6 m on the frame, where the legs stood (their height, so it neither rises
  // nor sinks as they go down); the front pair steer.
  s->feet_B.clear();
  for (double x : {2.5, 0.0, -2.5})
    for (double y : {-2.8, 2.8}) {
      s->feet_B.emplace_back(x, y, contact_height_m());
      s->wheels.push_back({x > 0.0, true});
    }
  s->foot_radius_m = 0.6;
  s->wheel_travel_m = 0.3;
  s->leg_damping_ratio = 0.7;
  return s;
}

KeyResult Drm1Habitat::surface_deploy(StepContext& ctx) {
  if (!landed() || !legs_deployed()) return KeyResult::refused("the wheels go down on the ground");
  if (wheels_released_)
    return KeyResult::refused("the wheels drive on their own as the cargo wheels");
  if (drive_.powered()) return KeyResult::refused("stop first (throttle 0)");
  wheels_stowed_ = !wheels_stowed_;
  ctx.world.emit_event(*this, wheels_stowed_ ? "wheels_raised" : "wheels_lowered");
  return KeyResult::ok(wheels_stowed_ ? "wheels raised: on its legs" : "wheels down");
}

KeyResult Drm1Habitat::jettison_after_legs(StepContext& ctx) {
  if (wheels_released_) return KeyResult::refused("nothing left to jettison");
  if (!landed()) return KeyResult::refused("the wheels are released on the ground");
  if (drive_.powered()) return KeyResult::refused("stop first (throttle 0)");
  // The frame rolls out to the habitat's left, away from the rover's side, and parks facing
  // as the habitat does.
  const SurfaceFix& fix = *surface_fix();
  constexpr double kOutM = 9.0;
  const double bearing = fix.heading_rad - kPi / 2;
  const double r = mars::kReferenceRadiusM;
  const std::string name_of = name() + "_wheels";
  if (ctx.world.vessel_named(name_of))
    return KeyResult::refused("a vessel named '" + name_of + "' is in the way");
  wheels_released_ = true;
  wheels_stowed_ = false;
  for (MassPart& p : parts())
    if (p.name == "habitat lander") p.mass_kg = budget::kHabitatDryKg - kWheelsKg;
  ctx.world.add_on_ground(create_vessel("DRM1_cargo_wheels", name_of),
                          fix.lon_rad + std::sin(bearing) * kOutM / (r * std::cos(fix.lat_rad)),
                          fix.lat_rad + std::cos(bearing) * kOutM / r, fix.heading_rad);
  ctx.world.emit_event(*this, "wheels_released");
  return KeyResult::ok("the cargo wheels '" + name_of + "' are out");
}

KeyResult Drm1Habitat::drive(double throttle, double steer, double brake) {
  if (!landed() || !wheels_down())
    return KeyResult::refused("'" + name() + "' drives with its wheels down (key 6)");
  if (!passage_mate_.empty() && throttle != 0.0)
    return KeyResult::refused("'" + name() + "' is joined to '" + passage_mate_ +
                              "' by its passageway: retract it (key 0) first");
  return drive_.set(throttle, steer, brake);
}

void Drm1Habitat::set_passage(bool stowed) {
  passage_stowed_ = stowed;
  auto& ports = docking_ports();
  ports.clear();
  if (stowed) return;
  DockingPort seal;
  seal.position_B = Vec3(kPassageReachM, 0, -kPassageDeckM);
  seal.direction_B = Vec3::UnitX();
  seal.rotation_B = -Vec3::UnitZ();
  seal.capture_lateral_m = 0.5;
  seal.capture_misalignment_rad = 10.0 * kDegToRad;
  seal.flexible = true;
  ports.push_back(seal);
}

KeyResult Drm1Habitat::toggle_passage(StepContext& ctx) {
  if (!landed() || !legs_deployed())
    return KeyResult::refused("the passageway extends on the ground");
  if (drive_.powered()) return KeyResult::refused("stop first (throttle 0)");
  std::string undocked;
  if (!passage_stowed_ && !passage_mate_.empty()) {
    undocked = passage_mate_;
    ctx.world.undock_all(*this);
  }
  set_passage(!passage_stowed_);
  ctx.world.emit_event(*this, passage_stowed_ ? "passageway_retracted" : "passageway_extended");
  if (!passage_stowed_) return KeyResult::ok("passageway extended");
  return KeyResult::ok(undocked.empty()
                           ? "passageway retracted"
                           : "passageway undocked from '" + undocked + "' and retracted");
}

bool Drm1Habitat::load_state_line(std::string_view key, std::string_view value,
                                  std::optional<StateLineError>& error) {
  std::optional<std::string> bad;
  if (drive_.load_state_line(key, value, bad)) {
    if (bad) error = StateLineError{*bad};
    return true;
  }
  return Drm1Lander::load_state_line(key, value, error);
}

void Drm1Habitat::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  Drm1Lander::save_state(lines);
  drive_.save_state_lines(lines);
}

void Drm1Habitat::dock_event(int port, Vessel* mate) {
  if (port != kPassagePort) return;
  passage_mate_ = mate ? mate->name() : std::string();
  // Sealed, it stops where it is: a passageway does not drag a habitat along.
  if (mate) drive_.set(0.0, 0.0, 1.0);
}

std::optional<WheelControls> Drm1Habitat::wheel_controls() const {
  if (!landed() || !wheels_down()) return std::nullopt;
  return drive_.controls(telemetry().v_horizontal_mps, weight_n());
}

bool Drm1Habitat::moving_on_surface() const {
  return landed() && wheels_down() && drive_.powered();
}

void Drm1Habitat::pre_step(StepContext& ctx) {
  Drm1Lander::pre_step(ctx);
  drive_.spend(telemetry().v_horizontal_mps, weight_n(), ctx.dt_s);
}

double Drm1Habitat::max_coast_step_s(double now_s) const {
  if (moving_on_surface()) return 0.0;
  return Drm1Lander::max_coast_step_s(now_s);
}

double Drm1Habitat::lander_tank_capacity_kg() const {
  return budget::kHabitatPropellantKg;
}

}  // namespace drm1
