// Powered descent: ignition prediction, polynomial steering to the aim point, terminal descent,
// thrust estimation and the pilot's programmes.
//
// The polynomial law is the Apollo lunar-descent E-guidance: the acceleration that reaches a
// position and velocity in a time to go while varying linearly in time. Its time to go is the
// shortest whose whole profile stays inside the thrust, tilt and altitude limits, chosen afresh
// each cycle; that keeps the burn short (little gravity loss) while the re-planning absorbs
// thrust errors, drag and attitude lag.
#include "world/gnc/powered_descent.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace drm1 {
namespace {

// Limits the polynomial profile must respect along the way.
struct PlanLimits {
  double accel_start = 1e300;      // thrust acceleration magnitude now...
  double accel_end = 1e300;        // ...and at the aim point, when the lander is lighter
  double accel_min = 0.0;          // vertical thrust acceleration: the minimum throttle, upright
  double accel_z_end_max = 1e300;  // vertical thrust acceleration on arrival at the aim point
  double tan_tilt_high = 1e300;    // tangent of the tilt allowed high up...
  double tan_tilt_low = 1e300;     // ...and at the aim point
  double taper_height_m = 300.0;   // over which the tilt limit narrows
};

PlanLimits base_limits(const PoweredDescentConfig& cfg, double g) {
  PlanLimits lim;
  lim.tan_tilt_high = std::tan(cfg.max_tilt_rad);
  lim.tan_tilt_low = std::tan(cfg.low_tilt_rad);
  lim.taper_height_m = cfg.tilt_taper_height_m;
  lim.accel_z_end_max = g + cfg.aim_decel_mps2;
  return lim;
}

// The tilt limit narrows (in tangent, which is what the check needs) toward the aim point.
double tan_tilt_at(const PlanLimits& lim, double height_above_aim_m) {
  const double f = std::clamp(height_above_aim_m / lim.taper_height_m, 0.0, 1.0);
  return lim.tan_tilt_low + f * (lim.tan_tilt_high - lim.tan_tilt_low);
}

struct Plan {
  Vec3 a0_H = Vec3::Zero();  // thrust acceleration now
  // The vertical net acceleration (thrust less weight) is n0 + n1 tau + n2 tau^2.
  double n0 = 0.0, n1 = 0.0, n2 = 0.0;
  double shape = 0.0;      // of the vertical profile, see evaluate_plan
  double violation = 0.0;  // zero when every limit holds

  /// Vertical velocity the plan holds `tau` seconds from now, starting from `vz`.
  double vertical_speed(double vz, double tau) const {
    return vz + tau * (n0 + tau * (n1 / 2.0 + tau * n2 / 3.0));
  }
};

constexpr int kPlanSamples = 8;

// The horizontal half of a plan, which no vertical shape changes: its start and, at each
// sample, the square and the size of its acceleration. All of it is worked out only as a plan's
// checks reach it: a search's plans mostly break a vertical limit first.
class HorizontalPlan {
 public:
  HorizontalPlan(const Vec3& dr, const Vec3& v, const Vec3& v_f, double t_go)
      : dr_(dr), v_(v), v_f_(v_f), t_(t_go) {}
  const Vec3& a0() {
    start();
    return a0_;
  }
  double accel2(int k) {
    fill(k);
    return accel2_[k];
  }
  double accel(int k) {
    fill(k);
    return accel_[k];
  }

