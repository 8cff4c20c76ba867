// Biconic lift and drag in body axes from the air-relative velocity.
#include "world/physics/biconic_aero.hpp"

#include <cmath>

namespace drm1 {

AeroCoefficients biconic_coefficients(double alpha_rad) {
  return biconic_coefficients(std::sin(alpha_rad), std::cos(alpha_rad));
}

AeroCoefficients biconic_coefficients(double sin_alpha, double cos_alpha) {
  const double s = sin_alpha, c = cos_alpha;
  return {0.99 * s * c * c, 0.4 + 2.26 * s * s};
}

AngleOfAttack angle_of_attack(const Vec3& v_hat_B) {
  const double xz = std::sqrt(v_hat_B.x() * v_hat_B.x() + v_hat_B.z() * v_hat_B.z());
  if (!(xz > 0.0)) return {};
  return {v_hat_B.z() / xz, v_hat_B.x() / xz};
}

AeroForces biconic_forces(const AeroInput& in, bool flipped, double lift_scale, double drag_scale) {
  AeroForces out;
  const double speed = in.airspeed_B.norm();
  if (speed < 1e-6 || in.dynamic_pressure_pa <= 0.0) return out;
  const Vec3 v_hat = in.airspeed_B / speed;
  const double qS = in.dynamic_pressure_pa * kBiconicReferenceAreaM2;
  if (flipped) {
    // Backplate forward: a blunt body, drag only (the manual's simplification).
    out.force_B = -in.dynamic_pressure_pa * drag_scale * kFlippedDragAreaM2 * v_hat;
    return out;
  }
  // Angle of attack in the body x-z plane: positive when the nose is above the flight path.
  const AngleOfAttack aoa = angle_of_attack(v_hat);
  const AeroCoefficients k = biconic_coefficients(aoa.sin_alpha, aoa.cos_alpha);
  Vec3 lift_dir = Vec3::UnitY().cross(v_hat);
  if (lift_dir.norm() > 1e-9) lift_dir.normalize();
  // CL is odd in alpha, so a nose-down attitude lifts toward the back of the shell.
  out.force_B = -qS * drag_scale * k.cd * v_hat + qS * lift_scale * k.cl * lift_dir;
  return out;
}

}  // namespace drm1
