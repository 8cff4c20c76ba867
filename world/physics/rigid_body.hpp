// 6-DOF rigid-body equations of motion and their fixed-step RK4 integration.
#pragma once

#include <functional>

#include "world/math.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

/// Accelerations of a rigid body at a state: linear in N, angular in B.
struct BodyAccel {
  Vec3 a_N = Vec3::Zero();
  Vec3 alpha_B = Vec3::Zero();
};

using BodyAccelFn = std::function<BodyAccel(const RigidState&)>;

/// Angular acceleration from Euler's equations: I w' = tau - w x I w.
Vec3 euler_angular_accel(const Mat3& inertia_B, const Mat3& inertia_inv_B, const Vec3& w_B,
                         const Vec3& torque_B);

/// One classic RK4 step of the full state; the quaternion is renormalised afterwards.
RigidState rk4_rigid_step(const RigidState& s, double dt, const BodyAccelFn& accel);

/// Torque-free rotation over `dt` (attitude and rate only), in RK4 substeps small enough for
/// the rate: used while the translational state coasts analytically.
void propagate_free_rotation(Quat& q_NB, Vec3& w_B, const Mat3& inertia_B, double dt);

}  // namespace drm1
