// Tests of the deorbit program: the manual's section 11.1 figures and the predicted burn time,
// for activation the manual's way and at other times.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "world/gnc/deorbit_program.hpp"
#include "world/gnc/entry_predictor.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/orbit.hpp"
#include "world/physics/propagator.hpp"

namespace drm1 {
namespace {

constexpr double kEpochMjd = 54613.125;
constexpr double kMass = 90890.0;
constexpr double kR = mars::kReferenceRadiusM;
// The tutorial's target, Isidis Planitia; the orbit passes over it at kOverTargetS.
constexpr double kTargetLonDeg = 85.891;
constexpr double kTargetLatDeg = 2.590;
constexpr double kOverTargetS = 30000.0;

double period_200km() {
  return orbital_period_s(kR + 200e3);
}

// A 200 km circular orbit inclined 18.5 deg, over the target at kOverTargetS on a descending
// pass (heading south-east, as in the manual's tutorial), flown back ~1.1 orbits with J2 so that
// flying it forward again returns exactly over the target.
struct TestOrbit {
  mars::MarsFrames frames{kEpochMjd};
  GroundTarget target{kTargetLonDeg * kDegToRad, kTargetLatDeg* kDegToRad, 0.0};
  double t0 = 0.0;
  KeplerState s0;

  TestOrbit() {
    const double lon = target.lon_rad, lat = target.lat_rad;
    const double mjd = kEpochMjd + kOverTargetS / 86400.0;
    const Mat3 R = frames.R_NP(mjd) * mars::R_PH(lon, lat);
    const Vec3 r = frames.position_P_to_N(mars::fixed_from_geo({lon, lat, 200e3}), mjd);
    const double speed = std::sqrt(mars::kGM / r.norm());
    const double az = kPi - std::asin(std::cos(18.5 * kDegToRad) / std::cos(lat));
    const Vec3 v = R * Vec3(speed * std::cos(az), speed * std::sin(az), 0.0);
    t0 = kOverTargetS - 1.1 * period_200km();
    s0 = propagate_coast(r, v, t0 - kOverTargetS);
  }

  NavState nav_at(double t) const {
    const KeplerState s = propagate_coast(s0.r, s0.v, t - t0);
    NavState n;
    n.t_s = t;
    n.mjd = kEpochMjd + t / 86400.0;
    n.r_N = s.r;
    n.v_N = s.v;
    n.geo = mars::geo_from_fixed(frames.position_N_to_P(s.r, n.mjd));
    n.agl_m = n.geo.alt_m;
    n.mass_kg = kMass;
    return n;
  }