 private:
  void start() {
    if (started_) return;
    started_ = true;
    const double t = t_;
    const double t2 = t * t;
    // a(tau) = a0 + b tau + c tau^2.
    const Vec3 rem = dr_ - v_ * t;  // displacement beyond coasting
    const Vec3 dv = v_f_ - v_;
    a0_ = 12.0 * rem / t2 - 6.0 * dv / t;
    b_ = 6.0 * (5.0 * t * dv - 8.0 * rem) / (t2 * t);
    c_ = 6.0 * (6.0 * rem - 4.0 * t * dv) / (t2 * t2);
  }
  void fill(int k) {
    start();
    for (; filled_ <= k; ++filled_) {
      const double f = static_cast<double>(filled_) / kPlanSamples;
      const double tau = f * t_;
      const double ah_x = a0_.x() + b_.x() * tau + c_.x() * tau * tau;
      const double ah_y = a0_.y() + b_.y() * tau + c_.y() * tau * tau;
      accel2_[filled_] = ah_x * ah_x + ah_y * ah_y;
      accel_[filled_] = std::sqrt(accel2_[filled_]);
    }
  }
  const Vec3& dr_;
  const Vec3& v_;
  const Vec3& v_f_;
  double t_;
  bool started_ = false;
  Vec3 a0_ = Vec3::Zero(), b_ = Vec3::Zero(), c_ = Vec3::Zero();
  int filled_ = 0;
  std::array<double, kPlanSamples + 1> accel2_{};
  std::array<double, kPlanSamples + 1> accel_{};
};

// What a search needs of a plan: only whether it keeps every limit (it can stop at the first
// limit broken), or also how far it breaks them (to pick the least-bad plan when none keeps them).
enum class Judge { Feasibility, Violation };

// The polynomial profile from (dr = r_f - r, v) to v_f in t_go, and how far it breaks the limits.
// Horizontally the acceleration is quadratic and ends at zero (Apollo's form with a target
// acceleration), so the lander arrives upright and the hand-over to the terminal descent asks for
// no sudden change of attitude. Vertically it is E-guidance's linear acceleration, free at the
// end, plus `shape` times mu q(s), where q(s) = 1 - 6 s + 6 s^2 (s = tau / t_go) is the one
// quadratic that changes neither velocity nor position over the burn and mu takes a third of
// the linear law's start-to-end slope off its ends. Shape 0 is the plain linear law, which
// brakes hardest at the start; shape 1 the flattest, nearest the fuel-optimal constant
// thrust, leaving the most thrust at the start for the horizontal. Which one lights lowest
// depends on how much turning back the horizontal has to do (a lander released long and
// drifting away needs a partial flattening), so guidance tries several.
Plan evaluate_plan(HorizontalPlan& hp, const Vec3& dr, const Vec3& v, const Vec3& v_f, double g,
                   double t_go, const PlanLimits& lim, double shape, Judge judge) {
  const double t = t_go;
  const double t2 = t * t;
  // Vertical: linear from az0 to azf, plus shape * mu q(s).
  const double az0 = 6.0 * dr.z() / t2 - 2.0 * (2.0 * v.z() + v_f.z()) / t;
  const double azf = -6.0 * dr.z() / t2 + 2.0 * (v.z() + 2.0 * v_f.z()) / t;
  const double mu = -shape * (az0 - azf) / 3.0;

  Plan p;
  p.n0 = az0 + mu;
  p.n1 = (azf - az0) / t - 6.0 * mu / t;
  p.n2 = 6.0 * mu / t2;
  p.shape = shape;
  const double end_viol = std::max(0.0, azf + mu + g - lim.accel_z_end_max);
  const double z0 = -dr.z();  // height above the aim point
  // The vertical acceleration and the height above the aim point at sample k.
  const auto vertical_at = [&](int k, double& az, double& z) {
    const double f = static_cast<double>(k) / kPlanSamples;
    const double tau = f * t;
    az = p.n0 + p.n1 * tau + p.n2 * tau * tau + g;
    z = z0 + tau * (v.z() + tau * (p.n0 / 2.0 + tau * (p.n1 / 6.0 + tau * p.n2 / 12.0)));
  };
  const auto a_lim_at = [&](int k) {
    const double f = static_cast<double>(k) / kPlanSamples;
    return lim.accel_start + f * (lim.accel_end - lim.accel_start);
  };
  if (judge == Judge::Feasibility) {
    // Every term of the violation below is zero or positive, so the plan is feasible exactly
    // when none is positive: they are tried cheapest first, the vertical ones (which need no
    // horizontal sample and break most plans of a search: the path through the aim point, the
    // end's deceleration) before the thrust and the tilt.
    p.violation = end_viol;
    if (p.violation > 0.0) return p;
    std::array<double, kPlanSamples + 1> az{}, z{};
    for (int k = 0; k <= kPlanSamples; ++k) {
      vertical_at(k, az[k], z[k]);
      p.violation = std::max(0.0, lim.accel_min - az[k]) + 0.05 * std::max(0.0, -0.5 - z[k]);
      if (p.violation > 0.0) return p;
    }
    for (int k = 0; k <= kPlanSamples; ++k) {
      p.violation = std::max(0.0, std::sqrt(hp.accel2(k) + az[k] * az[k]) - a_lim_at(k)) +
                    std::max(0.0, hp.accel(k) - tan_tilt_at(lim, z[k]) * std::max(az[k], 0.0));
      if (p.violation > 0.0) return p;
    }
    p.a0_H = Vec3(hp.a0().x(), hp.a0().y(), p.n0 + g);  // a broken plan's is never read
    return p;
  }
  p.a0_H = Vec3(hp.a0().x(), hp.a0().y(), p.n0 + g);
  double viol = 0.0;
  for (int k = 0; k <= kPlanSamples; ++k) {
    double az = 0.0, z = 0.0;
    vertical_at(k, az, z);
    viol += std::max(0.0, std::sqrt(hp.accel2(k) + az * az) - a_lim_at(k));
    viol += std::max(0.0, lim.accel_min - az);
    viol += std::max(0.0, hp.accel(k) - tan_tilt_at(lim, z) * std::max(az, 0.0));
    // The path must come down onto the aim point from above, never through it.
    viol += 0.05 * std::max(0.0, -0.5 - z);
  }
  viol += end_viol;
  p.violation = viol;
  return p;
}

Plan evaluate_plan(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g, double t_go,
                   const PlanLimits& lim, double shape) {
  HorizontalPlan hp(dr, v, v_f, t_go);
  return evaluate_plan(hp, dr, v, v_f, g, t_go, lim, shape, Judge::Violation);
}

// Vertical shapes tried, flattest first: it lights lowest in most cases.
constexpr double kVerticalShapes[] = {1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0};

// Whether some shape's plan may keep the end's limit on the vertical deceleration. That end
// acceleration, azf + mu + g with mu = -shape (az0 - azf) / 3, is monotonic in the shape in
// floating point as in exact arithmetic, so the extreme shape that lowers it most decides for all.
bool some_shape_keeps_the_end(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g, double t_go,
                              const PlanLimits& lim) {
  const double t = t_go;
  const double t2 = t * t;
  // As evaluate_plan works them out, to the bit.
  const double az0 = 6.0 * dr.z() / t2 - 2.0 * (2.0 * v.z() + v_f.z()) / t;
  const double azf = -6.0 * dr.z() / t2 + 2.0 * (v.z() + 2.0 * v_f.z()) / t;
  const double shape = az0 - azf >= 0.0 ? kVerticalShapes[0] : kVerticalShapes[3];
  const double mu = -shape * (az0 - azf) / 3.0;
  return !(std::max(0.0, azf + mu + g - lim.accel_z_end_max) > 0.0);
}

// The first shape that keeps every limit, else the least-violating one (judged by violation).
Plan evaluate_shapes(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g, double t_go,
                     const PlanLimits& lim, Judge judge) {
  Plan best;
  best.violation = 1e300;
  // Judged by feasibility alone, a broken plan is never read: any will do.
  if (judge == Judge::Feasibility && !some_shape_keeps_the_end(dr, v, v_f, g, t_go, lim))
    return best;
  HorizontalPlan hp(dr, v, v_f, t_go);
  for (const double shape : kVerticalShapes) {
    const Plan p = evaluate_plan(hp, dr, v, v_f, g, t_go, lim, shape, judge);
    if (p.violation <= 0.0) return p;
    if (p.violation < best.violation) best = p;
  }
  return best;
}

constexpr double kMinTgoS = 1.0;
constexpr double kMaxTgoS = 300.0;
constexpr double kTgoGrowth = 1.04;

struct TgoChoice {
  bool feasible = false;
  double t_go = 0.0;
  Plan plan;
};

// Refines the edge between an infeasible and a feasible time to go by bisection.
TgoChoice refine_edge(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g,
                      const PlanLimits& lim, double lo, double hi, const Plan& at_hi) {
  Plan ph = at_hi;
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    const Plan pm = evaluate_shapes(dr, v, v_f, g, mid, lim, Judge::Feasibility);
    if (pm.violation <= 0.0) {
      hi = mid;
      ph = pm;
    } else {
      lo = mid;
    }
  }
  return {true, hi, ph};
}

