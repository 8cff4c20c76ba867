// The tele-rover: a small frame on four wheels with a sounding-rocket rail, its keys, HUD page,
// record and scenario lines.
#include "world/vessels/drm1_telerover.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "world/gnc/hud.hpp"
#include "world/mars/frames.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"
#include "world/vessels/drm1_sounding_rocket.hpp"

namespace drm1 {
namespace {

/// Index of the rockets' mass part (after the frame's).
constexpr std::size_t kRocketsPart = 1;
/// A countdown's zero is reached when the clock is this close to it (the steps' rounding).
constexpr double kClockSlackS = 1e-6;

HudField field(std::string label, std::string key, double value, std::string text) {
  return {std::move(label), std::move(key), value, std::move(text)};
}

bool parse_int(std::string_view tok, int& out) {
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && p == tok.data() + tok.size();
}

bool parse_real(std::string_view tok, double& out) {
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && p == tok.data() + tok.size() && std::isfinite(out);
}

}  // namespace

double Drm1Telerover::rocket_mass_kg() {
  return Drm1SoundingRocket::kMassKg;
}

void Drm1Telerover::set_class_caps() {
  parts().push_back({"tele-rover", kMassKg, Vec3::Zero(), Vec3(0.5, 0.4, 0.5)});
  parts().push_back({"rockets", 0.0, kRailB, Vec3(0.1, 0.1, 0.5)});
  update_rocket_mass();
}

void Drm1Telerover::update_rocket_mass() {
  parts()[kRocketsPart].mass_kg = (stowed_ + (loaded_ ? 1 : 0)) * rocket_mass_kg();
}

std::optional<ContactBodyShape> Drm1Telerover::contact_shape() const {
  ContactBodyShape s = four_wheel_shape(kWheels);
  // The body clears the hubs (0.35 m up).
  s.hull_half_extents_B = Vec3(1.0, 0.7, 0.2);
  s.hull_centre_B = Vec3(0, 0, -0.05);
  return s;
}

std::vector<RenderPart> Drm1Telerover::render_parts(const WorldServices&) const {
  // The rail (and the rocket on it) along the launch direction: its z turned onto
  // (cos a, 0, -sin a) in body axes (z down), a turn of 90 deg + a about y.
  const Quat rail(Eigen::AngleAxisd(kPi / 2 + angle_deg_ * kDegToRad, Vec3::UnitY()));
  std::vector<RenderPart> parts = {
      RenderPart::primitive(RenderPart::Shape::Box, Vec3(2.0, 1.4, 0.4), Vec3(0, 0, -0.05),
                            Vec3(0.85, 0.85, 0.8)),
      RenderPart::primitive(RenderPart::Shape::Box, Vec3(0.08, 0.08, 1.2), kRailB,
                            Vec3(0.4, 0.4, 0.45), rail)};
  if (loaded_)
    parts.push_back(
        RenderPart::primitive(RenderPart::Shape::Cylinder,
                              Vec3(Drm1SoundingRocket::kDiameterM, Drm1SoundingRocket::kDiameterM,
                                   Drm1SoundingRocket::kLengthM),
                              kRailB + rail * Vec3(0.08, 0, 0), Vec3(0.95, 0.45, 0.1), rail));
  add_wheel_parts(parts, kWheels);
  return parts;
}

// ---- the rail ---------------------------------------------------------------------------------

std::optional<double> Drm1Telerover::countdown_left_s(double now_s) const {
  if (pending_countdown_s_) return *pending_countdown_s_;
  if (!countdown_end_s_) return std::nullopt;
  return std::max(0.0, *countdown_end_s_ - now_s);
}

std::optional<std::string> Drm1Telerover::launch_refusal() const {
  if (crashed()) return name() + " has crashed";
  if (!landed()) return name() + " is not on the ground";
  if (!loaded_)
    return stowed_ > 0 ? "no rocket on the rail: key 5 loads one (" + std::to_string(stowed_) +
                             " in the magazine)"
                       : std::string("no rocket on the rail, and none left to load");
  const double speed = telemetry().v_horizontal_mps;
  if (moving_on_surface() || speed > kStillMps)
    return name() + " is moving (" + fixed_text(speed, 2) + " m/s): stop it to launch";
  return std::nullopt;
}

KeyResult Drm1Telerover::change_angle(double step_deg) {
  if (countdown_end_s_ || pending_countdown_s_)
    return KeyResult::refused("the rail is locked while the countdown runs (key 4 cancels it)");
  const double to = angle_deg_ + step_deg;
  if (to < kAngleMinDeg - 1e-9)
    return KeyResult::refused("the launch angle is at its lowest, " + fixed_text(kAngleMinDeg, 0) +
                              " deg");
  if (to > kAngleMaxDeg + 1e-9)
    return KeyResult::refused("the launch angle is at its highest, " + fixed_text(kAngleMaxDeg, 0) +
                              " deg");
  angle_deg_ = to;
  return KeyResult::ok("launch angle " + fixed_text(angle_deg_, 0) + " deg");
}

KeyResult Drm1Telerover::launch(StepContext& ctx) {
  if (auto why = launch_refusal()) return KeyResult::refused(*why);
  WorldServices& world = ctx.world;
  // Named by the count fired, past any name already taken (a rocket kept from a scenario).
  int number = fired_ + 1;
  while (world.find_vessel(name() + "_rocket" + std::to_string(number))) ++number;
  const std::string rocket_name = name() + "_rocket" + std::to_string(number);
  ++fired_;
  auto rocket = std::make_unique<Drm1SoundingRocket>(rocket_name);
  rocket->set_class_caps();
  // The rail points along the rover's nose, raised by the launch angle above the horizon.
  const RigidState& s = state();
  const double mjd = world.mjd();
  const mars::MarsFrames& frames = world.frames();
  const Vec3 rail_N = s.r_N + s.q_NB * kRailB;
  const mars::Geo g = mars::geo_from_fixed(frames.position_N_to_P(rail_N, mjd));
  const Mat3 H = mars::R_PH(g.lon_rad, g.lat_rad);
  const Vec3 nose_P = frames.R_NP(mjd).transpose() * (s.q_NB * Vec3::UnitX());
  const double heading = std::atan2(nose_P.dot(H.col(1)), nose_P.dot(H.col(0)));
  const Vec3 v_rail_N =
      mars::MarsFrames::spin_N().cross(rail_N) + (s.v_N - mars::MarsFrames::spin_N().cross(s.r_N));
  rocket->fire_from_rail(frames, mjd, rail_N, v_rail_N, angle_deg_ * kDegToRad, heading);
  loaded_ = false;
  last_rocket_ = rocket_name;
  update_rocket_mass();
  world.spawn(std::move(rocket));
  world.emit_event(*this, "rocket_launched");
  return KeyResult::ok("launched " + rocket_name + " at " + fixed_text(angle_deg_, 0) +
                       " deg toward " +
                       fixed_text(std::fmod(heading / kDegToRad + 360.0, 360.0), 0) + " deg");
}

KeyResult Drm1Telerover::countdown(StepContext& ctx) {
  now_s_ = ctx.world.mission_time_s();
  if (countdown_end_s_ || pending_countdown_s_) {
    const double left = *countdown_left_s(now_s_);
    countdown_end_s_.reset();
    pending_countdown_s_.reset();
    ctx.world.emit_event(*this, "countdown_cancelled");
    return KeyResult::ok("countdown cancelled with " + fixed_text(left, 1) + " s to go");
  }
  if (auto why = launch_refusal()) return KeyResult::refused(*why);
  countdown_end_s_ = now_s_ + kCountdownS;
  ctx.world.emit_event(*this, "countdown_started");
  return KeyResult::ok("countdown: launch in " + fixed_text(kCountdownS, 0) + " s at " +
                       fixed_text(angle_deg_, 0) + " deg");
}

KeyResult Drm1Telerover::load_rocket(StepContext& ctx) {
  if (crashed()) return KeyResult::refused(name() + " has crashed");
  if (loaded_)
    return KeyResult::refused("a rocket is on the rail already (" + std::to_string(stowed_) +
                              " more in the magazine)");
  if (stowed_ == 0)
    return KeyResult::refused("no rockets left: all " + std::to_string(kRocketsCarried) +
                              " are fired or gone");
  --stowed_;
  loaded_ = true;
  update_rocket_mass();
  ctx.world.emit_event(*this, "rocket_loaded");
  return KeyResult::ok("rocket on the rail (" + std::to_string(stowed_) + " left in the magazine)");
}

void Drm1Telerover::pre_step(StepContext& ctx) {
  WheeledVessel::pre_step(ctx);
  now_s_ = ctx.world.mission_time_s();
  if (pending_countdown_s_) {
    countdown_end_s_ = now_s_ + *pending_countdown_s_;
    pending_countdown_s_.reset();
  }
}

void Drm1Telerover::post_step(StepContext& ctx) {
  WheeledVessel::post_step(ctx);
  now_s_ = ctx.world.mission_time_s();  // the end of the step: what a save between steps sees
  if (!countdown_end_s_ || now_s_ < *countdown_end_s_ - kClockSlackS) return;
  // Zero: the rocket leaves with the state the step ended in, and joins the world with it.
  countdown_end_s_.reset();
  const KeyResult r = launch(ctx);
  if (!r.accepted) ctx.world.emit_event(*this, "launch_aborted");
}

double Drm1Telerover::max_coast_step_s(double now_s) const {
  double limit = WheeledVessel::max_coast_step_s(now_s);
  // The chunk ends on the countdown's zero, so that the launch falls on the same step however
  // the world is advanced.
  if (const auto left = countdown_left_s(now_s)) limit = std::min(limit, *left + kClockSlackS);
  return limit;
}

std::string Drm1Telerover::countdown_text() const {
  const auto left = countdown_left_s(now_s_);
  return left ? fixed_text(*left, 1) : std::string("-");
}

std::vector<HudPanel> Drm1Telerover::hud_panels(const WorldServices&) const {
  HudPanel p;
  p.page = "telerover";
  p.title = "Tele-rover";
  p.header = {">1/2: angle  3: launch  4: countdown  5: load"};
  const auto left = countdown_left_s(now_s_);
  p.rows.push_back(
      {field("angle", "launch_angle_deg", angle_deg_, fixed_text(angle_deg_, 0)),
       field("rail", "rocket_loaded", loaded_ ? 1.0 : 0.0, loaded_ ? "loaded" : "empty"),
       field("stowed", "rockets_stowed", static_cast<double>(stowed_), std::to_string(stowed_))});
  p.rows.push_back(
      {field("count s", "countdown_s", left.value_or(0.0), countdown_text()),
       field("fired", "rockets_fired", static_cast<double>(fired_), std::to_string(fired_)),
       field("kWh", "energy_kwh", energy_kwh(), fixed_text(energy_kwh(), 1))});
  std::string status = ">Ready to launch";
  if (left)
    status = ">Countdown " + countdown_text() + " s";
  else if (auto why = launch_refusal())
    status = ">" + *why;
  p.footer = {status};
  return {p};
}

std::vector<ReportExtra> Drm1Telerover::report_extras() const {
  std::vector<ReportExtra> e = WheeledVessel::report_extras();
  const auto left = countdown_left_s(now_s_);
  e.push_back({"launch_angle_deg", angle_deg_});
  e.push_back({"rocket_loaded", loaded_});
  e.push_back({"rockets_stowed", static_cast<double>(stowed_)});
  e.push_back({"rockets_left", static_cast<double>(stowed_ + (loaded_ ? 1 : 0))});
  e.push_back({"rockets_fired", static_cast<double>(fired_)});
  e.push_back({"countdown", left.has_value()});
  e.push_back({"countdown_s", left.value_or(0.0)});
  e.push_back({"last_rocket", last_rocket_});
  return e;
}

// ---- scenario lines ---------------------------------------------------------------------------

bool Drm1Telerover::load_state_line(std::string_view key, std::string_view value,
                                    std::optional<StateLineError>& error) {
  const auto bad = [&](const std::string& expected) {
    error = StateLineError{std::string(key) + ": expected " + expected + ", got '" +
                           std::string(value) + "'"};
    return true;
  };
  const std::vector<std::string_view> w = scenario::words(value);
  if (scenario::key_equals(key, "LAUNCH_ANGLE")) {
    double deg = 0.0;
    if (w.size() != 1 || !parse_real(w[0], deg) || deg < kAngleMinDeg || deg > kAngleMaxDeg)
      return bad("the launch angle in degrees, " + fixed_text(kAngleMinDeg, 0) + " to " +
                 fixed_text(kAngleMaxDeg, 0));
    angle_deg_ = deg;
    return true;
  }
  if (scenario::key_equals(key, "ROCKETS")) {
    // ROCKETS STOWED LOADED FIRED
    int stowed = 0, loaded = 0, fired = 0;
    if (w.size() != 3 || !parse_int(w[0], stowed) || !parse_int(w[1], loaded) ||
        !parse_int(w[2], fired) || stowed < 0 || (loaded != 0 && loaded != 1) || fired < 0 ||
        stowed + loaded > kRocketsCarried)
      return bad("the rockets in the magazine, 1 or 0 on the rail (at most " +
                 std::to_string(kRocketsCarried) + " together) and the number fired");
    stowed_ = stowed;
    loaded_ = loaded == 1;
    fired_ = fired;
    update_rocket_mass();
    return true;
  }
  if (scenario::key_equals(key, "COUNTDOWN")) {
    double left = 0.0;
    if (w.size() != 1 || !parse_real(w[0], left) || left < 0.0 || left > kCountdownS)
      return bad("the seconds left to the launch, 0 to " + fixed_text(kCountdownS, 0));
    pending_countdown_s_ = left;
    countdown_end_s_.reset();
    return true;
  }
  if (scenario::key_equals(key, "RAIL_CLOCK")) {
    // After COUNTDOWN, which it refines: the countdown's zero and the rail's clock, exactly.
    std::optional<double> end;
    double now = 0.0;
    if (auto e = scenario::read_record("RAIL_CLOCK", value,
                                       [&](scenario::StateIo& io) { io.values(end, now); })) {
      error = StateLineError{*e};
    } else if (end) {
      rail_clock_ = std::pair{*end, now};
    }
    return true;
  }
  if (scenario::key_equals(key, "LAST_ROCKET")) {
    if (w.size() != 1 || !scenario::is_valid_vessel_name(w[0]))
      return bad("the name of the rocket fired last");
    last_rocket_ = std::string(w[0]);
    return true;
  }
  return WheeledVessel::load_state_line(key, value, error);
}

std::optional<Vessel::ReferenceError> Drm1Telerover::resolve_references(WorldServices& world) {
  now_s_ = world.mission_time_s();
  if (pending_countdown_s_) {
    countdown_end_s_ = now_s_ + *pending_countdown_s_;
    // The exact zero, unless the clock or the countdown was edited since.
    if (rail_clock_ && rail_clock_->second == now_s_ &&
        std::abs(rail_clock_->first - *countdown_end_s_) < 1e-6)
      countdown_end_s_ = rail_clock_->first;
    pending_countdown_s_.reset();
  }
  rail_clock_.reset();
  return WheeledVessel::resolve_references(world);
}

void Drm1Telerover::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  WheeledVessel::save_state(lines);
  char angle[32];
  std::snprintf(angle, sizeof angle, "%.17g", angle_deg_);
  lines.emplace_back("LAUNCH_ANGLE", angle);
  lines.emplace_back("ROCKETS", std::to_string(stowed_) + " " + (loaded_ ? "1" : "0") + " " +
                                    std::to_string(fired_));
  if (const auto left = countdown_left_s(now_s_)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", *left);
    lines.emplace_back("COUNTDOWN", buf);
  }
  if (!last_rocket_.empty()) lines.emplace_back("LAST_ROCKET", last_rocket_);
  if (countdown_left_s(now_s_)) {
    std::optional<double> end = countdown_end_s_;
    double now = now_s_;
    lines.emplace_back("RAIL_CLOCK",
                       scenario::record_text([&](scenario::StateIo& io) { io.values(end, now); }));
  }
}

