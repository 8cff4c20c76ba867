// Deorbit burn planning: the manual's section 11.1 estimate, the pass search and the predicted
// burn time.
#include "world/gnc/deorbit_program.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "world/mars/constants.hpp"
#include "world/physics/biconic_aero.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/orbit.hpp"
#include "world/physics/propagator.hpp"

namespace drm1 {
namespace {

constexpr double kR = mars::kReferenceRadiusM;
// A burn that has not brought the periapsis down in this long never will (empty tanks aside).
constexpr double kMaxBurnS = 3000.0;
// Beyond this downrange error the secant's answer is not a solution but a symptom.
constexpr double kSolvedWithinM = 1000.0;

struct MassState {
  Vec3 r, v;
  double m;
};

// Retrograde thrust: against the inertial velocity, as Orbiter's retrograde mode points.
MassState burn_rate(const MassState& s, double thrust, double mdot) {
  return {s.v, gravity_accel(s.r, true) - (thrust / s.m) * s.v.normalized(), -mdot};
}

MassState burn_step(const MassState& s, double h, double thrust, double mdot) {
  auto add = [](const MassState& a, const MassState& d, double k) {
    return MassState{a.r + k * d.r, a.v + k * d.v, a.m + k * d.m};
  };
  const MassState k1 = burn_rate(s, thrust, mdot);
  const MassState k2 = burn_rate(add(s, k1, 0.5 * h), thrust, mdot);
  const MassState k3 = burn_rate(add(s, k2, 0.5 * h), thrust, mdot);
  const MassState k4 = burn_rate(add(s, k3, h), thrust, mdot);
  return {s.r + (h / 6.0) * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r),
          s.v + (h / 6.0) * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
          s.m + (h / 6.0) * (k1.m + 2.0 * k2.m + 2.0 * k3.m + k4.m)};
}

// Signed angle from a to b about the axis n.
double angle_about(const Vec3& a, const Vec3& b, const Vec3& n) {
  return std::atan2(a.cross(b).dot(n), a.dot(b));
}

Vec3 unit_on_sphere(double lon, double lat) {
  const double c = std::cos(lat);
  return {c * std::cos(lon), c * std::sin(lon), std::sin(lat)};
}

}  // namespace

DeorbitProgram::DeorbitProgram(DeorbitConfig cfg) : cfg_(cfg) {}

void DeorbitProgram::set_aoa(double aoa_rad) {
  cfg_.aoa_rad = aoa_rad;
  replan_manual_ = true;
}

void DeorbitProgram::activate(const NavState& nav, const GroundTarget& target,
                              const mars::MarsFrames& frames, const DeorbitEngine& engine) {
  target_ = target;
  engine_ = engine;
  status_ = {};
  status_.active = true;
  last_r_N_ = nav.r_N;
  swept_rad_ = 0.0;
  replan_manual_ = false;
  manual_estimate(nav, frames);
  solve(nav, frames, true);
  next_replan_s_ = nav.t_s + cfg_.replan_period_s;
  update(nav, frames);
}

