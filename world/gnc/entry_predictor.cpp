// Scheduled-step RK4 prediction of the lander's entry, back-flip and parachute descent.
#include "world/gnc/entry_predictor.hpp"

#include <algorithm>
#include <cmath>

#include "world/gnc/onboard_atmosphere.hpp"
#include "world/gnc/wind_profile.hpp"
#include "world/mars/constants.hpp"
#include "world/physics/biconic_aero.hpp"
#include "world/physics/gravity.hpp"
#include "world/vessels/drm1_edl_figures.hpp"

namespace drm1 {
namespace {

// The end of the bank profile is pinned to the manual's back-flip conditions (about 1.2 km/s):
// the profile's shape, not the actual speed there, is what guidance solves for.
constexpr double kBankProfileEndSpeedMps = 1200.0;
// Long enough for a coast from a 200 km orbit through half a revolution and the whole descent.
constexpr double kMaxPredictionS = 8000.0;
// Below this non-gravitational acceleration the flight is a coast and RK4 may stride.
constexpr double kCoastAccelMps2 = 0.02;
// Step schedule, in units of the configured base step (see predict_entry).
constexpr double kCoastStepS = 10.0;
constexpr double kGlideSpeedFraction = 0.02;
constexpr double kMinGlideStepS = 0.5;
constexpr double kMaxGlideStepS = 4.0;
constexpr double kFlipStepS = 1.0;
constexpr double kInflationStepS = 0.25;
constexpr double kChuteSpeedFraction = 0.1;
constexpr double kMinChuteStepS = 0.25;
constexpr double kMaxChuteStepS = 2.0;

struct Vehicle {
  double density_scale;  // on the on-board density
  double omega;          // spin rate of the air (0 for a non-rotating planet)
  double inv_mass;
  double cds_trim;     // CD S of the trimmed shell, drag-scaled
  double cls_trim;     // CL S of the trimmed shell, lift-scaled
  double cds_flipped;  // CD S of the flipped shell, drag-scaled
  double alpha_trim;   // trimmed angle of attack, where the back-flip starts from
  double area_drag;    // reference area, drag-scaled and lift-scaled, for the coefficients
  double area_lift;    // of the angles the trim walks through in the flip
  bool lateral;
  const WindProfile* wind;  // under the canopies only; null: still air
};

struct Events {
  double flip_t0 = 0.0;
  double chute_t0 = 0.0;
  bool flipping = false;
  bool chute = false;
};

struct Sample {
  Vec3 dv;
  double aero;   // magnitude of the non-gravitational acceleration
  double power;  // its work rate on the air-relative speed: how fast the bank law's energy falls
};

// The profile's wind at r, in N: east is z x r (z the spin axis), whichever way the frame turns.
Vec3 profile_wind_N(const WindProfile& wind, const Vec3& r, double rn) {
  const double rxy = std::hypot(r.x(), r.y());
  if (rxy < 1.0) return Vec3::Zero();  // over a pole: no east
  const WindProfileSample w = wind.at(rn - mars::kReferenceRadiusM);
  const Vec3 east(-r.y() / rxy, r.x() / rxy, 0.0);
  const Vec3 north = (r / rn).cross(east);
  return w.east_mps * east + w.north_mps * north;
}

// Translational acceleration in N; `cb`, `sb` are the cosine and sine of the bank over this step.
Sample accel(const Vehicle& k, const Events& ev, const Vec3& r, const Vec3& v, double t, double cb,
             double sb) {
  Vec3 a = gravity_accel(r, true);
  const double rn = r.norm();
  const double rho =
      k.density_scale * OnboardAtmosphere::density_kgm3(rn - mars::kReferenceRadiusM);
  // The air turns with the planet: v_air = v - omega x r with omega along z.
  Vec3 va(v.x() + k.omega * r.y(), v.y() - k.omega * r.x(), v.z());
  if (ev.chute && k.wind) va -= profile_wind_N(*k.wind, r, rn);
  const double speed2 = va.squaredNorm();
  if (speed2 < 1e-6) return {a, 0.0, 0.0};
  const double speed = std::sqrt(speed2);
  const double q = 0.5 * rho * speed2;
  double blend = 0.0;
  double cds_shell = k.cds_trim;
  double cls_shell = k.cls_trim;
  if (ev.flipping) {
    blend = edl::backflip_progress(t - ev.flip_t0);
    // As on the vehicle, the shell's trimmed share walks from the trim angle to 180 deg,
    // through broadside, where its drag is three times the trimmed figure. Once the flip is
    // done (blend 1, under the canopies too) that share weighs nothing.
    if (blend < 1.0) {
      const AeroCoefficients c = biconic_coefficients(edl::backflip_trim_rad(k.alpha_trim, blend));
      cds_shell = c.cd * k.area_drag;
      cls_shell = c.cl * k.area_lift;
    }
  }
  double drag_area = (1.0 - blend) * cds_shell + blend * k.cds_flipped;
  if (ev.chute) drag_area += edl::chute_drag_area_m2(t - ev.chute_t0);
  const Vec3 v_hat = va / speed;
  const double drag = q * drag_area * k.inv_mass;
  Vec3 a_aero = -drag * v_hat;
  const double lift = q * (1.0 - blend) * cls_shell * k.inv_mass;
  if (lift > 0.0) {
    const Vec3 up = r / rn;
    Vec3 up_perp = up - up.dot(v_hat) * v_hat;
    const double n = up_perp.norm();
    if (n > 1e-9) {
      up_perp /= n;
      Vec3 dir = cb * up_perp;
      if (k.lateral) dir += sb * v_hat.cross(up_perp);
      a_aero += lift * dir;
    }
  }
  return {a + a_aero, a_aero.norm(), a_aero.dot(va)};
}

struct Rk4Result {
  Vec3 r, v;
  double aero0;   // non-gravitational acceleration at the start of the step
  double power0;  // and its work rate there
};

Rk4Result rk4(const Vehicle& k, const Events& ev, const Vec3& r, const Vec3& v, double t, double h,
              double cb, double sb) {
  const Sample s1 = accel(k, ev, r, v, t, cb, sb);
  const Vec3 r2 = r + 0.5 * h * v, v2 = v + 0.5 * h * s1.dv;
  const Sample s2 = accel(k, ev, r2, v2, t + 0.5 * h, cb, sb);
  const Vec3 r3 = r + 0.5 * h * v2, v3 = v + 0.5 * h * s2.dv;
  const Sample s3 = accel(k, ev, r3, v3, t + 0.5 * h, cb, sb);
  const Vec3 r4 = r + h * v3, v4 = v + h * s3.dv;
  const Sample s4 = accel(k, ev, r4, v4, t + h, cb, sb);
  return {r + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4),
          v + (h / 6.0) * (s1.dv + 2.0 * s2.dv + 2.0 * s3.dv + s4.dv), s1.aero, s1.power};
}

Vec3 unit_on_sphere(double lon, double lat) {
  const double c = std::cos(lat);
  return {c * std::cos(lon), c * std::sin(lon), std::sin(lat)};
}

}  // namespace

