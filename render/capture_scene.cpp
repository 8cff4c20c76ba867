// capture_scene: a flat copy of vessel states and configurations, taken between ticks.
#include "render/capture_scene.hpp"

#include <algorithm>
#include <cmath>

#include "world/gnc/hud.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/mars_time.hpp"
#include "world/mars/sites.hpp"
#include "world/world.hpp"

namespace drm1::render {
namespace {

VesselStatus status_of(FlightStatus s) {
  switch (s) {
    case FlightStatus::Landed:
      return VesselStatus::Landed;
    case FlightStatus::Orbiting:
      return VesselStatus::Orbiting;
    case FlightStatus::Flying:
      return VesselStatus::Flying;
    case FlightStatus::Crashed:
      return VesselStatus::Crashed;
  }
  return VesselStatus::Flying;
}

ThrusterSnapshot::Group group_of(ThrusterGroup g) {
  switch (g) {
    case ThrusterGroup::Main:
      return ThrusterSnapshot::Group::Main;
    case ThrusterGroup::Retro:
      return ThrusterSnapshot::Group::Retro;
    case ThrusterGroup::Hover:
      return ThrusterSnapshot::Group::Hover;
  }
  return ThrusterSnapshot::Group::Main;
}

// What only some classes have (a landing target, HUD pages), as each class describes it.
void capture_description(const World& world, const Vessel& v, VesselSnapshot& s,
                         const CaptureOptions& options) {
  s.parts = v.render_parts(world);
  const LandingReport landing = v.landing_report(world);
  if (landing.target && landing.target->lon_rad && landing.target->lat_rad) {
    const LandingAim& aim = *landing.target;
    TargetSnapshot ts;
    ts.name = aim.name;
    ts.lon_rad = *aim.lon_rad;
    ts.lat_rad = *aim.lat_rad;
    ts.elevation_m = aim.elevation_m;
    ts.r_P = mars::fixed_from_geo({ts.lon_rad, ts.lat_rad, ts.elevation_m});
    s.target = std::move(ts);
  }
  if (!options.hud_for.empty() && options.hud_for == v.name()) {
    for (const HudPanel& p : v.hud(world)) {
      if (!s.hud_text.empty()) s.hud_text += "\n";
      s.hud_text += format_hud(p);
    }
  }
}

}  // namespace

std::string_view to_string(VesselStatus s) {
  switch (s) {
    case VesselStatus::Landed:
      return "landed";
    case VesselStatus::Orbiting:
      return "orbiting";
    case VesselStatus::Flying:
      return "flying";
    case VesselStatus::Crashed:
      return "crashed";
  }
  return "flying";
}

const VesselSnapshot* SceneSnapshot::find(std::string_view name) const {
  for (const auto& v : vessels)
    if (v.name == name) return &v;
  return nullptr;
}

double stagnation_heat_flux_wm2(double dynamic_pressure_pa, double airspeed_mps) {
  if (airspeed_mps < 1.0 || dynamic_pressure_pa <= 0.0) return 0.0;
  const double rho = 2.0 * dynamic_pressure_pa / (airspeed_mps * airspeed_mps);
  return 1.9027e-4 * std::sqrt(rho) * airspeed_mps * airspeed_mps * airspeed_mps;
}

double entry_glow(double heat_flux_wm2) {
  // Shock-layer radiance rises steeply with heating: invisible below ~2 W/cm^2, full at 8 W/cm^2
  // (the tutorial entry peaks near 11 W/cm^2).
  constexpr double kOnsetWm2 = 2.0e4;
  constexpr double kFullWm2 = 8.0e4;
  const double x = std::clamp((heat_flux_wm2 - kOnsetWm2) / (kFullWm2 - kOnsetWm2), 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

SceneSnapshot capture_scene(const World& world, const CaptureOptions& options) {
  SceneSnapshot snap;
  snap.t_s = world.mission_time_s();
  snap.mjd = world.mjd();
  snap.tick = world.step_count();
  const mars::MarsFrames& frames = world.frames();
  snap.R_NP = frames.R_NP(snap.mjd);
  snap.sun_P = mars::sun_direction_fixed(snap.mjd).normalized();
  snap.sun_N = snap.R_NP * snap.sun_P;
  const Mat3 R_PN = snap.R_NP.transpose();
  const Quat q_PN(R_PN);

  snap.vessels.reserve(world.vessels().size());
  for (const auto& vp : world.vessels()) {
    const Vessel& v = *vp;
    VesselSnapshot& s = snap.vessels.emplace_back();
    s.name = v.name();
    s.class_name = std::string(v.class_name());
    s.status = status_of(v.status());
    const RigidState& st = v.state();
    s.r_N = st.r_N;
    s.v_N = st.v_N;
    s.q_NB = st.q_NB;
    s.r_P = R_PN * st.r_N;
    s.v_ground_P = frames.velocity_N_to_P(st.r_N, st.v_N, snap.mjd);
    s.q_PB = (q_PN * st.q_NB).normalized();
    const Telemetry& tm = v.telemetry();
    s.geo = tm.geo;
    s.agl_m = tm.agl_m;
    s.airspeed_mps = tm.airspeed_mps;
    s.dynamic_pressure_pa = tm.dynamic_pressure_pa;
    s.mach = tm.mach;
    s.mass_kg = v.mass_kg();
    s.heat_flux_wm2 = stagnation_heat_flux_wm2(tm.dynamic_pressure_pa, tm.airspeed_mps);
    s.glow = entry_glow(s.heat_flux_wm2);
    s.thrusters.reserve(v.thrusters().size());
    for (const Thruster& t : v.thrusters()) {
      ThrusterSnapshot ts;
      ts.group = group_of(t.group);
      ts.position_B = t.position_B;
      ts.direction_B = t.direction_B;
      ts.level = t.enabled ? std::clamp(t.level, 0.0, 1.0) : 0.0;
      double& group_max = ts.group == ThrusterSnapshot::Group::Main    ? s.main_level
                          : ts.group == ThrusterSnapshot::Group::Retro ? s.retro_level
                                                                       : s.hover_level;
      group_max = std::max(group_max, ts.level);
      s.thrusters.push_back(ts);
    }
    capture_description(world, v, s, options);
  }

  for (const mars::Site& site : mars::known_sites()) {
    BaseSnapshot b;
    b.name = std::string(site.name);
    b.lon_rad = site.lon_deg * kDegToRad;
    b.lat_rad = site.lat_deg * kDegToRad;
    b.elevation_m = site.elevation_m;
    b.r_P = mars::fixed_from_geo({b.lon_rad, b.lat_rad, b.elevation_m});
    snap.bases.push_back(std::move(b));
  }
  return snap;
}

}  // namespace drm1::render
