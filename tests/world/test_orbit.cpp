// Tests of Mars gravity, orbital elements, Kepler propagation and the J2 coast propagator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "world/mars/constants.hpp"
#include "world/math.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/orbit.hpp"
#include "world/physics/propagator.hpp"

namespace drm1 {
namespace {

constexpr double kMu = mars::kGM;
constexpr double kR = mars::kJ2RadiusM;
constexpr double kLowOrbitA = kR + 200e3;

Vec3 point_mass_accel(const Vec3& r, const Vec3& /*v*/) {
  return gravity_accel(r, false);
}
Vec3 j2_accel(const Vec3& r, const Vec3& /*v*/) {
  return gravity_accel(r, true);
}

double coast_energy(const KeplerState& s) {
  return 0.5 * s.v.squaredNorm() + gravity_potential(s.r, true);
}

OrbitalElements make_elements(double a, double e, double i_deg, double node_deg, double argp_deg,
                              double nu_deg) {
  return {a, e, i_deg * kDegToRad, node_deg * kDegToRad, argp_deg * kDegToRad, nu_deg * kDegToRad};
}

KeplerState state_of(const OrbitalElements& el) {
  KeplerState s;
  state_from_elements(el, s.r, s.v);
  return s;
}

// Fixed-step RK4 reference over t seconds in steps of at most h (the last one shortened).
KeplerState rk4_reference(KeplerState s, double t, double h,
                          Vec3 (*accel)(const Vec3&, const Vec3&)) {
  const auto n = static_cast<long>(std::floor(t / h));
  for (long k = 0; k < n; ++k) s = rk4_step(s.r, s.v, h, accel);
  const double rest = t - static_cast<double>(n) * h;
  if (rest > 0.0) s = rk4_step(s.r, s.v, rest, accel);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Gravity

TEST(Gravity, NegativeGradientOfPotentialIsAcceleration) {
  const std::vector<Vec3> points = {
      {kLowOrbitA, 0.0, 0.0},  {0.0, 0.0, kLowOrbitA}, {2.1e6, -1.7e6, 2.4e6},
      {-3.0e6, 1.2e6, -1.9e6}, {8.0e6, 5.0e6, -6.0e6}, {3.3e6, 0.9e6, 0.05e6},
  };
  const double step = 10.0;  // m: balances rounding of a 1e7 J/kg potential against curvature
  for (const bool with_j2 : {false, true}) {
    for (const Vec3& p : points) {
      Vec3 grad;
      for (int k = 0; k < 3; ++k) {
        Vec3 dp = Vec3::Zero();
        dp[k] = step;
        grad[k] = (gravity_potential(p + dp, with_j2) - gravity_potential(p - dp, with_j2)) /
                  (2.0 * step);
      }
      const Vec3 a = gravity_accel(p, with_j2);
      EXPECT_LT((a + grad).norm(), 1e-9 * a.norm()) << p.transpose() << " j2=" << with_j2;
    }
  }
  // The J2 part alone, which is a thousandth of the whole, must match too.
  for (const Vec3& p : points) {
    Vec3 grad;
    for (int k = 0; k < 3; ++k) {
      Vec3 dp = Vec3::Zero();
      dp[k] = step;
      const auto j2_part = [](const Vec3& q) {
        return gravity_potential(q, true) - gravity_potential(q, false);
      };
      grad[k] = (j2_part(p + dp) - j2_part(p - dp)) / (2.0 * step);
    }
    const Vec3 a_j2 = gravity_accel(p, true) - gravity_accel(p, false);
    EXPECT_LT((a_j2 + grad).norm(), 1e-6 * a_j2.norm()) << p.transpose();
  }
}

TEST(Gravity, J2StrengthensEquatorAndWeakensPole) {
  const double r = kLowOrbitA;
  const double q = mars::kJ2 * (kR / r) * (kR / r);
  const double g0 = kMu / (r * r);
  EXPECT_NEAR(gravity_accel(Vec3(r, 0, 0)).x(), -g0 * (1.0 + 1.5 * q), 1e-13 * g0);
  EXPECT_NEAR(gravity_accel(Vec3(0, -r, 0)).y(), g0 * (1.0 + 1.5 * q), 1e-13 * g0);
  EXPECT_NEAR(gravity_accel(Vec3(0, 0, r)).z(), -g0 * (1.0 - 3.0 * q), 1e-13 * g0);
  EXPECT_DOUBLE_EQ(gravity_potential(Vec3(r, 0, 0), false), -kMu / r);
  EXPECT_LT(gravity_potential(Vec3(r, 0, 0)), gravity_potential(Vec3(0, 0, r)));
}

// ---------------------------------------------------------------------------------------------
// Orbital elements

struct ElementsCase {
  std::string name;
  OrbitalElements el;
  bool circular;
  bool equatorial;
};

TEST(Orbit, ElementsRoundTrip) {
  const std::vector<ElementsCase> cases = {
      {"elliptic", make_elements(5.0e6, 0.3, 50, 120, 250, 80), false, false},
      {"elliptic near apoapsis", make_elements(9.0e6, 0.6, 10, 300, 15, 179.9), false, false},
      {"low orbit", make_elements(kLowOrbitA, 0.01, 30, 45, 90, 200), false, false},
      {"near-circular", make_elements(kLowOrbitA, 1e-7, 30, 45, 90, 200), false, false},
      {"circular", make_elements(kLowOrbitA, 0.0, 30, 45, 0, 200), true, false},
      {"equatorial", make_elements(6.0e6, 0.2, 0, 0, 70, 300), false, true},
      {"circular equatorial", make_elements(kLowOrbitA, 0.0, 0, 0, 0, 123), true, true},
      {"retrograde", make_elements(4.5e6, 0.15, 150, 200, 30, 10), false, false},
      {"retrograde equatorial", make_elements(4.5e6, 0.15, 180, 0, 30, 10), false, true},
      {"polar", make_elements(4.0e6, 0.05, 90, 10, 340, 45), false, false},
      {"hyperbolic inbound", make_elements(-4.0e6, 1.8, 25, 60, 100, -60), false, false},
      {"hyperbolic outbound", make_elements(-2.0e7, 1.1, 120, 330, 200, 40), false, false},
      {"hyperbolic equatorial", make_elements(-4.0e6, 2.5, 0, 0, 10, 90), false, true},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const KeplerState s = state_of(c.el);
    const OrbitalElements back = elements_from_state(s.r, s.v);
    EXPECT_NEAR(back.a_m, c.el.a_m, 1e-12 * std::abs(c.el.a_m));
    EXPECT_NEAR(back.e, c.el.e, 1e-12);
    EXPECT_NEAR(back.i_rad, c.el.i_rad, 1e-12);
    if (c.equatorial) {
      EXPECT_EQ(back.node_rad, 0.0);
    } else {
      EXPECT_NEAR(wrap_pi(back.node_rad - c.el.node_rad), 0.0, 1e-12);
    }
    if (c.circular) {
      EXPECT_EQ(back.argp_rad, 0.0);
    } else if (c.el.e > 1e-3) {
      EXPECT_NEAR(wrap_pi(back.argp_rad - c.el.argp_rad), 0.0, 1e-10);
      EXPECT_NEAR(wrap_pi(back.true_anomaly_rad - c.el.true_anomaly_rad), 0.0, 1e-10);
    }
    // Angle from the node to the craft is defined for every orbit.
    EXPECT_NEAR(
        wrap_pi(back.argp_rad + back.true_anomaly_rad - c.el.argp_rad - c.el.true_anomaly_rad), 0.0,
        1e-10);
    const KeplerState again = state_of(back);
    EXPECT_LT((again.r - s.r).norm(), 1e-12 * s.r.norm());
    EXPECT_LT((again.v - s.v).norm(), 1e-12 * s.v.norm());
    if (c.el.e > 1.0) {
      EXPECT_GT(std::abs(back.true_anomaly_rad), 0.0);
      EXPECT_LT(std::abs(back.true_anomaly_rad), kPi);
    }
  }
}

TEST(Orbit, EquatorialAndCircularConventions) {
  // Circular equatorial prograde: true anomaly is the angle from +x along the motion.
  const Vec3 r(0.0, kLowOrbitA, 0.0);
  const double vc = std::sqrt(kMu / kLowOrbitA);
  OrbitalElements el = elements_from_state(r, Vec3(-vc, 0.0, 0.0));
  EXPECT_NEAR(el.e, 0.0, 1e-14);
  EXPECT_EQ(el.node_rad, 0.0);
  EXPECT_EQ(el.argp_rad, 0.0);
  EXPECT_NEAR(el.true_anomaly_rad, 0.5 * kPi, 1e-14);
  // Same place, retrograde: the motion runs the other way round, so the same place is at 270.
  el = elements_from_state(r, Vec3(vc, 0.0, 0.0));
  EXPECT_NEAR(el.i_rad, kPi, 1e-14);
  EXPECT_NEAR(el.true_anomaly_rad, 1.5 * kPi, 1e-14);
  // Circular inclined orbit: measured from the ascending node.
  el = elements_from_state(Vec3(0.0, 0.0, kLowOrbitA), Vec3(0.0, -vc, 0.0));
  EXPECT_NEAR(el.i_rad, 0.5 * kPi, 1e-14);
  EXPECT_NEAR(el.node_rad, 0.5 * kPi, 1e-14);  // h along +x puts the ascending node on +y
  EXPECT_NEAR(el.true_anomaly_rad, 0.5 * kPi, 1e-14);
}

TEST(Orbit, AnomalyConversionsRoundTrip) {
  for (const double e : {0.0, 1e-9, 0.1, 0.5, 0.9, 0.999, 1.0, 1.001, 1.5, 5.0}) {
    const double nu_max = e < 1.0 ? 3.0 * kPi : std::acos(-1.0 / e) - 1e-3;
    for (int k = -30; k <= 30; ++k) {
      const double nu = nu_max * k / 30.0;
      const double m = mean_from_true(nu, e);
      const double back = true_from_mean(m, e);
      // dnu/dM grows as (1 + e)^2 / (1 - e^2)^1.5 at periapsis, and so does the rounding.
      const double tol = e < 1.0 ? 1e-13 * (1.0 + std::pow(1.0 - e, -1.5)) : 1e-12;
      EXPECT_NEAR(back, nu, tol) << "e=" << e << " nu=" << nu;
      if (e < 1.0) {
        const double ecc = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(nu / 2));
        EXPECT_NEAR(std::remainder(m - (ecc - e * std::sin(ecc)), kTwoPi), 0.0, 1e-12);
      }
    }
  }
  // Whole turns of true anomaly are whole turns of mean anomaly.
  EXPECT_NEAR(mean_from_true(1.0 + 4.0 * kPi, 0.3) - mean_from_true(1.0, 0.3), 4.0 * kPi, 1e-12);
  // Extreme mean anomalies still converge.
  EXPECT_NEAR(true_from_mean(mean_from_true(1.9, 3.0), 3.0), 1.9, 1e-12);
  EXPECT_NEAR(mean_from_true(true_from_mean(1e4, 1.2), 1.2), 1e4, 1e-10 * 1e4);
  EXPECT_NEAR(mean_from_true(true_from_mean(-0.7, 0.99999), 0.99999), -0.7, 1e-12);
}

TEST(Orbit, ShapeHelpers) {
  const OrbitalElements el = make_elements(5.0e6, 0.3, 40, 10, 20, 30);
  const KeplerState s = state_of(el);
  EXPECT_NEAR(periapsis_radius(el), 3.5e6, 1e-6);
  EXPECT_NEAR(apoapsis_radius(el), 6.5e6, 1e-6);
  EXPECT_NEAR(periapsis_radius(s.r, s.v), 3.5e6, 1e-6);
  EXPECT_NEAR(apoapsis_radius(s.r, s.v), 6.5e6, 1e-6);
  EXPECT_NEAR(specific_energy(s.r, s.v), -kMu / (2.0 * 5.0e6), 1e-14 * kMu / 5.0e6);
  EXPECT_NEAR(orbital_period_s(5.0e6), kTwoPi * std::sqrt(1.25e20 / kMu), 1e-9);
  EXPECT_TRUE(std::isinf(orbital_period_s(-1.0e6)));
  const OrbitalElements hyp = make_elements(-4.0e6, 1.5, 10, 0, 0, 0);
  const KeplerState sh = state_of(hyp);
  EXPECT_NEAR(periapsis_radius(hyp), 2.0e6, 1e-6);
  EXPECT_NEAR(periapsis_radius(sh.r, sh.v), 2.0e6, 1e-6);
  EXPECT_TRUE(std::isinf(apoapsis_radius(hyp)));
  EXPECT_TRUE(std::isinf(apoapsis_radius(sh.r, sh.v)));
  EXPECT_GT(specific_energy(sh.r, sh.v), 0.0);
  // A 200 km circular orbit of Mars takes a little under two hours.
  EXPECT_NEAR(orbital_period_s(kLowOrbitA), 6.6e3, 2e2);
}

// ---------------------------------------------------------------------------------------------
// Kepler

TEST(Kepler, MatchesRk4OverOneCircularOrbit) {
  const KeplerState s0 = state_of(make_elements(kLowOrbitA, 0.0, 30, 0, 0, 0));
  const double period = orbital_period_s(kLowOrbitA);
  const KeplerState ref = rk4_reference(s0, period, 1.0, point_mass_accel);
  const KeplerState kep = kepler_propagate(s0.r, s0.v, period);
  EXPECT_LT((kep.r - ref.r).norm(), 1.0);
  EXPECT_LT((kep.v - ref.v).norm(), 1e-3);
  // And it is back where it started.
  EXPECT_LT((kep.r - s0.r).norm(), 1e-6);
}

TEST(Kepler, MatchesRk4OnHyperbolicPass) {
  // A 4 km/s excess flyby, from 90% of the asymptote angle before periapsis to as far after.
  const double v_inf = 4000.0;
  const double a = -kMu / (v_inf * v_inf);
  const double rp = kR + 300e3;
  const double e = 1.0 - rp / a;
  const double nu0 = 0.9 * std::acos(-1.0 / e);
  const OrbitalElements el = make_elements(a, e, 35, 80, 40, -nu0 * kRadToDeg);
  const double n = std::sqrt(kMu / (-a * a * a));
  const double pass = 2.0 * mean_from_true(nu0, e) / n;
  const KeplerState s0 = state_of(el);
  for (const double fraction : {0.3, 0.7}) {
    const double t = fraction * pass;
    const KeplerState ref = rk4_reference(s0, t, 1.0, point_mass_accel);
    const KeplerState kep = kepler_propagate(s0.r, s0.v, t);
    EXPECT_LT((kep.r - ref.r).norm(), 1.0) << fraction;
    EXPECT_LT((kep.v - ref.v).norm(), 1e-3) << fraction;
  }
}

TEST(Kepler, AgreesWithKeplersEquation) {
  const std::vector<OrbitalElements> orbits = {
      make_elements(kLowOrbitA, 0.01, 30, 20, 40, 10),
      make_elements(2.0e7, 0.95, 70, 200, 300, 170),
      make_elements(-3.0e6, 1.3, 110, 20, 30, -100),
      make_elements(-1.0e8, 1.0001, 5, 50, 60, -70),
  };
  for (const auto& el : orbits) {
    const KeplerState s0 = state_of(el);
    const double n = std::sqrt(kMu / std::abs(el.a_m * el.a_m * el.a_m));
    const double m0 = mean_from_true(el.true_anomaly_rad, el.e);
    for (const double dt : {-5000.0, -1.0, 0.02, 1.0, 600.0, 3.7e4, 2.0e5}) {
      OrbitalElements target = el;
      target.true_anomaly_rad = true_from_mean(m0 + n * dt, el.e);
      if (el.e > 1.0 && std::abs(target.true_anomaly_rad) > 0.999 * std::acos(-1.0 / el.e)) {
        continue;  // past where anomalies are precise enough to serve as a reference
      }
      const KeplerState expect = state_of(target);
      const KeplerState got = kepler_propagate(s0.r, s0.v, dt);
      const double scale = expect.r.norm();
      EXPECT_LT((got.r - expect.r).norm(), 1e-10 * scale) << "e=" << el.e << " dt=" << dt;
      EXPECT_LT((got.v - expect.v).norm(), 1e-10 * expect.v.norm()) << "e=" << el.e;
    }
  }
}

TEST(Kepler, ParabolaFollowsBarkersEquation) {
  const double p = 2.0 * (kR + 250e3);
  const auto parabola = [&](double nu) {
    const double c = std::cos(nu), s = std::sin(nu);
    const double vs = std::sqrt(kMu / p);
    const Mat3 orient = rot_z(0.4) * rot_x(0.9);
    return KeplerState{orient * Vec3(p / (1.0 + c) * c, p / (1.0 + c) * s, 0.0),
                       orient * Vec3(-vs * s, vs * (1.0 + c), 0.0)};
  };
  const double nu0 = -1.9, nu1 = 1.2;
  const double rate = 2.0 * std::sqrt(kMu / (p * p * p));  // dM/dt of Barker's mean anomaly
  const double dt = (mean_from_true(nu1, 1.0) - mean_from_true(nu0, 1.0)) / rate;
  const KeplerState s0 = parabola(nu0), s1 = parabola(nu1);
  const KeplerState got = kepler_propagate(s0.r, s0.v, dt);
  EXPECT_LT((got.r - s1.r).norm(), 1e-9 * s1.r.norm());
  EXPECT_LT((got.v - s1.v).norm(), 1e-9 * s1.v.norm());
  const KeplerState back = kepler_propagate(s1.r, s1.v, -dt);
  EXPECT_LT((back.r - s0.r).norm(), 1e-9 * s0.r.norm());
  EXPECT_NEAR(true_from_mean(mean_from_true(nu1, 1.0), 1.0), nu1, 1e-14);
}

TEST(Kepler, ReturnsToStartAfterTenPeriods) {
  for (const double e : {0.0, 0.01, 0.5, 0.9}) {
    const OrbitalElements el = make_elements(kLowOrbitA / (1.0 - e), e, 30, 10, 20, 77);
    const KeplerState s0 = state_of(el);
    const KeplerState s = kepler_propagate(s0.r, s0.v, 10.0 * orbital_period_s(el.a_m));
    EXPECT_LT((s.r - s0.r).norm(), 1e-6 * s0.r.norm()) << e;
    EXPECT_LT((s.v - s0.v).norm(), 1e-6 * s0.v.norm()) << e;
  }
}

TEST(Kepler, BackwardUndoesForwardAndZeroIsIdentity) {
  const KeplerState s0 = state_of(make_elements(8.0e6, 0.4, 60, 30, 200, 140));
  const KeplerState fwd = kepler_propagate(s0.r, s0.v, 123456.789);
  const KeplerState back = kepler_propagate(fwd.r, fwd.v, -123456.789);
  EXPECT_LT((back.r - s0.r).norm(), 1e-9 * s0.r.norm());
  EXPECT_LT((back.v - s0.v).norm(), 1e-9 * s0.v.norm());
  const KeplerState same = kepler_propagate(s0.r, s0.v, 0.0);
  EXPECT_EQ(same.r, s0.r);
  EXPECT_EQ(same.v, s0.v);
  // Two-body invariants hold along the way.
  EXPECT_NEAR(specific_energy(fwd.r, fwd.v), specific_energy(s0.r, s0.v),
              1e-13 * std::abs(specific_energy(s0.r, s0.v)));
  EXPECT_LT((fwd.r.cross(fwd.v) - s0.r.cross(s0.v)).norm(), 1e-13 * s0.r.cross(s0.v).norm());
}

TEST(Kepler, RectilinearFallAndEscape) {
  // No angular momentum: straight up at below and above escape speed, along a direction whose
  // components do not round exactly, so the state is radial only to within rounding.
  const Vec3 up = Vec3(0.6, 0.8, 0.0).normalized();
  for (const double radius : {kR + 100e3, 7.3e6}) {
    for (const double v_up : {100.0, 2000.0, 6000.0}) {
      const KeplerState s0{radius * up, v_up * up};
      const KeplerState s = kepler_propagate(s0.r, s0.v, 300.0);
      const KeplerState ref = rk4_reference(s0, 300.0, 0.1, point_mass_accel);
      EXPECT_LT((s.r - ref.r).norm(), 1e-3) << radius << " " << v_up;
      EXPECT_NEAR(specific_energy(s.r, s.v), specific_energy(s0.r, s0.v), 1e-6) << v_up;
      const KeplerState back = kepler_propagate(s.r, s.v, -300.0);
      EXPECT_LT((back.r - s0.r).norm(), 1e-6) << radius << " " << v_up;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Coast propagator

KeplerState low_orbit_state() {
  return state_of(make_elements(kLowOrbitA, 0.01, 30, 40, 60, 0));
}

TEST(Propagator, ZeroTinyAndKeplerCases) {
  const KeplerState s0 = low_orbit_state();
  const KeplerState zero = propagate_coast(s0.r, s0.v, 0.0);
  EXPECT_EQ(zero.r, s0.r);
  EXPECT_EQ(zero.v, s0.v);
  CoastStats stats;
  const KeplerState tiny = propagate_coast(s0.r, s0.v, 0.02, {}, &stats);
  const KeplerState ref = rk4_step(s0.r, s0.v, 0.02, j2_accel);
  EXPECT_LT((tiny.r - ref.r).norm(), 1e-9);
  EXPECT_LT((tiny.v - ref.v).norm(), 1e-11);
  EXPECT_EQ(stats.steps, 1);
  EXPECT_EQ(stats.rejected, 0);
  CoastOptions no_j2;
  no_j2.with_j2 = false;
  const KeplerState kep = propagate_coast(s0.r, s0.v, 5000.0, no_j2);
  const KeplerState expect = kepler_propagate(s0.r, s0.v, 5000.0);
  EXPECT_EQ(kep.r, expect.r);
  EXPECT_EQ(kep.v, expect.v);
  const KeplerState bad =
      propagate_coast(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), s0.v, 10.0);
  EXPECT_TRUE(std::isnan(bad.r.x()));
}

TEST(Propagator, MatchesRk4WithJ2OverOneOrbit) {
  const KeplerState s0 = low_orbit_state();
  const double period = orbital_period_s(kLowOrbitA);
  const KeplerState ref = rk4_reference(s0, period, 1.0, j2_accel);
  const KeplerState got = propagate_coast(s0.r, s0.v, period);
  EXPECT_LT((got.r - ref.r).norm(), 1e-3);
  EXPECT_LT((got.v - ref.v).norm(), 1e-6);
  // J2 moved it well away from the Kepler orbit, so the comparison above means something.
  EXPECT_GT((got.r - kepler_propagate(s0.r, s0.v, period).r).norm(), 1e3);
}

TEST(Propagator, TenOrbitsConserveEnergyAndPolarAngularMomentum) {
  const KeplerState s0 = low_orbit_state();
  const double period = orbital_period_s(kLowOrbitA);
  CoastStats stats;
  const KeplerState s = propagate_coast(s0.r, s0.v, 10.0 * period, {}, &stats);
  const double e0 = coast_energy(s0);
  const double hz0 = s0.r.cross(s0.v).z();
  EXPECT_LT(std::abs(coast_energy(s) / e0 - 1.0), 1e-10);
  EXPECT_LT(std::abs(s.r.cross(s.v).z() / hz0 - 1.0), 1e-10);
  const double steps_per_orbit = stats.steps / 10.0;
  RecordProperty("steps_per_orbit", std::to_string(steps_per_orbit));
  RecordProperty("rejected", std::to_string(stats.rejected));
  std::printf("coast: %.1f steps per orbit, %d rejected, energy %.2e, hz %.2e\n", steps_per_orbit,
              stats.rejected, coast_energy(s) / e0 - 1.0, s.r.cross(s.v).z() / hz0 - 1.0);
  EXPECT_LT(steps_per_orbit, 150.0);
  EXPECT_LT(stats.rejected, stats.steps / 10 + 2);
}

TEST(Propagator, NodalRegressionMatchesJ2Theory) {
  const KeplerState s0 = low_orbit_state();
  const double period = orbital_period_s(kLowOrbitA);
  // Mean elements as the time average of the osculating ones over the first orbit.
  double a_sum = 0.0, e_sum = 0.0, i_sum = 0.0;
  const int samples = 600;
  KeplerState s = s0;
  for (int k = 0; k < samples; ++k) {
    const OrbitalElements el = elements_from_state(s.r, s.v);
    a_sum += el.a_m;
    e_sum += el.e;
    i_sum += el.i_rad;
    s = propagate_coast(s.r, s.v, period / samples);
  }
  const double a = a_sum / samples, e = e_sum / samples, inc = i_sum / samples;
  const double n = std::sqrt(kMu / (a * a * a));
  const double p = a * (1.0 - e * e);
  const double theory = -1.5 * n * mars::kJ2 * (kR / p) * (kR / p) * std::cos(inc);

  // Node at each ascending crossing of the equator, found by Newton on z(t).
  std::vector<double> times, nodes;
  s = s0;
  double t = 0.0;
  const double chunk = 20.0;
  while (t < 10.5 * period) {
    const KeplerState next = propagate_coast(s.r, s.v, chunk);
    if (s.r.z() < 0.0 && next.r.z() >= 0.0) {
      KeplerState c = next;
      double tc = t + chunk;
      for (int it = 0; it < 4; ++it) {
        const double dt = -c.r.z() / c.v.z();
        c = propagate_coast(c.r, c.v, dt);
        tc += dt;
      }
      times.push_back(tc);
      nodes.push_back(elements_from_state(c.r, c.v).node_rad);
    }
    s = next;
    t += chunk;
  }
  ASSERT_GE(times.size(), 10u);
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    nodes[k] = nodes[k - 1] + wrap_pi(nodes[k] - nodes[k - 1]);
  }
  // Least-squares slope.
  const double count = static_cast<double>(times.size());
  double tm = 0.0, nm = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    tm += times[k] / count;
    nm += nodes[k] / count;
  }
  double stt = 0.0, stn = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    stt += (times[k] - tm) * (times[k] - tm);
    stn += (times[k] - tm) * (nodes[k] - nm);
  }
  const double measured = stn / stt;
  std::printf("node rate: measured %.6e rad/s, theory %.6e rad/s (%.3f%%)\n", measured, theory,
              100.0 * (measured / theory - 1.0));
  EXPECT_LT(theory, 0.0);
  EXPECT_NEAR(measured / theory, 1.0, 0.01);
}

TEST(Propagator, OneLongCallMatchesManyShortCalls) {
  const KeplerState s0 = low_orbit_state();
  const KeplerState once = propagate_coast(s0.r, s0.v, 70000.0);
  KeplerState s = s0;
  CoastStats stats;
  for (int k = 0; k < 3500; ++k) s = propagate_coast(s.r, s.v, 20.0, {}, &stats);
  std::printf("70000 s: one call vs 3500 x 20 s differ by %.3e m (%d steps in chunks)\n",
              (once.r - s.r).norm(), stats.steps);
  EXPECT_LT((once.r - s.r).norm(), 1.0);
  EXPECT_LT((once.v - s.v).norm(), 1e-3);
}

TEST(Propagator, DeterministicAndReversible) {
  const KeplerState s0 = low_orbit_state();
  const KeplerState a = propagate_coast(s0.r, s0.v, 12345.6);
  const KeplerState b = propagate_coast(s0.r, s0.v, 12345.6);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.v, b.v);
  const KeplerState back = propagate_coast(a.r, a.v, -12345.6);
  EXPECT_LT((back.r - s0.r).norm(), 1e-3);
}

TEST(Propagator, Rk4StepIsFourthOrder) {
  // Halving the step must cut the error of one step by about 2^5.
  const KeplerState s0 = low_orbit_state();
  const auto err = [&](double h) {
    const KeplerState got = rk4_step(s0.r, s0.v, h, point_mass_accel);
    return (got.r - kepler_propagate(s0.r, s0.v, h).r).norm();
  };
  const double ratio = err(200.0) / err(100.0);
  EXPECT_GT(ratio, 25.0);
  EXPECT_LT(ratio, 40.0);
}

}  // namespace
}  // namespace drm1