double entry_bank_profile_end_energy(double target_elevation_m, double chute_agl_m) {
  const double r =
      mars::kReferenceRadiusM + target_elevation_m + chute_agl_m + edl::kBackflipAboveChuteM;
  return 0.5 * kBankProfileEndSpeedMps * kBankProfileEndSpeedMps - mars::kGM / r;
}

RangeSplit split_range(const mars::Geo& from, const GroundTarget& target, const mars::Geo& point) {
  const Vec3 c = unit_on_sphere(from.lon_rad, from.lat_rad);
  const Vec3 tg = unit_on_sphere(target.lon_rad, target.lat_rad);
  const Vec3 p = unit_on_sphere(point.lon_rad, point.lat_rad);
  constexpr double R = mars::kReferenceRadiusM;
  Vec3 n = c.cross(tg);
  const double nn = n.norm();
  if (nn < 1e-9) {
    // Standing on the target: there is no line to split along; all of the miss is downrange.
    return {R * std::acos(std::clamp(tg.dot(p), -1.0, 1.0)), 0.0};
  }
  n /= nn;  // to the left of the line from `from` to the target
  const double s = std::clamp(p.dot(n), -1.0, 1.0);
  const Vec3 on_line = p - s * n;
  return {R * std::atan2(tg.cross(on_line).dot(n), tg.dot(on_line)), -R * std::asin(s)};
}

