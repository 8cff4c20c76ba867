// The DRM1 lander's entry, descent and landing hardware: centre-of-mass trim, bank through the
// RCS, the back-flip, the four parachutes, the jettison sequence, legs, and touchdown.
#include <algorithm>
#include <bit>
#include <cmath>

#include "world/gnc/edl_autopilot.hpp"
#include "world/gnc/nav_modes.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/sites.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/biconic_aero.hpp"
#include "world/vessels/drm1_edl_figures.hpp"
#include "world/vessels/drm1_lander.hpp"
#include "world/vessels/jettisoned_part.hpp"

namespace drm1 {
namespace {

// Trim: the manual's HUD pairs CoM -0.2 m with 40 deg, -0.3 with 37 and -0.4 with 34.
constexpr double kTrimAtNominalRad = 40.0 * kDegToRad;
constexpr double kNominalComM = -0.2;
constexpr double kTrimPerMetre = 30.0 * kDegToRad;
constexpr double kComLimitM = 0.5;
// Pitch and yaw stiffness of the trimmed shell: moment coefficient per sin(angle error), about
// the shell's length. Its restoring moment overpowers the RCS below ~50 km, as the manual says.
constexpr double kMomentCoefficient = 0.15;
constexpr double kShellLengthM = 10.0;
constexpr double kDampingRatio = 0.7;
constexpr double kBankRateMaxRadS = 10.0 * kDegToRad;
constexpr double kSeparationSpeedMps = 2.0;

// Lander axes in the composite's: engines and legs toward the backplate (-x), so once flipped
// and released the lander already hangs engines down.
Mat3 R_composite_lander() {
  Mat3 m;
  m.col(0) = Vec3(0, 0, 1);   // lander x
  m.col(1) = Vec3(0, 1, 0);   // lander y
  m.col(2) = Vec3(-1, 0, 0);  // lander z (down, along the engines' exhaust)
  return m;
}

Vec3 air_velocity_N(const RigidState& s) {
  return mars::velocity_over_ground_N(s.r_N, s.v_N);
}

}  // namespace

std::string_view to_string(ArrowFunction f) {
  switch (f) {
    case ArrowFunction::Camera:
      return "camera";
    case ArrowFunction::CentreOfMass:
      return "centre of mass";
    case ArrowFunction::ChuteAltitude:
      return "chute altitude";
    case ArrowFunction::DescentRate:
      return "descent rate";
    case ArrowFunction::TargetBase:
      return "landing target (base)";
    case ArrowFunction::TargetVessel:
      return "landing target (vessel)";
  }
  return "camera";
}

Drm1Lander::Drm1Lander(std::string name)
    : Vessel(std::move(name)), autopilot_(std::make_unique<EdlAutopilot>(*this)) {}
Drm1Lander::~Drm1Lander() = default;

double Drm1Lander::trim_aoa_for_com(double com) {
  return kTrimAtNominalRad + kTrimPerMetre * (com - kNominalComM);
}
double Drm1Lander::com_for_trim_aoa(double aoa) {
  return std::clamp(kNominalComM + (aoa - kTrimAtNominalRad) / kTrimPerMetre, -kComLimitM,
                    kComLimitM);
}
double Drm1Lander::trim_aoa_rad() const {
  return trim_aoa_for_com(com_offset_m_);
}
void Drm1Lander::set_com_offset(double m) {
  com_offset_m_ = std::clamp(m, -kComLimitM, kComLimitM);
}

bool Drm1Lander::backplate_attached() const {
  for (const auto& p : parts())
    if (p.name == "backplate") return p.present;
  return false;
}

double Drm1Lander::angle_of_attack_rad() const {
  const Vec3 v_B = state_.q_NB.conjugate() * air_velocity_N(state_);
  return std::atan2(v_B.z(), v_B.x());
}

double Drm1Lander::bank_angle_rad() const {
  const Vec3 v = air_velocity_N(state_);
  if (v.norm() < 1.0) return 0.0;
  const Vec3 v_hat = v.normalized();
  const Vec3 up = state_.r_N.normalized();
  Vec3 up_perp = up - up.dot(v_hat) * v_hat;
  if (up_perp.norm() < 1e-9) return 0.0;
  up_perp.normalize();
  const Vec3 right = v_hat.cross(up_perp);
  // The lift direction is the body's y axis crossed with the flow (biconic_aero.cpp).
  const Vec3 lift = (state_.q_NB * Vec3::UnitY()).cross(v_hat);
  return std::atan2(lift.dot(right), lift.dot(up_perp));
}

AeroForces Drm1Lander::aerodynamics(const AeroInput& in) const {
  AeroForces f;
  const double speed = in.airspeed_B.norm();
  if (speed < 1e-6 || in.dynamic_pressure_pa <= 0.0) return f;
  const Vec3 v_hat = in.airspeed_B / speed;
  if (aeroshell() == AeroshellState::Released) {
    f.force_B = -in.dynamic_pressure_pa * dispersion_.drag_scale * edl::kLanderDragAreaM2 * v_hat;
    return f;
  }
  // Lift and drag blend from the trimmed biconic to the blunt, flipped shell over the flip.
  const double flip = flipped_                 ? 1.0
                      : flip_started_s_ >= 0.0 ? edl::backflip_progress(now_s_ - flip_started_s_)
                                               : 0.0;
  // Outside the flip one of the two shapes carries no weight: it is not worked out.
  const auto shape_force = [&](bool blunt) {
    return biconic_forces(in, blunt, dispersion_.lift_scale, dispersion_.drag_scale).force_B;
  };
  if (flip <= 0.0)
    f.force_B = shape_force(false);
  else if (flip >= 1.0)
    f.force_B = shape_force(true);
  else
    f.force_B = (1.0 - flip) * shape_force(false) + flip * shape_force(true);
  if (chutes_deployed() && chute_wind_) {
    f.force_B -= in.dynamic_pressure_pa * dispersion_.chute_drag_scale *
                 edl::chute_drag_area_m2(now_s_ - chute_deployed_s_) * v_hat;
  } else if (chutes_deployed()) {
    // The wind option off: the canopies pull as in still air, against the velocity over the
    // ground.
    const Vec3& v_g = in.ground_velocity_B;
    const double q_g = 0.5 * in.density_kgm3 * v_g.squaredNorm();
    if (q_g > 0.0)
      f.force_B -= q_g * dispersion_.chute_drag_scale *
                   edl::chute_drag_area_m2(now_s_ - chute_deployed_s_) * v_g.normalized();
  }

  // Restoring moments toward the trim: the CoM shift sets the angle; during the flip the
  // shift mechanism walks the trim point round to 180 deg (backplate forward).
  // The moments go with sin(alpha - trim) and sin(beta), beta = asin(y): both straight from
  // the components, without the angles.
  const AngleOfAttack aoa = angle_of_attack(v_hat);
  const double sin_beta = std::clamp(v_hat.y(), -1.0, 1.0);
  const double trim = flipped_ ? kPi : edl::backflip_trim_rad(trim_aoa_rad(), flip);
  // The trim moves only with the CoM and the flip; the moments are asked for five times a step.
  const auto [cos_trim, sin_trim] = trim_cos_sin_.get(std::bit_cast<std::uint64_t>(trim), [&] {
    return std::pair{std::cos(trim), std::sin(trim)};
  });
  const double sin_off_trim = aoa.sin_alpha * cos_trim - aoa.cos_alpha * sin_trim;
  const double stiffness =
      kMomentCoefficient * in.dynamic_pressure_pa * kBiconicReferenceAreaM2 * kShellLengthM;
  const Mat3& I = in.inertia_B;
  f.torque_B.y() =
      -stiffness * sin_off_trim - 2.0 * kDampingRatio * std::sqrt(stiffness * I(1, 1)) * in.w_B.y();
  f.torque_B.z() =
      stiffness * sin_beta - 2.0 * kDampingRatio * std::sqrt(stiffness * I(2, 2)) * in.w_B.z();
  return f;
}

double Drm1Lander::max_coast_step_s(double now_s) const {
  return autopilot_->max_coast_step_s(now_s);
}

void Drm1Lander::pre_step(StepContext& ctx) {
  now_s_ = ctx.world.mission_time_s();
  if (flipping() && now_s_ - flip_started_s_ >= edl::kBackflipDurationS) flipped_ = true;
  if (!landed() && !crashed()) autopilot_->update(ctx);
  control_attitude(ctx);
}

void Drm1Lander::control_attitude(StepContext& ctx) {
  controls().rcs_translation = Vec3(0, lateral_rcs_, 0);
  if (landed() || crashed()) {
    controls() = {};
    return;
  }
  const MassProperties mp = flight_computer_mass_properties();
  NavInput in;
  in.q_NB = state_.q_NB;
  in.w_B = state_.w_B;
  in.r_N = state_.r_N;
  in.v_N = state_.v_N;
  in.v_surface_N = air_velocity_N(state_);
  in.inertia_B = mp.inertia_B;
  in.max_torque_B = 2.0 * rcs().jet_thrust_n * rcs().moment_arm_m;
  if (attitude_command_) {
    // With the hover engines lit, differential throttle adds pitch and roll authority (the
    // engines' couple about the centre of mass), as on every hover-engine lander.
    double base = 0.0;
    int lit = 0;
    for (const auto& t : thrusters())
      if (t.group == ThrusterGroup::Hover && t.enabled && t.level > 0.0) {
        base += t.level;
        ++lit;
      }
    const double authority = lit > 0 ? 4.0 : 1.0;
    NavInput boosted = in;
    boosted.max_torque_B.x() *= authority;
    boosted.max_torque_B.y() *= authority;
    const Vec3 cmd =
        attitude_rcs_command(attitude_command_, Vec3::Zero(), boosted, 15.0 * kDegToRad, 1.0, 0.4);
    controls().rcs_rotation = cmd;
    if (lit > 0) {
      base /= lit;
      const Vec3 want = (authority - 1.0) * cmd.cwiseProduct(in.max_torque_B);  // beyond the RCS
      std::vector<Vec3> tau;
      double sum = 0.0;
      for (const auto& t : thrusters()) {
        if (t.group != ThrusterGroup::Hover) continue;
        tau.push_back((t.position_B - mp.com_B).cross(t.max_thrust_n * t.direction_B));
        sum += tau.back().squaredNorm();
      }
      std::size_t k = 0;
      for (auto& t : thrusters()) {
        if (t.group != ThrusterGroup::Hover) continue;
        const Vec3 w_xy(want.x(), want.y(), 0.0);
        t.level = std::clamp(base + 2.0 * tau[k++].dot(w_xy) / std::max(sum, 1.0), 0.0, 1.0);
      }
    }
    return;
  }
  if (bank_command_ && nav_mode() == NavMode::None) {
    // Roll about the flow: pitch and yaw trim themselves aerodynamically.
    const Vec3 v_B = state_.q_NB.conjugate() * air_velocity_N(state_);
    if (v_B.norm() < 1.0) return;
    const Vec3 axis = v_B.normalized();
    const double err = wrap_pi(*bank_command_ - bank_angle_rad());
    // Positive bank turns the lift to the right: a rotation about the flow direction.
    const double rate_des = std::clamp(0.5 * err, -kBankRateMaxRadS, kBankRateMaxRadS);
    const double rate = in.w_B.dot(axis);
    const double inertia = axis.dot(mp.inertia_B * axis);
    const Vec3 torque = axis * inertia * (rate_des - rate) / 1.0;
    Vec3 cmd = torque.cwiseQuotient(in.max_torque_B);
    cmd.y() = 0.0;  // pitch stays with the aerodynamic trim
    controls().rcs_rotation = cmd.cwiseMax(-Vec3::Ones()).cwiseMin(Vec3::Ones());
    return;
  }
  Vessel::pre_step(ctx);
}

std::string Drm1Lander::part_name(std::string_view suffix, WorldServices& world) const {
  std::string base = name() + "_" + std::string(suffix);
  std::string n = base;
  for (int i = 2; world.find_vessel(n); ++i) n = base + std::to_string(i);
  return n;
}

void Drm1Lander::spawn_part(int kind, std::string_view suffix, const Vec3& dv_B, StepContext& ctx) {
  auto part = std::make_unique<JettisonedPart>(part_name(suffix, ctx.world),
                                               static_cast<JettisonedPart::Kind>(kind));
  part->set_class_caps();
  RigidState s = state_;
  s.v_N += state_.q_NB * dv_B;
  part->set_state(s);
  if (kind == static_cast<int>(JettisonedPart::Kind::Aeroshell) && chutes_deployed())
    part->attach_chutes(chute_deployed_s_, name());
  part->telemetry() = telemetry();
  ctx.world.spawn(std::move(part));
}

KeyResult Drm1Lander::jettison_connector(StepContext& ctx) {
  if (aeroshell() != AeroshellState::WithConnector)
    return KeyResult::refused("no connector attached");
  spawn_part(static_cast<int>(JettisonedPart::Kind::Connector), "connector",
             Vec3(-kSeparationSpeedMps, 0, 0), ctx);
  set_aeroshell(AeroshellState::Attached);
  ctx.world.emit_event(*this, "connector_jettison");
  return KeyResult::ok("connector jettisoned");
}

KeyResult Drm1Lander::jettison_backplate(StepContext& ctx) {
  if (aeroshell() == AeroshellState::Released || !backplate_attached())
    return KeyResult::refused("no backplate to jettison");
  if (!chutes_deployed())
    return KeyResult::refused("deploy the parachutes (k) before the backplate");
  spawn_part(static_cast<int>(JettisonedPart::Kind::Backplate), "backplate",
             Vec3(-kSeparationSpeedMps, 0, 0), ctx);
  for (auto& p : parts())
    if (p.name == "backplate") p.present = false;
  ctx.world.emit_event(*this, "backplate_jettison");
  return KeyResult::ok("backplate jettisoned");
}

KeyResult Drm1Lander::release_lander(StepContext& ctx) {
  if (aeroshell() == AeroshellState::Released)
    return KeyResult::refused("the lander is already free");
  if (backplate_attached()) return KeyResult::refused("jettison the backplate first");
  // The aeroshell, with the parachutes still on it, flies on as a vessel of its own.
  spawn_part(static_cast<int>(JettisonedPart::Kind::Aeroshell), "aeroshell",
             Vec3(kSeparationSpeedMps, 0, 0), ctx);
  chute_deployed_s_ = -1.0;
  set_aeroshell(AeroshellState::Released);
  rebase_to_lander_axes(true);
  if (auto t = ground_target(ctx.world)) {
    const mars::Geo& g = telemetry().geo;
    release_miss_m_ = mars::surface_distance_m(g.lon_rad, g.lat_rad, t->lon_rad, t->lat_rad);
    release_geo_ = g;
  }
  ctx.world.emit_event(*this, "lander_release");
  return KeyResult::ok("lander released");
}

KeyResult Drm1Lander::deploy_legs(StepContext& ctx) {
  if (legs_deployed_) return KeyResult::refused("legs already deployed");
  if (aeroshell() != AeroshellState::Released)
    return KeyResult::refused("the legs deploy once the lander is released");
  legs_deployed_ = true;
  ctx.world.emit_event(*this, "legs_deploy");
  return KeyResult::ok("legs deployed");
}

KeyResult Drm1Lander::surface_deploy(StepContext&) {
  return KeyResult::refused("the habitat's wheels arrive with the base work");
}

KeyResult Drm1Lander::toggle_passage(StepContext&) {
  return KeyResult::refused("the MAV launches with the ascent vehicle's work");
}

KeyResult Drm1Lander::jettison_next(StepContext& ctx) {
  if (aeroshell() == AeroshellState::WithConnector) return jettison_connector(ctx);
  if (aeroshell() == AeroshellState::Attached) {
    if (backplate_attached()) return jettison_backplate(ctx);
    return release_lander(ctx);
  }
  if (!legs_deployed_) return deploy_legs(ctx);
  return jettison_after_legs(ctx);
}

KeyResult Drm1Lander::jettison_after_legs(StepContext&) {
  return KeyResult::refused("nothing left to jettison");
}

KeyResult Drm1Lander::start_backflip(StepContext& ctx) {
  if (aeroshell() == AeroshellState::Released) return KeyResult::refused("no aeroshell to flip");
  if (flip_started_s_ >= 0.0) return KeyResult::refused("the back-flip has already been done");
  flip_started_s_ = ctx.world.mission_time_s();
  ctx.world.emit_event(*this, "backflip_start");
  return KeyResult::ok("back-flip started");
}

KeyResult Drm1Lander::toggle_chute_wind() {
  chute_wind_ = !chute_wind_;
  return KeyResult::ok(chute_wind_ ? "parachute wind on: the canopies drift with the wind"
                                   : "parachute wind off: the canopies fly as in still air");
}

const WindProfile* Drm1Lander::wind_profile() const {
  return autopilot_->entry_guidance().config().wind_profile.get();
}

KeyResult Drm1Lander::set_wind_profile(const WindProfile* profile) {
  if (!profile) {
    autopilot_->set_wind_profile(nullptr);
    return KeyResult::ok(
        "wind profile cleared: the entry program predicts the canopies in still air");
  }
  autopilot_->set_wind_profile(std::make_shared<const WindProfile>(*profile));
  return KeyResult::ok("wind profile: " + std::to_string(profile->samples().size()) +
                       " altitudes, " + std::to_string(static_cast<long>(profile->lowest_m())) +
                       " to " + std::to_string(static_cast<long>(profile->highest_m())) + " m");
}

KeyResult Drm1Lander::deploy_chutes(StepContext& ctx) {
  if (aeroshell() == AeroshellState::Released)
    return KeyResult::refused("the parachutes are on the aeroshell");
  if (chutes_deployed()) return KeyResult::refused("parachutes already deployed");
  chute_deployed_s_ = ctx.world.mission_time_s();
  ctx.world.emit_event(*this, "parachutes_deploy");
  return KeyResult::ok("parachutes deployed");
}

void Drm1Lander::rebase_to_lander_axes(bool rotate_state) {
  const Mat3 R = R_composite_lander();
  const Mat3 Rt = R.transpose();
  if (rotate_state) {
    state_.q_NB = (state_.q_NB * Quat(R)).normalized();
    state_.w_B = Rt * state_.w_B;
  }
  for (auto& p : parts()) {
    p.position_B = Rt * p.position_B;
    p.gyration_radii_m = (Rt * p.gyration_radii_m).cwiseAbs();
  }
  for (auto& t : tanks()) t.position_B = Rt * t.position_B;
  // What the lander carries keeps its place on it.
  for (auto& a : attachment_points()) {
    a.position_B = Rt * a.position_B;
    a.direction_B = Rt * a.direction_B;
    a.rotation_B = Rt * a.rotation_B;
  }
  if (CrewCabin* c = cabin()) {
    c->airlock_B = Rt * c->airlock_B;
    c->cabin_B = Rt * c->cabin_B;
  }
  // The hover engines are defined in lander axes from the start (set_class_caps).
  rcs().moment_arm_m = Vec3(3.0, 3.0, 3.0);
}

std::optional<GroundTarget> Drm1Lander::ground_target(const WorldServices& world) const {
  if (!target_) return std::nullopt;
  GroundTarget g;
  if (target_->resolved) {
    g.lon_rad = target_->lon_rad;
    g.lat_rad = target_->lat_rad;
  } else if (const Vessel* v = world.vessel_named(target_->name)) {
    g.lon_rad = v->telemetry().geo.lon_rad;
    g.lat_rad = v->telemetry().geo.lat_rad;
  } else {
    return std::nullopt;
  }
  g.elevation_m = mars::terrain_elevation_m(g.lon_rad, g.lat_rad);
  return g;
}

void Drm1Lander::on_touchdown(bool crashed_now, const Telemetry& impact, StepContext& ctx) {
  TouchdownRecord r;
  r.crashed = crashed_now;
  r.v_vertical_mps = std::abs(impact.v_vertical_mps);
  r.v_horizontal_mps = impact.v_horizontal_mps;
  if (auto t = ground_target(ctx.world))
    r.miss_m =
        mars::surface_distance_m(impact.geo.lon_rad, impact.geo.lat_rad, t->lon_rad, t->lat_rad);
  touchdown_ = r;
  autopilot_->on_touchdown();
}

std::optional<ContactBodyShape> Drm1Lander::contact_shape() const {
  if (aeroshell() != AeroshellState::Released || !legs_deployed_) return std::nullopt;
  const MassProperties mp = mass_properties();
  ContactBodyShape s;
  s.mass_kg = mp.mass_kg;
  s.inertia_B = mp.inertia_B;
  // Four legs at the corners of a 5 m square, feet 3 m below the centre of mass.
  for (double x : {-2.5, 2.5})
    for (double y : {-2.5, 2.5}) s.feet_B.emplace_back(x, y, contact_height_m());
  s.hull_half_extents_B = Vec3(3.0, 3.0, 1.8);
  return s;
}

void Drm1Lander::on_ground_contact(StepContext&) {
  // Contact light: engines off, the legs take the rest.
  set_group_level(ThrusterGroup::Hover, 0.0);
  set_attitude_command(std::nullopt);
  autopilot_->on_contact();
}

double Drm1Lander::contact_height_m() const {
  if (aeroshell() != AeroshellState::Released) return 5.0;
  return legs_deployed_ ? 3.0 : 1.5;
}

double Drm1Lander::crash_speed_mps() const {
  // On its legs the lander takes 4 m/s; on its belly or in its shell hardly anything.
  return aeroshell() == AeroshellState::Released && legs_deployed_ ? 4.0 : 1.0;
}

KeyResult Drm1Lander::arrow(int direction, bool horizontal, StepContext& ctx) {
  switch (arrow_function_) {
    case ArrowFunction::Camera:
      return KeyResult::ok("arrow keys move the camera, which the renderer owns");
    case ArrowFunction::CentreOfMass:
      set_com_offset(com_offset_m_ + direction * (horizontal ? 0.01 : 0.1));
      return KeyResult::ok("CoM " + std::to_string(com_offset_m_) + " m");
    case ArrowFunction::ChuteAltitude:
      return autopilot_->adjust_chute_altitude(direction * (horizontal ? 10.0 : 100.0));
    case ArrowFunction::DescentRate:
      return autopilot_->adjust_descent_rate(direction * 0.5);
    case ArrowFunction::TargetBase: {
      const auto sites = mars::known_sites();
      std::size_t i = 0;
      for (; i < sites.size(); ++i)
        if (target_ && target_->name == sites[i].name) break;
      i = (i + sites.size() + (direction > 0 ? 1 : sites.size() - 1)) % sites.size();
      target_ = LandingTarget{std::string(sites[i].name), sites[i].lon_deg * kDegToRad,
                              sites[i].lat_deg * kDegToRad, true};
      return KeyResult::ok("target " + target_->name);
    }
    case ArrowFunction::TargetVessel: {
      (void)ctx;
      return KeyResult::refused(
          "vessel targets are chosen by name (TARGET) until the server lists vessels");
    }
  }
  return KeyResult::refused("no arrow function");
}

MassProperties Drm1Lander::flight_computer_mass_properties() const {
  if (mass_table_kg_.empty()) return mass_properties();
  return flight_computer_mass_.get(mass_version(), [&] {
    MassSum own = flight_computer_parts_.get(parts_generation(), [&] {
      // The table's figure by part name; a part it does not list weighs what it weighs.
      std::vector<double> kg;
      for (const MassPart& p : parts()) {
        kg.push_back(p.mass_kg);
        for (const auto& [name, table_kg] : mass_table_kg_)
          if (name == p.name) kg.back() = table_kg;
      }
      return sum_parts(parts(), kg);
    });
    own.add_tanks(tanks());
    return with_children(own);
  });
}

void Drm1Lander::apply_dispersion(const VehicleDispersion& d) {
  dispersion_ = d;
  if (mass_table_kg_.empty())
    for (const MassPart& p : parts()) mass_table_kg_.emplace_back(p.name, p.mass_kg);
  for (auto& p : parts()) p.mass_kg *= d.mass_scale;
  for (auto& t : thrusters()) {
    t.thrust_scale = d.thrust_scale;
    t.isp_scale = d.isp_scale;
  }
}

void Drm1Lander::cycle_arrow_function() {
  arrow_function_ = static_cast<ArrowFunction>((static_cast<int>(arrow_function_) + 1) % 6);
}

}  // namespace drm1