// The scan's times to go are kMinTgoS * kTgoGrowth^k, wherever it starts: near the edge of
// feasibility a plan may be feasible over less than one step, and a grid that moved with the hint
// would make the answer (and the ignition height found with it) flicker from cycle to cycle.
double on_tgo_grid(double t_s) {
  const double k =
      std::floor(std::log(std::clamp(t_s, kMinTgoS, kMaxTgoS) / kMinTgoS) / std::log(kTgoGrowth));
  return kMinTgoS * std::pow(kTgoGrowth, k);
}

// Shortest feasible time to go: a geometric scan, then bisection on the first feasible step.
// A hint (last cycle's answer) starts the scan near the edge: scan down while feasible, up while
// not. Without any feasible time to go it returns the least-violating one when judged by
// violation, and an arbitrary infeasible one when judged by feasibility alone.
TgoChoice scan_tgo(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g, const PlanLimits& lim,
                   double hint_s, Judge judge) {
  if (hint_s > kMinTgoS) {
    double t = on_tgo_grid(hint_s);
    Plan p = evaluate_shapes(dr, v, v_f, g, t, lim, judge);
    if (p.violation <= 0.0) {
      while (t > kMinTgoS) {
        const double lower = std::max(kMinTgoS, t / kTgoGrowth);
        const Plan pl = evaluate_shapes(dr, v, v_f, g, lower, lim, Judge::Feasibility);
        if (pl.violation > 0.0) return refine_edge(dr, v, v_f, g, lim, lower, t, p);
        t = lower;
        p = pl;
      }
      return {true, t, p};
    }
  }
  double prev = 0.0;
  double best_t = kMinTgoS;
  double best_v = 1e300;
  Plan best_plan;
  const double t0 = hint_s > kMinTgoS ? on_tgo_grid(hint_s) : kMinTgoS;
  for (double t = t0; t <= kMaxTgoS; t *= kTgoGrowth) {
    const Plan p = evaluate_shapes(dr, v, v_f, g, t, lim, judge);
    if (p.violation <= 0.0) {
      if (prev <= 0.0) return {true, t, p};
      return refine_edge(dr, v, v_f, g, lim, prev, t, p);
    }
    if (p.violation < best_v) {
      best_v = p.violation;
      best_t = t;
      best_plan = p;
    }
    prev = t;
  }
  if (t0 > kMinTgoS) return scan_tgo(dr, v, v_f, g, lim, 0.0, judge);
  return {false, best_t, best_plan};
}

