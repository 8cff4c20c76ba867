// Classical elements, anomaly equations and universal-variable Kepler propagation.
#include "world/physics/orbit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace drm1 {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Below these the apse line (e) or node line (sin i) is lost in rounding noise of the state, so
// the conventions of OrbitalElements take over. The round trip stays exact either way.
constexpr double kCircularTol = 1e-10;
constexpr double kEquatorialTol = 1e-10;

// Root of an increasing function by Newton steps kept inside a shrinking bracket [lo, hi]. As in
// Numerical Recipes' rtsafe, a bisection replaces any Newton step that would leave the bracket or
// fails to halve the step before last: Newton alone crawls along exponentials (hyperbolic
// anomalies) approached from their flat side. The callback writes f(x), f'(x) and the rounding
// noise of f (eps times the sum of the magnitudes of its terms); once f is down in that noise the
// root is as exact as doubles allow, and further steps would only wander. A non-finite f means x
// overshot so far that terms overflowed, which happens only on the side away from zero.
template <class FDF>
double solve_increasing(const FDF& fdf, double lo, double hi, double x) {
  double step_before_last = hi - lo;
  double last_step = hi - lo;
  for (int it = 0; it < 200; ++it) {
    double f = 0.0, df = 0.0, noise = 0.0;
    fdf(x, f, df, noise);
    if (std::abs(f) <= noise) {
      const double polished = x - f / df;
      return polished >= lo && polished <= hi ? polished : x;
    }
    if (!std::isfinite(f)) {
      (x > 0.0 ? hi : lo) = x;
    } else if (f < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    double next = std::isfinite(f) ? x - f / df : lo;
    if (!(next >= lo && next <= hi) || std::abs(next - x) > 0.5 * std::abs(step_before_last)) {
      next = 0.5 * (lo + hi);
    }
    step_before_last = last_step;
    last_step = next - x;
    x = next;
    if (std::abs(last_step) <= kEps * std::abs(x) || hi - lo <= 2.0 * kEps * std::abs(x)) break;
  }
  return x;
}

// Taylor coefficients 1/(2k+2)! and 1/(2k+3)! of the Stumpff functions C and S.
constexpr int kStumpffTerms = 13;
constexpr std::array<double, kStumpffTerms> stumpff_coefficients(int offset) {
  std::array<double, kStumpffTerms> c{};
  double fact = 1.0;
  for (int n = 1; n < offset; ++n) fact *= n;
  for (int k = 0; k < kStumpffTerms; ++k) {
    const int n = 2 * k + offset;
    if (k > 0)
      fact *= static_cast<double>(n - 1) * static_cast<double>(n);
    else
      fact *= n;
    c[static_cast<std::size_t>(k)] = 1.0 / fact;
  }
  return c;
}
constexpr auto kStumpffC = stumpff_coefficients(2);
constexpr auto kStumpffS = stumpff_coefficients(3);

// Stumpff functions C(z) = (1 - cos sqrt z) / z and S(z) = (sqrt z - sin sqrt z) / z^1.5, with
// their hyperbolic continuations for z < 0. The closed forms cancel badly near z = 0, where the
// series (13 terms reach machine precision for |z| < 2.5) takes over.
void stumpff(double z, double& c, double& s) {
  if (z > 2.5) {
    const double q = std::sqrt(z);
    const double h = std::sin(0.5 * q);
    c = 2.0 * h * h / z;
    s = (q - std::sin(q)) / (z * q);
  } else if (z < -2.5) {
    const double q = std::sqrt(-z);
    const double h = std::sinh(0.5 * q);
    c = -2.0 * h * h / z;
    s = (std::sinh(q) - q) / (-z * q);
  } else {
    c = kStumpffC[kStumpffTerms - 1];
    s = kStumpffS[kStumpffTerms - 1];
    for (int k = kStumpffTerms - 2; k >= 0; --k) {
      c = kStumpffC[static_cast<std::size_t>(k)] - z * c;
      s = kStumpffS[static_cast<std::size_t>(k)] - z * s;
    }
  }
}

// Semi-latus rectum and eccentricity of the orbit through (r, v), computed without a so that
// they stay finite through the parabolic case.
void conic_shape(const Vec3& r, const Vec3& v, double mu, double& p, double& e) {
  p = r.cross(v).squaredNorm() / mu;
  const Vec3 e_vec = (v.squaredNorm() / mu - 1.0 / r.norm()) * r - (r.dot(v) / mu) * v;
  e = e_vec.norm();
}

}  // namespace