  // First time after t0 at which the latitude falls through the target's (descending).
  double target_latitude_time() const {
    double t = t0;
    double lat = nav_at(t).geo.lat_rad;
    for (;;) {
      const double lat_next = nav_at(t + 10.0).geo.lat_rad;
      if (lat >= target.lat_rad && lat_next < target.lat_rad) {
        return t + 10.0 * (lat - target.lat_rad) / (lat - lat_next);
      }
      lat = lat_next;
      t += 10.0;
    }
  }
};

// An independent check of a planned burn: the test's own retro burn (RK4, 0.05 s steps, mass
// flow, J2), then the coast with the general integrator down to 120 km, then the predictor.
struct CheckedBurn {
  EntryPrediction prediction;
  double duration_s = 0.0;
};
CheckedBurn fly_burn(const TestOrbit& o, double t_burn, const DeorbitEngine& eng) {
  const NavState n = o.nav_at(t_burn);
  Vec3 r = n.r_N, v = n.v_N;
  double m = kMass;
  const double mdot = eng.thrust_n / (eng.isp_s * kG0);
  double h = 0.05;
  double t = 0.0;
  auto acc = [&](const Vec3& rr, const Vec3& vv, double mm) {
    return Vec3(gravity_accel(rr, true) - eng.thrust_n / mm * vv.normalized());
  };
  // Ends on the periapsis goal by shrinking the step as it gets there: the glide downrange moves
  // some 80 km per m/s of burn, so even a 0.05 s overshoot would cost kilometres.
  while (h > 1e-5) {
    const Vec3 a1 = acc(r, v, m);
    const Vec3 a2 = acc(r + 0.5 * h * v, v + 0.5 * h * a1, m - 0.5 * h * mdot);
    const Vec3 a3 = acc(r + 0.5 * h * (v + 0.5 * h * a1), v + 0.5 * h * a2, m - 0.5 * h * mdot);
    const Vec3 a4 = acc(r + h * (v + 0.5 * h * a2), v + h * a3, m - h * mdot);
    const Vec3 r_new = r + h * v + (h * h / 6.0) * (a1 + a2 + a3);
    const Vec3 v_new = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (periapsis_radius(r_new, v_new) <= kR - 20e3) {
      h *= 0.1;
      continue;
    }
    r = r_new;
    v = v_new;
    m -= h * mdot;
    t += h;
  }
  // Down to the entry interface in 1 s coast steps.
  double tc = 0.0;
  while ((r.norm() - kR) > 120e3) {
    const KeplerState s = propagate_coast(r, v, 1.0);
    r = s.r;
    v = s.v;
    tc += 1.0;
  }
  NavState e;
  e.t_s = t_burn + t + tc;
  e.mjd = kEpochMjd + e.t_s / 86400.0;
  e.r_N = r;
  e.v_N = v;
  e.mass_kg = m;
  EntryPredictorConfig c;
  c.mass_kg = m;
  c.alpha_rad = 40.0 * kDegToRad;
  CheckedBurn out;
  out.prediction = predict_entry(e, o.frames, o.target, c);
  out.duration_s = t;
  return out;
}

TEST(DeorbitProgram, ManualFiguresForA200KmOrbit) {
  const TestOrbit o;
  DeorbitProgram p;
  p.activate(o.nav_at(o.target_latitude_time()), o.target, o.frames);
  const DeorbitStatus& s = p.status();
  std::printf(
      "v_p %.1f m/s, e %.4f, tau %.2f deg, d_free %.0f km, glide %.0f km, d_start %.0f km, "
      "entry %.1f m/s at %.2f deg, L/D %.2f\n",
      s.periapsis_speed_mps, s.eccentricity, s.entry_true_anomaly_deg, s.free_km, s.glide_km,
      s.manual_burn_at_km, s.entry_velocity_mps, s.entry_angle_deg, s.lift_to_drag);
  EXPECT_GT(s.entry_velocity_mps, 3450.0);
  EXPECT_LT(s.entry_velocity_mps, 3500.0);
  EXPECT_GT(s.entry_angle_deg, -2.5);
  EXPECT_LT(s.entry_angle_deg, -1.5);
  EXPECT_NEAR(s.lift_to_drag, 0.28, 0.01);
  // The glide is the manual's order (its HUD: 3376 km) and d_start sits between half an orbit
  // and a whole one.
  EXPECT_GT(s.glide_km, 2500.0);
  EXPECT_LT(s.glide_km, 4500.0);
  EXPECT_GT(s.manual_burn_at_km, kPi * kR / 1e3);
  EXPECT_LT(s.manual_burn_at_km, 2.0 * kPi * kR / 1e3);
  EXPECT_NEAR(s.so_far_km, 0.0, 1e-6);
}

void expect_good_burn(const TestOrbit& o, double t_activate, const char* what) {
  const DeorbitEngine engine{60000.0, 320.0};
  DeorbitProgram p;
  const NavState a = o.nav_at(t_activate);
  p.activate(a, o.target, o.frames, engine);
  const DeorbitStatus s = p.status();
  ASSERT_TRUE(s.solved) << what;
  ASSERT_TRUE(s.reachable) << what;
  EXPECT_GT(s.burn_time_s, t_activate + 100.0) << what;
  const CheckedBurn check = fly_burn(o, s.burn_time_s, engine);
  const double miss = check.prediction.miss_m;
  const double agree = mars::surface_distance_m(
      check.prediction.release_geo.lon_rad, check.prediction.release_geo.lat_rad,
      s.prediction.release_geo.lon_rad, s.prediction.release_geo.lat_rad);
  std::printf(
      "%s: activated at %.0f s, burn at %.1f s (%.1f s, %.1f m/s; manual point %.0f km, predicted "
      "%.0f km "
      "ahead), release %.0f s: planned miss %.0f m (%.0f long, %.0f cross), checked miss %.0f m, "
      "plan vs check %.0f m, burn %.1f vs %.1f s\n",
      what, t_activate, s.burn_time_s, s.burn_duration_s, s.burn_dv_mps, s.manual_burn_at_km,
      s.to_go_km, s.release_time_s, s.prediction.miss_m, s.prediction.downrange_m,
      s.prediction.crossrange_m, miss, agree, s.burn_duration_s, check.duration_s);
  EXPECT_LT(miss, 30e3) << what;
  EXPECT_LT(std::abs(s.prediction.downrange_m), 100.0) << what;
  EXPECT_LT(agree, 2000.0) << what;
  EXPECT_NEAR(s.burn_duration_s, check.duration_s, 0.5) << what;
  // The count-down runs with the orbit and the burn happens on time.
  EXPECT_FALSE(p.burn_now(s.burn_time_s - 1.0));
  const NavState later = o.nav_at(0.5 * (t_activate + s.burn_time_s));
  const DeorbitStatus u = p.update(later, o.frames);
  EXPECT_GT(u.so_far_km, 0.0);
  EXPECT_NEAR(u.so_far_km + u.to_go_km, s.to_go_km, 0.02 * s.to_go_km) << what;
  EXPECT_TRUE(p.burn_now(u.burn_time_s));
}

TEST(DeorbitProgram, ActivatedAtTargetLatitudeOneOrbitBefore) {
  const TestOrbit o;
  const double t = o.target_latitude_time();
  expect_good_burn(o, t, "manual activation");
  // The manual's own burn point, d_start along the orbit, for comparison (reported only: the
  // manual itself expects ~100 km).
  DeorbitProgram p;
  const NavState a = o.nav_at(t);
  p.activate(a, o.target, o.frames);
  const double rate = a.r_N.cross(a.v_N).norm() / a.r_N.squaredNorm() * kR;
  const double t_manual = t + p.status().manual_burn_at_km * 1e3 / rate;
  const CheckedBurn manual = fly_burn(o, t_manual, DeorbitEngine{});
  std::printf("burning at the manual's point (%.1f s later than predicted) misses by %.1f km\n",
              t_manual - p.burn_time_s(), manual.prediction.miss_m / 1e3);
  EXPECT_GT(manual.prediction.miss_m, p.status().prediction.miss_m);
}

TEST(DeorbitProgram, ActivatedAtRandomTimesInTheOrbitBefore) {
  const TestOrbit o;
  std::mt19937 rng(20240607);
  // Anywhere in the orbit before the pass, up to where the burn for it must begin.
  std::uniform_real_distribution<double> when(o.t0, kOverTargetS - 0.5 * period_200km());
  for (int i = 0; i < 3; ++i) expect_good_burn(o, when(rng), "random activation");
}

TEST(DeorbitProgram, ActivatedTooLateForAPassWaitsForALaterOne) {
  // A quarter orbit before the pass its burn point is behind us: the program must not plan a
  // burn in the past, and whatever later pass it picks must be honest about its reach.
  const TestOrbit o;
  const double t = kOverTargetS - 0.25 * period_200km();
  DeorbitProgram p;
  p.activate(o.nav_at(t), o.target, o.frames);
  const DeorbitStatus& s = p.status();
  std::printf("late activation: burn at %.0f s (%d orbits ahead), reachable %d, miss %.1f km\n",
              s.burn_time_s, s.orbits_ahead, s.reachable, s.prediction.miss_m / 1e3);
  EXPECT_GT(s.burn_time_s, kOverTargetS);
  if (s.solved && s.reachable) {
    const CheckedBurn check = fly_burn(o, s.burn_time_s, DeorbitEngine{});
    EXPECT_LT(check.prediction.miss_m, 30e3);
  }
}

}  // namespace
}  // namespace drm1