// The scan judged by feasibility (most plans tried break a limit early), and only when no time
// to go is feasible, again by violation for the least-bad plan: the same answer either way.
TgoChoice shortest_tgo(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g,
                       const PlanLimits& lim, double hint_s = 0.0) {
  const TgoChoice c = scan_tgo(dr, v, v_f, g, lim, hint_s, Judge::Feasibility);
  return c.feasible ? c : scan_tgo(dr, v, v_f, g, lim, hint_s, Judge::Violation);
}

// The shortest feasible time to go, or none: the plan of an infeasible answer is not one to fly.
TgoChoice shortest_feasible_tgo(const Vec3& dr, const Vec3& v, const Vec3& v_f, double g,
                                const PlanLimits& lim, double hint_s) {
  return scan_tgo(dr, v, v_f, g, lim, hint_s, Judge::Feasibility);
}

constexpr double kTypicalBurnS = 40.0;
// Below the plan's limit on average: the mass estimate at the aim point errs heavy, not light.
constexpr double kTypicalThrottle = 0.6;

// The lander is lighter at the end of the burn; the plan may count on the mass it will have then.
double end_mass(const PoweredDescentInput& in, double burn_s) {
  if (in.isp_s <= 0.0) return in.mass_kg;
  const double mdot = kTypicalThrottle * in.max_thrust_n / (in.isp_s * kG0);
  return std::max(0.7 * in.mass_kg, in.mass_kg - mdot * burn_s);
}

double heading_to(const Vec3& from_H, const Vec3& to_H) {
  return wrap_two_pi(std::atan2(to_H.y() - from_H.y(), to_H.x() - from_H.x()));
}

double horizontal_norm(const Vec3& a) {
  return std::hypot(a.x(), a.y());
}

// The turn rate the ignition height allows for, from where the engines point to where the burn
// will first push: the attitude loop's 15 deg/s, less for the start and the stop of the turn.
constexpr double kTurnAllowanceRadS = 10.0 * kDegToRad;
// The nose follows the bearing to the target no faster than this.
constexpr double kHeadingSlewRadS = 5.0 * kDegToRad;

// Below this the polynomial's gains grow too stiff for the attitude loop: stop re-planning.
constexpr double kFreezeTgoS = 4.0;
// Stage A turns the engines to the burn's first direction this far above the ignition height.
constexpr double kPreTiltAboveIgnitionM = 400.0;
// Hand over to the terminal descent this close to the aim point.
constexpr double kTerminalTgoS = 1.0;
// ... or this long after the time to go last fell (by more than the margin), within this height
// above the aim point.
constexpr double kTgoStallS = 5.0;
constexpr double kTgoStallMarginS = 0.5;
constexpr double kStallHandOverM = 30.0;
// Stage B lasts while the engines come up to thrust.
constexpr double kStageBS = 2.0;
constexpr double kStageCMaxS = 15.0;
constexpr double kStageDMaxS = 20.0;
// Closer than this the bearing to the target is too jumpy to steer the nose by.
constexpr double kHeadingRangeM = 20.0;

}  // namespace

PoweredDescentGuidance::PoweredDescentGuidance(PoweredDescentConfig cfg) : cfg_(cfg) {}

void PoweredDescentGuidance::set_programmes(bool p1, bool p2, bool p3, bool p4) {
  pilot_p1_ = p1;
  pilot_p2_ = p2;
  pilot_p3_ = p3;
  pilot_p4_ = p4;
}

void PoweredDescentGuidance::set_descent_rate(double rate_mps) {
  set_rate_mps_ = std::clamp(rate_mps, 0.0, 100.0);
}

void PoweredDescentGuidance::step_descent_rate(int steps) {
  // Up arrow (positive) means "slower down": the rate is positive downward.
  set_descent_rate(set_rate_mps_ - 0.5 * steps);
}

void PoweredDescentGuidance::set_autopilot(bool on) {
  if (!on && autopilot_ && ignited_ && !landed_) {
    // The pilot takes over with the programmes the autopilot was running, so the engines do
    // not drop out under him; keys 1-4 then change them.
    pilot_p1_ = active_p1_;
    pilot_p2_ = active_p2_;
    pilot_p3_ = active_p3_;
    pilot_p4_ = active_p4_;
  }
  if (on && !autopilot_) {
    // Re-engaging: the polynomial picks up from wherever the pilot left the lander.
    terminal_ = false;
    t_go_s_ = 0.0;
    tgo_low_s_ = 0.0;
  }
  autopilot_ = on;
}

