// Tests of the entry predictor against independent fine-step integrations, and of the entry
// guidance (predictor-corrector, range trigger, the manual's programmes) in a closed loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <vector>

#include "world/gnc/entry_guidance.hpp"
#include "world/gnc/entry_predictor.hpp"
#include "world/gnc/onboard_atmosphere.hpp"
#include "world/mars/atmosphere.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"
#include "world/physics/biconic_aero.hpp"
#include "world/physics/gravity.hpp"
#include "world/vessels/drm1_edl_figures.hpp"

namespace drm1 {
namespace {

constexpr double kEpochMjd = 54613.125;
constexpr double kMass = 90890.0;
constexpr double kR = mars::kReferenceRadiusM;
constexpr double kAlpha = 40.0 * kDegToRad;

// ---------------------------------------------------------------------------------------------
// A test-local 3-DOF "truth": its own integrator, its own event logic and air data, written
// apart from the predictor so that the two can check each other.

struct TruthModel {
  /// Density at an altitude above the sphere.
  std::function<double(double)> density;
  double lift_scale = 1.0;
  double drag_scale = 1.0;
  double mass_kg = kMass;
  double step_s = 0.05;
  /// Bank and trim follow their commands at these rates (<= 0: at once).
  double bank_rate_rad_s = 10.0 * kDegToRad;
  double alpha_rate_rad_s = 2.0 * kDegToRad;
  double target_elevation_m = 0.0;
  double rcs_accel_max_mps2 = 0.5;
  bool accelerometer = true;
};

struct Control {
  double bank_rad = 0.0;
  double alpha_rad = kAlpha;
  double chute_agl_m = edl::kNominalChuteAglM;
  bool deploy_chutes = false;
  double lateral_accel_mps2 = 0.0;  // + to the right of the flight path
  bool chutes_on_command = false;   // guidance says when (deploy_chutes); else at chute_agl_m
};

struct TruthResult {
  bool released = false;
  mars::Geo chute_geo;
  mars::Geo release_geo;
  double chute_time_s = 0.0;
  double release_time_s = 0.0;
  double chute_speed_mps = 0.0;
  double max_g = 0.0;
  double deploy_agl_m = 0.0;
  int bank_reversals = 0;
};

struct TruthState {
  Vec3 r, v;
  double t = 0.0;
  double bank = 0.0;
  double alpha = kAlpha;
  bool flipping = false;
  double flip_t0 = 0.0;
  bool chute = false;
  double chute_t0 = 0.0;
};

Vec3 omega_N() {
  return Vec3(0.0, 0.0, mars::kSiderealRateRadS);
}

// Aerodynamic acceleration (N components) and the lift direction used, at the given controls.
double flip_blend(const TruthState& s, double t) {
  return s.flipping ? edl::backflip_progress(t - s.flip_t0) : 0.0;
}

// The vehicle's trim walks to 180 deg over the flip, through broadside.
double flown_alpha(const TruthState& s, double t) {
  return edl::backflip_trim_rad(s.alpha, flip_blend(s, t));
}

Vec3 aero_accel(const TruthModel& m, const TruthState& s, const Vec3& r, const Vec3& v, double t,
                Vec3* lift_dir_out = nullptr) {
  const Vec3 va = v - omega_N().cross(r);
  const double speed = va.norm();
  if (speed < 1e-3) return Vec3::Zero();
  const Vec3 vh = va / speed;
  const double q = 0.5 * m.density(r.norm() - kR) * speed * speed;
  const double blend = flip_blend(s, t);
  const AeroCoefficients c = biconic_coefficients(flown_alpha(s, t));
  double cda = (1.0 - blend) * c.cd * kBiconicReferenceAreaM2 * m.drag_scale +
               blend * kFlippedDragAreaM2 * m.drag_scale;
  if (s.chute) cda += edl::chute_drag_area_m2(t - s.chute_t0);
  const Vec3 up = r.normalized();
  const Vec3 up_perp = (up - up.dot(vh) * vh).normalized();
  const Vec3 right = vh.cross(up_perp);
  const Vec3 lift_dir = std::cos(s.bank) * up_perp + std::sin(s.bank) * right;
  if (lift_dir_out) *lift_dir_out = lift_dir;
  const double cla = (1.0 - blend) * c.cl * kBiconicReferenceAreaM2 * m.lift_scale;
  return (q / m.mass_kg) * (-cda * vh + cla * lift_dir);
}

// The sensed state a perfect navigation system would give the flight software.
NavState navigate(const mars::MarsFrames& frames, const TruthModel& m, const TruthState& s,
                  const Vec3& a_nongrav_N) {
  NavState n;
  n.t_s = s.t;
  n.mjd = kEpochMjd + s.t / 86400.0;
  n.r_N = s.r;
  n.v_N = s.v;
  const Vec3 r_P = frames.position_N_to_P(s.r, n.mjd);
  n.geo = mars::geo_from_fixed(r_P);
  n.agl_m = n.geo.alt_m - m.target_elevation_m;
  n.v_surface_H = mars::R_PH(n.geo.lon_rad, n.geo.lat_rad).transpose() *
                  frames.velocity_N_to_P(s.r, s.v, n.mjd);
  n.mass_kg = kMass;  // the flight computer's book value, not the dispersed truth
  // Body axes from the trim and bank: the flow lies in the body x-z plane at angle alpha, and
  // the lift is body y crossed with the flow (the aeroshell's convention).
  const Vec3 va = s.v - omega_N().cross(s.r);
  Vec3 lift_dir;
  TruthState st = s;
  st.flipping = false;
  st.chute = false;
  aero_accel(m, st, s.r, s.v, s.t, &lift_dir);
  const Vec3 vh = va.normalized();
  const double alpha = flown_alpha(s, s.t);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Mat3 R_NB;
  R_NB.col(0) = ca * vh + sa * lift_dir;
  R_NB.col(2) = sa * vh - ca * lift_dir;
  R_NB.col(1) = R_NB.col(2).cross(R_NB.col(0));
  n.q_NB = Quat(R_NB);
  n.accel_nongrav_B = m.accelerometer ? Vec3(R_NB.transpose() * a_nongrav_N) : Vec3::Zero();
  return n;
}

using Controller = std::function<Control(const NavState&, double dt)>;

// Flies from (r0, v0) to the lander's release, with RK4 steps of m.step_s, asking `controller`
// for commands every `control_period_s`.
TruthResult fly(const mars::MarsFrames& frames, const TruthModel& m, const Vec3& r0, const Vec3& v0,
                const Controller& controller, double control_period_s, Control initial = {}) {
  TruthResult out;
  TruthState s;
  s.r = r0;
  s.v = v0;
  s.alpha = initial.alpha_rad;
  s.bank = initial.bank_rad;
  Control cmd = initial;
  double next_control = 0.0;
  double last_sign = 0.0;
  const double ground = kR + m.target_elevation_m;
  double rcs = 0.0;
  Vec3 a_nongrav = aero_accel(m, s, s.r, s.v, s.t);
  while (s.t < 4000.0) {
    if (s.t >= next_control - 1e-9) {
      cmd = controller(navigate(frames, m, s, a_nongrav), control_period_s);
      next_control += control_period_s;
    }
    const double h = m.step_s;
    // Actuators: rate-limited bank and trim; sideways RCS translation.
    auto follow = [h](double x, double target, double rate) {
      if (rate <= 0.0) return target;
      return x + std::clamp(target - x, -rate * h, rate * h);
    };
    s.bank = follow(s.bank, cmd.bank_rad, m.bank_rate_rad_s);
    s.alpha = follow(s.alpha, cmd.alpha_rad, m.alpha_rate_rad_s);
    if (s.bank * last_sign < 0.0) ++out.bank_reversals;
    if (std::abs(s.bank) > 1e-3) last_sign = s.bank;
    rcs = std::clamp(cmd.lateral_accel_mps2, -m.rcs_accel_max_mps2, m.rcs_accel_max_mps2);
    // Events, on the height above the target's ground (a flat site).
    const double agl = s.r.norm() - ground;
    if (!s.flipping && (agl <= cmd.chute_agl_m + edl::kBackflipAboveChuteM || cmd.deploy_chutes)) {
      s.flipping = true;
      s.flip_t0 = s.t;
    }
    if (!s.chute && (cmd.chutes_on_command ? cmd.deploy_chutes : agl <= cmd.chute_agl_m)) {
      s.chute = true;
      s.chute_t0 = s.t;
      out.chute_time_s = s.t;
      out.chute_geo = mars::geo_from_fixed(frames.position_N_to_P(s.r, kEpochMjd + s.t / 86400.0));
      out.chute_speed_mps = (s.v - omega_N().cross(s.r)).norm();
      out.deploy_agl_m = agl;
    }
    auto deriv = [&](const Vec3& r, const Vec3& v, double t, Vec3& a_ng) {
      a_ng = aero_accel(m, s, r, v, t);
      if (rcs != 0.0) {
        const Vec3 vh = (v - omega_N().cross(r)).normalized();
        const Vec3 up_perp = (r.normalized() - r.normalized().dot(vh) * vh).normalized();
        a_ng += rcs * vh.cross(up_perp);
      }
      return Vec3(gravity_accel(r, true) + a_ng);
    };
    Vec3 a1n, a2n, a3n, a4n;
    const Vec3 k1 = deriv(s.r, s.v, s.t, a1n);
    const Vec3 k2 = deriv(s.r + 0.5 * h * s.v, s.v + 0.5 * h * k1, s.t + 0.5 * h, a2n);
    const Vec3 v2 = s.v + 0.5 * h * k1;
    const Vec3 v3 = s.v + 0.5 * h * k2;
    const Vec3 k3 = deriv(s.r + 0.5 * h * v2, v3, s.t + 0.5 * h, a3n);
    const Vec3 v4 = s.v + h * k3;
    const Vec3 k4 = deriv(s.r + h * v3, v4, s.t + h, a4n);
    const Vec3 r_new = s.r + (h / 6.0) * (s.v + 2.0 * v2 + 2.0 * v3 + v4);
    const Vec3 v_new = s.v + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    out.max_g = std::max(out.max_g, a1n.norm() / kG0);
    const double agl_new = r_new.norm() - ground;
    if (s.chute && agl_new <= edl::kLanderReleaseAglM) {
      const double f = (agl - edl::kLanderReleaseAglM) / (agl - agl_new);
      const Vec3 r_rel = s.r + f * (r_new - s.r);
      const double t_rel = s.t + f * h;
      out.released = true;
      out.release_time_s = t_rel;
      out.release_geo =
          mars::geo_from_fixed(frames.position_N_to_P(r_rel, kEpochMjd + t_rel / 86400.0));
      return out;
    }
    s.r = r_new;
    s.v = v_new;
    s.t += h;
    a_nongrav = a4n;
    if (agl_new <= 0.0) break;
  }
  return out;
}

double energy_of(const Vec3& r, const Vec3& v) {
  return 0.5 * (v - omega_N().cross(r)).squaredNorm() - mars::kGM / r.norm();
}

// Entry state: altitude, inertial speed, inertial flight path angle and heading at (lon, lat).
struct EntryState {
  Vec3 r, v;
};
EntryState entry_state(const mars::MarsFrames& frames, double lon_deg, double lat_deg, double alt_m,
                       double speed_mps, double fpa_deg, double heading_deg) {
  const double lon = lon_deg * kDegToRad, lat = lat_deg * kDegToRad;
  const Vec3 r_P = mars::fixed_from_geo({lon, lat, alt_m});
  const Mat3 H = mars::R_PH(lon, lat);
  const double g = fpa_deg * kDegToRad, hd = heading_deg * kDegToRad;
  const Vec3 v_H(speed_mps * std::cos(g) * std::cos(hd), speed_mps * std::cos(g) * std::sin(hd),
                 speed_mps * std::sin(g));
  const Mat3 R = frames.R_NP(kEpochMjd);
  return {R * r_P, R * (H * v_H)};
}

// The point `dist_m` from (lon, lat) along `bearing` on the sphere.
mars::Geo destination(const mars::Geo& from, double bearing_rad, double dist_m) {
  const double d = dist_m / kR;
  const double lat = std::asin(std::sin(from.lat_rad) * std::cos(d) +
                               std::cos(from.lat_rad) * std::sin(d) * std::cos(bearing_rad));
  const double lon =
      from.lon_rad + std::atan2(std::sin(bearing_rad) * std::sin(d) * std::cos(from.lat_rad),
                                std::cos(d) - std::sin(from.lat_rad) * std::sin(lat));
  return {lon, lat, 0.0};
}

double distance(const mars::Geo& a, const mars::Geo& b) {
  return mars::surface_distance_m(a.lon_rad, a.lat_rad, b.lon_rad, b.lat_rad);
}

double distance(const mars::Geo& a, const GroundTarget& b) {
  return mars::surface_distance_m(a.lon_rad, a.lat_rad, b.lon_rad, b.lat_rad);
}

NavState nav_of(const mars::MarsFrames& frames, const Vec3& r, const Vec3& v, double t = 0.0) {
  NavState n;
  n.t_s = t;
  n.mjd = kEpochMjd + t / 86400.0;
  n.r_N = r;
  n.v_N = v;
  n.geo = mars::geo_from_fixed(frames.position_N_to_P(r, n.mjd));
  n.agl_m = n.geo.alt_m;
  n.mass_kg = kMass;
  return n;
}

double onboard_density(double alt_m) { return OnboardAtmosphere::density_kgm3(alt_m); }

// The scenario of the manual's tutorial, roughly: 120 km, 3.5 km/s, -1.9 deg, heading south-east
// toward Isidis Planitia.
EntryState tutorial_entry(const mars::MarsFrames& frames, double fpa_deg = -1.9) {
  return entry_state(frames, 62.0, 14.0, 120e3, 3500.0, fpa_deg, 115.0);
}

// ---------------------------------------------------------------------------------------------
// Predictor

TEST(EntryPredictor, AgreesWithFineStepIntegrationOfTheSameModels) {
  const mars::MarsFrames frames(kEpochMjd);
  const EntryState e = tutorial_entry(frames);
  const GroundTarget target{85.891 * kDegToRad, 2.59 * kDegToRad, 0.0};
  for (const double bank_deg : {0.0, 40.0, -70.0}) {
    EntryPredictorConfig cfg;
    cfg.mass_kg = kMass;
    cfg.alpha_rad = kAlpha;
    cfg.bank_start_rad = bank_deg * kDegToRad;
    cfg.bank_end_rad = 0.5 * bank_deg * kDegToRad;
    const NavState nav = nav_of(frames, e.r, e.v);
    const EntryPrediction p = predict_entry(nav, frames, target, cfg);
    ASSERT_TRUE(p.reached_chute);

    // The same bank law as the predictor: linear in energy to the manual's back-flip point.
    const double e0 = energy_of(e.r, e.v);
    const double e_end = 0.5 * 1200.0 * 1200.0 - mars::kGM / (kR + 12500.0);
    TruthModel m;
    m.density = onboard_density;
    m.step_s = 0.01;
    m.bank_rate_rad_s = 0.0;
    m.alpha_rate_rad_s = 0.0;
    const TruthResult ref = fly(
        frames, m, e.r, e.v,
        [&](const NavState& n, double) {
          Control c;
          const double f = std::clamp((e0 - energy_of(n.r_N, n.v_N)) / (e0 - e_end), 0.0, 1.0);
          c.bank_rad = cfg.bank_start_rad + f * (cfg.bank_end_rad - cfg.bank_start_rad);
          return c;
        },
        0.01, Control{cfg.bank_start_rad, kAlpha, 10000.0, false, 0.0});
    ASSERT_TRUE(ref.released);
    const double d_chute = distance(p.chute_geo, ref.chute_geo);
    const double d_release = distance(p.release_geo, ref.release_geo);
    std::printf(
        "bank %5.1f: glide %.1f km, chute at %.1f s (ref %.1f s), %.0f m/s, max g %.2f (ref %.2f), "
        "chute point off by %.1f m, release off by %.1f m, %d steps\n",
        bank_deg, p.glide_m / 1e3, p.time_to_chute_s, ref.chute_time_s, p.chute_speed_mps, p.max_g,
        ref.max_g, d_chute, d_release, p.steps);
    EXPECT_LT(d_chute, 200.0);
    EXPECT_LT(d_release, 200.0);
    EXPECT_NEAR(p.time_to_chute_s, ref.chute_time_s, 2.0);
    EXPECT_NEAR(p.max_g, ref.max_g, 0.05 * ref.max_g);
  }
}

TEST(EntryPredictor, AgreesWithTruthWhenTheModelsAgree) {
  // The truth flies Orbiter's layered atmosphere, dispersed by 15 %, reshaped to the on-board
  // profile (so the models agree up to that scale), with dispersed lift, drag and mass. Told the
  // scales, the predictor must land where the truth does.
  const mars::MarsFrames frames(kEpochMjd);
  const EntryState e = tutorial_entry(frames);
  const GroundTarget target{85.891 * kDegToRad, 2.59 * kDegToRad, 0.0};
  mars::AtmosphereDispersion ad;
  ad.density_scale = 1.15;
  const mars::OrbiterMarsAtmosphere dispersed(ad), nominal;
  TruthModel m;
  m.density = [&](double alt) {
    return dispersed.at_altitude(alt).density_kgm3 * onboard_density(alt) /
           nominal.at_altitude(alt).density_kgm3;
  };
  m.lift_scale = 0.92;
  m.drag_scale = 1.07;
  m.mass_kg = 1.015 * kMass;
  m.step_s = 0.02;
  m.bank_rate_rad_s = 0.0;
  m.alpha_rate_rad_s = 0.0;
  const double bank = 30.0 * kDegToRad;
  const TruthResult truth = fly(
      frames, m, e.r, e.v,
      [&](const NavState&, double) {
        return Control{bank, kAlpha, 10000.0, false, 0.0};
      },
      1.0, Control{bank, kAlpha, 10000.0, false, 0.0});
  ASSERT_TRUE(truth.released);

  EntryPredictorConfig cfg;
  cfg.mass_kg = m.mass_kg;
  cfg.alpha_rad = kAlpha;
  cfg.bank_start_rad = cfg.bank_end_rad = bank;
  cfg.density_scale = ad.density_scale;  // the truth/on-board ratio
  cfg.lift_scale = m.lift_scale;
  cfg.drag_scale = m.drag_scale;
  const EntryPrediction p = predict_entry(nav_of(frames, e.r, e.v), frames, target, cfg);
  const double d = distance(p.release_geo, truth.release_geo);
  std::printf(
      "truth-matched prediction: release off by %.1f m, chute point by %.1f m, time %.1f vs %.1f "
      "s\n",
      d, distance(p.chute_geo, truth.chute_geo), p.time_to_release_s, truth.release_time_s);
  EXPECT_LT(distance(p.chute_geo, truth.chute_geo), 200.0);
  EXPECT_LT(d, 200.0);
  EXPECT_NEAR(p.time_to_release_s, truth.release_time_s, 2.0);

  // Told nothing, the predictor is off by the model error (reported, not asserted).
  EntryPredictorConfig plain = cfg;
  plain.density_scale = plain.lift_scale = plain.drag_scale = 1.0;
  plain.mass_kg = kMass;
  const EntryPrediction q = predict_entry(nav_of(frames, e.r, e.v), frames, target, plain);
  std::printf("untold prediction: release off by %.1f km\n",
              distance(q.release_geo, truth.release_geo) / 1e3);
}

TEST(EntryPredictor, PicksUpAFlightAlreadyFlippedOrUnderCanopies) {
  // States along a truth flight, after the back-flip began and after the canopies opened: told
  // how long ago, the predictor must still land where the truth does.
  const mars::MarsFrames frames(kEpochMjd);
  const EntryState e = tutorial_entry(frames);
  const GroundTarget target{85.891 * kDegToRad, 2.59 * kDegToRad, 0.0};
  TruthModel m;
  m.density = onboard_density;
  m.step_s = 0.01;
  m.bank_rate_rad_s = 0.0;
  m.alpha_rate_rad_s = 0.0;
  std::vector<NavState> samples;
  double flip_t = -1.0;
  const TruthResult truth = fly(
      frames, m, e.r, e.v,
      [&](const NavState& n, double) {
        if (flip_t < 0.0 && n.agl_m <= 12500.0) flip_t = n.t_s;
        if (flip_t >= 0.0 && (samples.size() == 0 ? n.t_s >= flip_t + 10.0
                                                  : samples.size() == 1 && n.agl_m <= 8000.0))
          samples.push_back(n);
        return Control{};
      },
      0.01);
  ASSERT_TRUE(truth.released);
  ASSERT_EQ(samples.size(), 2u);
  EntryPredictorConfig cfg;
  cfg.mass_kg = kMass;
  cfg.alpha_rad = kAlpha;
  cfg.flip_elapsed_s = samples[0].t_s - flip_t;
  const EntryPrediction flipping = predict_entry(samples[0], frames, target, cfg);
  cfg.flip_elapsed_s = samples[1].t_s - flip_t;
  cfg.chute_elapsed_s = samples[1].t_s - truth.chute_time_s;
  const EntryPrediction hanging = predict_entry(samples[1], frames, target, cfg);
  EXPECT_LT(distance(flipping.release_geo, truth.release_geo), 50.0);
  EXPECT_LT(distance(flipping.chute_geo, truth.chute_geo), 50.0);
  EXPECT_NEAR(samples[0].t_s + flipping.time_to_release_s, truth.release_time_s, 0.5);
  EXPECT_LT(distance(hanging.release_geo, truth.release_geo), 20.0);
  EXPECT_NEAR(samples[1].t_s + hanging.time_to_release_s, truth.release_time_s, 0.5);
}

TEST(EntryPredictor, AnOrbitNeverReachesTheChutes) {
  const mars::MarsFrames frames(kEpochMjd);
  const double r = kR + 200e3;
  NavState n = nav_of(frames, Vec3(r, 0, 0), Vec3(0, std::sqrt(mars::kGM / r), 0));
  EntryPredictorConfig cfg;
  cfg.mass_kg = kMass;
  cfg.alpha_rad = kAlpha;
  const EntryPrediction p = predict_entry(n, frames, {0.0, 0.0, 0.0}, cfg);
  EXPECT_FALSE(p.reached_chute);
  EXPECT_TRUE(std::isfinite(p.downrange_m));
}

TEST(EntryPredictor, RangeSplitSigns) {
  // From the equator at 0 E toward a target at 10 E: a point beyond it and to the south is long
  // and to the right.
  const mars::Geo from{0.0, 0.0, 0.0};
  const GroundTarget target{10.0 * kDegToRad, 0.0, 0.0};
  const double m_per_rad = kR;
  const RangeSplit s = split_range(from, target, {10.2 * kDegToRad, -0.1 * kDegToRad, 0.0});
  EXPECT_NEAR(s.downrange_m, 0.2 * kDegToRad * m_per_rad, 50.0);
  EXPECT_NEAR(s.crossrange_m, 0.1 * kDegToRad * m_per_rad, 50.0);
  const RangeSplit t = split_range(from, target, {9.9 * kDegToRad, 0.05 * kDegToRad, 0.0});
  EXPECT_LT(t.downrange_m, 0.0);
  EXPECT_LT(t.crossrange_m, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Guidance, closed loop: the test-local truth flies Orbiter's atmosphere (not the on-board one),
// dispersed, with bank and trim following the commands at 10 and 2 deg/s.

struct Dispersion {
  double density_scale = 1.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 1;
  double lift_scale = 1.0;
  double drag_scale = 1.0;
  double mass_scale = 1.0;
  double dfpa_deg = 0.0;
};

TruthModel orbiter_truth(const Dispersion& d) {
  mars::AtmosphereDispersion ad;
  ad.density_scale = d.density_scale;
  ad.noise_sigma = d.noise_sigma;
  ad.seed = d.seed;
  const mars::OrbiterMarsAtmosphere atm(ad);
  TruthModel m;
  m.density = [atm](double alt) { return atm.at_altitude(alt).density_kgm3; };
  m.lift_scale = d.lift_scale;
  m.drag_scale = d.drag_scale;
  m.mass_kg = kMass * d.mass_scale;
  return m;
}

Control to_control(const EntryCommand& c) {
  Control k;
  k.bank_rad = c.bank_rad;
  k.alpha_rad = c.alpha_rad;
  k.chute_agl_m = c.chute_agl_m;
  k.deploy_chutes = c.deploy_chutes;
  k.chutes_on_command = true;
  k.lateral_accel_mps2 = c.lateral_accel_mps2;
  return k;
}

struct Scenario {
  mars::MarsFrames frames{kEpochMjd};
  EntryState entry;
  mars::Geo start;
  GroundTarget target;
  RangeSplit unguided;  // nominal truth, lift up, 40 deg
};

// A target `long_m` short of where the un-guided nominal flight releases (so that flight is
// long by long_m) and `cross_m` to its left (so that it is cross by +cross_m, to the right).
Scenario make_scenario(double long_m, double cross_m) {
  Scenario s;
  s.entry = tutorial_entry(s.frames);
  s.start = mars::geo_from_fixed(s.frames.position_N_to_P(s.entry.r, kEpochMjd));
  const TruthResult u = fly(
      s.frames, orbiter_truth({}), s.entry.r, s.entry.v,
      [](const NavState&, double) { return Control{}; }, 1.0);
  const double back = mars::initial_bearing_rad(u.release_geo.lon_rad, u.release_geo.lat_rad,
                                                s.start.lon_rad, s.start.lat_rad);
  const mars::Geo on_track = destination(u.release_geo, back, long_m);
  const double forward = mars::initial_bearing_rad(on_track.lon_rad, on_track.lat_rad,
                                                   s.start.lon_rad, s.start.lat_rad) +
                         kPi;
  const mars::Geo t = destination(on_track, forward - 0.5 * kPi, cross_m);
  s.target = {t.lon_rad, t.lat_rad, 0.0};
  s.unguided = split_range(s.start, s.target, u.release_geo);
  return s;
}

struct GuidedRun {
  TruthResult truth;
  EntryCommand last;
  RangeSplit split;
  double miss_m = 0.0;
};

GuidedRun fly_guided(const Scenario& s, const Dispersion& d, const EntryGuidanceConfig& cfg,
                     bool accelerometer = true) {
  EntryGuidance g(cfg);
  TruthModel m = orbiter_truth(d);
  m.accelerometer = accelerometer;
  const EntryState e = d.dfpa_deg != 0.0 ? tutorial_entry(s.frames, -1.9 + d.dfpa_deg) : s.entry;
  GuidedRun run;
  run.truth = fly(
      s.frames, m, e.r, e.v,
      [&](const NavState& n, double dt) {
        run.last = g.update(n, s.frames, s.target, dt);
        return to_control(run.last);
      },
      0.1);
  run.miss_m = distance(run.truth.release_geo, s.target);
  run.split = split_range(s.start, s.target, run.truth.release_geo);
  return run;
}

void print_run(const char* what, const Dispersion& d, const GuidedRun& r) {
  std::printf(
      "%s rho %.2f(+-%.2f) L %.2f D %.2f m %.2f fpa %+.2f: miss %5.0f m (%+6.0f long, %+5.0f "
      "cross), "
      "chute at %5.0f m, %4.0f m/s, %2d reversals, est. density %.3f L/D %.3f\n",
      what, d.density_scale, d.noise_sigma, d.lift_scale, d.drag_scale, d.mass_scale, d.dfpa_deg,
      r.miss_m, r.split.downrange_m, r.split.crossrange_m, r.truth.deploy_agl_m,
      r.truth.chute_speed_mps, r.truth.bank_reversals, r.last.density_scale, r.last.lift_scale);
}

TEST(EntryGuidance, GuidedReleaseWithinAKilometreNominally) {
  for (const double long_m : {30e3, -30e3}) {
    const Scenario s = make_scenario(long_m, 5e3);
    // The un-guided flight is 30 km long (or short) and 5 km to the right.
    EXPECT_NEAR(s.unguided.downrange_m, long_m, 500.0);
    EXPECT_NEAR(s.unguided.crossrange_m, 5e3, 500.0);
    const GuidedRun r = fly_guided(s, {}, {});
    print_run(long_m > 0 ? "nominal, target short:" : "nominal, target long: ", {}, r);
    ASSERT_TRUE(r.truth.released);
    EXPECT_LT(r.miss_m, 1000.0);
    EXPECT_TRUE(r.last.range_triggered);
    EXPECT_GE(r.truth.deploy_agl_m, 6000.0 - 50.0);
    EXPECT_LE(r.truth.deploy_agl_m, 14000.0 + 50.0);
  }
}

TEST(EntryGuidance, GuidedReleaseInADispersionSweep) {
  // Corners of density +-20 % (with 5 % altitude-correlated noise), lift and drag +-10 %, mass
  // +-2 % and entry flight path +-0.25 deg, and a few inside.
  const std::vector<Dispersion> cases = {
      {1.2, 0.05, 11, 0.9, 1.1, 1.02, 0.25},   {0.8, 0.05, 12, 1.1, 0.9, 0.98, -0.25},
      {1.2, 0.05, 13, 1.1, 0.9, 0.98, -0.25},  {0.8, 0.05, 14, 0.9, 1.1, 1.02, 0.25},
      {1.0, 0.05, 15, 0.9, 0.9, 1.0, 0.0},     {1.1, 0.05, 16, 1.1, 1.1, 1.02, 0.1},
      {0.9, 0.05, 17, 0.95, 1.05, 0.99, -0.1},
  };
  double worst = 0.0;
  for (const double long_m : {30e3, -30e3}) {
    const Scenario s = make_scenario(long_m, 5e3);
    for (const Dispersion& d : cases) {
      const GuidedRun r = fly_guided(s, d, {});
      print_run(long_m > 0 ? "target short:" : "target long: ", d, r);
      ASSERT_TRUE(r.truth.released);
      EXPECT_LT(r.miss_m, 2000.0);
      EXPECT_LT(std::abs(r.split.crossrange_m), 1000.0);
      EXPECT_GE(r.truth.deploy_agl_m, 6000.0 - 50.0);
      EXPECT_LE(r.truth.deploy_agl_m, 14000.0 + 50.0);
      worst = std::max(worst, r.miss_m);
    }
  }
  std::printf("worst guided release miss in the sweep: %.0f m\n", worst);
}

TEST(EntryGuidance, DeployTriggerTakesOutTheErrorOfTheFlip) {
  // Density, drag and flight path errors act on the 25 s of the flip after the range trigger's
  // decision; the deploy trigger decides again during it. Over dispersed flights its downrange
  // spread at release is smaller than with the canopies at the planned height.
  const std::vector<Dispersion> cases = {
      {1.15, 0.05, 21, 1.0, 1.05, 1.0, 0.1},  {0.85, 0.05, 22, 1.0, 0.95, 1.0, -0.1},
      {1.1, 0.05, 23, 0.95, 1.0, 1.01, 0.2},  {0.9, 0.05, 24, 1.05, 1.0, 0.99, -0.2},
      {1.0, 0.05, 25, 1.0, 1.08, 1.0, 0.0},   {1.0, 0.05, 26, 1.0, 0.92, 1.0, 0.0},
  };
  const Scenario s = make_scenario(30e3, 5e3);
  const EntryGuidanceConfig on_cfg;
  EntryGuidanceConfig off = on_cfg;
  off.deploy_trigger = false;
  double ss_on = 0.0, ss_off = 0.0;
  for (const Dispersion& d : cases) {
    const GuidedRun on = fly_guided(s, d, on_cfg);
    const GuidedRun planned = fly_guided(s, d, off);
    print_run("deploy trigger:", d, on);
    print_run("planned height:", d, planned);
    ASSERT_TRUE(on.truth.released);
    ASSERT_TRUE(planned.truth.released);
    ss_on += on.split.downrange_m * on.split.downrange_m;
    ss_off += planned.split.downrange_m * planned.split.downrange_m;
  }
  const double rms_on = std::sqrt(ss_on / static_cast<double>(cases.size()));
  const double rms_off = std::sqrt(ss_off / static_cast<double>(cases.size()));
  std::printf("release downrange rms: %.0f m with the deploy trigger, %.0f m without\n", rms_on,
              rms_off);
  EXPECT_LT(rms_on, 0.8 * rms_off);
}

TEST(EntryGuidance, FilterLearnsDensityAndLiftToDrag) {
  // Lift 0.9 and drag 1.1 of the model: L/D is 0.818 of it, and drag measures density times the
  // drag coefficient. Near the end the estimates must have found both; without them (no
  // accelerometer) the same flight lands far worse.
  const Scenario s = make_scenario(-30e3, 5e3);
  const Dispersion d{0.9, 0.0, 1, 0.9, 1.1, 1.0, 0.0};
  const GuidedRun r = fly_guided(s, d, {});
  const GuidedRun blind = fly_guided(s, d, {}, false);
  print_run("with filter:   ", d, r);
  print_run("no accelerometer:", d, blind);
  EXPECT_NEAR(r.last.lift_scale, 0.9 / 1.1, 0.01);
  // Orbiter's air is within a few per cent of the on-board model's near 12 km.
  EXPECT_NEAR(r.last.density_scale, 0.9 * 1.1, 0.08);
  EXPECT_DOUBLE_EQ(blind.last.density_scale, 1.0);
  EXPECT_LT(r.miss_m, blind.miss_m);
}

TEST(EntryGuidance, SimpleProgrammesReduceTheirErrors) {
  // The manual's programmes alone (no predictor-corrector, no range trigger): CoM nulls the
  // downrange by angle of attack, bank and RCS null the cross-range.
  const Scenario s = make_scenario(30e3, 5e3);
  auto run = [&](bool com, bool bank, bool rcs) {
    EntryGuidanceConfig c;
    c.predictor_corrector = false;
    c.range_trigger = false;
    c.programme_com = com;
    c.programme_bank = bank;
    c.programme_rcs = rcs;
    const GuidedRun r = fly_guided(s, {}, c);
    std::printf(
        "programmes com %d bank %d rcs %d: %+.0f m long, %+.0f m cross (un-guided %+.0f, %+.0f)\n",
        com, bank, rcs, r.split.downrange_m, r.split.crossrange_m, s.unguided.downrange_m,
        s.unguided.crossrange_m);
    EXPECT_NEAR(r.truth.deploy_agl_m, 10000.0, 50.0);
    return r;
  };
  const GuidedRun com = run(true, false, false);
  EXPECT_LT(std::abs(com.split.downrange_m), 0.1 * std::abs(s.unguided.downrange_m));
  EXPECT_GE(com.last.alpha_rad, 30.0 * kDegToRad);
  EXPECT_LE(com.last.alpha_rad, 50.0 * kDegToRad);
  const GuidedRun bank = run(false, true, false);
  EXPECT_LT(std::abs(bank.split.crossrange_m), 0.5 * std::abs(s.unguided.crossrange_m));
  const GuidedRun rcs = run(false, false, true);
  EXPECT_LT(std::abs(rcs.split.crossrange_m), 0.5 * std::abs(s.unguided.crossrange_m));
  const GuidedRun all = run(true, true, true);
  EXPECT_LT(all.miss_m, 2000.0);
}

TEST(EntryGuidance, CommandsStayWithinTheirLimits) {
  const Scenario s = make_scenario(30e3, 5e3);
  EntryGuidanceConfig cfg;
  EntryGuidance g(cfg);
  const TruthModel m = orbiter_truth({});
  bool any_chute = false;
  fly(
      s.frames, m, s.entry.r, s.entry.v,
      [&](const NavState& n, double dt) {
        const EntryCommand c = g.update(n, s.frames, s.target, dt);
        EXPECT_LE(std::abs(c.bank_rad), cfg.bank_max_rad + 1e-9);
        EXPECT_GE(c.alpha_rad, cfg.alpha_min_rad - 1e-9);
        EXPECT_LE(c.alpha_rad, cfg.alpha_rad + 1e-9);
        EXPECT_GE(c.chute_agl_m, cfg.trigger_min_chute_agl_m - 1e-9);
        EXPECT_LE(c.chute_agl_m, cfg.trigger_max_chute_agl_m + 1e-9);
        EXPECT_EQ(c.lateral_accel_mps2, 0.0);
        // The canopies open only after the trigger, inside the deploy window about the height
        // it set.
        if (c.deploy_chutes && !any_chute) {
          any_chute = true;
          EXPECT_TRUE(c.range_triggered);
          EXPECT_LE(n.agl_m, c.chute_agl_m + cfg.deploy_window_above_m + 1.0);
          // One 0.1 s step of fall past the floor at most.
          EXPECT_GE(n.agl_m, c.chute_agl_m - cfg.deploy_window_below_m - 20.0);
        }
        return to_control(c);
      },
      0.1);
  EXPECT_TRUE(any_chute);
}

}  // namespace
}  // namespace drm1