void DeorbitProgram::manual_estimate(const NavState& nav, const mars::MarsFrames& frames) {
  // Section 11.1, for a burn on a circular orbit of the present radius, opposite the periapsis.
  constexpr double mu = mars::kGM;
  const double r_a = nav.r_N.norm();
  const double r_p = kR + cfg_.periapsis_alt_m;
  const double r_e = kR + cfg_.entry_interface_alt_m;
  const double v_p = std::sqrt(2.0 * mu * r_a / (r_p * (r_p + r_a)));  // I
  const double e = r_p * v_p * v_p / mu - 1.0;                         // II
  const double a = 0.5 * (r_p + r_a);
  const double cos_tau = std::clamp(a * (1.0 - e * e) / (e * r_e) - 1.0 / e, -1.0, 1.0);
  const double tau = std::acos(cos_tau);                                           // III
  const double d_free = tau * kR;                                                  // IV
  const double gamma = -std::atan(e * std::sin(tau) / (1.0 + e * std::cos(tau)));  // V
  // VI: the manual's printed formula is not a speed (its units are off); vis-viva is meant.
  const double v_e = std::sqrt(mu * (2.0 / r_e - 1.0 / a));

  // VII: the glide, from the entry point on the equator heading east, the planet not turning.
  NavState g;
  g.t_s = 0.0;
  g.mjd = nav.mjd;
  g.r_N = Vec3(r_e, 0.0, 0.0);
  g.v_N = Vec3(v_e * std::sin(gamma), v_e * std::cos(gamma), 0.0);
  g.mass_kg = nav.mass_kg;
  EntryPredictorConfig pc;
  pc.mass_kg = nav.mass_kg;
  pc.alpha_rad = cfg_.aoa_rad;
  pc.bank_start_rad = pc.bank_end_rad = cfg_.planning_bank_rad;
  pc.chute_agl_m = cfg_.chute_agl_m;
  pc.rotating_planet = false;
  pc.include_chute_descent = false;
  const EntryPrediction glide = predict_entry(g, frames, target_, pc);
  const double d_glide = glide.glide_m;

  const AeroCoefficients k = biconic_coefficients(cfg_.aoa_rad);
  status_.periapsis_speed_mps = v_p;
  status_.eccentricity = e;
  status_.entry_true_anomaly_deg = tau * kRadToDeg;
  status_.free_km = d_free / 1e3;
  status_.entry_angle_deg = gamma * kRadToDeg;
  status_.entry_velocity_mps = v_e;
  status_.glide_km = d_glide / 1e3;
  status_.aoa_deg = cfg_.aoa_rad * kRadToDeg;
  status_.lift_to_drag = k.cl / k.cd;
  status_.manual_burn_at_km = (kPi * kR + d_free - d_glide) / 1e3;  // VIII, d_start
}

DeorbitProgram::BurnPlan DeorbitProgram::plan_burn(const NavState& nav,
                                                   const mars::MarsFrames& frames,
                                                   double t_burn_s) const {
  BurnPlan plan;
  const double dt = t_burn_s - nav.t_s;
  KeplerState s0{nav.r_N, nav.v_N};
  if (dt != 0.0) s0 = propagate_coast(nav.r_N, nav.v_N, dt);
  if (!std::isfinite(s0.r.x())) return plan;

  const double thrust = std::max(engine_.thrust_n, 1.0);
  const double mdot = thrust / (std::max(engine_.isp_s, 1.0) * kG0);
  const double r_goal = kR + cfg_.periapsis_alt_m;
  MassState s{s0.r, s0.v, std::max(nav.mass_kg, 1.0)};
  const double m0 = s.m;
  double t = 0.0;
  double rp = periapsis_radius(s.r, s.v);
  const double h = std::max(cfg_.burn_step_s, 1e-3);
  while (rp > r_goal) {
    if (t > kMaxBurnS) return plan;
    MassState next = burn_step(s, h, thrust, mdot);
    const double rp_next = periapsis_radius(next.r, next.v);
    if (rp_next <= r_goal) {
      // End the burn on the periapsis goal: the periapsis falls nearly linearly over a step.
      const double f = std::clamp((rp - r_goal) / (rp - rp_next), 0.0, 1.0);
      s = burn_step(s, f * h, thrust, mdot);
      t += f * h;
      break;
    }
    s = next;
    rp = rp_next;
    t += h;
  }
  plan.duration_s = t;
  plan.dv_mps = std::max(engine_.isp_s, 1.0) * kG0 * std::log(m0 / s.m);

  // Coast to the entry interface: Kepler's time to the inbound crossing, flown with J2.
  const double r_e = kR + cfg_.entry_interface_alt_m;
  double t_coast = 0.0;
  if (s.r.norm() > r_e) {
    const OrbitalElements el = elements_from_state(s.r, s.v);
    if (!(el.e > 0.0 && el.e < 1.0) || periapsis_radius(el) >= r_e) return plan;
    const double p = el.a_m * (1.0 - el.e * el.e);
    const double nu_e = kTwoPi - std::acos(std::clamp((p / r_e - 1.0) / el.e, -1.0, 1.0));
    const double n = std::sqrt(mars::kGM / std::pow(el.a_m, 3));
    const double dm =
        wrap_two_pi(mean_from_true(nu_e, el.e) - mean_from_true(el.true_anomaly_rad, el.e));
    t_coast = dm / n;
  }
  KeplerState e = t_coast > 0.0 ? propagate_coast(s.r, s.v, t_coast) : KeplerState{s.r, s.v};
  // J2 moves the crossing by kilometres of height from Kepler's; land on the interface itself,
  // since even the thin air just below it shifts a glide of thousands of kilometres.
  for (int k = 0; k < 3 && t_coast > 0.0; ++k) {
    const double climb = e.r.dot(e.v) / e.r.norm();
    if (climb >= 0.0) break;
    const double fix = (e.r.norm() - r_e) / -climb;
    if (std::abs(fix) < 1e-3) break;
    e = propagate_coast(e.r, e.v, fix);
    t_coast += fix;
  }

  NavState entry;
  entry.t_s = t_burn_s + t + t_coast;
  entry.mjd = nav.mjd + (entry.t_s - nav.t_s) / 86400.0;
  entry.r_N = e.r;
  entry.v_N = e.v;
  entry.mass_kg = s.m;
  entry.geo = mars::geo_from_fixed(frames.position_N_to_P(e.r, entry.mjd));
  entry.agl_m = entry.geo.alt_m - target_.elevation_m;
  plan.entry = entry;

  EntryPredictorConfig pc;
  pc.mass_kg = s.m;
  pc.alpha_rad = cfg_.aoa_rad;
  pc.bank_start_rad = pc.bank_end_rad = cfg_.planning_bank_rad;
  pc.chute_agl_m = cfg_.chute_agl_m;
  plan.prediction = predict_entry(entry, frames, target_, pc);
  plan.ok = plan.prediction.reached_chute;
  return plan;
}

