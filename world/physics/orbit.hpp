// Two-body orbit vocabulary: classical elements, anomalies and exact Kepler propagation.
#pragma once

#include "world/mars/constants.hpp"
#include "world/math.hpp"

namespace drm1 {

/// Osculating classical elements about a body of gravitational parameter mu.
///
/// Conventions, chosen so that every state maps to elements and back without special cases:
/// - a_m < 0 for hyperbolic orbits (e > 1); a parabola (e == 1) has no finite a and is not
///   representable here (kepler_propagate still handles it).
/// - i_rad in [0, pi]; node_rad, argp_rad in [0, 2 pi).
/// - Equatorial orbits (i ~ 0 or ~ pi) have node_rad = 0: the node line is taken as +x, so
///   argp_rad then measures the periapsis from +x in the direction of motion.
/// - Circular orbits (e ~ 0) have argp_rad = 0: true_anomaly_rad is then the argument of
///   latitude, measured from the node (from +x for circular equatorial orbits).
/// - true_anomaly_rad in [0, 2 pi) for closed orbits, in (-pi, pi) for open ones (negative on
///   the inbound leg).
/// - A rectilinear state (r parallel to v) has no orbital plane: its angles come out NaN.
struct OrbitalElements {
  double a_m = 0.0;
  double e = 0.0;
  double i_rad = 0.0;
  double node_rad = 0.0;
  double argp_rad = 0.0;
  double true_anomaly_rad = 0.0;
};

/// Osculating elements of the state (r, v) [m, m/s].
OrbitalElements elements_from_state(const Vec3& r, const Vec3& v, double mu = mars::kGM);
/// Inverse of elements_from_state; any angles are accepted (they need not be wrapped).
void state_from_elements(const OrbitalElements& el, Vec3& r, Vec3& v, double mu = mars::kGM);

/// Mean anomaly from true anomaly: M = E - e sin E (e < 1, on the same revolution as nu),
/// M = e sinh H - H (e > 1), and Barker's M = tan(nu/2) + tan^3(nu/2) / 3 (e == 1), so that
/// dM/dt = sqrt(mu / a^3), sqrt(mu / -a^3) and 2 sqrt(mu / p^3) respectively. On an open orbit
/// nu must lie between the asymptotes (|nu| < acos(-1/e)); beyond them the result is NaN.
double mean_from_true(double nu_rad, double e);
/// Inverse of mean_from_true, by bracketed Newton iteration to machine precision for any e >= 0.
/// For e < 1 the result lies on the same revolution as M.
double true_from_mean(double mean_rad, double e);

/// Radius of periapsis a (1 - e) [m]; also valid for hyperbolae.
double periapsis_radius(const OrbitalElements& el);
/// Radius of apoapsis a (1 + e) [m]; +infinity for open orbits.
double apoapsis_radius(const OrbitalElements& el);
/// Periapsis and apoapsis radii of the two-body orbit through the state (r, v).
double periapsis_radius(const Vec3& r, const Vec3& v, double mu = mars::kGM);
double apoapsis_radius(const Vec3& r, const Vec3& v, double mu = mars::kGM);
/// Period 2 pi sqrt(a^3 / mu) [s]; +infinity for a <= 0 (open orbits).
double orbital_period_s(double a_m, double mu = mars::kGM);
/// Two-body specific orbital energy v^2/2 - mu/r [J/kg]; negative for bound orbits.
double specific_energy(const Vec3& r, const Vec3& v, double mu = mars::kGM);

/// Position and velocity at one instant, in frame N.
struct KeplerState {
  Vec3 r;
  Vec3 v;
};

/// Exact two-body propagation of (r0, v0) over dt_s (either sign, any length) by the universal
/// variable formulation: one Kepler equation in Stumpff functions, solved to machine precision,
/// then the Lagrange f and g coefficients. Works across elliptic, parabolic and hyperbolic orbits;
/// ellipses are first reduced by whole periods so that many revolutions cost no accuracy.
KeplerState kepler_propagate(const Vec3& r0, const Vec3& v0, double dt_s, double mu = mars::kGM);

}  // namespace drm1