// ---- keys -------------------------------------------------------------------------------------

namespace {

Drm1Telerover& rover(Vessel& v) {
  return static_cast<Drm1Telerover&>(v);
}

const std::array<KeyBinding, 5> kTeleroverKeys = {{
    {"1", false, false, "lower the sounding rocket's launch angle by 5 deg (to 30 deg)",
     [](Vessel& v, StepContext&) { return rover(v).change_angle(-Drm1Telerover::kAngleStepDeg); }},
    {"2", false, false, "raise the sounding rocket's launch angle by 5 deg (to 85 deg)",
     [](Vessel& v, StepContext&) { return rover(v).change_angle(Drm1Telerover::kAngleStepDeg); }},
    {"3", false, false, "launch the sounding rocket on the rail",
     [](Vessel& v, StepContext& c) {
       if (const auto left = rover(v).countdown_left_s(c.world.mission_time_s()))
         return KeyResult::refused("a countdown is running (" + fixed_text(*left, 1) +
                                   " s to go): it launches at zero, key 4 cancels it");
       return rover(v).launch(c);
     }},
    {"4", false, false, "20 second launch countdown (again: cancel it)",
     [](Vessel& v, StepContext& c) { return rover(v).countdown(c); }},
    {"5", false, false, "load a new rocket from the magazine onto the rail",
     [](Vessel& v, StepContext& c) { return rover(v).load_rocket(c); }},
}};

}  // namespace

std::span<const KeyBinding> Drm1Telerover::class_keys() const {
  return kTeleroverKeys;
}

}  // namespace drm1
