// Mars gravity field of the truth model: point mass plus the J2 oblateness term, in frame N.
#pragma once

#include "world/math.hpp"

namespace drm1 {

/// Gravitational acceleration [m/s^2] at r_N (Mars-centred inertial, z along the spin axis).
/// The J2 term is zonal, so it needs no planet rotation: it takes its textbook form in N.
Vec3 gravity_accel(const Vec3& r_N, bool with_j2 = true);

/// Specific gravitational potential energy [J/kg], negative, zero at infinity; its negative
/// gradient is gravity_accel with the same flag, so kinetic + potential is the conserved energy
/// of unpowered flight.
double gravity_potential(const Vec3& r_N, bool with_j2 = true);

}  // namespace drm1
