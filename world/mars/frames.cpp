// Orbiter's axis model (rotation, obliquity, precession) turned into right-handed frame rotations.
#include "world/mars/frames.hpp"

#include <cmath>
#include <limits>

#include "world/mars/constants.hpp"

namespace drm1::mars {
namespace {

// Orbiter's matrices are rotations about its y (up) axis and x axis in a left-handed frame. With y
// and z swapped they become right-handed rotations: about y(up) by phi -> rot_z(phi), and its
// obliquity tilt about x by eps -> rot_x(-eps) (the swap reverses the sense of that one).
Mat3 orbiter_axis_rotation(double lan_rad, double obliquity_rad) {
  return rot_z(lan_rad) * rot_x(-obliquity_rad);
}

double relative_lan(double mjd) {
  return kLanRad + kTwoPi * (mjd - kAxisEpochMjd) / kPrecessionPeriodDays;
}

}  // namespace

Vec3 from_orbiter_axes(const Vec3& v) {
  return {v.x(), v.z(), v.y()};
}
Vec3 to_orbiter_axes(const Vec3& v) {
  return {v.x(), v.z(), v.y()};
}

MarsFrames::MarsFrames(double epoch_mjd) : epoch_mjd_(epoch_mjd) {
  const Mat3 R_ref = orbiter_axis_rotation(kPrecessionLanRad, kPrecessionObliquityRad);
  const double l_rel = relative_lan(epoch_mjd);
  const Mat3 R_rel = orbiter_axis_rotation(l_rel, kObliquityRad);
  // Orbiter's R_ref R_rel maps the planet's axis frame (before spin) to the ecliptic; we freeze it
  // at the epoch and call it N.
  R_EN_ = R_ref * R_rel;
  // phi(t) with Orbiter's node-to-node correction, then the offset between Orbiter's reference
  // direction and N's x axis, which is zero here because N is exactly R_ref R_rel.
  rotation_at_epoch_rad_ = kRotationOffsetRad +
                           kTwoPi * (epoch_mjd - kAxisEpochMjd) * 86400.0 / kSiderealPeriodS +
                           (kLanRad - l_rel) * std::cos(kObliquityRad);
}

double MarsFrames::rotation_angle_rad(double mjd) const {
  // Measured from the epoch so that the large offset term does not eat precision.
  return wrap_two_pi(rotation_at_epoch_rad_ +
                     kTwoPi * (mjd - epoch_mjd_) * 86400.0 / kSiderealPeriodS);
}

Vec3 MarsFrames::spin_N() {
  return {0.0, 0.0, kSiderealRateRadS};
}

Mat3 MarsFrames::R_NP(double mjd) const {
  // Asked several times a step for one instant (telemetry, air, wind). Frames with the same
  // epoch turn alike, so the epoch and the instant name the answer, whichever object asks.
  struct Last {
    double epoch_mjd = std::numeric_limits<double>::quiet_NaN();
    double mjd = 0.0;
    Mat3 R = Mat3::Identity();
  };
  thread_local Last last;
  if (last.epoch_mjd != epoch_mjd_ || last.mjd != mjd)
    last = {epoch_mjd_, mjd, rot_z(rotation_angle_rad(mjd))};
  return last.R;
}

Vec3 MarsFrames::position_N_to_P(const Vec3& r_N, double mjd) const {
  return R_NP(mjd).transpose() * r_N;
}

Vec3 MarsFrames::position_P_to_N(const Vec3& r_P, double mjd) const {
  return R_NP(mjd) * r_P;
}

Vec3 MarsFrames::velocity_N_to_P(const Vec3& r_N, const Vec3& v_N, double mjd) const {
  return R_NP(mjd).transpose() * (v_N - spin_N().cross(r_N));
}

Vec3 MarsFrames::velocity_P_to_N(const Vec3& r_P, const Vec3& v_P, double mjd) const {
  const Mat3 R = R_NP(mjd);
  const Vec3 r_N = R * r_P;
  return R * v_P + spin_N().cross(r_N);
}

Vec3 velocity_over_ground_N(const Vec3& r_N, const Vec3& v_N) {
  return v_N - MarsFrames::spin_N().cross(r_N);
}

Geo geo_from_fixed(const Vec3& r_P) {
  // Not std::hypot: its guard against overflow costs more than the rest of the call.
  const double rho = std::sqrt(r_P.x() * r_P.x() + r_P.y() * r_P.y());
  return {std::atan2(r_P.y(), r_P.x()), std::atan2(r_P.z(), rho), r_P.norm() - kReferenceRadiusM};
}

Vec3 fixed_from_geo(const Geo& g) {
  const double r = kReferenceRadiusM + g.alt_m;
  const double c = std::cos(g.lat_rad);
  return {r * c * std::cos(g.lon_rad), r * c * std::sin(g.lon_rad), r * std::sin(g.lat_rad)};
}

Mat3 R_PH(double lon_rad, double lat_rad) {
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  const double sa = std::sin(lat_rad), ca = std::cos(lat_rad);
  Mat3 m;
  m.col(0) = Vec3(-sa * co, -sa * so, ca);  // north
  m.col(1) = Vec3(-so, co, 0.0);            // east
  m.col(2) = Vec3(ca * co, ca * so, sa);    // up
  return m;
}

double surface_distance_m(double lon1, double lat1, double lon2, double lat2) {
  // Haversine: well conditioned for the metre-scale misses the landers care about.
  const double dlat = lat2 - lat1, dlon = lon2 - lon1;
  const double h = std::pow(std::sin(dlat / 2), 2) +
                   std::cos(lat1) * std::cos(lat2) * std::pow(std::sin(dlon / 2), 2);
  return 2.0 * kReferenceRadiusM * std::asin(std::min(1.0, std::sqrt(h)));
}

double initial_bearing_rad(double lon1, double lat1, double lon2, double lat2) {
  const double dlon = lon2 - lon1;
  return std::atan2(
      std::sin(dlon) * std::cos(lat2),
      std::cos(lat1) * std::sin(lat2) - std::sin(lat1) * std::cos(lat2) * std::cos(dlon));
}

}  // namespace drm1::mars
