// The sounding rocket: its motor, its aerodynamics (axial drag by Mach number, the fins' normal
// force and the moment that weathercocks it into the air it flies through), the air sampler,
// keys, HUD page, record and scenario lines.
#include "world/vessels/drm1_sounding_rocket.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

#include "world/gnc/hud.hpp"
#include "world/mars/atmosphere.hpp"
#include "world/mars/terrain.hpp"
#include "world/mars/wind.hpp"
#include "world/physics/effector.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"

namespace drm1 {
namespace {

/// Drag coefficient of a slender finned rocket on its cross-section by Mach number (ours, the
/// usual shape: flat subsonic, a transonic rise, a slow supersonic fall).
constexpr std::array<std::array<double, 2>, 6> kDragByMach = {
    {{0.0, 0.45}, {0.8, 0.45}, {1.05, 0.80}, {1.5, 0.70}, {3.0, 0.50}, {5.0, 0.40}}};

/// The sampler rides the vessel's effector list because that is where the world hands over the
/// wind and the air it flies in (World::effector_context): it reads them where each step begins
/// and pushes nothing.
class AirSamplerEffector final : public Effector {
 public:
  explicit AirSamplerEffector(Drm1SoundingRocket& rocket) : rocket_(rocket) {}
  std::string_view name() const override { return "air_sampler"; }
  bool allows_coast() const override { return true; }
  void prepare(const EffectorContext& ctx) override { rocket_.observe(ctx); }
  void accumulate(const EffectorContext&, const RigidState&, Wrench&) const override {}