void PoweredDescentGuidance::notify_touchdown() {
  landed_ = true;
}

double PoweredDescentGuidance::tilt_limit(double height_m) const {
  // Full tilt only well above the ground, where an attitude error has time to be corrected.
  return std::atan(tan_tilt_at(base_limits(cfg_, 0.0), height_m - cfg_.aim_height_m));
}

void PoweredDescentGuidance::estimate_thrust(const PoweredDescentInput& in, double dt_s) {
  // The accelerometer sees thrust (and a little drag) produced by last cycle's throttle. Their
  // ratio to the nominal figure also absorbs the error of the mass estimate, which is what the
  // guidance needs: the acceleration a throttle setting really gives.
  if (!ignited_ || last_throttle_ < 0.15 || lit_time_s_ < 0.5 || in.mass_kg <= 0.0 ||
      in.max_thrust_n <= 0.0) {
    return;
  }
  const double nominal = last_throttle_ * in.max_thrust_n / in.mass_kg;
  const double ratio = in.accel_meas_H.norm() / nominal;
  // Far outside the engines' tolerance is a sensor fault, not a weak engine: ignore it.
  if (ratio < 0.7 || ratio > 1.3) return;
  const double alpha = dt_s / (cfg_.thrust_filter_time_s + dt_s);
  thrust_scale_ += alpha * (ratio - thrust_scale_);
}

double PoweredDescentGuidance::predict_ignition_alt(const PoweredDescentInput& in) {
  // The lowest height from which a burn lit now, at the present velocity, is feasible with the
  // ignition margin. It grows as the lander falls faster; the engines light when it meets the
  // present height.
  const double a_max = thrust_scale_ * in.max_thrust_n / in.mass_kg;
  PlanLimits lim = base_limits(cfg_, in.g_mps2);
  lim.accel_start = cfg_.ignition_thrust_fraction * a_max;
  lim.accel_end = cfg_.ignition_thrust_fraction * a_max * in.mass_kg / end_mass(in, kTypicalBurnS);
  lim.accel_min = cfg_.min_throttle * a_max * 1.05;
  const Vec3 v_f(0.0, 0.0, -cfg_.aim_descent_rate_mps);
  double hint = pred_tgo_s_;
  double feasible_height = -1.0;
  const auto feasible = [&](double height) {
    const Vec3 dr(-in.r_H.x(), -in.r_H.y(), cfg_.aim_height_m - height);
    const TgoChoice c = shortest_feasible_tgo(dr, in.v_H, v_f, in.g_mps2, lim, hint);
    if (c.feasible) {
      hint = c.t_go;
      // The burn's first thrust direction, from the lowest feasible height tried so far.
      if (feasible_height < 0.0 || height < feasible_height) {
        feasible_height = height;
        ignition_dir_H_ = c.plan.a0_H.normalized();
      }
    }
    return c.feasible;
  };
  constexpr double kCeilingM = 10000.0;
  // Last cycle's answer brackets this one's: the state has barely moved.
  double lo = cfg_.aim_height_m;
  double hi = kCeilingM;
  if (pred_alt_m_ > 0.0) {
    double step = 25.0;
    hi = std::min(kCeilingM, pred_alt_m_ + step);
    while (hi < kCeilingM && !feasible(hi)) {
      lo = hi;
      step *= 2.0;
      hi = std::min(kCeilingM, hi + step);
    }
    if (lo <= cfg_.aim_height_m) {
      step = 25.0;
      lo = std::max(cfg_.aim_height_m, pred_alt_m_ - step);
      while (lo > cfg_.aim_height_m && feasible(lo)) {
        hi = lo;
        step *= 2.0;
        lo = std::max(cfg_.aim_height_m, lo - step);
      }
    }
  }
  if (feasible(lo)) {
    hi = lo;
  } else if (!feasible(hi)) {
    hi = kCeilingM;
  } else {
    while (hi - lo > 0.5) {
      const double mid = 0.5 * (lo + hi);
      (feasible(mid) ? hi : lo) = mid;
    }
  }
  pred_alt_m_ = hi;
  pred_tgo_s_ = hint;
  return hi;
}

