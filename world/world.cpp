// The world's step loop: flight software first, then forces and RK4 (or exact coast), then
// ground contact, telemetry and events.
#include "world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/propagator.hpp"
#include "world/physics/rigid_body.hpp"
#include "world/surface_site.hpp"

namespace drm1 {
namespace {


World::Firing plan_firing(const Vessel& v, const MassProperties& mp, double h) {
  World::Firing f;
  const auto& tanks = v.tanks();
  f.burn_kg.assign(tanks.size(), 0.0);
  std::vector<double> demand(tanks.size(), 0.0);
  auto flow = [](double thrust, double isp) { return isp > 0 ? thrust / (isp * kG0) : 0.0; };
  for (const auto& t : v.thrusters()) {
    if (!t.enabled || t.level <= 0.0 || t.tank < 0 || t.tank >= static_cast<int>(tanks.size()))
      continue;
    demand[t.tank] += flow(t.level * t.max_thrust_n * t.thrust_scale, t.isp_s * t.isp_scale) * h;
  }
  const RcsSystem& rcs = v.rcs();
  const Controls& c = v.controls();
  const double rcs_jets = 2.0 * (c.rcs_rotation.cwiseAbs().sum() + c.rcs_translation.cwiseAbs().sum());
  const bool rcs_on = rcs.present && rcs_jets > 0 && rcs.tank >= 0 && rcs.tank < static_cast<int>(tanks.size());
  if (rcs_on) demand[rcs.tank] += flow(rcs_jets * rcs.jet_thrust_n, rcs.isp_s) * h;

  // A tank that cannot feed the whole step scales every consumer down alike.
  std::vector<double> scale(tanks.size(), 1.0);
  for (std::size_t i = 0; i < tanks.size(); ++i) {
    const double avail = tanks[i].present ? tanks[i].mass_kg : 0.0;
    if (demand[i] > avail) scale[i] = demand[i] > 0 ? avail / demand[i] : 0.0;
    f.burn_kg[i] = demand[i] * scale[i];
  }
  for (const auto& t : v.thrusters()) {
    if (!t.enabled || t.level <= 0.0 || t.tank < 0 || t.tank >= static_cast<int>(tanks.size()))
      continue;
    const Vec3 F = t.level * t.max_thrust_n * t.thrust_scale * scale[t.tank] * t.direction_B;
    f.force_B += F;
    f.torque_B += (t.position_B - mp.com_B).cross(F);
  }
  if (rcs_on) {
    const double s = scale[rcs.tank];
    f.torque_B += s * 2.0 * rcs.jet_thrust_n * c.rcs_rotation.cwiseProduct(rcs.moment_arm_m);
    f.force_B += s * 2.0 * rcs.jet_thrust_n * c.rcs_translation;
  }
  return f;
}

}  // namespace

World::World(double epoch_mjd, WorldOptions options)
    : options_(options),
      frames_(epoch_mjd),
      atmosphere_(std::make_unique<mars::OrbiterMarsAtmosphere>(options.atmosphere)),
      wind_(std::make_unique<mars::CalmWind>()),
      sites_(std::make_unique<SurfaceSites>()) {
  if (!(options_.dt_s > 0.0)) throw std::invalid_argument("world step must be positive");
}

World::~World() = default;

void World::emit_event(const Vessel& v, std::string_view event) {
  events_.push_back({mission_time_s(), v.name(), std::string(event), v.telemetry().geo.alt_m,
                     v.telemetry().agl_m, v.telemetry().v_surface_H.norm()});
}

Vessel* World::find_vessel(std::string_view name) {
  for (auto& v : vessels_)
    if (v->name() == name) return v.get();
  for (auto& v : spawned_)
    if (v->name() == name) return v.get();
  return nullptr;
}

const Vessel* World::vessel_named(std::string_view name) const {
  return const_cast<World*>(this)->find_vessel(name);  // lookup only; nothing is modified
}

void World::spawn(std::unique_ptr<Vessel> v) { spawned_.push_back(std::move(v)); }

Vessel& World::add_vessel(std::unique_ptr<Vessel> v) {
  if (!v) throw std::invalid_argument("null vessel");
  if (find_vessel(v->name())) throw std::invalid_argument("a vessel named '" + v->name() + "' exists");
  vessels_.push_back(std::move(v));
  Vessel& added = *vessels_.back();
  update_telemetry(added, Vec3::Zero());
  return added;
}

KeyResult World::press_key(std::string_view vessel, const KeyPress& key) {
  Vessel* v = find_vessel(vessel);
  if (!v) return KeyResult::refused("no vessel named '" + std::string(vessel) + "'");
  StepContext ctx{*this, options_.dt_s};
  KeyResult r = v->consume_key(key, ctx);
  for (auto& s : spawned_) vessels_.push_back(std::move(s));
  spawned_.clear();
  return r;
}

bool World::can_coast(const Vessel& v, double h) const {
  if (v.crashed() || v.landed()) return true;
  if (v.under_thrust()) return false;
  if (v.nav_mode() != NavMode::None) return false;
  const RigidState& s = v.state();
  const double r = s.r_N.norm();
  const double vr = s.r_N.dot(s.v_N) / r;
  const double g = mars::kGM / (r * r);
  // Lowest the vessel can reach within the chunk, with a margin for curvature.
  const double alt_min = r - mars::kReferenceRadiusM - std::max(0.0, -vr) * h - g * h * h;
  return alt_min > kDragCeilingM;
}

World::Loads World::loads_on(const Vessel& v, double h) const {
  Loads L;
  L.mp = v.mass_properties();
  L.firing = plan_firing(v, L.mp, h);
  const RigidState& s0 = v.state();
  const double t_mjd = mjd();
  L.geo0 = mars::geo_from_fixed(frames_.position_N_to_P(s0.r_N, t_mjd));
  // Wind is sampled once a step, where the step starts: it varies over kilometres, not metres.
  const double agl0 = L.geo0.alt_m - mars::terrain_elevation_m(L.geo0.lon_rad, L.geo0.lat_rad);
  L.wind_N = frames_.R_NP(t_mjd) * mars::R_PH(L.geo0.lon_rad, L.geo0.lat_rad) *
             wind_->wind_H(agl0, L.geo0.lon_rad, L.geo0.lat_rad, mission_time_s());
  return L;
}

AeroForces World::aero_on(const Vessel& v, const RigidState& s, const Loads& L) const {
  const double alt = s.r_N.norm() - mars::kReferenceRadiusM;
  const mars::AtmosphereSample air = atmosphere_->sample(alt, L.geo0.lon_rad, L.geo0.lat_rad);
  const Vec3 v_air_B = s.q_NB.conjugate() * (mars::velocity_over_ground_N(s.r_N, s.v_N) - L.wind_N);
  AeroInput in;
  in.airspeed_B = v_air_B;
  in.density_kgm3 = air.density_kgm3;
  in.speed_of_sound_mps = air.speed_of_sound_mps;
  in.dynamic_pressure_pa = 0.5 * air.density_kgm3 * v_air_B.squaredNorm();
  in.mach = v_air_B.norm() / std::max(air.speed_of_sound_mps, 1.0);
  in.w_B = s.w_B;
  in.up_B = s.q_NB.conjugate() * s.r_N.normalized();
  in.inertia_B = L.mp.inertia_B;
  return v.aerodynamics(in);
}

void World::burn_propellant(Vessel& v, const Loads& L) {
  for (std::size_t i = 0; i < L.firing.burn_kg.size(); ++i)
    v.tanks()[i].mass_kg = std::max(0.0, v.tanks()[i].mass_kg - L.firing.burn_kg[i]);
}

Vec3 World::step_vessel_fixed(Vessel& v, double h) {
  const Loads L = loads_on(v, h);
  const Mat3 I = L.mp.inertia_B;
  const Mat3 I_inv = I.inverse();
  const BodyAccelFn accel = [&](const RigidState& s) {
    const AeroForces aero = aero_on(v, s, L);
    BodyAccel a;
    a.a_N = gravity_accel(s.r_N) + s.q_NB * (L.firing.force_B + aero.force_B) / L.mp.mass_kg;
    a.alpha_B = euler_angular_accel(I, I_inv, s.w_B, L.firing.torque_B + aero.torque_B);
    return a;
  };
  const RigidState s1 = rk4_rigid_step(v.state(), h, accel);
  // Non-gravitational acceleration at the end of the step, as an accelerometer would read it.
  const Vec3 nongrav_N = accel(s1).a_N - gravity_accel(s1.r_N);
  v.set_state(s1);
  burn_propellant(v, L);
  return nongrav_N;
}

void World::coast_vessel(Vessel& v, double h) {
  RigidState s = v.state();
  const KeplerState k = propagate_coast(s.r_N, s.v_N, h);
  s.r_N = k.r;
  s.v_N = k.v;
  propagate_free_rotation(s.q_NB, s.w_B, v.mass_properties().inertia_B, h);
  v.set_state(s);
}

void World::update_telemetry(Vessel& v, const Vec3& accel_nongrav_N) {
  Telemetry& t = v.telemetry();
  const RigidState& s = v.state();
  const double t_mjd = mjd();
  const Vec3 r_P = frames_.position_N_to_P(s.r_N, t_mjd);
  t.geo = mars::geo_from_fixed(r_P);
  t.agl_m = t.geo.alt_m - mars::terrain_elevation_m(t.geo.lon_rad, t.geo.lat_rad);
  const Vec3 v_P = frames_.velocity_N_to_P(s.r_N, s.v_N, t_mjd);
  const Mat3 H = mars::R_PH(t.geo.lon_rad, t.geo.lat_rad);
  t.v_surface_H = H.transpose() * v_P;
  t.v_vertical_mps = t.v_surface_H.z();
  t.v_horizontal_mps = std::hypot(t.v_surface_H.x(), t.v_surface_H.y());
  t.airspeed_mps = v_P.norm();
  const mars::AtmosphereSample air = atmosphere_->sample(t.geo.alt_m, t.geo.lon_rad, t.geo.lat_rad);
  t.dynamic_pressure_pa = 0.5 * air.density_kgm3 * t.airspeed_mps * t.airspeed_mps;
  t.mach = t.airspeed_mps / std::max(air.speed_of_sound_mps, 1.0);
  t.acceleration_g = accel_nongrav_N.norm() / kG0;
  t.accel_nongrav_N = accel_nongrav_N;
  if (t.acceleration_g > t.peak_g) {
    t.peak_g = t.acceleration_g;
    t.peak_g_t_s = mission_time_s();
  }
}

void World::update_telemetry() {
  for (auto& v : vessels_) {
    // A vessel standing in a site is where its body is; a pinned one is put back on its pin.
    if (v->landed() && !sites_->find(*v)) hold_landed(*v);
    update_telemetry(*v, Vec3::Zero());
  }
}

void World::run_chunk(std::int64_t steps) {
  const double h = static_cast<double>(steps) * options_.dt_s;
  const std::size_t n = vessels_.size();  // vessels spawned during the chunk join after it
  for (std::size_t i = 0; i < n; ++i) {
    StepContext ctx{*this, h};
    vessels_[i]->pre_step(ctx);
  }
  // Integrate from the chunk's start (frame conversions read the start time), then move the
  // clock, then read the instruments at the end.
  std::vector<Vec3> nongrav(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    Vessel& v = *vessels_[i];
    if (v.crashed() || v.landed()) continue;
    if (const SiteMember* m = site_member_for(v); m && m->body >= 0) continue;  // its site steps it
    if (can_coast(v, h)) {
      coast_vessel(v, h);
    } else {
      // Flight software that lit an engine inside a long chunk gets fixed steps for the rest of
      // it, its commands held (chunks are at most kMaxCoastChunkS long).
      const std::int64_t saved = step_count_;
      for (std::int64_t k = 0; k < steps; ++k) {
        nongrav[i] = step_vessel_fixed(v, options_.dt_s);
        ++step_count_;
      }
      step_count_ = saved;
    }
  }
  step_sites(steps);
  step_count_ += steps;
  for (std::size_t i = 0; i < n; ++i) {
    Vessel& v = *vessels_[i];
    const SurfaceSites::Place p = sites_->find(v);
    if (p && p.member->body >= 0) {
      if (v.landed()) {
        // A body that slept has moved with nothing but the planet: the telemetry stands.
        if (!p.member->moved) continue;
        update_telemetry(v, Vec3::Zero());
        rest_in_site(v, *p.site, *p.member);
        continue;
      }
      nongrav[i] = p.member->accel_N;
    }
    if (v.landed()) hold_landed(v);
    update_telemetry(v, nongrav[i]);
    if (SiteMember* m = site_member_for(v); m && m->body >= 0)
      settle_contact(v, *sites_->find(v).site, *m);
    else
      check_ground_contact(v);
  }
  sites_->drop_leavers();
  for (std::size_t i = 0; i < n; ++i) {
    StepContext ctx{*this, h};
    vessels_[i]->post_step(ctx);
  }
  for (auto& s : spawned_) vessels_.push_back(std::move(s));
  spawned_.clear();
}

void World::step() { run_chunk(1); }

void World::advance(double seconds) {
  std::int64_t remaining = std::llround(seconds / options_.dt_s);
  const auto max_chunk = static_cast<std::int64_t>(kMaxCoastChunkS / options_.dt_s);
  while (remaining > 0) {
    std::int64_t chunk = std::min(remaining, max_chunk);
    for (const auto& v : vessels_) {
      const auto limit = static_cast<std::int64_t>(v->max_coast_step_s() / options_.dt_s);
      chunk = std::min(chunk, std::max<std::int64_t>(1, limit));
      if (chunk > 1 && !can_coast(*v, static_cast<double>(chunk) * options_.dt_s)) chunk = 1;
    }
    run_chunk(chunk);
    remaining -= chunk;
  }
}

}  // namespace drm1