 private:
  Drm1SoundingRocket& rocket_;
};

bool is_flag(double v) {
  return v == 0.0 || v == 1.0;
}

bool valid_place(double lon_deg, double lat_deg) {
  return std::abs(lon_deg) <= 360.0 && std::abs(lat_deg) <= 90.0;
}

}  // namespace

void Drm1SoundingRocket::set_class_caps() {
  // Centre of mass at the origin, the grain about it: the balance does not shift as it burns.
  const double k_roll = 0.35 * kDiameterM, k_pitch = kLengthM / std::sqrt(12.0);
  parts().push_back({"rocket", kDryKg, Vec3::Zero(), Vec3(k_roll, k_pitch, k_pitch)});
  tanks().push_back({"grain", kPropellantKg, kPropellantKg, Vec3::Zero()});
  Thruster motor;
  motor.name = "motor";
  motor.group = ThrusterGroup::Main;
  motor.tank = 0;
  motor.position_B = Vec3(-0.5 * kLengthM, 0, 0);
  motor.direction_B = Vec3::UnitX();
  motor.max_thrust_n = kThrustN;
  motor.isp_s = kIspS;
  thrusters().push_back(motor);
  effectors().push_back(std::make_unique<AirSamplerEffector>(*this));
}

double Drm1SoundingRocket::reference_area_m2() {
  return 0.25 * kPi * kDiameterM * kDiameterM;
}

double Drm1SoundingRocket::drag_coefficient(double mach) {
  if (mach <= kDragByMach.front()[0]) return kDragByMach.front()[1];
  for (std::size_t i = 1; i < kDragByMach.size(); ++i)
    if (mach <= kDragByMach[i][0]) {
      const auto& a = kDragByMach[i - 1];
      const auto& b = kDragByMach[i];
      return a[1] + (b[1] - a[1]) * (mach - a[0]) / (b[0] - a[0]);
    }
  return kDragByMach.back()[1];
}

AeroForces Drm1SoundingRocket::aerodynamics(const AeroInput& in) const {
  AeroForces f;
  const double v = in.airspeed_B.norm();
  if (v < 1e-9) return f;
  const double qa = in.dynamic_pressure_pa * reference_area_m2();
  // Axial drag along the body, by the share of the airflow along it.
  f.force_B.x() = -qa * drag_coefficient(in.mach) * in.airspeed_B.x() / v;
  // The fins' normal force, from the air as it meets them at the centre of pressure: the body's
  // turn adds to the angle of attack there, which damps the swing.
  const Vec3 cp_B(-kStaticMarginM, 0, 0);
  Vec3 across = in.airspeed_B + in.w_B.cross(cp_B);
  across.x() = 0.0;
  const Vec3 normal = -qa * kNormalForceSlope * across / v;
  f.force_B += normal;
  f.torque_B = cp_B.cross(normal);
  return f;
}

void Drm1SoundingRocket::fire_from_rail(const mars::MarsFrames& frames, double mjd, const Vec3& r_N,
                                        const Vec3& v_N, double elevation_rad, double heading_rad) {
  const Mat3 R_NP = frames.R_NP(mjd);
  const mars::Geo g = mars::geo_from_fixed(frames.position_N_to_P(r_N, mjd));
  const Mat3 H = mars::R_PH(g.lon_rad, g.lat_rad);  // north, east, up
  const Vec3 ahead = std::cos(heading_rad) * H.col(0) + std::sin(heading_rad) * H.col(1);
  const Vec3 right = -std::sin(heading_rad) * H.col(0) + std::cos(heading_rad) * H.col(1);
  Mat3 m;
  m.col(0) = std::cos(elevation_rad) * ahead + std::sin(elevation_rad) * H.col(2);
  m.col(1) = right;
  m.col(2) = m.col(0).cross(right);
  RigidState s;
  s.r_N = r_N;
  s.v_N = v_N;
  s.q_NB = Quat(R_NP * m).normalized();
  s.w_B = s.q_NB.conjugate() * mars::MarsFrames::spin_N();  // at rest on the turning ground
  set_state(s);
  elevation_rad_ = elevation_rad;
  heading_rad_ = heading_rad;
  launch_geo_ = g;
  epoch_mjd_ = frames.epoch_mjd();
  Telemetry& t = telemetry();
  t.geo = g;
  t.agl_m = g.alt_m - mars::terrain_elevation_m(g.lon_rad, g.lat_rad);
  set_group_level(ThrusterGroup::Main, 1.0);
}

AirSample Drm1SoundingRocket::sample_between(const EffectorContext& ctx, const Fix& now,
                                             double alt_m) const {
  const Fix& was = *fix_;
  const double f = now.alt_m == was.alt_m ? 0.0 : (alt_m - was.alt_m) / (now.alt_m - was.alt_m);
  AirSample s;
  s.t_s = was.t_s + f * (now.t_s - was.t_s);
  s.lon_rad = std::remainder(was.lon_rad + f * std::remainder(now.lon_rad - was.lon_rad, 2.0 * kPi),
                             2.0 * kPi);
  s.lat_rad = was.lat_rad + f * (now.lat_rad - was.lat_rad);
  s.alt_m = alt_m;
  // The same models, read the same way, as the `weather` message and the aerodynamics.
  s.agl_m = alt_m - mars::terrain_elevation_m(s.lon_rad, s.lat_rad);
  const Vec3 w = ctx.wind.wind_H(std::max(0.0, s.agl_m), s.lon_rad, s.lat_rad, s.t_s);
  s.wind_north_mps = w.x();
  s.wind_east_mps = w.y();
  s.wind_up_mps = w.z();
  const mars::AtmosphereSample air = ctx.atmosphere.sample(alt_m, s.lon_rad, s.lat_rad);
  s.density_kgm3 = air.density_kgm3;
  s.pressure_pa = air.pressure_pa;
  s.temperature_k = air.temperature_k;
  s.ascending = ascending_;
  return s;
}

void Drm1SoundingRocket::observe(const EffectorContext& ctx) {
  epoch_mjd_ = ctx.frames.epoch_mjd();
  const mars::Geo g = mars::geo_from_fixed(ctx.frames.position_N_to_P(state().r_N, ctx.mjd));
  const Fix now{ctx.mission_time_s, g.lon_rad, g.lat_rad, g.alt_m};
  if (!fix_) {
    // On the rail: the first sample is the air it leaves, then every multiple of the step.
    fix_ = now;
    if (samples_.empty()) samples_.push_back(sample_between(ctx, now, now.alt_m));
    next_alt_m_ = (std::floor(now.alt_m / kSampleStepM) + 1.0) * kSampleStepM;
    top_alt_m_ = std::max(top_alt_m_, now.alt_m);
    return;
  }
  if (ascending_ && now.alt_m < fix_->alt_m) {
    // Over the top: the samples go on downward from the multiple below.
    ascending_ = false;
    next_alt_m_ = std::floor(fix_->alt_m / kSampleStepM) * kSampleStepM;
  }
  if (ascending_) {
    for (; now.alt_m >= next_alt_m_; next_alt_m_ += kSampleStepM)
      samples_.push_back(sample_between(ctx, now, next_alt_m_));
  } else {
    for (; now.alt_m <= next_alt_m_; next_alt_m_ -= kSampleStepM)
      samples_.push_back(sample_between(ctx, now, next_alt_m_));
  }
  top_alt_m_ = std::max(top_alt_m_, now.alt_m);
  fix_ = now;
}

void Drm1SoundingRocket::post_step(StepContext& ctx) {
  Vessel::post_step(ctx);
  if (!launch_geo_) return;
  if (!burnout_told_ && std::as_const(*this).tanks()[0].mass_kg <= 0.0) {
    // The grain is spent: the motor is off, not commanded on with nothing to burn.
    burnout_told_ = true;
    set_group_level(ThrusterGroup::Main, 0.0);
    ctx.world.emit_event(*this, "burnout");
  }
  if (!apogee_told_ && !ascending_) {
    apogee_told_ = true;
    ctx.world.emit_event(*this, "apogee");
  }
}

double Drm1SoundingRocket::range_m() const {
  if (!launch_geo_) return 0.0;
  const mars::Geo& g = telemetry().geo;
  return mars::surface_distance_m(launch_geo_->lon_rad, launch_geo_->lat_rad, g.lon_rad, g.lat_rad);
}

std::string Drm1SoundingRocket::phase() const {
  if (crashed() || (landed() && launch_geo_)) return "down";
  if (!launch_geo_) return "on_ground";
  if (std::as_const(*this).tanks()[0].mass_kg > 0.0) return "burning";
  return ascending_ ? "coasting" : "descending";
}

std::vector<HudPanel> Drm1SoundingRocket::hud_panels(const WorldServices&) const {
  HudPanel p;
  p.page = "sounding";
  p.title = "Sounding rocket";
  p.header = {">1: weather data " + std::string(weather_on_ ? "on" : "off")};
  const Telemetry& t = telemetry();
  p.rows.push_back({fixed_field("height", "height_m", t.agl_m, 0),
                    fixed_field("climb", "climb_mps", t.v_vertical_mps, 1),
                    fixed_field("mach", "mach", t.mach, 2)});
  p.rows.push_back({fixed_field("apogee km", "apogee_km", top_alt_m_ / 1000.0, 2),
                    fixed_field("range km", "range_km", range_m() / 1000.0, 2),
                    fixed_field("samples", "samples", static_cast<double>(samples_.size()), 0)});
  if (weather_on_ && !samples_.empty()) {
    const AirSample& s = samples_.back();
    p.rows.push_back({fixed_field("at km", "sample_alt_km", s.alt_m / 1000.0, 2),
                      fixed_field("wind E", "wind_east_mps", s.wind_east_mps, 1),
                      fixed_field("wind N", "wind_north_mps", s.wind_north_mps, 1)});
    p.rows.push_back({fixed_field("rho g/m3", "density_gm3", s.density_kgm3 * 1000.0, 3),
                      fixed_field("temp K", "temperature_k", s.temperature_k, 1),
                      fixed_field("press Pa", "pressure_pa", s.pressure_pa, 1)});
  }
  p.footer = {">" + phase()};
  return {p};
}

std::vector<ReportExtra> Drm1SoundingRocket::report_extras() const {
  std::vector<ReportExtra> e = {{"phase", phase()},
                                {"samples", static_cast<double>(samples_.size())},
                                {"apogee_m", launch_geo_ ? top_alt_m_ : telemetry().geo.alt_m},
                                {"height_m", telemetry().agl_m},
                                {"range_km", range_m() / 1000.0},
                                {"launch_angle_deg", elevation_deg()},
                                {"heading_deg", heading_deg()},
                                {"weather", weather_on_}};
  if (!samples_.empty()) {
    const AirSample& s = samples_.back();
    e.push_back({"sample_alt_m", s.alt_m});
    e.push_back({"wind_east_mps", s.wind_east_mps});
    e.push_back({"wind_north_mps", s.wind_north_mps});
    e.push_back({"density_kgm3", s.density_kgm3});
    e.push_back({"temperature_k", s.temperature_k});
  }
  return e;
}

std::vector<RenderPart> Drm1SoundingRocket::render_parts(const WorldServices&) const {
  // Cylinders and cones lie along their z: turned onto the body's x (the rocket's axis).
  const Quat along_x(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  const double body = 0.85 * kLengthM, nose = kLengthM - body;
  const double tail = -0.5 * kLengthM;
  const Vec3 white(0.92, 0.92, 0.9), orange(0.95, 0.45, 0.1);
  return {RenderPart::primitive(RenderPart::Shape::Cylinder, Vec3(kDiameterM, kDiameterM, body),
                                Vec3(tail + 0.5 * body, 0, 0), white, along_x),
          RenderPart::primitive(RenderPart::Shape::Cone, Vec3(kDiameterM, kDiameterM, nose),
                                Vec3(tail + body + 0.5 * nose, 0, 0), orange, along_x),
          RenderPart::primitive(RenderPart::Shape::Box, Vec3(0.25, 3.5 * kDiameterM, 0.005),
                                Vec3(tail + 0.125, 0, 0), orange),
          RenderPart::primitive(RenderPart::Shape::Box, Vec3(0.25, 0.005, 3.5 * kDiameterM),
                                Vec3(tail + 0.125, 0, 0), orange)};
}

// ---- scenario lines ---------------------------------------------------------------------------

bool Drm1SoundingRocket::load_state_line(std::string_view key, std::string_view value,
                                         std::optional<StateLineError>& error) {
  const auto bad = [&](std::string_view expected) {
    error = StateLineError{std::string(key) + ": expected " + std::string(expected) + ", got '" +
                           std::string(value) + "'"};
    return true;
  };
  if (scenario::key_equals(key, "WEATHER")) {
    const auto n = scenario::exact_numbers(value, 1);
    if (!n || !is_flag((*n)[0])) return bad("0 or 1 (the weather data on the HUD)");
    weather_on_ = (*n)[0] == 1.0;
    return true;
  }
  if (scenario::key_equals(key, "LAUNCH")) {
    const auto n = scenario::exact_numbers(value, 4);
    if (!n || !valid_place((*n)[0], (*n)[1]) || (*n)[2] < 0.0 || (*n)[2] > 90.0)
      return bad(
          "the rail's longitude and latitude, the launch angle (0..90) and the heading, in "
          "degrees");
    launch_geo_ = mars::Geo{(*n)[0] * kDegToRad, (*n)[1] * kDegToRad, 0.0};
    elevation_rad_ = (*n)[2] * kDegToRad;
    heading_rad_ = (*n)[3] * kDegToRad;
    return true;
  }
  if (scenario::key_equals(key, "SOUNDING")) {
    const auto n = scenario::exact_numbers(value, 4);
    if (!n || !is_flag((*n)[0]) || !is_flag((*n)[3]))
      return bad(
          "1 (ascending) or 0, the next sample's altitude and the highest altitude (m), 1 (burnt "
          "out) or 0");
    ascending_ = (*n)[0] == 1.0;
    apogee_told_ = !ascending_;
    next_alt_m_ = (*n)[1];
    top_alt_m_ = (*n)[2];
    burnout_told_ = (*n)[3] == 1.0;
    return true;
  }
  if (scenario::key_equals(key, "FIX")) {
    const auto n = scenario::exact_numbers(value, 4);
    if (!n || !valid_place((*n)[1], (*n)[2]))
      return bad("the MJD, longitude, latitude (degrees) and altitude (m) of the last step");
    fix_ = Fix{0.0, (*n)[1] * kDegToRad, (*n)[2] * kDegToRad, (*n)[3]};
    pending_fix_mjd_ = (*n)[0];
    return true;
  }
  if (scenario::key_equals(key, "ROCKET_STATE")) {
    ExactRecord r;
    if (auto e = scenario::read_record("ROCKET_STATE", value,
                                       [&](scenario::StateIo& io) { exchange(io, r); }))
      error = StateLineError{*e};
    else
      pending_exact_ = std::move(r);
    return true;
  }
  if (scenario::key_equals(key, "SAMPLE")) {
    const auto n = scenario::exact_numbers(value, 12);
    if (!n || !valid_place((*n)[1], (*n)[2]) || (*n)[8] < 0.0 || (*n)[9] < 0.0 || (*n)[10] <= 0.0 ||
        !is_flag((*n)[11]))
      return bad(
          "MJD LON LAT ALT_M AGL_M WIND_EAST WIND_NORTH WIND_UP DENSITY PRESSURE TEMPERATURE "
          "ASCENDING(0|1)");
    const auto& v = *n;
    AirSample s{0.0,   v[1] * kDegToRad, v[2] * kDegToRad, v[3], v[4], v[5], v[6], v[7], v[8], v[9],
                v[10], v[11] == 1.0};
    samples_.push_back(s);
    pending_sample_mjd_.push_back(v[0]);
    return true;
  }
  return false;
}

std::optional<Vessel::ReferenceError> Drm1SoundingRocket::resolve_references(WorldServices& world) {
  // The file gives times as dates; the world counts mission seconds from its own epoch.
  epoch_mjd_ = world.frames().epoch_mjd();
  const auto seconds = [&](double mjd) { return (mjd - epoch_mjd_) * 86400.0; };
  const std::size_t first = samples_.size() - pending_sample_mjd_.size();
  for (std::size_t i = 0; i < pending_sample_mjd_.size(); ++i)
    samples_[first + i].t_s = seconds(pending_sample_mjd_[i]);
  pending_sample_mjd_.clear();
  if (pending_fix_mjd_ && fix_) fix_->t_s = seconds(*pending_fix_mjd_);
  pending_fix_mjd_.reset();
  // The exact record replaces what the degrees and dates gave, unless they were edited since.
  if (pending_exact_) {
    const ExactRecord& x = *pending_exact_;
    const auto near = [](double a, double b) { return std::abs(a - b) < 1e-6; };
    const auto same_place = [&](const Fix& a, double lon, double lat) {
      return near(a.lon_rad, lon) && near(a.lat_rad, lat);
    };
    bool agrees = x.launch.has_value() == launch_geo_.has_value() &&
                  x.fix.has_value() == fix_.has_value() && x.samples.size() == samples_.size() &&
                  near(x.elevation_rad, elevation_rad_) && near(x.heading_rad, heading_rad_);
    if (agrees && x.launch)
      agrees = near(x.launch->lon_rad, launch_geo_->lon_rad) &&
               near(x.launch->lat_rad, launch_geo_->lat_rad);
    if (agrees && x.fix)
      agrees = near(x.fix->t_s, fix_->t_s) && same_place(*x.fix, fix_->lon_rad, fix_->lat_rad);
    for (std::size_t i = 0; agrees && i < samples_.size(); ++i)
      agrees = near(x.samples[i].t_s, samples_[i].t_s) &&
               same_place(x.samples[i], samples_[i].lon_rad, samples_[i].lat_rad);
    if (agrees) {
      launch_geo_ = x.launch;
      elevation_rad_ = x.elevation_rad;
      heading_rad_ = x.heading_rad;
      apogee_told_ = x.apogee_told;
      if (x.fix) fix_ = x.fix;
      for (std::size_t i = 0; i < samples_.size(); ++i) {
        samples_[i].t_s = x.samples[i].t_s;
        samples_[i].lon_rad = x.samples[i].lon_rad;
        samples_[i].lat_rad = x.samples[i].lat_rad;
      }
    }
    pending_exact_.reset();
  }
  return std::nullopt;
}

void Drm1SoundingRocket::exchange(scenario::StateIo& io, ExactRecord& r) {
  bool launched = r.launch.has_value();
  io.value(launched);
  if (launched) {
    if (!r.launch) r.launch.emplace();
    io.values(r.launch->lon_rad, r.launch->lat_rad, r.launch->alt_m);
  }
  io.values(r.elevation_rad, r.heading_rad, r.apogee_told);
  bool fixed = r.fix.has_value();
  io.value(fixed);
  if (fixed) {
    if (!r.fix) r.fix.emplace();
    io.values(r.fix->t_s, r.fix->lon_rad, r.fix->lat_rad, r.fix->alt_m);
  }
  std::int64_t n = static_cast<std::int64_t>(r.samples.size());
  io.value(n);
  if (io.reading())
    r.samples.resize(static_cast<std::size_t>(std::clamp<std::int64_t>(n, 0, 100000)));
  for (Fix& f : r.samples) io.values(f.t_s, f.lon_rad, f.lat_rad);
}

void Drm1SoundingRocket::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  const auto join = [](std::initializer_list<double> values) {
    std::string out;
    for (double v : values) out += (out.empty() ? "" : " ") + scenario::number_text(v);
    return out;
  };
  const auto mjd = [&](double t_s) { return epoch_mjd_ + t_s / 86400.0; };
  lines.emplace_back("WEATHER", weather_on_ ? "1" : "0");
  if (!launch_geo_) return;
  lines.emplace_back("LAUNCH",
                     join({launch_geo_->lon_rad / kDegToRad, launch_geo_->lat_rad / kDegToRad,
                           elevation_deg(), heading_deg()}));
  lines.emplace_back("SOUNDING", join({ascending_ ? 1.0 : 0.0, next_alt_m_, top_alt_m_,
                                       burnout_told_ ? 1.0 : 0.0}));
  if (fix_)
    lines.emplace_back("FIX", join({mjd(fix_->t_s), fix_->lon_rad / kDegToRad,
                                    fix_->lat_rad / kDegToRad, fix_->alt_m}));
  for (const AirSample& s : samples_)
    lines.emplace_back(
        "SAMPLE", join({mjd(s.t_s), s.lon_rad / kDegToRad, s.lat_rad / kDegToRad, s.alt_m, s.agl_m,
                        s.wind_east_mps, s.wind_north_mps, s.wind_up_mps, s.density_kgm3,
                        s.pressure_pa, s.temperature_k, s.ascending ? 1.0 : 0.0}));
  ExactRecord x{launch_geo_, elevation_rad_, heading_rad_, apogee_told_, fix_, {}};
  for (const AirSample& s : samples_) x.samples.push_back({s.t_s, s.lon_rad, s.lat_rad, 0.0});
  lines.emplace_back("ROCKET_STATE",
                     scenario::record_text([&](scenario::StateIo& io) { exchange(io, x); }));
}

// ---- keys -------------------------------------------------------------------------------------

namespace {

const std::array<KeyBinding, 1> kRocketKeys = {{
    {"1", false, false, "show or hide the weather data on the HUD",
     [](Vessel& v, StepContext&) {
       auto& r = static_cast<Drm1SoundingRocket&>(v);
       r.toggle_weather();
       return KeyResult::ok(r.weather_on() ? "weather data on" : "weather data off");
     }},
}};

}  // namespace

std::span<const KeyBinding> Drm1SoundingRocket::class_keys() const {
  return kRocketKeys;
}

}  // namespace drm1
