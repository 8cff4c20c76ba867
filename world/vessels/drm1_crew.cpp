// The walker: kinematic walking over the terrain, the suit's oxygen, death, keys and its record.
#include "world/vessels/drm1_crew.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "world/mars/atmosphere.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/mars/wind.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"

namespace drm1 {

void Drm1Walker::set_class_caps() {
  parts().push_back({"suit", kSuitKg, Vec3::Zero(), Vec3(0.3, 0.3, 0.5)});
  parts().push_back({"crew member", member_.weight_kg, Vec3::Zero(), Vec3(0.25, 0.25, 0.5)});
}

void Drm1Walker::set_member(const CrewMember& m) {
  member_ = m;
  parts()[1].mass_kg = m.weight_kg;
}

double Drm1Walker::o2_kg_per_min(double speed_mps) {
  const double f = std::min(1.0, speed_mps / kWalkMps);
  return kO2RestKgPerMin * (1.0 + 2.0 * f * f);
}

double Drm1Walker::slope_factor(double grade) {
  return std::min(1.0, std::exp(-3.5 * (std::abs(grade + 0.05) - 0.05)));
}

double Drm1Walker::wind_grade(double v_air_mps, double density_kgm3, double mass_kg) {
  const double drag_n = 0.5 * density_kgm3 * kWalkerDragAreaM2 * v_air_mps * std::abs(v_air_mps);
  return drag_n / (mass_kg * mars::kSurfaceGravity);
}

double Drm1Walker::refill(double available_kg) {
  const double take = std::clamp(kSuitO2Kg - o2_kg_, 0.0, std::max(0.0, available_kg));
  o2_kg_ += take;
  return take;
}

KeyResult Drm1Walker::walk(double forward, double turn) {
  if (!alive()) return KeyResult::refused(name() + " is dead");
  forward_ = std::clamp(forward, -1.0, 1.0);
  turn_ = std::clamp(turn, -1.0, 1.0);
  return KeyResult::ok();
}

bool Drm1Walker::moving_on_surface() const {
  return alive() && (forward_ != 0.0 || turn_ != 0.0);
}

double Drm1Walker::max_coast_step_s(double) const {
  // Walking is stepped every physics step, so a walk is the same however the world advances;
  // standing, the chunk ends where the oxygen does.
  if (!alive()) return kMaxCoastChunkS;
  if (moving_on_surface()) return 0.0;
  return std::max(0.0, o2_kg_ / o2_kg_per_min(0.0) * 60.0);
}

void Drm1Walker::pre_step(StepContext& ctx) {
  if (!alive() || !landed()) return;
  const double h = ctx.dt_s;
  SurfaceFix fix = *surface_fix();
  // The wind meets her as a slope would: a headwind's drag along the walk is worth a climb.
  wind_H_ = ctx.world.wind().wind_H(kWalkerWindHeightM, fix.lon_rad, fix.lat_rad,
                                    ctx.world.mission_time_s());
  wind_push_n_ = 0.0;
  const double moved = speed_mps_;
  speed_mps_ = 0.0;
  if (forward_ != 0.0 || turn_ != 0.0) {
    fix.heading_rad = wrap_two_pi(fix.heading_rad + turn_ * kWalkTurnRadS * h);
    const double r = mars::kReferenceRadiusM;
    const double dir = forward_ >= 0.0 ? 1.0 : -1.0;
    const double cos_lat = std::max(1e-6, std::cos(fix.lat_rad));
    // The slope one metre along the walk.
    const double dn = std::cos(fix.heading_rad) * dir, de = std::sin(fix.heading_rad) * dir;
    const double here = mars::terrain_elevation_m(fix.lon_rad, fix.lat_rad);
    const double ahead =
        mars::terrain_elevation_m(fix.lon_rad + de / (r * cos_lat), fix.lat_rad + dn / r);
    // Backwards, half as fast.
    const double top = kWalkMps * (forward_ >= 0.0 ? 1.0 : 0.5);
    // The air along the walk, from ahead: her own speed plus the wind against her.
    const double wind_along = wind_H_.x() * dn + wind_H_.y() * de;
    const double v_air = moved - wind_along;
    const double density = ctx.world.atmosphere()
                               .sample(here + kWalkerWindHeightM, fix.lon_rad, fix.lat_rad)
                               .density_kgm3;
    const double grade_wind = wind_grade(v_air, density, mass_kg());
    wind_push_n_ = -grade_wind * mass_kg() * mars::kSurfaceGravity;
    speed_mps_ = std::abs(forward_) * top * slope_factor(ahead - here + grade_wind);
    const double d = speed_mps_ * h;
    fix.lat_rad += dn * d / r;
    fix.lon_rad += de * d / (r * cos_lat);
    set_landed(fix);
  }
  o2_kg_ -= o2_kg_per_min(speed_mps_) * h / 60.0;
  if (o2_kg_ <= 0.0) {
    o2_kg_ = 0.0;
    member_.pulse = 0;
    forward_ = turn_ = 0.0;
    speed_mps_ = 0.0;
    died_of_ = "the suit's oxygen ran out";
    ctx.world.emit_crew_event(*this, "crew_died", member_.name, {}, died_of_);
  }
}

bool Drm1Walker::load_state_line(std::string_view key, std::string_view value,
                                 std::optional<StateLineError>& error) {
  if (scenario::key_equals(key, "MEMBER")) {
    const CrewLine l = parse_crew_line(value);
    if (!l.member)
      error = StateLineError{"MEMBER" + l.error.substr(4)};
    else
      set_member(*l.member);
    return true;
  }
  if (scenario::key_equals(key, "WALK")) {
    // The walk control held, the pace it has come to and the wind's push on it.
    if (auto e = scenario::read_record("WALK", value, [&](scenario::StateIo& io) {
          io.values(forward_, turn_, speed_mps_, wind_push_n_);
        }))
      error = StateLineError{*e};
    else if (std::abs(forward_) > 1.0 || std::abs(turn_) > 1.0)
      error = StateLineError{"WALK: forward and turn are -1..1"};
    return true;
  }
  if (scenario::key_equals(key, "DEAD")) {
    died_of_ = std::string(value);
    return true;
  }
  if (scenario::key_equals(key, "O2")) {
    std::istringstream in{std::string(value)};
    double kg = -1.0;
    if (!(in >> kg) || kg < 0.0 || kg > kSuitO2Kg * 1.0001)
      error = StateLineError{"O2: expected the suit's oxygen in kg, 0 to " +
                             std::to_string(kSuitO2Kg) + ", got '" + std::string(value) + "'"};
    else
      o2_kg_ = std::min(kg, kSuitO2Kg);
    return true;
  }
  return false;
}

void Drm1Walker::finish_load() {
  // Without a MEMBER line (a spawned walker) the member is named after the vessel.
  if (member_.name.empty()) member_.name = name();
  if (!died_of_.empty()) member_.pulse = 0;
}

void Drm1Walker::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  CrewMember m = member_;
  if (!alive()) m.pulse = 1;  // the line carries who they were; DEAD says what became of them
  lines.emplace_back("MEMBER", format_crew_line(m));
  std::ostringstream o;
  o.precision(17);
  o << o2_kg_;
  lines.emplace_back("O2", o.str());
  double forward = forward_, turn = turn_, speed = speed_mps_, push = wind_push_n_;
  lines.emplace_back("WALK", scenario::record_text([&](scenario::StateIo& io) {
                       io.values(forward, turn, speed, push);
                     }));
  if (!alive()) lines.emplace_back("DEAD", died_of_.empty() ? "unknown" : died_of_);
}