OrbitalElements elements_from_state(const Vec3& r, const Vec3& v, double mu) {
  OrbitalElements el;
  const double rn = r.norm();
  const Vec3 h = r.cross(v);
  const double hn = h.norm();
  const Vec3 e_vec = v.cross(h) / mu - r / rn;
  el.e = e_vec.norm();
  el.a_m = -0.5 * mu / specific_energy(r, v, mu);
  const double h_xy = std::hypot(h.x(), h.y());
  el.i_rad = std::atan2(h_xy, h.z());
  // The ascending node lies along z x h = (-h_y, h_x, 0).
  el.node_rad = h_xy > kEquatorialTol * hn ? wrap_two_pi(std::atan2(h.x(), -h.y())) : 0.0;

  const Vec3 h_hat = h / hn;
  const Vec3 node_hat(std::cos(el.node_rad), std::sin(el.node_rad), 0.0);
  const Vec3 node_perp = h_hat.cross(node_hat);  // 90 degrees past the node, along the motion
  double nu = 0.0;
  if (el.e > kCircularTol) {
    el.argp_rad = wrap_two_pi(std::atan2(e_vec.dot(node_perp), e_vec.dot(node_hat)));
    const Vec3 e_hat = e_vec / el.e;
    nu = std::atan2(r.dot(h_hat.cross(e_hat)), r.dot(e_hat));
  } else {
    el.argp_rad = 0.0;
    nu = std::atan2(r.dot(node_perp), r.dot(node_hat));  // the argument of latitude
  }
  el.true_anomaly_rad = el.e < 1.0 ? wrap_two_pi(nu) : wrap_pi(nu);
  return el;
}

void state_from_elements(const OrbitalElements& el, Vec3& r, Vec3& v, double mu) {
  const double p = el.a_m * (1.0 - el.e * el.e);
  const double c = std::cos(el.true_anomaly_rad), s = std::sin(el.true_anomaly_rad);
  const double radius = p / (1.0 + el.e * c);
  const double vs = std::sqrt(mu / p);
  const Mat3 to_n = rot_z(el.node_rad) * rot_x(el.i_rad) * rot_z(el.argp_rad);
  r = to_n * Vec3(radius * c, radius * s, 0.0);
  v = to_n * Vec3(-vs * s, vs * (el.e + c), 0.0);
}

double mean_from_true(double nu_rad, double e) {
  if (e < 1.0) {
    const double turns = std::round(nu_rad / kTwoPi);
    const double half = 0.5 * (nu_rad - turns * kTwoPi);  // in [-pi/2, pi/2], so cos >= 0
    const double ecc_anom =
        2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(half), std::sqrt(1.0 + e) * std::cos(half));
    return ecc_anom - e * std::sin(ecc_anom) + turns * kTwoPi;
  }
  const double t = std::tan(0.5 * nu_rad);
  if (e == 1.0) return t + t * t * t / 3.0;
  const double hyp_anom = 2.0 * std::atanh(std::sqrt((e - 1.0) / (e + 1.0)) * t);
  return e * std::sinh(hyp_anom) - hyp_anom;
}

double true_from_mean(double mean_rad, double e) {
  if (e < 1.0) {
    const double turns = std::round(mean_rad / kTwoPi);
    const double m0 = mean_rad - turns * kTwoPi;
    const double m = std::abs(m0);
    // E - M = e sin E lies in [0, e] for M in [0, pi], and E - e sin E - M is convex there, so
    // Newton from the upper end of the bracket walks down onto the root without overshooting.
    const double hi = std::min(m + e, kPi);
    const double ecc_anom = solve_increasing(
        [&](double x, double& f, double& df, double& noise) {
          const double es = e * std::sin(x);
          f = x - es - m;
          df = 1.0 - e * std::cos(x);
          noise = 2.0 * kEps * (x + es + m);
        },
        m, hi, hi);
    const double half = 0.5 * std::copysign(ecc_anom, m0);
    return 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(half),
                            std::sqrt(1.0 - e) * std::cos(half)) +
           turns * kTwoPi;
  }
  const double m = std::abs(mean_rad);
  if (e == 1.0) {
    // Cardano's root of B^3 + 3 B = 3 M, written to avoid cancellation for small M.
    const double a = 1.5 * m;
    const double w = std::cbrt(a + std::sqrt(a * a + 1.0));
    const double b = w - 1.0 / w;
    return std::copysign(2.0 * std::atan(b), mean_rad);
  }
  // e sinh H - H = M with sinh H >= H gives asinh(M / e) <= H <= asinh(M / (e - 1)); convex
  // again, so Newton starts from the upper bound.
  const double hi = std::asinh(m / (e - 1.0));
  const double hyp_anom = solve_increasing(
      [&](double x, double& f, double& df, double& noise) {
        const double es = e * std::sinh(x);
        f = es - x - m;
        df = e * std::cosh(x) - 1.0;
        noise = 2.0 * kEps * (es + x + m);
      },
      std::asinh(m / e), hi, hi);
  const double nu = 2.0 * std::atan(std::sqrt((e + 1.0) / (e - 1.0)) * std::tanh(0.5 * hyp_anom));
  return std::copysign(nu, mean_rad);
}

double periapsis_radius(const OrbitalElements& el) {
  return el.a_m * (1.0 - el.e);
}

double apoapsis_radius(const OrbitalElements& el) {
  return el.e < 1.0 ? el.a_m * (1.0 + el.e) : kInf;
}

double periapsis_radius(const Vec3& r, const Vec3& v, double mu) {
  double p = 0.0, e = 0.0;
  conic_shape(r, v, mu, p, e);
  return p / (1.0 + e);
}