PoweredDescentGuidance::Accel PoweredDescentGuidance::polynomial_guidance(
    const PoweredDescentInput& in, double dt_s) {
  const Vec3 r_f(0.0, 0.0, cfg_.aim_height_m);
  const Vec3 v_f(0.0, 0.0, -cfg_.aim_descent_rate_mps);
  const Vec3 dr = r_f - in.r_H;
  Plan plan;
  if (t_go_s_ > 0.0 && t_go_s_ < kFreezeTgoS) {
    t_go_s_ = std::max(t_go_s_ - dt_s, 1e-3);
    plan = evaluate_plan(dr, in.v_H, v_f, in.g_mps2, t_go_s_, PlanLimits{}, plan_shape_);
  } else {
    const double a_max = thrust_scale_ * in.max_thrust_n / in.mass_kg;
    PlanLimits lim = base_limits(cfg_, in.g_mps2);
    lim.accel_start = cfg_.run_thrust_fraction * a_max;
    const double m_end = end_mass(in, t_go_s_ > 0.0 ? t_go_s_ : kTypicalBurnS);
    lim.accel_end = cfg_.run_thrust_fraction * thrust_scale_ * in.max_thrust_n / m_end;
    lim.accel_min = cfg_.min_throttle * a_max * 1.05;
    const double hint = t_go_s_ > 0.0 ? t_go_s_ - dt_s : pred_tgo_s_;
    TgoChoice c = shortest_feasible_tgo(dr, in.v_H, v_f, in.g_mps2, lim, hint);
    if (!c.feasible) {
      // Behind the plan: allow the full thrust before settling for the least-bad profile.
      lim.accel_start = a_max;
      lim.accel_end = a_max * in.mass_kg / m_end;
      c = shortest_tgo(dr, in.v_H, v_f, in.g_mps2, lim, hint);
    }
    t_go_s_ = c.t_go;
    plan = c.plan;
    plan_shape_ = plan.shape;
  }
  if (t_go_s_ <= kTerminalTgoS) terminal_ = true;
  // A plan that no longer shortens is circling the aim point: a lander drifting past the target
  // low down, its tilt held to the low limit, re-plans about it without reaching the last
  // second, and hovers there until it runs dry. Near the aim's height the terminal descent takes
  // it from there, holding position while it comes down.
  if (t_go_s_ < tgo_low_s_ - kTgoStallMarginS || tgo_low_s_ <= 0.0) {
    tgo_low_s_ = t_go_s_;
    tgo_low_t_s_ = in.t_s;
  }
  if (in.t_s - tgo_low_t_s_ >= kTgoStallS && in.r_H.z() < cfg_.aim_height_m + kStallHandOverM)
    terminal_ = true;
  // "set@": the descent rate the plan holds a second from now.
  const double tau = std::min(1.0, t_go_s_);
  const double vz = plan.vertical_speed(in.v_H.z(), tau);
  return {plan.a0_H, -vz};
}

PoweredDescentGuidance::Accel PoweredDescentGuidance::terminal_guidance(
    const PoweredDescentInput& in) const {
  // Descent rate eases from the aim point's down to the touchdown rate as the ground nears.
  const double h = std::max(0.0, in.r_H.z());
  const double sloped = cfg_.touchdown_rate_mps + cfg_.terminal_rate_gain_per_m * h;
  const double rate = std::min(cfg_.aim_descent_rate_mps, sloped);
  // Feed forward the schedule's own deceleration, d(rate)/dt, while on the sloped part.
  const double ff =
      sloped < cfg_.aim_descent_rate_mps ? -cfg_.terminal_rate_gain_per_m * in.v_H.z() : 0.0;
  constexpr double kRateGain = 0.8;
  // Position hold: about 0.3 rad/s, critically damped, slow enough for the attitude loop.
  constexpr double kPosGain = 0.09;
  constexpr double kVelGain = 0.6;
  Vec3 a;
  a.z() = in.g_mps2 + ff + kRateGain * (-rate - in.v_H.z());
  a.x() = -kPosGain * in.r_H.x() - kVelGain * in.v_H.x();
  a.y() = -kPosGain * in.r_H.y() - kVelGain * in.v_H.y();
  return {a, rate};
}

PoweredDescentGuidance::Accel PoweredDescentGuidance::manual_programmes(
    const PoweredDescentInput& in) const {
  constexpr double kRateGain = 0.8;
  constexpr double kVelGain = 0.5;
  constexpr double kApproachTimeS = 20.0;
  constexpr double kApproachSpeedMps = 20.0;
  const double h = std::max(0.0, in.r_H.z());
  const Vec3 r_h(in.r_H.x(), in.r_H.y(), 0.0);
  const Vec3 v_h(in.v_H.x(), in.v_H.y(), 0.0);
  const double range = r_h.norm();

  double rate = set_rate_mps_;
  Vec3 a_h = Vec3::Zero();
  if (pilot_p4_) {
    // Glide path: fly toward the target at a speed that shrinks with range, and come down so
    // the height above the aim point runs out when the range does.
    Vec3 v_des = -r_h / kApproachTimeS;
    if (v_des.norm() > kApproachSpeedMps) v_des *= kApproachSpeedMps / v_des.norm();
    a_h = kVelGain * (v_des - v_h);
    const double schedule = std::min(cfg_.aim_descent_rate_mps,
                                     cfg_.touchdown_rate_mps + cfg_.terminal_rate_gain_per_m * h);
    if (h > cfg_.aim_height_m) {
      const double t_range = range / std::max(v_des.norm(), 1.0);
      rate = (h - cfg_.aim_height_m) / std::max(t_range, 1.0);
      rate = std::clamp(rate, schedule, 15.0);
    } else {
      rate = (range < 3.0 && v_h.norm() < 0.5) ? schedule : 0.0;
    }
  } else if (pilot_p2_) {
    a_h = -kVelGain * v_h;
  }
  Vec3 a = a_h;
  // Without P1 the engines only carry the weight, so a tilt for P2 or P4 does not sink the lander.
  a.z() = in.g_mps2 + (pilot_p1_ ? kRateGain * (-rate - in.v_H.z()) : 0.0);
  return {a, rate};
}