namespace {

Drm1Walker& walker(Vessel& v) {
  return static_cast<Drm1Walker&>(v);
}
const std::array<KeyBinding, 2> kWalkerKeys = {{
    {"b", false, false, "board the vessel whose open airlock is within 3 m",
     [](Vessel& v, StepContext& c) {
       if (!walker(v).alive()) return KeyResult::refused(v.name() + " is dead");
       return c.world.crew_board_nearest(v).key_result();
     }},
    {"r", false, false, "refill the suit's oxygen at an open airlock within 3 m",
     [](Vessel& v, StepContext& c) {
       if (!walker(v).alive()) return KeyResult::refused(v.name() + " is dead");
       return c.world.crew_refill(v).key_result();
     }},
}};

}  // namespace

std::span<const KeyBinding> Drm1Walker::class_keys() const {
  return kWalkerKeys;
}

std::vector<ReportExtra> Drm1Walker::report_extras() const {
  return {{"role", std::string(to_string(member_.role))},
          {"age", static_cast<double>(member_.age)},
          {"pulse", static_cast<double>(member_.pulse)},
          {"weight_kg", member_.weight_kg},
          {"alive", alive()},
          {"o2_min", o2_minutes()},
          {"speed_mps", speed_mps_},
          {"wind_east_mps", wind_H_.y()},
          {"wind_north_mps", wind_H_.x()},
          {"wind_push_n", wind_push_n_}};
}

std::vector<RenderPart> Drm1Walker::render_parts(const WorldServices&) const {
  // Body z is down: a white suit from the boots (z +1 m) to the shoulders, a gold visor above.
  const Vec3 suit = alive() ? Vec3(0.92, 0.92, 0.9) : Vec3(0.5, 0.5, 0.5);
  return {RenderPart::primitive(RenderPart::Shape::Cylinder, Vec3(0.6, 0.6, 1.5), Vec3(0, 0, 0.25),
                                suit),
          RenderPart::primitive(RenderPart::Shape::Box, Vec3(0.35, 0.35, 0.35), Vec3(0, 0, -0.7),
                                Vec3(0.85, 0.7, 0.3))};
}

}  // namespace drm1
