// Attitude targets of each navigation mode and a rate-limited, braking-curve RCS control law.
#include "world/gnc/nav_modes.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace drm1 {
namespace {

constexpr std::array<std::pair<NavMode, std::string_view>, 9> kNames = {{
    {NavMode::None, "none"},
    {NavMode::KillRotation, "killrot"},
    {NavMode::Prograde, "prograde"},
    {NavMode::Retrograde, "retrograde"},
    {NavMode::NormalPlus, "normal+"},
    {NavMode::NormalMinus, "normal-"},
    {NavMode::RadialPlus, "radial+"},
    {NavMode::RadialMinus, "radial-"},
    {NavMode::HoldLevel, "holdlevel"},
}};

// Builds the attitude whose nose points along `x` with the belly (z) as close to `z_hint` as
// the nose allows. Returns nothing when the two are parallel.
std::optional<Quat> attitude_from(const Vec3& x_dir, const Vec3& z_hint) {
  if (x_dir.norm() < 1e-9) return std::nullopt;
  const Vec3 x = x_dir.normalized();
  Vec3 z = z_hint - z_hint.dot(x) * x;
  if (z.norm() < 1e-9) return std::nullopt;
  z.normalize();
  const Vec3 y = z.cross(x);
  Mat3 m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = z;
  return Quat(m).normalized();
}

// Rate limit keeps the manoeuvre gentle and the fuel bill bounded; deadbands stop the jets from
// chattering once the attitude has settled.
constexpr double kMaxRateRadS = 2.0 * kDegToRad;
constexpr double kAngleDeadbandRad = 0.15 * kDegToRad;
constexpr double kRateDeadbandRadS = 0.01 * kDegToRad;
constexpr double kRateLoopTimeS = 1.0;
// Outer (angle) loop three times slower than the rate loop: well damped, no overshoot.
constexpr double kAngleGain = 0.3;

}  // namespace

std::string_view to_string(NavMode m) {
  for (auto [mode, name] : kNames)
    if (mode == m) return name;
  return "none";
}

std::optional<NavMode> nav_mode_from_string(std::string_view s) {
  for (auto [mode, name] : kNames)
    if (name == s) return mode;
  return std::nullopt;
}

std::optional<Quat> nav_target_attitude(NavMode m, const NavInput& in) {
  const Vec3 down = -in.r_N;
  const Vec3 h = in.r_N.cross(in.v_N);
  switch (m) {
    case NavMode::Prograde:
      return attitude_from(in.v_N, down);
    case NavMode::Retrograde:
      return attitude_from(-in.v_N, down);
    case NavMode::NormalPlus:
      return attitude_from(h, down);
    case NavMode::NormalMinus:
      return attitude_from(-h, down);
    case NavMode::RadialPlus:
      return attitude_from(in.r_N, -in.v_N);
    case NavMode::RadialMinus:
      return attitude_from(-in.r_N, in.v_N);
    case NavMode::HoldLevel: {
      // Level with the horizon, nose along the ground track (or the current nose when hovering).
      const Vec3 up = in.r_N.normalized();
      Vec3 fwd = in.v_surface_N - in.v_surface_N.dot(up) * up;
      if (fwd.norm() < 0.5) {
        const Vec3 nose = in.q_NB * Vec3::UnitX();
        fwd = nose - nose.dot(up) * up;
      }
      return attitude_from(fwd, down);
    }
    case NavMode::None:
    case NavMode::KillRotation:
      break;
  }
  return std::nullopt;
}

// The orbit-referenced frames turn at the orbital rate; the attitude loop follows it.
Vec3 target_rate_N(NavMode m, const NavInput& in) {
  if (m == NavMode::None || m == NavMode::KillRotation) return Vec3::Zero();
  const double r2 = in.r_N.squaredNorm();
  if (r2 <= 0.0) return Vec3::Zero();
  const Vec3& v = m == NavMode::HoldLevel ? in.v_surface_N : in.v_N;
  return in.r_N.cross(v) / r2;
}

NavError nav_error(NavMode m, const NavInput& in) {
  NavError e;
  e.rate_rad_s = (in.w_B - in.q_NB.conjugate() * target_rate_N(m, in)).norm();
  if (auto target = nav_target_attitude(m, in)) e.angle_rad = in.q_NB.angularDistance(*target);
  return e;
}

bool nav_settled(NavMode m, const NavInput& in) {
  const NavError e = nav_error(m, in);
  return e.angle_rad < 0.5 * kDegToRad && e.rate_rad_s < 0.05 * kDegToRad;
}

Vec3 attitude_rcs_command(const std::optional<Quat>& target, const Vec3& target_rate_N,
                          const NavInput& in, double max_rate_rad_s, double angle_gain,
                          double rate_time_s) {
  Vec3 angle_B = Vec3::Zero();  // rotation that takes the body onto the target, body axes
  if (target) {
    const Eigen::AngleAxisd err(in.q_NB.conjugate() * *target);
    double a = err.angle();
    Vec3 axis = err.axis();
    if (a > kPi) {
      a = kTwoPi - a;
      axis = -axis;
    }
    angle_B = a * axis;
  }
  const Vec3 w_ref_B = in.q_NB.conjugate() * target_rate_N;
  if (angle_B.norm() < kAngleDeadbandRad && (in.w_B - w_ref_B).norm() < kRateDeadbandRadS)
    return Vec3::Zero();

  Vec3 cmd;
  for (int i = 0; i < 3; ++i) {
    const double alpha = std::max(in.max_torque_B[i] / in.inertia_B(i, i), 1e-9);
    // Braking curve: the rate from which the axis can still stop at the target with half the
    // available angular acceleration.
    const double theta = angle_B[i];
    const double w_brake = std::min(std::sqrt(alpha * std::abs(theta)), angle_gain * std::abs(theta));
    const double w_des =
        w_ref_B[i] + std::clamp(std::copysign(w_brake, theta), -max_rate_rad_s, max_rate_rad_s);
    const double torque = in.inertia_B(i, i) * (w_des - in.w_B[i]) / rate_time_s;
    cmd[i] = std::clamp(torque / in.max_torque_B[i], -1.0, 1.0);
  }
  // Gyroscopic coupling is small at these rates; the per-axis loop absorbs it.
  return cmd;
}

Vec3 nav_rcs_command(NavMode m, const NavInput& in) {
  if (m == NavMode::None) return Vec3::Zero();
  const auto target = nav_target_attitude(m, in);
  if (!target && m != NavMode::KillRotation) return Vec3::Zero();
  return attitude_rcs_command(target, target_rate_N(m, in), in, kMaxRateRadS, kAngleGain, kRateLoopTimeS);
}

}  // namespace drm1
