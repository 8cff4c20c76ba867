// RK4 over position, velocity, attitude quaternion and body rate.
#include "world/physics/rigid_body.hpp"

#include <algorithm>
#include <cmath>

namespace drm1 {
namespace {

struct Deriv {
  Vec3 dr, dv;
  Eigen::Vector4d dq;  // w, x, y, z
  Vec3 dw;
};

Eigen::Vector4d quat_rate(const Quat& q, const Vec3& w_B) {
  // q' = 1/2 q (0, w) for a body-to-inertial quaternion with body rates.
  const Quat p = q * Quat(0.0, w_B.x(), w_B.y(), w_B.z());
  return 0.5 * Eigen::Vector4d(p.w(), p.x(), p.y(), p.z());
}

RigidState advance(const RigidState& s, const Deriv& d, double h) {
  RigidState o;
  o.r_N = s.r_N + h * d.dr;
  o.v_N = s.v_N + h * d.dv;
  o.q_NB = Quat(s.q_NB.w() + h * d.dq[0], s.q_NB.x() + h * d.dq[1], s.q_NB.y() + h * d.dq[2],
                s.q_NB.z() + h * d.dq[3]);
  o.w_B = s.w_B + h * d.dw;
  return o;
}

Deriv derive(const RigidState& s, const BodyAccelFn& accel) {
  const BodyAccel a = accel(s);
  return {s.v_N, a.a_N, quat_rate(s.q_NB, s.w_B), a.alpha_B};
}

}  // namespace

Vec3 euler_angular_accel(const Mat3& inertia_B, const Mat3& inertia_inv_B, const Vec3& w_B,
                         const Vec3& torque_B) {
  return inertia_inv_B * (torque_B - w_B.cross(inertia_B * w_B));
}

RigidState rk4_rigid_step(const RigidState& s, double dt, const BodyAccelFn& accel) {
  const Deriv k1 = derive(s, accel);
  const Deriv k2 = derive(advance(s, k1, 0.5 * dt), accel);
  const Deriv k3 = derive(advance(s, k2, 0.5 * dt), accel);
  const Deriv k4 = derive(advance(s, k3, dt), accel);
  Deriv sum;
  sum.dr = (k1.dr + 2.0 * k2.dr + 2.0 * k3.dr + k4.dr) / 6.0;
  sum.dv = (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv) / 6.0;
  sum.dq = (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq) / 6.0;
  sum.dw = (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw) / 6.0;
  RigidState out = advance(s, sum, dt);
  out.q_NB.normalize();
  return out;
}

void propagate_free_rotation(Quat& q_NB, Vec3& w_B, const Mat3& inertia_B, double dt) {
  const double w = w_B.norm();
  if (w < 1e-12) return;
  const Mat3 inv = inertia_B.inverse();
  // Substeps of at most 0.02 rad of rotation keep RK4's attitude error far below a millidegree.
  const int n = std::max(1, static_cast<int>(std::ceil(w * dt / 0.02)));
  const double h = dt / n;
  RigidState s;
  s.q_NB = q_NB;
  s.w_B = w_B;
  const BodyAccelFn free = [&](const RigidState& st) {
    return BodyAccel{Vec3::Zero(), euler_angular_accel(inertia_B, inv, st.w_B, Vec3::Zero())};
  };
  for (int i = 0; i < n; ++i) s = rk4_rigid_step(s, h, free);
  q_NB = s.q_NB;
  w_B = s.w_B;
}

}  // namespace drm1
