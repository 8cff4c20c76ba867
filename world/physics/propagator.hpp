// Coast propagation of unpowered flight in vacuum: exact Kepler, or adaptive Runge-Kutta with J2.
#pragma once

#include <functional>

#include "world/math.hpp"
#include "world/physics/orbit.hpp"

namespace drm1 {

struct CoastOptions {
  bool with_j2 = true;
  /// Local error allowed per step, relative to the size of position and velocity; values below
  /// 1e-14 are taken as 1e-14, where rounding starts to dominate the error estimate.
  double rel_tol = 1e-12;
  /// Absolute position error allowed per step [m]; velocity gets abs_tol_m divided by the
  /// orbit's time scale sqrt(r^3 / mu), so that both mean the same thing.
  double abs_tol_m = 1e-6;
  /// Longest step [s] (0 or less: no limit): keeps the integrator sampling the field even where
  /// the error estimate of a nearly Keplerian arc would allow more.
  double max_step_s = 600.0;
};

/// Work counters; propagate_coast adds to them, so one object can total many calls. A Kepler
/// solution (with_j2 false) counts as one step.
struct CoastStats {
  int steps = 0;
  int rejected = 0;
};

/// State after dt_s seconds of unpowered flight under Mars gravity (point mass + J2, or the point
/// mass alone, exactly, when options.with_j2 is false). Any dt_s from 0 to many orbits in one
/// call, either sign; steps are chosen afresh in each call from its inputs alone, so the result
/// is a pure function of the arguments, bit for bit. Non-finite input, or a trajectory through
/// the centre of Mars, gives a NaN state.
KeplerState propagate_coast(const Vec3& r0, const Vec3& v0, double dt_s,
                            const CoastOptions& options = {}, CoastStats* stats = nullptr);

/// One classic fourth-order Runge-Kutta step of h seconds for r'' = accel(r, r').
KeplerState rk4_step(const Vec3& r, const Vec3& v, double h,
                     const std::function<Vec3(const Vec3& r, const Vec3& v)>& accel);

}  // namespace drm1