EntryPrediction predict_entry(const NavState& nav, const mars::MarsFrames& frames,
                              const GroundTarget& target, const EntryPredictorConfig& cfg) {
  EntryPrediction out;
  const AeroCoefficients k_trim = biconic_coefficients(cfg.alpha_rad);
  const double mass = cfg.mass_kg > 0.0 ? cfg.mass_kg : nav.mass_kg;
  const Vehicle veh{cfg.density_scale,
                    cfg.rotating_planet ? mars::kSiderealRateRadS : 0.0,
                    1.0 / std::max(mass, 1.0),
                    k_trim.cd * kBiconicReferenceAreaM2 * cfg.drag_scale,
                    k_trim.cl * kBiconicReferenceAreaM2 * cfg.lift_scale,
                    kFlippedDragAreaM2 * cfg.drag_scale,
                    cfg.alpha_rad,
                    kBiconicReferenceAreaM2 * cfg.drag_scale,
                    kBiconicReferenceAreaM2 * cfg.lift_scale,
                    cfg.lateral_lift,
                    cfg.wind_profile};
  const double step = std::max(cfg.step_s, 1e-3);
  constexpr double R = mars::kReferenceRadiusM;
  const double ground = R + target.elevation_m;
  const double r_flip = ground + cfg.chute_agl_m + edl::kBackflipAboveChuteM;
  const double r_chute = ground + cfg.chute_agl_m;
  const double r_release = ground + edl::kLanderReleaseAglM;

  // Planet-fixed positions from inertial ones at prediction time t.
  const double theta0 = frames.rotation_angle_rad(nav.mjd);
  auto geo_at = [&](const Vec3& r_N, double t) {
    const double th = theta0 + veh.omega * t;
    const double c = std::cos(th), s = std::sin(th);
    return mars::geo_from_fixed(
        Vec3(c * r_N.x() + s * r_N.y(), -s * r_N.x() + c * r_N.y(), r_N.z()));
  };
  const mars::Geo start_geo = geo_at(nav.r_N, 0.0);

  Vec3 r = nav.r_N, v = nav.v_N;
  double t = 0.0;
  Events ev;
  if (cfg.chute_elapsed_s >= 0.0) {
    ev.chute = true;
    ev.chute_t0 = -cfg.chute_elapsed_s;
    ev.flipping = true;
    ev.flip_t0 = cfg.flip_elapsed_s >= 0.0 ? -cfg.flip_elapsed_s : -edl::kBackflipDurationS;
  } else if (cfg.flip_elapsed_s >= 0.0) {
    ev.flipping = true;
    ev.flip_t0 = -cfg.flip_elapsed_s;
  }

  auto air_speed = [&](const Vec3& rr, const Vec3& vv) {
    return Vec3(vv.x() + veh.omega * rr.y(), vv.y() - veh.omega * rr.x(), vv.z()).norm();
  };
  auto record_chute = [&](const Vec3& rr, const Vec3& vv, double tt) {
    out.reached_chute = true;
    out.time_to_chute_s = tt;
    out.chute_geo = geo_at(rr, tt);
    out.chute_speed_mps = air_speed(rr, vv);
  };

  // Energy-linear bank profile, anchored at the current energy.
  auto energy = [&](const Vec3& rr, const Vec3& vv) {
    return 0.5 * std::pow(air_speed(rr, vv), 2) - mars::kGM / rr.norm();
  };
  const double e0 = energy(r, v);
  const double e_end = entry_bank_profile_end_energy(target.elevation_m, cfg.chute_agl_m);
  const double e_span = e0 - e_end;

  double r_norm = r.norm();
  if (!ev.flipping && r_norm <= r_flip) {
    ev.flipping = true;
    ev.flip_t0 = 0.0;
  }
  if (!ev.chute && r_norm <= r_chute) {
    ev.chute = true;
    ev.chute_t0 = 0.0;
    record_chute(r, v, 0.0);
  }
  if (ev.flipping) out.time_to_flip_s = std::max(0.0, -ev.flip_t0);
  if (ev.chute && !out.reached_chute) {
    // Already under the canopies: the chute point lies behind us.
    out.reached_chute = true;
    out.chute_geo = start_geo;
    out.chute_speed_mps = air_speed(r, v);
  }
  const double r_skip = std::max(r_norm, R + 130e3) + 10e3;

  bool released = false;
  int steps = 0;
  double power = 0.0;
  double last_aero = 0.0;
  double last_speed = air_speed(r, v);
  while (t < kMaxPredictionS) {
    const bool chute_is_last = !cfg.include_chute_descent;
    double r_event;
    if (!ev.flipping) {
      r_event = r_flip;
    } else if (!ev.chute) {
      r_event = r_chute;
    } else {
      r_event = r_release;
    }
    if (ev.chute && chute_is_last) break;

    // Step schedule: a fraction of the time in which the air would change the speed
    // (speed / acceleration), within bounds per phase; strides in the near vacuum above.
    const double agl = r_norm - ground;
    const double t_speed = last_speed / std::max(last_aero, 1e-6);
    double h;
    if (ev.chute) {
      const double since = t - ev.chute_t0;
      if (since < edl::kChuteInflationS) {
        // The canopy's area grows as t^2 and stops growing at full inflation: end a step there.
        h = std::min(kInflationStepS * step, edl::kChuteInflationS - since);
        if (h < 1e-6) h = kInflationStepS * step;
      } else {
        h = step * std::clamp(kChuteSpeedFraction * t_speed, kMinChuteStepS, kMaxChuteStepS);
      }
    } else if (ev.flipping) {
      h = kFlipStepS * step;
    } else if (last_aero < kCoastAccelMps2 && agl > 60e3) {
      h = kCoastStepS * step;
    } else {
      h = step * std::clamp(kGlideSpeedFraction * t_speed, kMinGlideStepS, kMaxGlideStepS);
    }

    double cb = 1.0, sb = 0.0;
    if (!(ev.flipping && t - ev.flip_t0 >= edl::kBackflipDurationS)) {
      double bank = cfg.bank_start_rad;
      if (e_span > 1.0) {
        // The bank of the step's middle, from the energy rate of the step before: holding the
        // start value instead lags the profile by half a step and biases the range.
        const double e_mid = energy(r, v) + 0.5 * h * power;
        const double f = std::clamp((e0 - e_mid) / e_span, 0.0, 1.0);
        bank += f * (cfg.bank_end_rad - cfg.bank_start_rad);
      }
      cb = std::cos(bank);
      sb = std::sin(bank);
    }

    Rk4Result s = rk4(veh, ev, r, v, t, h, cb, sb);
    ++steps;
    power = s.power0;
    last_aero = s.aero0;
    last_speed = air_speed(r, v);
    if (s.aero0 / kG0 > out.max_g) {
      out.max_g = s.aero0 / kG0;
      out.time_to_max_g_s = t;
    }
    double r1 = s.r.norm();
    if (r1 <= r_event) {
      // Land the step on the event altitude (linear in radius), then change the dynamics.
      const double f = std::clamp((r_norm - r_event) / std::max(r_norm - r1, 1e-9), 0.0, 1.0);
      const double hf = f * h;
      if (hf > 0.0) s = rk4(veh, ev, r, v, t, hf, cb, sb);
      r = s.r;
      v = s.v;
      t += hf;
      r_norm = r.norm();
      if (!ev.flipping) {
        ev.flipping = true;
        ev.flip_t0 = t;
        out.time_to_flip_s = t;
      } else if (!ev.chute) {
        ev.chute = true;
        ev.chute_t0 = t;
        record_chute(r, v, t);
      } else {
        released = true;
        break;
      }
      continue;
    }
    r = s.r;
    v = s.v;
    t += h;
    r_norm = r1;
    if (r_norm > r_skip) break;  // skipped out of the atmosphere
  }
  out.steps = steps;
  if (!out.reached_chute) {
    // No deployment: report where the prediction stopped so a caller still sees a direction.
    out.chute_geo = geo_at(r, t);
    out.time_to_chute_s = t;
    out.chute_speed_mps = air_speed(r, v);
  }
  out.glide_m = mars::surface_distance_m(start_geo.lon_rad, start_geo.lat_rad,
                                         out.chute_geo.lon_rad, out.chute_geo.lat_rad);
  if (released || (out.reached_chute && cfg.include_chute_descent)) {
    // Released, or still hanging when the time ran out: where the prediction ended.
    out.release_geo = geo_at(r, t);
    out.time_to_release_s = t;
  } else {
    out.release_geo = out.chute_geo;
    out.time_to_release_s = out.time_to_chute_s;
  }
  const RangeSplit split = split_range(start_geo, target, out.release_geo);
  out.downrange_m = split.downrange_m;
  out.crossrange_m = split.crossrange_m;
  out.miss_m = mars::surface_distance_m(out.release_geo.lon_rad, out.release_geo.lat_rad,
                                        target.lon_rad, target.lat_rad);
  return out;
}

}  // namespace drm1
