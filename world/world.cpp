// The world's step loop: flight software first, then forces and RK4 (or exact coast), then
// ground contact, telemetry and events.
#include "world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/effectors.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/propagator.hpp"
#include "world/physics/rigid_body.hpp"

namespace drm1 {
namespace {


Quat level_attitude_N(const mars::MarsFrames& frames, double mjd, double lon, double lat,
                      double heading) {
  const Mat3 H = mars::R_PH(lon, lat);  // columns north, east, up (a basis, not a rotation)
  const Vec3 nose = std::cos(heading) * H.col(0) + std::sin(heading) * H.col(1);
  const Vec3 down = -H.col(2);
  Mat3 m;
  m.col(0) = nose;
  m.col(1) = down.cross(nose);
  m.col(2) = down;
  return Quat(frames.R_NP(mjd) * m).normalized();
}

}  // namespace

World::World(double epoch_mjd, WorldOptions options)
    : options_(options),
      frames_(epoch_mjd),
      atmosphere_(std::make_unique<mars::OrbiterMarsAtmosphere>(options.atmosphere)),
      wind_(std::make_unique<mars::CalmWind>()) {
  if (!(options_.dt_s > 0.0)) throw std::invalid_argument("world step must be positive");
}

World::~World() = default;

void World::emit_event(const Vessel& v, std::string_view event) {
  events_.push_back({mission_time_s(), v.name(), std::string(event), v.telemetry().geo.alt_m,
                     v.telemetry().agl_m, v.telemetry().v_surface_H.norm(), {}});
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

void World::spawn(std::unique_ptr<Vessel> v) {
  v->set_id(next_id_++);
  install_effectors(*v);
  spawned_.push_back(std::move(v));
}

void World::join_spawned() {
  for (auto& s : spawned_) {
    vessels_.push_back(std::move(s));
    emit_event(*vessels_.back(), "created");
  }
  spawned_.clear();
}

Vessel& World::add_vessel(std::unique_ptr<Vessel> v, bool announce) {
  if (!v) throw std::invalid_argument("null vessel");
  if (find_vessel(v->name())) throw std::invalid_argument("a vessel named '" + v->name() + "' exists");
  v->set_id(next_id_++);
  install_effectors(*v);
  vessels_.push_back(std::move(v));
  Vessel& added = *vessels_.back();
  update_telemetry(added, Vec3::Zero());
  if (announce) emit_event(added, "created");
  return added;
}

void World::land_vessel(Vessel& v, double lon_rad, double lat_rad, double heading_rad) {
  v.set_landed({lon_rad, lat_rad, heading_rad});
  hold_landed(v);
  update_telemetry(v, Vec3::Zero());
}

void World::place_at_rest(Vessel& v, double lon_rad, double lat_rad, double heading_rad, double agl_m) {
  v.lift_off();
  const double t_mjd = mjd();
  RigidState s;
  const double ground = mars::terrain_elevation_m(lon_rad, lat_rad);
  s.r_N = frames_.position_P_to_N(mars::fixed_from_geo({lon_rad, lat_rad, ground + agl_m}), t_mjd);
  s.v_N = mars::MarsFrames::spin_N().cross(s.r_N);
  s.q_NB = level_attitude_N(frames_, t_mjd, lon_rad, lat_rad, heading_rad);
  s.w_B = s.q_NB.conjugate() * mars::MarsFrames::spin_N();
  v.set_state(s);
  place_children(v);
  update_telemetry(v, Vec3::Zero());
}

KeyResult World::press_key(std::string_view vessel, const KeyPress& key) {
  Vessel* v = find_vessel(vessel);
  if (!v) return KeyResult::refused("no vessel named '" + std::string(vessel) + "'");
  StepContext ctx{*this, options_.dt_s};
  KeyResult r = v->consume_key(key, ctx);
  join_spawned();
  return r;
}

void World::hold_landed(Vessel& v) {
  const SurfaceFix& fix = *v.surface_fix();
  const double ground = mars::terrain_elevation_m(fix.lon_rad, fix.lat_rad);
  RigidState s;
  const Vec3 r_P = mars::fixed_from_geo({fix.lon_rad, fix.lat_rad, ground + v.contact_height_m()});
  const double t_mjd = mjd();
  s.r_N = frames_.position_P_to_N(r_P, t_mjd);
  s.v_N = mars::MarsFrames::spin_N().cross(s.r_N);
  s.q_NB = level_attitude_N(frames_, t_mjd, fix.lon_rad, fix.lat_rad, fix.heading_rad);
  s.w_B = s.q_NB.conjugate() * mars::MarsFrames::spin_N();
  v.set_state(s);
}

bool World::can_coast(const Vessel& v, double h) const {
  if (v.crashed() || v.landed() || joints_.contains(v.id())) return true;
  if (v.under_thrust()) return false;
  if (v.nav_mode() != NavMode::None) return false;
  for (const auto& e : v.effectors())
    if (!e->allows_coast()) return false;
  const RigidState& s = v.state();
  const double r = s.r_N.norm();
  const double vr = s.r_N.dot(s.v_N) / r;
  const double g = mars::kGM / (r * r);
  // Lowest the vessel can reach within the chunk, with a margin for curvature.
  const double alt_min = r - mars::kReferenceRadiusM - std::max(0.0, -vr) * h - g * h * h;
  return alt_min > kDragCeilingM;
}

EffectorContext World::effector_context(const Vessel& v, const MassProperties& mp, double h) const {
  return {v, mp, frames_, *atmosphere_, *wind_, mission_time_s(), mjd(), h};
}

void World::prepare_effectors(Vessel& v, const EffectorContext& ctx) {
  for (auto& e : v.effectors()) e->prepare(ctx);
}

Wrench World::wrench_on(const Vessel& v, const EffectorContext& ctx, const RigidState& s) {
  Wrench w;
  for (const auto& e : v.effectors()) e->accumulate(ctx, s, w);
  return w;
}

void World::finish_effectors(Vessel& v) {
  for (auto& e : v.effectors()) e->finish(v);
}

void World::install_effectors(Vessel& v) {
  auto& list = v.effectors();
  std::vector<std::unique_ptr<Effector>> builtin;
  builtin.push_back(std::make_unique<GravityEffector>());
  builtin.push_back(std::make_unique<EngineEffector>());
  builtin.push_back(std::make_unique<AeroEffector>());
  list.insert(list.begin(), std::make_move_iterator(builtin.begin()), std::make_move_iterator(builtin.end()));
}

Vec3 World::step_vessel_fixed(Vessel& v, double h) {
  const MassProperties mp = v.mass_properties();
  const EffectorContext ctx = effector_context(v, mp, h);
  prepare_effectors(v, ctx);
  const Mat3 I = mp.inertia_B;
  const Mat3 I_inv = I.inverse();
  const BodyAccelFn accel = [&](const RigidState& s) {
    const Wrench w = wrench_on(v, ctx, s);
    BodyAccel a;
    a.a_N = w.accel_N + s.q_NB * w.force_B / mp.mass_kg;
    a.alpha_B = euler_angular_accel(I, I_inv, s.w_B, w.torque_B);
    return a;
  };
  const RigidState s1 = rk4_rigid_step(v.state(), h, accel);
  // Non-gravitational acceleration at the end of the step, as an accelerometer would read it.
  const Vec3 nongrav_N = accel(s1).a_N - gravity_accel(s1.r_N);
  v.set_state(s1);
  finish_effectors(v);
  return nongrav_N;
}

Vec3 World::step_vessel_contact(Vessel& v, ContactSession& c, double h) {
  // The same loads as in flight, integrated by Bullet in the site's frame L, which turns with
  // the planet (its Coriolis and centrifugal terms, under 0.02 m/s^2 here, are left out).
  const MassProperties mp = v.mass_properties();
  const EffectorContext ctx = effector_context(v, mp, h);
  prepare_effectors(v, ctx);
  const RigidState s0 = v.state();
  const Wrench w = wrench_on(v, ctx, s0);
  const double t0 = mjd(), t1 = t0 + h / 86400.0;
  const Mat3 R_NL0 = frames_.R_NP(t0) * c.site->R_PL();
  const Vec3 spin = mars::MarsFrames::spin_N();
  // Bullet holds the state while in contact (resetting it would restart its rest timer); only
  // the mass and legs are refreshed as propellant burns.
  if (auto shape = v.contact_shape()) c.site->set_body_shape(c.body, *shape);
  const Vec3 force_L = R_NL0.transpose() * (s0.q_NB * w.force_B + mp.mass_kg * w.accel_N);
  std::vector<std::pair<Vec3, Vec3>> loads(static_cast<std::size_t>(c.body + 1), {Vec3::Zero(), Vec3::Zero()});
  loads[static_cast<std::size_t>(c.body)] = {force_L, w.torque_B};
  c.site->step(h, loads);
  const ContactBodyState e = c.site->state(c.body);
  const Mat3 R_NL1 = frames_.R_NP(t1) * c.site->R_PL();
  RigidState s1;
  s1.r_N = frames_.position_P_to_N(c.site->local_to_fixed(e.r_L), t1);
  s1.v_N = R_NL1 * e.v_L + spin.cross(s1.r_N);
  s1.q_NB = Quat(R_NL1 * e.q_LB.toRotationMatrix()).normalized();
  s1.w_B = e.w_B + s1.q_NB.conjugate() * spin;
  v.set_state(s1);
  finish_effectors(v);
  // The accelerometer: everything but gravity, ground reaction included.
  return (s1.v_N - s0.v_N) / h - gravity_accel(s0.r_N);
}

void World::coast_vessel(Vessel& v, double h) {
  RigidState s = v.state();
  const KeplerState k = propagate_coast(s.r_N, s.v_N, h);
  s.r_N = k.r;
  s.v_N = k.v;
  propagate_free_rotation(s.q_NB, s.w_B, v.mass_properties().inertia_B, h);
  v.set_state(s);
}

ContactBodyState World::to_site(const RigidState& s, const SurfaceContact& site) const {
  const double t = mjd();
  const Mat3 R_NL = frames_.R_NP(t) * site.R_PL();
  const Vec3 spin = mars::MarsFrames::spin_N();
  ContactBodyState b;
  b.r_L = site.fixed_to_local(frames_.position_N_to_P(s.r_N, t));
  b.v_L = R_NL.transpose() * (s.v_N - spin.cross(s.r_N));
  b.q_LB = Quat(R_NL.transpose() * s.q_NB.toRotationMatrix()).normalized();
  b.w_B = s.w_B - s.q_NB.conjugate() * spin;
  return b;
}

World::ContactSession* World::contact_session_for(Vessel& v) {
  if (v.landed() || v.crashed()) return nullptr;
  const auto shape = v.contact_shape();
  auto it = contacts_.find(v.name());
  if (!shape) return nullptr;
  const Telemetry& t = v.telemetry();
  constexpr double kBuildBelowM = 300.0, kEnterBelowM = 25.0, kLeaveAboveM = 60.0, kDropAboveM = 600.0;
  if (it == contacts_.end()) {
    if (t.agl_m > kBuildBelowM) return nullptr;
    // Built early: a site's heightfield takes tens of milliseconds, too long for one tick.
    ContactSession c;
    c.site = std::make_unique<SurfaceContact>(t.geo.lon_rad, t.geo.lat_rad);
    it = contacts_.emplace(v.name(), std::move(c)).first;
  }
  ContactSession& c = it->second;
  const double over_contact = t.agl_m - v.contact_height_m();
  if (!c.active && over_contact < kEnterBelowM) {
    const Vec3 r_L = c.site->fixed_to_local(frames_.position_N_to_P(v.state().r_N, mjd()));
    if (c.site->covers(r_L)) {
      c.body = c.site->add_body(*shape, to_site(v.state(), *c.site));
      c.active = true;
    }
  } else if (c.active && over_contact > kLeaveAboveM) {
    c.site->remove_body(c.body);
    c.active = false;
  }
  if (!c.active && t.agl_m > kDropAboveM) c.done = true;
  return &c;
}

void World::settle_contact(Vessel& v, ContactSession& c) {
  const ContactReport rep = c.site->report(c.body);
  StepContext ctx{*this, options_.dt_s};
  if (!c.touched && (rep.feet_in_contact > 0 || rep.hull_in_contact)) {
    c.touched = true;
    c.impact = v.telemetry();
    c.impact.v_vertical_mps = -rep.max_impact_speed_mps;
    v.on_ground_contact(ctx);
  }
  if (!c.touched) return;
  const bool crashed = rep.hull_touched || rep.max_impact_speed_mps > v.crash_speed_mps();
  if (!crashed && !rep.resting) return;
  const Telemetry& t = v.telemetry();
  const Mat3 H_N = frames_.R_NP(mjd()) * mars::R_PH(t.geo.lon_rad, t.geo.lat_rad);
  const Vec3 nose_N = v.state().q_NB * Vec3::UnitX();
  v.set_group_level(ThrusterGroup::Hover, 0.0);
  v.set_group_level(ThrusterGroup::Main, 0.0);
  v.controls() = {};
  v.set_nav_mode(NavMode::None);
  if (crashed) {
    v.set_crashed();
  } else {
    v.set_landed({t.geo.lon_rad, t.geo.lat_rad, std::atan2(nose_N.dot(H_N.col(1)), nose_N.dot(H_N.col(0)))});
    hold_landed(v);
    update_telemetry(v, Vec3::Zero());
  }
  emit_event(v, crashed ? "crash" : "touchdown");
  v.on_touchdown(crashed, c.impact, ctx);
  c.done = true;
}

void World::check_ground_contact(Vessel& v) {
  if (v.landed() || v.crashed()) return;
  const Telemetry& t = v.telemetry();
  if (t.agl_m > v.contact_height_m()) return;
  const double speed = t.v_surface_H.norm();
  const Mat3 H_N = frames_.R_NP(mjd()) * mars::R_PH(t.geo.lon_rad, t.geo.lat_rad);
  const Vec3 nose_N = v.state().q_NB * Vec3::UnitX();
  const double heading = std::atan2(nose_N.dot(H_N.col(1)), nose_N.dot(H_N.col(0)));
  v.set_landed({t.geo.lon_rad, t.geo.lat_rad, heading});
  hold_landed(v);
  v.set_group_level(ThrusterGroup::Main, 0.0);
  v.set_group_level(ThrusterGroup::Retro, 0.0);
  v.set_group_level(ThrusterGroup::Hover, 0.0);
  v.set_nav_mode(NavMode::None);
  v.controls() = {};
  const Telemetry impact = t;
  update_telemetry(v, Vec3::Zero());
  // Report the touchdown speeds the vessel hit the ground with, not the resting ones.
  v.telemetry().v_vertical_mps = impact.v_vertical_mps;
  v.telemetry().v_horizontal_mps = impact.v_horizontal_mps;
  const bool crashed = speed > v.crash_speed_mps();
  if (crashed) v.set_crashed();
  emit_event(v, crashed ? "crash" : "touchdown");
  StepContext ctx{*this, options_.dt_s};
  v.on_touchdown(crashed, impact, ctx);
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
  for (auto& v : vessels_)
    if (v->landed() && !joints_.contains(v->id())) hold_landed(*v);
  place_all_children();
  for (auto& v : vessels_) update_telemetry(*v, Vec3::Zero());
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
    if (v.crashed() || v.landed() || joints_.contains(v.id())) continue;
    ContactSession* contact = contact_session_for(v);
    if (contact && contact->active) {
      for (std::int64_t k = 0; k < steps; ++k) nongrav[i] = step_vessel_contact(v, *contact, options_.dt_s);
    } else if (can_coast(v, h)) {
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
  step_count_ += steps;
  for (std::size_t i = 0; i < n; ++i) {
    Vessel& v = *vessels_[i];
    if (v.landed() && !joints_.contains(v.id())) hold_landed(v);
  }
  place_all_children();
  for (std::size_t i = 0; i < n; ++i) {
    Vessel& v = *vessels_[i];
    update_telemetry(v, nongrav[i]);
    if (joints_.contains(v.id())) continue;
    if (ContactSession* c = contact_session_for(v); c && c->active)
      settle_contact(v, *c);
    else
      check_ground_contact(v);
  }
  for (auto it = contacts_.begin(); it != contacts_.end();)
    it = it->second.done ? contacts_.erase(it) : std::next(it);
  capture_docks();
  for (std::size_t i = 0; i < n; ++i) {
    StepContext ctx{*this, h};
    vessels_[i]->post_step(ctx);
  }
  join_spawned();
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
    // A capture is checked once a chunk: ports that may meet need every step.
    if (chunk > 1 && free_ports_near()) chunk = 1;
    run_chunk(chunk);
    remaining -= chunk;
  }
}

}  // namespace drm1