double apoapsis_radius(const Vec3& r, const Vec3& v, double mu) {
  double p = 0.0, e = 0.0;
  conic_shape(r, v, mu, p, e);
  return e < 1.0 ? p / (1.0 - e) : kInf;
}

double orbital_period_s(double a_m, double mu) {
  return a_m > 0.0 ? kTwoPi * std::sqrt(a_m * a_m * a_m / mu) : kInf;
}

double specific_energy(const Vec3& r, const Vec3& v, double mu) {
  return 0.5 * v.squaredNorm() - mu / r.norm();
}

KeplerState kepler_propagate(const Vec3& r0, const Vec3& v0, double dt_s, double mu) {
  if (dt_s == 0.0) return {r0, v0};
  const double sqrt_mu = std::sqrt(mu);
  const double r0n = r0.norm();
  const double sigma0 = r0.dot(v0) / sqrt_mu;
  const double alpha = 2.0 / r0n - v0.squaredNorm() / mu;  // 1/a, zero for a parabola

  // Whole revolutions change nothing; dropping them keeps the universal anomaly small, so its
  // solution is as precise after a thousand periods as after one.
  double dt = dt_s;
  if (alpha > 0.0) {
    const double period = kTwoPi / (sqrt_mu * alpha * std::sqrt(alpha));
    dt -= std::round(dt / period) * period;
    if (dt == 0.0) return {r0, v0};
  }

  const double target = sqrt_mu * dt;
  double c = 0.0, s = 0.0;
  const auto kepler = [&](double chi, double& f, double& df, double& noise) {
    const double chi2 = chi * chi;
    const double z = alpha * chi2;
    stumpff(z, c, s);
    const double t1 = sigma0 * chi2 * c;
    const double t2 = (1.0 - alpha * r0n) * chi2 * chi * s;
    const double t3 = r0n * chi;
    f = t1 + t2 + t3 - target;
    df = chi2 * c + sigma0 * chi * (1.0 - z * s) + r0n * (1.0 - z * c);
    noise = 2.0 * kEps * (std::abs(t1) + std::abs(t2) + std::abs(t3) + std::abs(target));
  };

  // Bracket the root by magnitude, |chi| in [near, far]. dt/dchi = r / sqrt(mu), so
  // chi = sqrt(mu) dt / r for some r on the arc, and rp <= r <= ra.
  double p = 0.0, e = 0.0;
  conic_shape(r0, v0, mu, p, e);
  const double rp = p / (1.0 + e);
  const double abs_target = std::abs(target);
  double near = 0.0, far = 0.0;
  double guess = 0.0;
  if (alpha > 0.0) {
    // ra from a rather than from p / (1 - e), which is rounding noise on near-radial ellipses.
    near = abs_target / (2.0 / alpha - rp);
    far = rp > 0.0 ? abs_target / rp : kInf;
    // chi = sqrt(a) (E1 - E0), and Kepler's equation keeps E1 - E0 within 2 e of the mean
    // anomaly swept, which bounds chi even for radial ellipses, whose rp is zero.
    const double sqrt_a = 1.0 / std::sqrt(alpha);
    const double swept = abs_target * alpha / sqrt_a;  // mean motion times |dt|
    near = std::max(near, (swept - 2.0) * sqrt_a);
    far = std::min(far, (swept + 2.0) * sqrt_a);
    guess = swept * sqrt_a;
  } else {
    // Open orbit: double a probe from the local rate until it passes the root. Cheaper than
    // bisecting down from the periapsis bound, which is useless on near-radial paths.
    double probe = abs_target / r0n;
    for (int k = 0; k < 1100; ++k) {
      double f = 0.0, df = 0.0, noise = 0.0;
      kepler(std::copysign(probe, dt), f, df, noise);
      if (!std::isfinite(f) || std::abs(f) <= noise || (dt > 0.0) == (f > 0.0)) break;
      near = probe;
      probe *= 2.0;
    }
    far = probe;
    // Large-time asymptote of the hyperbolic Kepler equation, where it is defined.
    const double a = 1.0 / alpha;
    const double sign = dt > 0.0 ? 1.0 : -1.0;
    const double arg =
        -2.0 * mu * alpha * dt / (r0.dot(v0) + sign * std::sqrt(-mu * a) * (1.0 - r0n * alpha));
    guess = std::isfinite(arg) && arg > 1.0 ? std::sqrt(-a) * std::log(arg) : far;
  }
  far = std::max(far, near);
  guess = std::clamp(guess, near, far);
  const double lo = dt > 0.0 ? near : -far;
  const double hi = dt > 0.0 ? far : -near;
  guess = std::copysign(guess, dt);
  const double chi = solve_increasing(kepler, lo, hi, guess);

  const double chi2 = chi * chi;
  const double z = alpha * chi2;
  stumpff(z, c, s);
  const double f = 1.0 - chi2 * c / r0n;
  const double g = dt - chi2 * chi * s / sqrt_mu;
  const Vec3 r = f * r0 + g * v0;
  const double rn = r.norm();
  const double fdot = sqrt_mu / (rn * r0n) * chi * (z * s - 1.0);
  const double gdot = 1.0 - chi2 * c / rn;
  return {r, fdot * r0 + gdot * v0};
}

}  // namespace drm1
