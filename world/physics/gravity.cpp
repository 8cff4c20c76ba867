// Point-mass and J2 gravity of Mars, in closed form.
#include "world/physics/gravity.hpp"

#include <cmath>

#include "world/mars/constants.hpp"

namespace drm1 {

Vec3 gravity_accel(const Vec3& r_N, bool with_j2) {
  // One division and one square root: this runs in every stage of every integrator step.
  const double inv_r2 = 1.0 / r_N.squaredNorm();
  const double mu_over_r3 = mars::kGM * inv_r2 * std::sqrt(inv_r2);
  if (!with_j2) return -mu_over_r3 * r_N;
  // -grad of the potential below; the two factors differ only in the constant (1 for x, y; 3 for
  // z) because the z derivative also hits the z^2 in the Legendre polynomial.
  const double k = 1.5 * mars::kJ2 * mars::kJ2RadiusM * mars::kJ2RadiusM * inv_r2;
  const double s = 5.0 * r_N.z() * r_N.z() * inv_r2;
  const double f_xy = mu_over_r3 * (1.0 + k * (1.0 - s));
  const double f_z = mu_over_r3 * (1.0 + k * (3.0 - s));
  return Vec3(-f_xy * r_N.x(), -f_xy * r_N.y(), -f_z * r_N.z());
}

double gravity_potential(const Vec3& r_N, bool with_j2) {
  const double r2 = r_N.squaredNorm();
  const double r = std::sqrt(r2);
  const double point_mass = -mars::kGM / r;
  if (!with_j2) return point_mass;
  // U = (mu / r) (1 - J2 (R/r)^2 P2(z/r)) is the geodesists' potential; energy is its negative.
  const double p2 = 0.5 * (3.0 * r_N.z() * r_N.z() / r2 - 1.0);
  return point_mass * (1.0 - mars::kJ2 * mars::kJ2RadiusM * mars::kJ2RadiusM / r2 * p2);
}

}  // namespace drm1
