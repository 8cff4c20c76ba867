// Linear-algebra vocabulary of the world: Eigen double vectors, matrices and quaternions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace drm1 {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
/// Standard gravity, the one used to turn specific impulse in seconds into exhaust speed.
inline constexpr double kG0 = 9.80665;

/// Angle wrapped into [-pi, pi).
double wrap_pi(double angle_rad);
/// Angle wrapped into [0, 2 pi).
double wrap_two_pi(double angle_rad);

/// Right-handed rotation matrices about the coordinate axes (active: rotate a vector by +angle).
Mat3 rot_x(double angle_rad);
Mat3 rot_y(double angle_rad);
Mat3 rot_z(double angle_rad);

}  // namespace drm1
