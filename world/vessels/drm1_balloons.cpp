// The balloons: envelope drag, launch and landing, the solar envelope's heat balance, the
// hydrogen envelope's volume, keys, HUD page, record and scenario lines.
#include "world/vessels/drm1_balloons.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "world/mars/mars_time.hpp"
#include "world/physics/buoyancy.hpp"
#include "world/physics/gravity.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"

namespace drm1 {
namespace {

constexpr double kStefanBoltzmann = 5.670374e-8;  // W/(m^2 K^4)
/// A sphere's drag at the envelope's Reynolds numbers (1e4..1e5, below the drag crisis).
constexpr double kSphereDragCoefficient = 0.5;
/// Damping of the envelope's swing and spin by the air around it [1/s].
constexpr double kRotationDampingPerS = 0.5;
/// The gondola hangs this far below the envelope's base [m].
constexpr double kRiggingM = 6.0;

bool parse_flag(std::string_view value, bool& out) {
  if (value == "0" || value == "1") {
    out = value == "1";
    return true;
  }
  return false;
}

std::string degrees_text(double v) {
  return fixed_text(v, 9);
}

double solar_radius_m() {
  return std::cbrt(3.0 * Drm1SolarBalloon::kVolumeM3 / (4.0 * kPi));
}

}  // namespace

// ---- shared ---------------------------------------------------------------------------------

void Drm1Balloon::add_buoyancy(const Vec3& centre_B) {
  auto e = std::make_unique<BuoyancyEffector>(
      [this](const mars::AtmosphereSample& a) { return displaced_volume_m3(a); }, centre_B);
  buoyancy_ = e.get();
  effectors().push_back(std::move(e));
}

double Drm1Balloon::structure_kg() const {
  double kg = 0.0;
  for (const MassPart& p : parts())
    if (p.present && p.name != "gas") kg += p.mass_kg;
  return kg;
}

double Drm1Balloon::lift_n() const {
  return (air_.density_kgm3 * displaced_volume_m3(air_) - gas_kg()) * gravity_mps2_;
}

double Drm1Balloon::weight_n() const {
  return structure_kg() * gravity_mps2_;
}

Vec3 Drm1Balloon::wind_felt_H() const {
  if (landed() || !buoyancy_) return Vec3::Zero();
  return buoyancy_->wind_H();
}

double Drm1Balloon::drift_m() const {
  if (!launch_geo_) return 0.0;
  const mars::Geo& g = telemetry().geo;
  return mars::surface_distance_m(launch_geo_->lon_rad, launch_geo_->lat_rad, g.lon_rad, g.lat_rad);
}

void Drm1Balloon::pre_step(StepContext& ctx) {
  Vessel::pre_step(ctx);
  const Telemetry& t = telemetry();
  air_ = ctx.world.atmosphere().sample(t.geo.alt_m, t.geo.lon_rad, t.geo.lat_rad);
  gravity_mps2_ = gravity_accel(state().r_N).norm();
  const double mjd = ctx.world.mjd();
  const double lon_deg = t.geo.lon_rad / kDegToRad, lat_deg = t.geo.lat_rad / kDegToRad;
  local_time_h_ = mars::local_true_solar_time_h(mjd, lon_deg);
  sun_elevation_deg_ = mars::sun_elevation_deg(mjd, lon_deg, lat_deg);
  step_envelope(ctx);
}

KeyResult Drm1Balloon::launch(StepContext& ctx) {
  if (crashed()) return KeyResult::refused(name() + " has crashed");
  if (!landed()) return KeyResult::refused(name() + " is flying already");
  // The air where it stands now (a key may come before the first step).
  const Telemetry& t = telemetry();
  air_ = ctx.world.atmosphere().sample(t.geo.alt_m, t.geo.lon_rad, t.geo.lat_rad);
  gravity_mps2_ = gravity_accel(state().r_N).norm();
  const double lift = lift_n(), weight = weight_n();
  if (lift <= weight) {
    std::string why = "buoyancy " + fixed_text(lift, 0) + " N is below the weight " +
                      fixed_text(weight, 0) + " N";
    why += refusal_detail();
    return KeyResult::refused(why);
  }
  lift_off();
  launched_ = true;
  launch_geo_ = t.geo;
  ctx.world.emit_event(*this, "launched");
  return KeyResult::ok("launched: " + fixed_text(lift - weight, 1) + " N of free lift");
}

AeroForces Drm1Balloon::aerodynamics(const AeroInput& in) const {
  // The envelope is a sphere to the air from every side; the gondola's drag is lost beside it.
  AeroForces f;
  const double area = kPi * radius_m_ * radius_m_;
  const double v = in.airspeed_B.norm();
  f.force_B = -0.5 * in.density_kgm3 * kSphereDragCoefficient * area * v * in.airspeed_B;
  f.torque_B = -kRotationDampingPerS * (in.inertia_B * in.w_B);
  return f;
}

std::vector<HudPanel> Drm1Balloon::hud_panels(const WorldServices&) const {
  if (!hud_on_) return {};
  HudPanel p;
  p.page = "balloon";
  p.title = std::string(hud_title());
  p.header = {">1: HUD  2: launch" + std::string(class_keys().size() > 2 ? "  3: vent" : "")};
  const Vec3 w = wind_felt_H();
  const Telemetry& t = telemetry();
  p.rows.push_back({fixed_field("wind E", "wind_east_mps", w.y(), 1),
                    fixed_field("wind N", "wind_north_mps", w.x(), 1),
                    fixed_field("wind up", "wind_up_mps", w.z(), 1)});
  p.rows.push_back({fixed_field("height", "height_m", t.agl_m, 0),
                    fixed_field("climb", "climb_mps", t.v_vertical_mps, 2),
                    fixed_field("drift km", "drift_km", drift_m() / 1000.0, 2)});
  p.rows.push_back({fixed_field("lift N", "lift_n", lift_n(), 1),
                    fixed_field("weight N", "weight_n", weight_n(), 1),
                    fixed_field("time", "local_time_h", local_time_h_, 2)});
  add_hud_rows(p.rows);
  p.footer = {landed() ? (launched_ ? ">Landed" : ">On the ground") : ">Flying"};
  return {p};
}

std::vector<ReportExtra> Drm1Balloon::report_extras() const {
  const Vec3 w = wind_felt_H();
  const Telemetry& t = telemetry();
  const Vec3 air_H = t.v_surface_H - w;
  std::vector<ReportExtra> e = {{"height_m", t.agl_m},
                                {"climb_mps", t.v_vertical_mps},
                                {"wind_east_mps", w.y()},
                                {"wind_north_mps", w.x()},
                                {"wind_up_mps", w.z()},
                                {"airspeed_mps", landed() ? 0.0 : air_H.norm()},
                                {"lift_n", lift_n()},
                                {"weight_n", weight_n()},
                                {"free_lift_n", lift_n() - weight_n()},
                                {"buoyant", buoyant()},
                                {"launched", launched_},
                                {"flying", !landed() && !crashed()},
                                {"local_time_h", local_time_h_},
                                {"sun_elevation_deg", sun_elevation_deg_},
                                {"drift_km", drift_m() / 1000.0},
                                {"air_temp_k", air_.temperature_k},
                                {"hud", hud_on_}};
  add_extras(e);
  return e;
}

bool Drm1Balloon::load_state_line(std::string_view key, std::string_view value,
                                  std::optional<StateLineError>& error) {
  if (scenario::key_equals(key, "HUD")) {
    if (!parse_flag(value, hud_on_))
      error = StateLineError{"HUD: expected 0 or 1, got '" + std::string(value) + "'"};
    return true;
  }
  if (scenario::key_equals(key, "BALLOON_STATE")) {
    // After LAUNCHED, which it refines: the air and sun it last read, its launch point exactly.
    std::optional<mars::Geo> launch = launch_geo_;
    if (auto e = scenario::read_record("BALLOON_STATE", value, [&](scenario::StateIo& io) {
          io.values(air_.temperature_k, air_.pressure_pa, air_.density_kgm3,
                    air_.speed_of_sound_mps, gravity_mps2_, local_time_h_, sun_elevation_deg_);
          bool has = launch.has_value();
          io.value(has);
          if (!has) return launch.reset();
          if (!launch) launch.emplace();
          io.values(launch->lon_rad, launch->lat_rad, launch->alt_m);
        }))
      error = StateLineError{*e};
    else if (launched_ && launch)
      launch_geo_ = launch;
    return true;
  }
  if (scenario::key_equals(key, "LAUNCHED")) {
    // LAUNCHED 1 LON LAT: launched from LON LAT (degrees); LAUNCHED 0: never launched.
    std::istringstream in{std::string(value)};
    int flag = -1;
    double lon = 0.0, lat = 0.0;
    in >> flag;
    const bool with_place = static_cast<bool>(in >> lon >> lat);
    if (flag == 0) {
      launched_ = false;
      launch_geo_.reset();
    } else if (flag == 1 && with_place && std::abs(lat) <= 90.0) {
      launched_ = true;
      launch_geo_ = mars::Geo{lon * kDegToRad, lat * kDegToRad, 0.0};
    } else {
      error = StateLineError{
          "LAUNCHED: expected 0, or 1 and the launch's longitude and latitude "
          "in degrees, got '" +
          std::string(value) + "'"};
    }
    return true;
  }
  return false;
}

void Drm1Balloon::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  lines.emplace_back("HUD", hud_on_ ? "1" : "0");
  if (launched_ && launch_geo_)
    lines.emplace_back("LAUNCHED", "1 " + degrees_text(launch_geo_->lon_rad / kDegToRad) + " " +
                                       degrees_text(launch_geo_->lat_rad / kDegToRad));
  else
    lines.emplace_back("LAUNCHED", "0");
  auto air = air_;
  double g = gravity_mps2_, hour = local_time_h_, sun = sun_elevation_deg_;
  auto launch = launch_geo_;
  lines.emplace_back("BALLOON_STATE", scenario::record_text([&](scenario::StateIo& io) {
                       io.values(air.temperature_k, air.pressure_pa, air.density_kgm3,
                                 air.speed_of_sound_mps, g, hour, sun);
                       bool has = launch.has_value();
                       io.value(has);
                       if (has) io.values(launch->lon_rad, launch->lat_rad, launch->alt_m);
                     }));
}

