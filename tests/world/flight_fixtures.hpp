// Test fixtures: a DRM1 cargo lander placed in flight over the Isidis plains.
#pragma once

#include <cmath>
#include <memory>

#include "world/mars/terrain.hpp"
#include "world/vessels/drm1_lander.hpp"
#include "world/vessels/registry.hpp"
#include "world/world.hpp"

namespace drm1::fixtures {

/// A world with one cargo lander named "lander" at `agl` over 80 E, 2.59 N, flying east at
/// `speed` along flight path angle `fpa_deg`, nose on the flight path and belly down.
inline std::unique_ptr<World> lander_in_flight(double agl, double speed, double fpa_deg,
                                               std::optional<LandingTarget> target = std::nullopt) {
  auto w = std::make_unique<World>(54613.125);
  auto v = create_vessel("DRM1_cargo", "lander");
  const double lon = 80.0 * kDegToRad, lat = 2.59 * kDegToRad;
  const double alt = mars::terrain_elevation_m(lon, lat) + agl;
  const Vec3 r_P = mars::fixed_from_geo({lon, lat, alt});
  const Mat3 H = mars::R_PH(lon, lat);
  const double g = fpa_deg * kDegToRad;
  const Vec3 v_P = speed * (std::cos(g) * H.col(1) + std::sin(g) * H.col(2));
  RigidState s;
  s.r_N = w->frames().position_P_to_N(r_P, w->mjd());
  s.v_N = w->frames().velocity_P_to_N(r_P, v_P, w->mjd());
  Mat3 m;
  m.col(0) = w->frames().R_NP(w->mjd()) * v_P.normalized();
  m.col(2) = -(w->frames().R_NP(w->mjd()) * H.col(2));
  m.col(2) = (m.col(2) - m.col(2).dot(m.col(0)) * m.col(0)).normalized();
  m.col(1) = m.col(2).cross(m.col(0));
  s.q_NB = Quat(m);
  v->set_state(s);
  if (target) static_cast<Drm1Lander&>(*v).set_target(*target);
  w->add_vessel(std::move(v)).populate(*w);  // its MAV and rover aboard
  return w;
}

inline Drm1Lander& lander(World& w) { return static_cast<Drm1Lander&>(*w.find_vessel("lander")); }

}  // namespace drm1::fixtures
