// Orbiter's navigation modes (prograde, retrograde, normal, radial, hold level, kill rotation)
// as closed-loop attitude control through the RCS.
#pragma once

#include <optional>
#include <string_view>

#include "world/math.hpp"

namespace drm1 {

enum class NavMode {
  None,
  KillRotation,
  Prograde,
  Retrograde,
  NormalPlus,
  NormalMinus,
  RadialPlus,
  RadialMinus,
  HoldLevel
};

std::string_view to_string(NavMode m);
std::optional<NavMode> nav_mode_from_string(std::string_view s);

/// What the attitude loop reads. Body axes: x forward (nose), y right, z down.
struct NavInput {
  Quat q_NB = Quat::Identity();
  Vec3 w_B = Vec3::Zero();
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();         // orbital (inertial) velocity: prograde and normal modes
  Vec3 v_surface_N = Vec3::Zero();  // velocity over the ground: the heading that hold-level keeps
  Mat3 inertia_B = Mat3::Identity();
  Vec3 max_torque_B = Vec3::Ones();  // RCS authority per axis
};

/// Attitude the mode drives to, or nothing for kill rotation / none.
std::optional<Quat> nav_target_attitude(NavMode m, const NavInput& in);

/// Angular velocity (N) of the frame the mode holds: the orbit's rate for the orbit modes.
Vec3 target_rate_N(NavMode m, const NavInput& in);

/// RCS rotation command (-1..1 per body axis) that drives the body to `target` (or, with no
/// target, only to the rate of the target frame), turning at most `max_rate_rad_s`.
/// `angle_gain` (1/s) and `rate_time_s` set how briskly the loop closes.
Vec3 attitude_rcs_command(const std::optional<Quat>& target, const Vec3& target_rate_N,
                          const NavInput& in, double max_rate_rad_s, double angle_gain = 0.3,
                          double rate_time_s = 1.0);

/// RCS rotation command (-1..1 per body axis) that drives toward the mode's attitude.
Vec3 nav_rcs_command(NavMode m, const NavInput& in);

/// Pointing error (rad) and residual rate (rad/s) of a mode; kill rotation has zero error.
struct NavError {
  double angle_rad = 0.0;
  double rate_rad_s = 0.0;
};
NavError nav_error(NavMode m, const NavInput& in);
bool nav_settled(NavMode m, const NavInput& in);

}  // namespace drm1