// ---- solar ----------------------------------------------------------------------------------

void Drm1SolarBalloon::set_class_caps() {
  radius_m_ = solar_radius_m();
  const Vec3 centre(0, 0, -(radius_m_ + kRiggingM));  // body z is down
  const double shell = std::sqrt(2.0 / 3.0) * radius_m_, ball = std::sqrt(0.4) * radius_m_;
  parts().push_back({"gondola", kGondolaKg, Vec3::Zero(), Vec3(0.4, 0.4, 0.4)});
  parts().push_back({"envelope", kEnvelopeKg, centre, Vec3(shell, shell, shell)});
  // The air inside moves with the envelope: it weighs and it has inertia.
  parts().push_back({"gas", air_.density_kgm3 * kVolumeM3, centre, Vec3(ball, ball, ball)});
  add_buoyancy(centre);
}

double Drm1SolarBalloon::displaced_volume_m3(const mars::AtmosphereSample&) const {
  return kVolumeM3;
}

double Drm1SolarBalloon::gas_kg() const {
  // Open at its base, the envelope holds the air at the ambient pressure and its own temperature.
  const double inside = inside_k_ > 0.0 ? inside_k_ : air_.temperature_k;
  return air_.density_kgm3 * kVolumeM3 * air_.temperature_k / inside;
}

