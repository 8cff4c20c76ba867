// Aerodynamic coefficients of the DRM1 10 m biconic aeroshell against angle of attack.
#pragma once

#include "world/math.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

/// Reference area for every coefficient below: the 110 m^2 the manual's section 11.2 uses with
/// its coefficient charts (length times width of the biconic). Its table's "wing area" of
/// 171 m^2 with these coefficients would make the shell far draggier than its flight figures.
inline constexpr double kBiconicReferenceAreaM2 = 110.0;

/// Once flipped (backplate forward) the shell is a blunt 10 m disc: CD 1.2 on 78.5 m^2.
inline constexpr double kFlippedDragAreaM2 = 1.2 * 78.54;

struct AeroCoefficients {
  double cl = 0.0;
  double cd = 0.0;
};

/// A modified-Newtonian fit to the manual's figures: CD 0.4 at 0 deg, L/D 0.45 at 20 deg and
/// about 0.28 at 40 deg (its HUD examples show 0.26 to 0.31 at 37 to 42 deg).
/// CL = 0.99 sin(a) cos^2(a), CD = 0.4 + 2.26 sin^2(a), with `a` in radians, symmetric in sign.
AeroCoefficients biconic_coefficients(double alpha_rad);
/// The same from the sine and cosine of the angle of attack.
AeroCoefficients biconic_coefficients(double sin_alpha, double cos_alpha);

/// The sine and cosine of the angle of attack, alpha = atan2(z, x) of the air-relative unit
/// velocity in body axes, straight from its components (alpha 0 along the axis).
struct AngleOfAttack {
  double sin_alpha = 0.0;
  double cos_alpha = 1.0;
};
AngleOfAttack angle_of_attack(const Vec3& v_hat_B);

/// Lift and drag on the aeroshell (no lift once flipped: `flipped` gives drag only at the
/// backplate-forward attitude). Scales multiply the coefficients (dispersions).
AeroForces biconic_forces(const AeroInput& in, bool flipped, double lift_scale = 1.0,
                          double drag_scale = 1.0);

}  // namespace drm1