void DeorbitProgram::solve(const NavState& nav, const mars::MarsFrames& frames, bool search) {
  const double earliest = nav.t_s + cfg_.min_lead_s;
  double t_guess = status_.burn_time_s;
  if (search || !status_.solved) {
    // The pass search. A reference plan gives the burn-to-release angle in the orbit plane and
    // the time it takes; along the coming orbits, wherever the release point that angle ahead
    // of the burn point would meet the target's track (the target turning with the planet),
    // its distance from the plane says whether the bank can make up the rest.
    const BurnPlan ref = plan_burn(nav, frames, earliest);
    if (!ref.ok) {
      status_.solved = false;
      return;
    }
    const KeplerState b = propagate_coast(nav.r_N, nav.v_N, earliest - nav.t_s);
    const double t_release = ref.entry.t_s + ref.prediction.time_to_release_s;
    const double mjd_release = nav.mjd + (t_release - nav.t_s) / 86400.0;
    const Vec3 rel_N = frames.position_P_to_N(
        unit_on_sphere(ref.prediction.release_geo.lon_rad, ref.prediction.release_geo.lat_rad),
        mjd_release);
    const Vec3 h0 = b.r.cross(b.v).normalized();
    double phi = angle_about(b.r.normalized(), rel_N, h0);
    if (phi < 0.0) phi += kTwoPi;
    const double t_descent = t_release - earliest;
    const Vec3 target_P = unit_on_sphere(target_.lon_rad, target_.lat_rad);

    KeplerState s = b;
    double t = earliest;
    double prev_along = 0.0, prev_cross = 0.0;
    bool have_prev = false, found = false;
    double best_cross = std::numeric_limits<double>::infinity(), best_t = earliest;
    const double step = std::max(cfg_.search_step_s, 1.0);
    while (t <= earliest + cfg_.search_horizon_s) {
      const Vec3 rh = s.r.normalized();
      const Vec3 hh = s.r.cross(s.v).normalized();
      const Vec3 release = std::cos(phi) * rh + std::sin(phi) * hh.cross(rh);
      const double mjd = nav.mjd + (t + t_descent - nav.t_s) / 86400.0;
      const Vec3 tN = frames.position_P_to_N(target_P, mjd);
      const double cross = std::asin(std::clamp(tN.dot(hh), -1.0, 1.0)) * kR;
      const double along = angle_about(release, (tN - tN.dot(hh) * hh).normalized(), hh);
      if (have_prev && prev_along > 0.0 && along <= 0.0 && prev_along - along < kPi) {
        const double f = prev_along / (prev_along - along);
        const double t_cross = t - step + f * step;
        const double c = prev_cross + f * (cross - prev_cross);
        if (std::abs(c) < best_cross) {
          best_cross = std::abs(c);
          best_t = t_cross;
        }
        if (std::abs(c) <= cfg_.reach_m) {
          t_guess = t_cross;
          found = true;
          break;
        }
      }
      prev_along = along;
      prev_cross = cross;
      have_prev = true;
      s = propagate_coast(s.r, s.v, step);
      t += step;
    }
    if (!found) t_guess = best_t;
    status_.reachable = found;
  }
  if (t_guess < earliest) t_guess = earliest;

  // Secant on the burn time for zero downrange error of the predicted release; a burn a second
  // later moves the release about one second of orbital travel along the track.
  const double rate = nav.r_N.cross(nav.v_N).norm() / nav.r_N.squaredNorm() * kR;
  BurnPlan p0 = plan_burn(nav, frames, t_guess);
  if (!p0.ok) {
    status_.solved = false;
    return;
  }
  double t0 = t_guess, f0 = p0.prediction.downrange_m;
  BurnPlan best = p0;
  double best_t = t0;
  double t1 = t0 - f0 / rate;
  for (int k = 0;
       k < cfg_.max_iterations && std::abs(best.prediction.downrange_m) > cfg_.tolerance_m; ++k) {
    t1 = std::max(t1, earliest);
    const BurnPlan p1 = plan_burn(nav, frames, t1);
    if (!p1.ok) break;
    const double f1 = p1.prediction.downrange_m;
    if (std::abs(f1) < std::abs(best.prediction.downrange_m)) {
      best = p1;
      best_t = t1;
    }
    const double slope = (t1 != t0 && f1 != f0) ? (f1 - f0) / (t1 - t0) : rate;
    t0 = t1;
    f0 = f1;
    t1 = t1 - f1 / (slope > 0.0 ? slope : rate);
  }
  status_.burn_time_s = best_t;
  status_.burn_duration_s = best.duration_s;
  status_.burn_dv_mps = best.dv_mps;
  status_.prediction = best.prediction;
  status_.release_time_s = best.entry.t_s + best.prediction.time_to_release_s;
  status_.solved = std::abs(best.prediction.downrange_m) < kSolvedWithinM;
  status_.reachable = std::abs(best.prediction.crossrange_m) <= cfg_.reach_m;
  const double period = orbital_period_s(std::max(elements_from_state(nav.r_N, nav.v_N).a_m, kR));
  status_.orbits_ahead = static_cast<int>(std::floor((best_t - nav.t_s) / period));
}