double Drm1SolarBalloon::absorbed_sunlight_w(double elevation_deg, double flux_wm2, double agl_m) {
  const double mu = std::sin(elevation_deg * kDegToRad);
  if (mu <= 0.0) return 0.0;
  // Dust thins with height; the slant path through it grows as the sun sinks.
  const double tau = kDustOpticalDepth * std::exp(-std::max(0.0, agl_m) / kDustScaleHeightM);
  const double path = std::min(1.0 / mu, 20.0);
  const double transmitted = std::exp(-tau * path);
  const double direct = flux_wm2 * transmitted;                      // normal to the beam
  const double diffuse = 0.5 * flux_wm2 * mu * (1.0 - transmitted);  // on the level, from the sky
  const double global = direct * mu + diffuse;                       // on the level
  // A sphere intercepts a beam over pi r^2 and an isotropic half-sky of irradiance E over
  // 2 E pi r^2: the sky above and the sunlit ground below.
  const double r = solar_radius_m();
  return kSolarAbsorptance * kPi * r * r * (direct + 2.0 * diffuse + 2.0 * kGroundAlbedo * global);
}

double Drm1SolarBalloon::infrared_surroundings_k(double elevation_deg, double air_k) {
  // The ground below fills half the envelope's view, the sky the other half.
  const double mu = std::max(0.0, std::sin(elevation_deg * kDegToRad));
  const double ground = air_k + kGroundNightExcessK + kGroundDayRiseK * mu;
  const double sky = kSkyToAirRatio * air_k;
  return std::pow(0.5 * (std::pow(ground, 4) + std::pow(sky, 4)), 0.25);
}