void PoweredDescentGuidance::turn_heading_toward(double bearing_rad, double dt_s) {
  // The nose follows the bearing at a slew the attitude loop keeps up with under thrust. Passing
  // near the target the bearing can swing by a right angle in a second; a yaw that large, flown
  // while tilted, throws the engines' axis tens of degrees off the thrust it must give.
  const double most = kHeadingSlewRadS * dt_s;
  const double step = std::clamp(wrap_pi(bearing_rad - hold_heading_rad_), -most, most);
  hold_heading_rad_ = wrap_two_pi(hold_heading_rad_ + step);
}

void PoweredDescentGuidance::advance_stage(const PoweredDescentInput& in) {
  // One stage per cycle at most, so the sequence is always A, B, C, D, E, F in order.
  const double in_stage = in.t_s - stage_t_s_;
  const Vec3 r_h(in.r_H.x(), in.r_H.y(), 0.0);
  const Vec3 v_h(in.v_H.x(), in.v_H.y(), 0.0);
  const double range = r_h.norm();
  bool next = false;
  switch (stage_) {
    case 'A':
      next = ignited_;
      break;
    case 'B':
      next = in.t_s - ignition_t_s_ >= kStageBS || terminal_;
      break;
    case 'C': {
      // Forward velocity nulled: what is left of it points at the target.
      const Vec3 u = range > 1e-6 ? Vec3(-r_h / range) : Vec3::Zero();
      const double along = v_h.dot(u);
      const double across = (v_h - along * u).norm();
      next = (along >= -0.5 && across <= 2.0 + 0.2 * std::abs(along)) || range < kHeadingRangeM ||
             in_stage >= kStageCMaxS || terminal_;
      break;
    }
    case 'D': {
      const double err = std::abs(wrap_pi(heading_to(in.r_H, Vec3::Zero()) - in.heading_rad));
      next =
          err < 10.0 * kDegToRad || range < kHeadingRangeM || in_stage >= kStageDMaxS || terminal_;
      break;
    }
    case 'E':
      next = terminal_;
      break;
    default:
      break;
  }
  if (next) {
    stage_ = static_cast<char>(stage_ + 1);
    stage_t_s_ = in.t_s;
  }
}

PoweredDescentCommand PoweredDescentGuidance::to_command(const PoweredDescentInput& in,
                                                         const Accel& a,
                                                         double tilt_max_rad) const {
  PoweredDescentCommand cmd;
  const double a_max = thrust_scale_ * in.max_thrust_n / in.mass_kg;
  Vec3 acc = a.a_H;
  // Tilt limit: keep the vertical part, trim the horizontal one.
  acc.z() = std::max(acc.z(), cfg_.min_throttle * a_max);
  const double h = horizontal_norm(acc);
  const double h_max = std::tan(tilt_max_rad) * acc.z();
  if (h > h_max) {
    acc.x() *= h_max / h;
    acc.y() *= h_max / h;
  }
  // Saturation: the vertical part has priority, the horizontal one gets what is left.
  if (acc.norm() > a_max) {
    acc.z() = std::min(acc.z(), a_max);
    const double h_left = std::sqrt(std::max(0.0, a_max * a_max - acc.z() * acc.z()));
    const double hn = horizontal_norm(acc);
    if (hn > h_left && hn > 0.0) {
      acc.x() *= h_left / hn;
      acc.y() *= h_left / hn;
    }
  }
  cmd.engines_on = true;
  cmd.thrust_dir_H = acc.normalized();
  cmd.throttle = std::clamp(acc.norm() / a_max, cfg_.min_throttle, 1.0);
  cmd.set_descent_rate_mps = a.set_rate_mps;
  return cmd;
}