// Mission times are step counts times dt: a re-plan due on a step must not slip to the next
// call by a rounding error, or it would fall where the world's chunks happen to end.
constexpr double kTimeEpsilonS = 1e-6;

double DeorbitProgram::next_replan_s() const {
  if (!status_.active) return std::numeric_limits<double>::infinity();
  if (replan_manual_) return -std::numeric_limits<double>::infinity();
  if (status_.solved && next_replan_s_ >= status_.burn_time_s - cfg_.min_lead_s)
    return std::numeric_limits<double>::infinity();
  return next_replan_s_;
}

DeorbitStatus DeorbitProgram::update(const NavState& nav, const mars::MarsFrames& frames) {
  if (!status_.active) return status_;
  // Distance along the orbit since activation: the angle swept in the orbit plane, on the sphere.
  const Vec3 h = nav.r_N.cross(nav.v_N);
  if (h.norm() > 0.0 && last_r_N_.norm() > 0.0)
    swept_rad_ += angle_about(last_r_N_, nav.r_N, h.normalized());
  last_r_N_ = nav.r_N;
  status_.so_far_km = swept_rad_ * kR / 1e3;

  if (replan_manual_) {
    replan_manual_ = false;
    manual_estimate(nav, frames);
    solve(nav, frames, false);
    next_replan_s_ = nav.t_s + cfg_.replan_period_s;
  } else if (nav.t_s >= next_replan_s_ - kTimeEpsilonS &&
             (!status_.solved || nav.t_s < status_.burn_time_s - cfg_.min_lead_s)) {
    // Refresh the plan from the latest state, or search again if there was none.
    solve(nav, frames, !status_.solved);
    next_replan_s_ = nav.t_s + cfg_.replan_period_s;
  }

  status_.manual_to_go_km = status_.manual_burn_at_km - status_.so_far_km;
  if (status_.solved) {
    const double rate = h.norm() / nav.r_N.squaredNorm();  // angular rate in the orbit plane
    status_.distance_to_go_m = std::max(0.0, (status_.burn_time_s - nav.t_s) * rate * kR);
    status_.to_go_km = status_.distance_to_go_m / 1e3;
  } else {
    status_.to_go_km = std::max(0.0, status_.manual_to_go_km);
    status_.distance_to_go_m = status_.to_go_km * 1e3;
  }
  status_.burn_at_km = status_.so_far_km + status_.to_go_km;
  return status_;
}

}  // namespace drm1
