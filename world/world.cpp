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
#include "world/surface_site.hpp"

namespace drm1 {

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
  events_.push_back({mission_time_s(),
                     v.name(),
                     std::string(event),
                     v.telemetry().geo.alt_m,
                     v.telemetry().agl_m,
                     v.telemetry().v_surface_H.norm(),
                     {},
                     {},
                     {}});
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
  if (find_vessel(v->name()))
    throw std::invalid_argument("a vessel named '" + v->name() + "' exists");
  v->set_id(next_id_++);
  install_effectors(*v);
  vessels_.push_back(std::move(v));
  Vessel& added = *vessels_.back();
  update_telemetry(added, Vec3::Zero());
  if (announce) emit_event(added, "created");
  return added;
}

KeyResult World::press_key(std::string_view vessel, const KeyPress& key) {
  Vessel* v = find_vessel(vessel);
  if (!v) return KeyResult::refused("no vessel named '" + std::string(vessel) + "'");
  StepContext ctx{*this, options_.dt_s};
  KeyResult r = v->consume_key(key, ctx);
  delete_boarded();
  join_spawned();
  return r;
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
  list.insert(list.begin(), std::make_move_iterator(builtin.begin()),
              std::make_move_iterator(builtin.end()));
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
  t.v_horizontal_mps = t.v_surface_H.head<2>().norm();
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
    // A vessel standing in a site is where its body is; a pinned one is put back on its pin.
    if (const SurfaceSites::Place p = sites_->find(*v);
        v->landed() && !joints_.contains(v->id()) && (!p || p.member->body < 0))
      hold_landed(*v);
  place_all_children();
  // The accelerometer keeps its last reading: a ship loaded or spawned beside a flight must not
  // blank the flight computer's sensed acceleration until the next step.
  for (auto& v : vessels_) update_telemetry(*v, Vec3(v->telemetry().accel_nongrav_N));
}

void World::run_chunk(std::int64_t steps) {
  const double h = static_cast<double>(steps) * options_.dt_s;
  const std::size_t n = vessels_.size();  // vessels spawned during the chunk join after it
  for (std::size_t i = 0; i < n; ++i) {
    StepContext ctx{*this, h};
    vessels_[i]->pre_step(ctx);
  }
  consume_aboard(h);
  // Integrate from the chunk's start (frame conversions read the start time), then move the
  // clock, then read the instruments at the end.
  std::vector<Vec3> nongrav(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    Vessel& v = *vessels_[i];
    if (v.crashed() || v.landed() || joints_.contains(v.id())) continue;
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
    if (joints_.contains(v.id())) continue;  // placed with its root below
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
  place_all_children();
  children_telemetry_stale_ = !joints_.empty();
  sites_->drop_leavers();
  capture_docks();
  for (std::size_t i = 0; i < n; ++i) {
    StepContext ctx{*this, h};
    vessels_[i]->post_step(ctx);
  }
  join_spawned();
}

void World::step() {
  run_chunk(1);
  refresh_children_telemetry();
}

void World::refresh_children_telemetry() {
  // Held vessels' instruments are read by reports, not by the step: once an advance is enough.
  if (!children_telemetry_stale_) return;
  for (auto& v : vessels_)
    if (joints_.contains(v->id())) update_telemetry(*v, Vec3::Zero());
  children_telemetry_stale_ = false;
}

void World::advance(double seconds) {
  std::int64_t remaining = std::llround(seconds / options_.dt_s);
  while (remaining > 0) {
    const std::int64_t chunk = next_chunk_steps(remaining);
    run_chunk(chunk);
    remaining -= chunk;
  }
  refresh_children_telemetry();
}

std::int64_t World::next_chunk_steps(std::int64_t remaining) const {
  const auto max_chunk = static_cast<std::int64_t>(kMaxCoastChunkS / options_.dt_s);
  std::int64_t chunk = std::max<std::int64_t>(1, std::min(remaining, max_chunk));
  for (const auto& v : vessels_) {
    const auto limit =
        static_cast<std::int64_t>(v->max_coast_step_s(mission_time_s()) / options_.dt_s);
    chunk = std::min(chunk, std::max<std::int64_t>(1, limit));
    if (chunk > 1 && !can_coast(*v, static_cast<double>(chunk) * options_.dt_s)) chunk = 1;
  }
  // A capture is checked once a chunk: ports that may meet need every step.
  if (chunk > 1 && free_ports_near()) chunk = 1;
  return chunk;
}

}  // namespace drm1