std::pair<double, double> Drm1SolarBalloon::equilibrium(double absorbed_w,
                                                        const mars::AtmosphereSample& air,
                                                        double surroundings_k, bool vent_open,
                                                        double g_mps2) {
  const double r = solar_radius_m();
  const double area = 4.0 * kPi * r * r;
  const double ta = air.temperature_k;
  // Hot gas leaving the vent (replaced by cold air at the base) carries c_p (T - Ta) per kg; the
  // flow is driven by the buoyant pressure at the crown, (rho_a - rho_in) g (2 r).
  const auto vent_w_per_k = [&](double t) {
    if (!vent_open) return 0.0;
    const double rho_in = air.density_kgm3 * ta / t;
    const double dp = std::max(0.0, air.density_kgm3 - rho_in) * g_mps2 * 2.0 * r;
    const double flow = kVentDischarge * kVentAreaM2 * std::sqrt(2.0 * dp * rho_in);
    return flow * kGasCpJkgK;
  };
  const auto loss_w = [&](double t) {
    return area * (kInfraredEmittance * kStefanBoltzmann *
                       (std::pow(t, 4) - std::pow(surroundings_k, 4)) +
                   kConvectionWm2K * (t - ta)) +
           vent_w_per_k(t) * (t - ta);
  };
  // The loss grows with the temperature: bisect between the colder of air and surroundings
  // (no sun) and a temperature where the loss exceeds the sunlight.
  double lo = std::min(ta, surroundings_k), hi = std::max(ta, surroundings_k) + 50.0;
  while (loss_w(hi) < absorbed_w && hi < ta + 2000.0) hi += 50.0;
  for (int i = 0; i < 48; ++i) {
    const double mid = 0.5 * (lo + hi);
    (loss_w(mid) < absorbed_w ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  const double conductance =
      area * (4.0 * kInfraredEmittance * kStefanBoltzmann * t * t * t + kConvectionWm2K) +
      vent_w_per_k(t);
  return {t, conductance};
}

void Drm1SolarBalloon::step_envelope(StepContext& ctx) {
  const double h = ctx.dt_s;
  const Telemetry& t = telemetry();
  if (inside_k_ <= 0.0) inside_k_ = air_.temperature_k;
  // Rising, the gas inside expands and cools at the dry adiabatic rate g / c_p.
  if (!landed() && !crashed()) inside_k_ -= gravity_mps2_ / kGasCpJkgK * t.v_vertical_mps * h;
  absorbed_w_ =
      absorbed_sunlight_w(sun_elevation_deg_, mars::solar_flux_wm2(ctx.world.mjd()), t.agl_m);
  surroundings_k_ = infrared_surroundings_k(sun_elevation_deg_, air_.temperature_k);
  const auto [t_eq, conductance] =
      equilibrium(absorbed_w_, air_, surroundings_k_, vent_open_, gravity_mps2_);
  // First order toward the balance: the film's and the gas's heat capacity over the losses.
  const double capacity = gas_kg() * kGasCpJkgK + kEnvelopeKg * kFilmCpJkgK;
  time_constant_s_ = capacity / conductance;
  inside_k_ = t_eq + (inside_k_ - t_eq) * std::exp(-h / time_constant_s_);
  parts()[2].mass_kg = gas_kg();
}

KeyResult Drm1SolarBalloon::toggle_vent(StepContext& ctx) {
  vent_open_ = !vent_open_;
  ctx.world.emit_event(*this, vent_open_ ? "vent_opened" : "vent_closed");
  return KeyResult::ok(vent_open_ ? "vent open" : "vent closed");
}

std::string Drm1SolarBalloon::refusal_detail() const {
  return " (inside " + fixed_text(inside_k_ > 0.0 ? inside_k_ : air_.temperature_k, 0) +
         " K, air " + fixed_text(air_.temperature_k, 0) + " K): the sun is too low";
}

void Drm1SolarBalloon::add_hud_rows(std::vector<std::vector<HudField>>& rows) const {
  rows.push_back({fixed_field("inside K", "inside_temp_k", inside_k_, 1),
                  fixed_field("air K", "air_temp_k", air_.temperature_k, 1),
                  {"vent", "vent_open", vent_open_ ? 1.0 : 0.0, vent_open_ ? "open" : "shut"}});
}

void Drm1SolarBalloon::add_extras(std::vector<ReportExtra>& extras) const {
  extras.push_back({"inside_temp_k", inside_k_ > 0.0 ? inside_k_ : air_.temperature_k});
  extras.push_back({"vent_open", vent_open_});
  extras.push_back({"sunlight_kw", absorbed_w_ / 1000.0});
  extras.push_back({"surroundings_k", surroundings_k_});
  extras.push_back({"gas_kg", gas_kg()});
}

bool Drm1SolarBalloon::load_state_line(std::string_view key, std::string_view value,
                                       std::optional<StateLineError>& error) {
  if (scenario::key_equals(key, "VENT")) {
    if (!parse_flag(value, vent_open_))
      error =
          StateLineError{"VENT: expected 0 (shut) or 1 (open), got '" + std::string(value) + "'"};
    return true;
  }
  if (scenario::key_equals(key, "ENVELOPE")) {
    // After INSIDE_T, which it refines: the heat balance as it stood.
    if (auto e = scenario::read_record("ENVELOPE", value, [&](scenario::StateIo& io) {
          io.values(inside_k_, absorbed_w_, surroundings_k_, time_constant_s_);
        }))
      error = StateLineError{*e};
    return true;
  }
  if (scenario::key_equals(key, "INSIDE_T")) {
    std::istringstream in{std::string(value)};
    double k = 0.0;
    if (!(in >> k) || !std::isfinite(k) || k < 100.0 || k > 500.0)
      error = StateLineError{
          "INSIDE_T: expected the envelope's inside temperature in K, 100 to "
          "500, got '" +
          std::string(value) + "'"};
    else
      inside_k_ = k;
    return true;
  }
  return Drm1Balloon::load_state_line(key, value, error);
}

void Drm1SolarBalloon::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  Drm1Balloon::save_state(lines);
  lines.emplace_back("VENT", vent_open_ ? "1" : "0");
  if (inside_k_ > 0.0) lines.emplace_back("INSIDE_T", fixed_text(inside_k_, 9));
  double inside = inside_k_, sun = absorbed_w_, around = surroundings_k_, tau = time_constant_s_;
  lines.emplace_back("ENVELOPE", scenario::record_text([&](scenario::StateIo& io) {
                       io.values(inside, sun, around, tau);
                     }));
}

// ---- hydrogen -------------------------------------------------------------------------------

void Drm1GasBalloon::set_class_caps() {
  radius_m_ = 0.5 * kDiameterM;
  const Vec3 centre(0, 0, -(radius_m_ + kRiggingM));
  const double shell = std::sqrt(2.0 / 3.0) * radius_m_, ball = std::sqrt(0.4) * radius_m_;
  parts().push_back({"gondola", kGondolaKg, Vec3::Zero(), Vec3(0.3, 0.3, 0.3)});
  parts().push_back({"envelope", kEnvelopeKg, centre, Vec3(shell, shell, shell)});
  parts().push_back({"gas", kHydrogenKg, centre, Vec3(ball, ball, ball)});
  add_buoyancy(centre);
}

double Drm1GasBalloon::volume_max_m3() const {
  return kPi / 6.0 * kDiameterM * kDiameterM * kDiameterM;
}

double Drm1GasBalloon::displaced_volume_m3(const mars::AtmosphereSample& air) const {
  // The gas at the air's temperature and, while the envelope is slack, its pressure.
  const double free = kHydrogenKg * kHydrogenGasConstant * air.temperature_k / air.pressure_pa;
  return std::min(volume_max_m3(), free);
}

double Drm1GasBalloon::superpressure_pa() const {
  return kHydrogenKg * kHydrogenGasConstant * air_.temperature_k / volume_max_m3() -
         air_.pressure_pa;
}

void Drm1GasBalloon::add_hud_rows(std::vector<std::vector<HudField>>& rows) const {
  rows.push_back({fixed_field("volume m3", "volume_m3", displaced_volume_m3(air_), 0),
                  fixed_field("superp Pa", "superpressure_pa", superpressure_pa(), 1),
                  fixed_field("air K", "air_temp_k", air_.temperature_k, 1)});
}

void Drm1GasBalloon::add_extras(std::vector<ReportExtra>& extras) const {
  extras.push_back({"volume_m3", displaced_volume_m3(air_)});
  extras.push_back({"superpressure_pa", superpressure_pa()});
  extras.push_back({"gas_kg", gas_kg()});
}

// ---- keys -----------------------------------------------------------------------------------

namespace {

Drm1Balloon& balloon(Vessel& v) {
  return static_cast<Drm1Balloon&>(v);
}
KeyResult hud_key(Vessel& v, StepContext&) {
  balloon(v).toggle_hud();
  return KeyResult::ok(balloon(v).hud_on() ? "HUD on" : "HUD off");
}
KeyResult launch_key(Vessel& v, StepContext& c) {
  return balloon(v).launch(c);
}

const std::array<KeyBinding, 3> kSolarKeys = {{
    {"1", false, false, "show or hide the wind and flight data on the HUD", &hud_key},
    {"2", false, false, "launch (refused while buoyancy is below weight)", &launch_key},
    {"3", false, false, "open or close the vent at the crown (a descent)",
     [](Vessel& v, StepContext& c) { return static_cast<Drm1SolarBalloon&>(v).toggle_vent(c); }},
}};
const std::array<KeyBinding, 2> kGasKeys = {{
    {"1", false, false, "show or hide the wind and flight data on the HUD", &hud_key},
    {"2", false, false, "launch (refused while buoyancy is below weight)", &launch_key},
}};

}  // namespace

std::span<const KeyBinding> Drm1SolarBalloon::class_keys() const {
  return kSolarKeys;
}
std::span<const KeyBinding> Drm1GasBalloon::class_keys() const {
  return kGasKeys;
}

}  // namespace drm1