PoweredDescentCommand PoweredDescentGuidance::update(const PoweredDescentInput& in, double dt_s) {
  if (!heading_held_) {
    hold_heading_rad_ = in.heading_rad;
    heading_held_ = true;
  }
  estimate_thrust(in, dt_s);

  PoweredDescentCommand cmd;
  const double range = std::hypot(in.r_H.x(), in.r_H.y());
  const double bearing = heading_to(in.r_H, Vec3::Zero());

  if (landed_ || in.mass_kg <= 0.0 || in.max_thrust_n <= 0.0) {
    cmd.stage = stage_;
    cmd.heading_rad = hold_heading_rad_;
    last_throttle_ = 0.0;
    return cmd;
  }

  if (autopilot_) {
    if (!ignited_) {
      const double last_light_at = light_at_m_;
      ignition_alt_m_ = predict_ignition_alt(in);
      // The prediction is for a burn lit now along its first direction; engines pointing
      // elsewhere (a lander let go still hanging engines-up) push only once turned, and the
      // lander falls on meanwhile. They light that much higher.
      const double axis_error =
          std::acos(std::clamp(in.thrust_axis_H.normalized().dot(ignition_dir_H_), -1.0, 1.0));
      const double t_turn = axis_error / kTurnAllowanceRadS;
      light_at_m_ = ignition_alt_m_ +
                    (std::max(0.0, -in.v_H.z()) * t_turn + 0.5 * in.g_mps2 * t_turn * t_turn);
      // Light on the cycle nearest to where the required height meets the present one: the gap
      // closes by a cycle's fall plus the requirement's own rise.
      const double closing =
          std::max(0.0, -in.v_H.z()) * dt_s +
          (last_light_at > 0.0 ? std::max(0.0, light_at_m_ - last_light_at) : 0.0);
      if (in.r_H.z() - light_at_m_ <= 0.5 * closing) {
        ignited_ = true;
        ignition_t_s_ = in.t_s;
        ignition_alt_m_ = in.r_H.z();
      }
    }
    advance_stage(in);
    if (!ignited_) {
      // Stage A: level the lander, nose held, engines cold. Near the ignition height the
      // engines turn to where the burn will first push, so that it does not start with seconds
      // of turning (up to the 30 deg tilt) while the plan, at the edge of feasibility, runs on.
      const bool near = in.r_H.z() < light_at_m_ + kPreTiltAboveIgnitionM;
      cmd.thrust_dir_H = near && ignition_dir_H_.z() > 0.0 ? ignition_dir_H_ : Vec3::UnitZ();
      cmd.heading_rad = hold_heading_rad_;
      cmd.stage = stage_;
      cmd.ignition_alt_m = ignition_alt_m_;
      cmd.light_at_m = light_at_m_;
      cmd.set_descent_rate_mps = -in.v_H.z();
      last_throttle_ = 0.0;
      return cmd;
    }
    const Accel a = terminal_ ? terminal_guidance(in) : polynomial_guidance(in, dt_s);
    cmd = to_command(in, a, terminal_ ? cfg_.low_tilt_rad : tilt_limit(in.r_H.z()));
    const double axis_error =
        std::acos(std::clamp(in.thrust_axis_H.normalized().dot(cmd.thrust_dir_H), -1.0, 1.0));
    if (axis_error > cfg_.max_thrust_axis_error_rad) cmd.throttle = cfg_.min_throttle;
    cmd.ignition_alt_m = ignition_alt_m_;
    cmd.stage = stage_;
    cmd.p1 = true;
    cmd.p2 = stage_ == 'C' || stage_ == 'D';
    cmd.p3 = stage_ == 'D' || stage_ == 'E';
    cmd.p4 = stage_ == 'E' || stage_ == 'F';
    if (cmd.p3 && range > kHeadingRangeM) turn_heading_toward(bearing, dt_s);
    cmd.heading_rad = hold_heading_rad_;
  } else {
    const bool thrusting = pilot_p1_ || pilot_p2_ || pilot_p4_;
    if (thrusting) {
      if (!ignited_) {
        ignition_t_s_ = in.t_s;
        ignition_alt_m_ = in.r_H.z();
      }
      ignited_ = true;
      cmd = to_command(in, manual_programmes(in), tilt_limit(in.r_H.z()));
    } else {
      // Nothing of ours acts: the engines are the pilot's.
      cmd.set_descent_rate_mps = set_rate_mps_;
    }
    if (pilot_p3_ && range > kHeadingRangeM) turn_heading_toward(bearing, dt_s);
    cmd.heading_rad = hold_heading_rad_;
    cmd.p1 = pilot_p1_;
    cmd.p2 = pilot_p2_;
    cmd.p3 = pilot_p3_;
    cmd.p4 = pilot_p4_;
    cmd.stage = stage_;
    cmd.ignition_alt_m = ignited_ ? ignition_alt_m_ : std::max(0.0, in.r_H.z());
  }

  if (cmd.engines_on) {
    lit_time_s_ += dt_s;
  } else {
    lit_time_s_ = 0.0;
  }
  last_throttle_ = cmd.engines_on ? cmd.throttle : 0.0;
  active_p1_ = cmd.p1;
  active_p2_ = cmd.p2;
  active_p3_ = cmd.p3;
  active_p4_ = cmd.p4;
  cmd.touchdown_imminent = cmd.engines_on && in.r_H.z() < 0.5 && in.v_H.z() <= 0.0;
  return cmd;
}

}  // namespace drm1
