// The world near the ground: vessels with contact shapes go into a surface site's Bullet world,
// shared with whatever else is there, and rest on their contacts; a site whose bodies all sleep
// only rides the planet. Vessels without contact shape keep the simple touchdown and a pin.
#include <algorithm>
#include <cmath>

#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/gravity.hpp"
#include "world/surface_site.hpp"
#include "world/world.hpp"

namespace drm1 {
namespace {

// Built early: a site's heightfield takes tens of milliseconds, too long for one tick. A body
// enters below kEnterBelowM over its contact height and leaves above kLeaveAboveM (hysteresis);
// a member without a body leaves the site above kDropAboveM.
constexpr double kBuildBelowM = 300.0;
constexpr double kEnterBelowM = 25.0;
constexpr double kLeaveAboveM = 60.0;
constexpr double kDropAboveM = 600.0;
// Every touchdown ends: a vessel that has not come to rest this long after its first contact
// (rocking on uneven feet, creeping down a slope, jittering in a contact Bullet cannot settle)
// is judged as it stands: upright within kMaxStandingTiltRad and slower than kMaxCreepMps, it
// has landed where it is; otherwise it has tipped over or is sliding: a crash.
constexpr double kSettleWithinS = 30.0;
constexpr double kMaxStandingTiltRad = 25.0 * kDegToRad;
constexpr double kMaxCreepMps = 0.2;
// Bullet sleeps an island only when all its bodies are still, and contact jitter (a box rocking
// on its corners on the heightfield, and whatever stands on it) can keep one awake for ever. A
// site whose awake bodies have all been landed, free of their own force and slower than
// kMaxCreepMps for this long is put to sleep whole; anything that moves wakes it again.
constexpr double kSleepAfterS = 10.0;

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

// The points a body stands on, B axes: its feet, or the bottom corners of its hull.
std::vector<Vec3> support_points_B(const ContactBodyShape& s) {
  if (!s.feet_B.empty()) return s.feet_B;
  const Vec3& e = s.hull_half_extents_B;
  std::vector<Vec3> p;
  for (double x : {-e.x(), e.x()})
    for (double y : {-e.y(), e.y()}) p.push_back(s.hull_centre_B + Vec3(x, y, e.z()));
  return p;
}

// A body stood on the ground at rest: tilted onto the plane that best fits the ground under its
// supports, about its CoM, and moved along the vertical (so its place on the map stays) until its
// supports sink into the ground as far as its weight presses them: g / omega^2 along the plane's
// normal, since a leg's spring is sized by the body's bounce.
ContactBodyState stand(const ContactBodyShape& shape, const SurfaceContact& site,
                       ContactBodyState b, double g) {
  const std::vector<Vec3> sup = support_points_B(shape);
  const double omega = kTwoPi * shape.leg_frequency_hz;
  const double sag = g / (omega * omega);
  for (int pass = 0; pass < 3; ++pass) {
    const Mat3 R_LB = b.q_LB.toRotationMatrix();
    // Least squares z = a + bx x + by y through the ground points under the supports.
    Mat3 A = Mat3::Zero();
    Vec3 rhs = Vec3::Zero();
    for (const Vec3& p : sup) {
      const Vec3 q = b.r_L + R_LB * p;
      const Vec3 row(1.0, q.x(), q.y());
      const double z = site.ground_height_L(q.x(), q.y());
      A += row * row.transpose();
      rhs += row * z;
    }
    Vec3 n = site.up_L(b.r_L);
    if (sup.size() >= 3 && std::abs(A.determinant()) > 1e-9) {
      const Vec3 c = A.ldlt().solve(rhs);
      n = Vec3(-c.y(), -c.z(), 1.0).normalized();
    }
    const Vec3 up_B_L = -(R_LB * Vec3::UnitZ());
    b.q_LB = (Quat::FromTwoVectors(up_B_L, n) * b.q_LB).normalized();
    const Mat3 R = b.q_LB.toRotationMatrix();
    double gap = 0.0;  // mean height of the supports over the ground
    for (const Vec3& p : sup) {
      const Vec3 q = b.r_L + R * p;
      gap += q.z() - site.ground_height_L(q.x(), q.y());
    }
    gap /= static_cast<double>(sup.size());
    const Vec3 up = site.up_L(b.r_L);
    b.r_L += up * ((-gap - sag / n.z()) / up.z());
  }
  b.v_L.setZero();
  b.w_B.setZero();
  return b;
}

}  // namespace

SurfaceFix World::fix_where(const RigidState& s) const {
  const double t = mjd();
  const mars::Geo g = mars::geo_from_fixed(frames_.position_N_to_P(s.r_N, t));
  const Mat3 H_N = frames_.R_NP(t) * mars::R_PH(g.lon_rad, g.lat_rad);
  const Vec3 nose_N = s.q_NB * Vec3::UnitX();
  return {g.lon_rad, g.lat_rad, std::atan2(nose_N.dot(H_N.col(1)), nose_N.dot(H_N.col(0)))};
}

std::optional<std::string> World::site_of(const Vessel& v) const {
  const SurfaceSites::Place p = sites_->find(v);
  if (!p || (p.member->body < 0 && !p.member->kinematic)) return std::nullopt;
  return p.site->name();
}

std::optional<std::pair<double, double>> World::flight_site_anchor(const Vessel& v) const {
  const SurfaceSites::Place p = sites_->find(v);
  if (!p || v.landed() || v.crashed()) return std::nullopt;
  return std::pair{p.site->contact().anchor_lon_rad(), p.site->contact().anchor_lat_rad()};
}

void World::rejoin_site(Vessel& v, double lon_rad, double lat_rad) {
  SurfaceSite* site = nullptr;
  for (auto& s : sites_->all())
    if (s->contact().anchor_lon_rad() == lon_rad && s->contact().anchor_lat_rad() == lat_rad)
      site = s.get();
  if (!site) site = &sites_->create(lon_rad, lat_rad);
  if (sites_->find(v))
    sites_->move(v, *site);
  else
    sites_->join(*site, v);
}

std::size_t World::site_count() const {
  return sites_->all().size();
}

bool World::sites_at_rest() const {
  for (const auto& site : sites_->all())
    if (site->contact().any_awake()) return false;
  return true;
}

void World::land_vessel(Vessel& v, double lon_rad, double lat_rad, double heading_rad) {
  v.set_landed({lon_rad, lat_rad, heading_rad});
  hold_landed(v);
  if (auto shape = v.contact_shape())
    place_in_site(v, *shape);
  else if (v.walks())
    stand_in_site(v);
  update_telemetry(v, Vec3::Zero());
}

void World::stand_in_site(Vessel& v) {
  const Vec3 r_P = frames_.position_N_to_P(v.state().r_N, mjd());
  SurfaceSite* site = sites_->covering(r_P, false);
  SurfaceSites::Place p = sites_->find(v);
  if (!site) {
    if (p) p.member->leaving = true;
    return;
  }
  if (!p)
    p = sites_->join(*site, v);
  else if (p.site != site)
    p = sites_->move(v, *site);
  p.member->kinematic = true;
  p.member->leaving = false;
}

void World::place_at_rest(Vessel& v, double lon_rad, double lat_rad, double heading_rad,
                          double agl_m) {
  leave_site(v);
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

void World::leave_site(const Vessel& v) {
  // Every member leaves, one still flying above its site's ground too: a deleted vessel's
  // membership must not outlive it.
  const SurfaceSites::Place p = sites_->find(v);
  if (!p) return;
  if (p.member->body >= 0) {
    p.site->contact().remove_body(p.member->body);
    p.member->body = -1;
  }
  p.member->leaving = true;
}

void World::place_in_site(Vessel& v, const ContactBodyShape& shape) {
  // The pin is a first guess (level, CoM at its contact height over the ground); the site then
  // stands the body on its contacts and sends it to sleep.
  const SurfaceFix fix = *v.surface_fix();
  const double t = mjd();
  const Vec3 r_P = frames_.position_N_to_P(v.state().r_N, t);
  SurfaceSite* site = sites_->covering(r_P, false);
  if (!site) site = &sites_->create(fix.lon_rad, fix.lat_rad);
  if (const SurfaceSites::Place old = sites_->find(v); old && old.member->body >= 0) {
    old.site->contact().remove_body(old.member->body);
    old.member->body = -1;
  }
  SurfaceSites::Place p = sites_->find(v);
  p = p ? sites_->move(v, *site) : sites_->join(*site, v);
  SurfaceContact& sc = site->contact();
  const Mat3 R_NL = frames_.R_NP(t) * sc.R_PL();
  const Vec3 g_N = gravity_accel(v.state().r_N);
  const ContactBodyState b = stand(shape, sc, to_site(v.state(), sc), g_N.norm());
  p.member->body = sc.add_body(shape, b);
  p.member->touched = true;
  p.member->weight_L = R_NL.transpose() * (shape.mass_kg * g_N);
  sc.sleep(p.member->body);
  v.set_state(from_site(b, sc, frames_.R_NP(t)));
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

RigidState World::from_site(const ContactBodyState& e, const SurfaceContact& site,
                            const Mat3& R_NP) const {
  const Mat3 R_NL = R_NP * site.R_PL();
  const Vec3 spin = mars::MarsFrames::spin_N();
  RigidState s;
  s.r_N = R_NP * site.local_to_fixed(e.r_L);
  s.v_N = R_NL * e.v_L + spin.cross(s.r_N);
  s.q_NB = Quat(R_NL * e.q_LB.toRotationMatrix()).normalized();
  s.w_B = e.w_B + s.q_NB.conjugate() * spin;
  return s;
}

SiteMember* World::site_member_for(Vessel& v) {
  if (v.landed() || v.crashed()) return nullptr;
  const auto shape = v.contact_shape();
  if (!shape) return nullptr;
  const Telemetry& t = v.telemetry();
  SurfaceSites::Place p = sites_->find(v);
  if (!p) {
    if (t.agl_m > kBuildBelowM) return nullptr;
    const Vec3 r_P = frames_.position_N_to_P(v.state().r_N, mjd());
    SurfaceSite* site = sites_->covering(r_P, false);
    p = sites_->join(site ? *site : sites_->create(t.geo.lon_rad, t.geo.lat_rad), v);
  }
  SiteMember& m = *p.member;
  if (m.leaving) return &m;
  const double over_contact = t.agl_m - v.contact_height_m();
  if (m.body < 0 && over_contact < kEnterBelowM) {
    const Vec3 r_P = frames_.position_N_to_P(v.state().r_N, mjd());
    // Where there are bodies already, it joins them: things at one site touch.
    if (SurfaceSite* there = sites_->covering(r_P, true); there && there != p.site) {
      p = sites_->move(v, *there);
    }
    SurfaceContact& sc = p.site->contact();
    const Vec3 r_L = sc.fixed_to_local(r_P);
    if (sc.covers(r_L)) p.member->body = sc.add_body(*shape, to_site(v.state(), sc));
  } else if (m.body >= 0 && over_contact > kLeaveAboveM) {
    p.site->contact().remove_body(m.body);
    m.body = -1;
  }
  if (p.member->body < 0 && t.agl_m > kDropAboveM) p.member->leaving = true;
  return p.member;
}

void World::step_sites(std::int64_t steps) {
  const double h = options_.dt_s;
  const double t_end = mjd() + static_cast<double>(steps) * h / 86400.0;
  for (auto& site : sites_->all()) {
    SurfaceContact& sc = site->contact();
    // A body's own force wakes it; a sleeping site's bodies are all free of one.
    for (auto& [name, m] : site->members()) {
      m.moved = false;
      if (m.body >= 0 && (m.vessel->under_thrust() || m.vessel->moving_on_surface()))
        sc.wake(m.body);
    }
    if (sc.any_awake()) {
      // Fixed steps with the clock moving, as for a vessel flying under power in a chunk.
      const std::int64_t saved = step_count_;
      for (std::int64_t k = 0; k < steps; ++k) {
        step_site(*site, h);
        ++step_count_;
      }
      step_count_ = saved;
      sleep_if_settled(*site, mission_time_s() + static_cast<double>(steps) * h);
    } else {
      site->settling_since_s = mission_time_s();
    }
    // What slept through the chunk rides the planet from where it lies.
    const Mat3 R_NP = frames_.R_NP(t_end);
    for (auto& [name, m] : site->members()) {
      if (m.body >= 0 && !m.moved) m.vessel->set_state(from_site(sc.state(m.body), sc, R_NP));
    }
  }
  hand_over_leavers();
}

void World::hand_over_leavers() {
  // Gathered first: a hand-over moves members between sites and may make a site.
  std::vector<Vessel*> leaving;
  for (auto& site : sites_->all())
    for (auto& [name, m] : site->members())
      if (m.body >= 0 && !site->contact().covers(site->contact().state(m.body).r_L))
        leaving.push_back(m.vessel);
  for (Vessel* v : leaving) hand_over(*v);
}

void World::hand_over(Vessel& v) {
  // A vessel driving off its site's ground goes on in the site that covers it, or in a new one
  // made where it is, with its body's state (a drive never stops at a site's edge).
  SurfaceSites::Place p = sites_->find(v);
  const Vec3 r_P = frames_.position_N_to_P(v.state().r_N, mjd());
  SurfaceSite* to = sites_->covering(r_P, false);
  if (!to || to == p.site) {
    const mars::Geo g = mars::geo_from_fixed(r_P);
    to = &sites_->create(g.lon_rad, g.lat_rad);
    p = sites_->find(v);  // the list of sites grew
  }
  SurfaceContact& from_sc = p.site->contact();
  const ContactBodyState s_from = from_sc.state(p.member->body);
  from_sc.remove_body(p.member->body);
  p.member->body = -1;
  const auto shape = v.contact_shape();
  SurfaceSites::Place q = sites_->move(v, *to);
  SurfaceContact& sc = to->contact();
  const RigidState s = from_site(s_from, from_sc, frames_.R_NP(mjd()));
  q.member->body = sc.add_body(*shape, to_site(s, sc));
  if (auto wc = v.wheel_controls()) sc.set_wheel_controls(q.member->body, *wc);
}

void World::sleep_if_settled(SurfaceSite& site, double t_end_s) {
  SurfaceContact& sc = site.contact();
  for (auto& [name, m] : site.members()) {
    if (m.body < 0 || !sc.awake(m.body)) continue;
    const Vessel& v = *m.vessel;
    if (!v.landed() || v.under_thrust() || v.moving_on_surface() ||
        sc.state(m.body).v_L.norm() > kMaxCreepMps) {
      site.settling_since_s = t_end_s;
      return;
    }
  }
  if (t_end_s - site.settling_since_s < kSleepAfterS) return;
  for (auto& [name, m] : site.members())
    if (m.body >= 0 && sc.awake(m.body)) sc.sleep(m.body);
}

void World::step_site(SurfaceSite& site, double h) {
  // The same loads as in flight, integrated by Bullet in the site's frame L, which turns with
  // the planet (its Coriolis and centrifugal terms, under 0.02 m/s^2 here, are left out).
  SurfaceContact& sc = site.contact();
  const double t0 = mjd(), t1 = t0 + h / 86400.0;
  const Mat3 R_NL0 = frames_.R_NP(t0) * sc.R_PL();
  struct Moving {
    SiteMember* m;
    RigidState s0;
  };
  std::vector<Moving> moving;
  std::vector<std::pair<Vec3, Vec3>> loads(static_cast<std::size_t>(sc.body_ids()),
                                           {Vec3::Zero(), Vec3::Zero()});
  for (auto& [name, m] : site.members()) {
    if (m.body < 0) continue;
    const auto id = static_cast<std::size_t>(m.body);
    // A sleeping body's weight goes on, for the substep that may wake it.
    if (!sc.awake(m.body)) {
      loads[id] = {m.weight_L, Vec3::Zero()};
      continue;
    }
    Vessel& v = *m.vessel;
    const MassProperties mp = v.mass_properties();
    const EffectorContext ctx = effector_context(v, mp, h);
    prepare_effectors(v, ctx);
    const RigidState s0 = v.state();
    const Wrench w = wrench_on(v, ctx, s0);
    // Bullet holds the state while in contact (resetting it would restart its rest timer); only
    // the mass and legs are refreshed as propellant burns.
    if (auto shape = v.contact_shape()) sc.set_body_shape(m.body, *shape);
    if (auto wc = v.wheel_controls()) sc.set_wheel_controls(m.body, *wc);
    const Vec3 weight_N = mp.mass_kg * w.accel_N;
    m.weight_L = R_NL0.transpose() * weight_N;
    loads[id] = {R_NL0.transpose() * (s0.q_NB * w.force_B + weight_N), w.torque_B};
    moving.push_back({&m, s0});
  }
  sc.step(h, loads);
  const Mat3 R_NP1 = frames_.R_NP(t1);
  for (Moving& mv : moving) {
    Vessel& v = *mv.m->vessel;
    const RigidState s1 = from_site(sc.state(mv.m->body), sc, R_NP1);
    v.set_state(s1);
    finish_effectors(v);
    // The accelerometer: everything but gravity, ground reaction included.
    mv.m->accel_N = (s1.v_N - mv.s0.v_N) / h - gravity_accel(mv.s0.r_N);
    mv.m->moved = true;
  }
  // Bodies this step woke (something landed on them) move from now on.
  for (auto& [name, m] : site.members()) {
    if (m.body >= 0 && !m.moved && sc.awake(m.body)) {
      m.vessel->set_state(from_site(sc.state(m.body), sc, R_NP1));
      m.moved = true;
    }
  }
}

void World::settle_contact(Vessel& v, SurfaceSite& site, SiteMember& m) {
  SurfaceContact& sc = site.contact();
  const ContactReport rep = sc.report(m.body);
  StepContext ctx{*this, options_.dt_s};
  if (!m.touched && (rep.feet_in_contact > 0 || rep.hull_in_contact)) {
    m.touched = true;
    m.touched_t_s = mission_time_s();
    m.impact = v.telemetry();
    m.impact.v_vertical_mps = -rep.max_impact_speed_mps;
    v.on_ground_contact(ctx);
  }
  if (!m.touched) return;
  // A hull on the ground is a crash for a body on legs; a box has nothing but its hull.
  const auto shape = v.contact_shape();
  const bool on_legs = shape && !shape->feet_B.empty();
  bool crashed = (on_legs && rep.hull_touched) || rep.max_impact_speed_mps > v.crash_speed_mps();
  // A body that fell asleep is at rest, even one Bullet holds still on fewer than all its feet.
  const bool at_rest = rep.resting || !sc.awake(m.body);
  if (!crashed && !at_rest) {
    if (mission_time_s() - m.touched_t_s < kSettleWithinS) return;
    crashed = rep.tilt_rad > kMaxStandingTiltRad || v.telemetry().v_surface_H.norm() > kMaxCreepMps;
  }
  v.set_group_level(ThrusterGroup::Hover, 0.0);
  v.set_group_level(ThrusterGroup::Main, 0.0);
  v.controls() = {};
  v.set_nav_mode(NavMode::None);
  if (crashed) {
    v.set_crashed();
    sc.remove_body(m.body);
    m.body = -1;
    m.leaving = true;
  } else {
    // It stays a body of the site, held up by its own contacts.
    v.set_landed(fix_where(v.state()));
    update_telemetry(v, Vec3::Zero());
  }
  emit_event(v, crashed ? "crash" : "touchdown");
  events_.back().speed_mps = m.impact.v_surface_H.norm();  // as it hit, not as it came to rest
  v.on_touchdown(crashed, m.impact, ctx);
}

void World::rest_in_site(Vessel& v, SurfaceSite& site, SiteMember& m) {
  SurfaceContact& sc = site.contact();
  const ContactReport rep = sc.report(m.body);
  if (v.under_thrust() && rep.feet_in_contact == 0 && !rep.hull_in_contact) {
    // Off the ground under its own power: in flight again, its next touch a new touchdown.
    v.lift_off();
    m.touched = false;
    sc.reset_report(m.body);
    return;
  }
  v.set_landed(fix_where(v.state()));
}

void World::check_ground_contact(Vessel& v) {
  if (v.landed() || v.crashed()) return;
  const Telemetry& t = v.telemetry();
  if (t.agl_m > v.contact_height_m()) return;
  const double speed = t.v_surface_H.norm();
  v.set_landed(fix_where(v.state()));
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
  events_.back().speed_mps = speed;
  StepContext ctx{*this, options_.dt_s};
  v.on_touchdown(crashed, impact, ctx);
}

}  // namespace drm1
