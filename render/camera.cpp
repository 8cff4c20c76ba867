// Camera modes as eye, look-at and field of view in the planet-fixed frame.
#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "render/image.hpp"
#include "render/mesh.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"

namespace drm1::render {
namespace {

constexpr double kDefaultFovDeg = 50.0;

const VesselSnapshot& need_vessel(const SceneSnapshot& scene, const std::string& name) {
  if (const VesselSnapshot* v = scene.find(name)) return *v;
  std::string known;
  for (const auto& v : scene.vessels) known += (known.empty() ? "" : ", ") + v.name;
  throw RenderError(
      "unknown vessel '" + name + "'" +
      (known.empty() ? std::string(": the mission has no vessels") : "; vessels: " + known));
}

double fov_or(const CameraRequest& r, double deg) {
  return std::clamp(r.fov_deg > 0.0 ? r.fov_deg : deg, 0.2, 120.0) * kDegToRad;
}

// Unit vector along `d` with its component along `up` removed; `fallback` when that vanishes.
Vec3 horizontal(const Vec3& d, const Vec3& up, const Vec3& fallback) {
  Vec3 h = d - d.dot(up) * up;
  if (h.norm() < 1e-6 * std::max(1.0, d.norm())) h = fallback - fallback.dot(up) * up;
  return h.normalized();
}

// North at a point, or any horizontal direction at a pole.
Vec3 north_at(const Vec3& up) {
  return horizontal(Vec3::UnitZ(), up, Vec3::UnitX());
}

// Moves a point up until it is at least `clearance` above the terrain.
Vec3 above_ground(const Vec3& p, double clearance) {
  const double ground = mars::kReferenceRadiusM + mars::terrain_elevation_m(p);
  const double r = p.norm();
  return r < ground + clearance ? Vec3(p / r * (ground + clearance)) : p;
}

double view_radius(const VesselSnapshot& v) {
  return vessel_radius(v);
}

CameraPose chase(const VesselSnapshot& v, const CameraRequest& req) {
  const Vec3 up = v.r_P.normalized();
  const double r = view_radius(v);
  // Close behind a compact vessel; a vessel under its canopies is framed whole.
  const double dist = req.distance_m > 0.0 ? req.distance_m : (r < 20.0 ? 3.2 * r : 1.4 * r);
  const Vec3 heading = horizontal(v.q_PB * Vec3::UnitX(), up, north_at(up));
  Vec3 d = v.v_ground_P.norm() > 1.0 ? Vec3(v.v_ground_P.normalized()) : heading;
  // Along the velocity, but never looking more than 35 deg up or down: straight down the
  // line of a vertical descent the vessel would hide everything that tells where it is.
  const double elev =
      std::clamp(std::asin(std::clamp(d.dot(up), -1.0, 1.0)), -35.0 * kDegToRad, 35.0 * kDegToRad);
  const Vec3 h = horizontal(d, up, heading);
  d = std::cos(elev) * h + std::sin(elev) * up;
  CameraPose pose;
  if (v.under_chutes()) {
    // Under canopies, from the side and level: behind, they would fill the view; from the
    // side they stand above the vessel on their risers, trailing back.
    const Vec3 side = h.cross(up).normalized();
    pose.eye_P = above_ground(v.r_P + side * dist - h * (0.3 * dist), 2.0);
  } else {
    pose.eye_P = above_ground(v.r_P - d * dist + up * (0.35 * dist), 2.0);
  }
  pose.look_at_P = v.r_P;
  pose.up_P = up;
  pose.fov_y_rad = fov_or(req, kDefaultFovDeg);
  return pose;
}

CameraPose target(const VesselSnapshot& v, const CameraRequest& req) {
  if (!v.target)
    throw RenderError(
        "vessel '" + v.name +
        "' has no landing target; cameras that need none: chase, ground, orbit, free");
  const Vec3 up = v.r_P.normalized();
  const double r = view_radius(v);
  const Vec3 to = v.target->r_P - v.r_P;
  const Vec3 h = horizontal(to, up, north_at(up));
  CameraPose pose;
  // Just behind and above the vessel, so it stands in the foreground of its destination.
  pose.eye_P = above_ground(v.r_P - h * (2.5 * std::min(r, 20.0)) + up * std::min(r, 20.0), 2.0);
  pose.look_at_P = v.target->r_P;
  if ((pose.look_at_P - pose.eye_P).norm() < 1.0) pose.look_at_P = pose.eye_P + h;
  pose.up_P = up;
  pose.fov_y_rad = fov_or(req, kDefaultFovDeg);
  return pose;
}

CameraPose ground(const SceneSnapshot& scene, const VesselSnapshot& v, const CameraRequest& req) {
  const BaseSnapshot* base = nullptr;
  if (!req.base.empty()) {
    for (const auto& b : scene.bases)
      if (b.name == req.base) base = &b;
    if (!base) {
      std::string known;
      for (const auto& b : scene.bases) known += (known.empty() ? "" : ", ") + b.name;
      throw RenderError("unknown base '" + req.base + "'; bases: " + known);
    }
  } else {
    for (const auto& b : scene.bases)
      if (!base || (b.r_P - v.r_P).norm() < (base->r_P - v.r_P).norm()) base = &b;
    if (!base) throw RenderError("no base to stand at: the ground camera needs a surface site");
  }
  const Vec3 up = base->r_P.normalized();
  const Vec3 north = north_at(up), east = up.cross(north).normalized();
  // An observer 1.8 m tall south-west of the pad, so the outpost (north-east of the pad,
  // render/vessel_meshes.cpp) stands behind a lander on it; a lens keeps the vessel readable.
  const Vec3 spot = base->r_P - north * 45.0 - east * 10.0;
  CameraPose pose;
  pose.eye_P = above_ground(spot - (spot.norm() - base->r_P.norm()) * up, 1.8);
  pose.look_at_P = v.r_P;
  pose.up_P = up;
  const double dist = std::max(1.0, (v.r_P - pose.eye_P).norm());
  const double size = 2.0 * std::atan(view_radius(v) / dist);
  pose.fov_y_rad = req.fov_deg > 0.0
                       ? fov_or(req, kDefaultFovDeg)
                       : std::clamp(2.2 * size, (dist < 500.0 ? 35.0 : 1.0) * kDegToRad,
                                    kDefaultFovDeg * kDegToRad);
  return pose;
}

CameraPose orbit(const VesselSnapshot& v, const CameraRequest& req) {
  const Vec3 r_hat = v.r_P.normalized();
  Vec3 n = v.r_N.cross(v.v_N);
  n = n.norm() > 1e-6 ? Vec3(n.normalized()) : north_at(r_hat);
  const Vec3 v_hat = horizontal(v.v_ground_P, r_hat, north_at(r_hat));
  CameraPose pose;
  // High above and a little behind the vessel, off its orbit plane, the whole globe in view.
  const double range = std::max(3.2 * mars::kReferenceRadiusM, 1.6 * v.r_P.norm());
  // n is inertial; the offset only needs to leave the orbit plane, so the P components of the
  // same vector serve (the frames differ by a rotation about the pole).
  pose.eye_P =
      (r_hat * 0.85 - v_hat * 0.25 + Vec3::UnitZ() * 0.3 * (n.z() >= 0 ? 1.0 : -1.0)).normalized() *
      range;
  pose.look_at_P = Vec3::Zero();
  pose.up_P = Vec3::UnitZ();
  if (std::abs((pose.look_at_P - pose.eye_P).normalized().dot(pose.up_P)) > 0.99)
    pose.up_P = Vec3::UnitX();
  pose.fov_y_rad = fov_or(req, 45.0);
  return pose;
}

}  // namespace

std::optional<CameraRequest::Mode> parse_camera_mode(std::string_view name) {
  using M = CameraRequest::Mode;
  if (name == "chase") return M::Chase;
  if (name == "target") return M::Target;
  if (name == "ground") return M::Ground;
  if (name == "orbit") return M::Orbit;
  if (name == "free") return M::Free;
  return std::nullopt;
}

std::string_view to_string(CameraRequest::Mode mode) {
  switch (mode) {
    case CameraRequest::Mode::Chase:
      return "chase";
    case CameraRequest::Mode::Target:
      return "target";
    case CameraRequest::Mode::Ground:
      return "ground";
    case CameraRequest::Mode::Orbit:
      return "orbit";
    case CameraRequest::Mode::Free:
      return "free";
  }
  return "chase";
}

std::string_view camera_mode_names() {
  return "chase, target, ground, orbit, free";
}

CameraPose resolve_camera(const SceneSnapshot& scene, const CameraRequest& req) {
  using M = CameraRequest::Mode;
  if (req.mode == M::Free) {
    CameraPose pose;
    pose.eye_P = scene.position_N_to_P(req.position_N);
    pose.look_at_P = scene.position_N_to_P(req.look_at_N);
    const Vec3 d = pose.look_at_P - pose.eye_P;
    if (!(d.norm() > 1e-3)) throw RenderError("free camera: position and look-at must differ");
    if (!pose.eye_P.allFinite() || !pose.look_at_P.allFinite())
      throw RenderError("free camera: non-finite position");
    pose.up_P = pose.eye_P.norm() > 1.0 ? Vec3(pose.eye_P.normalized()) : Vec3::UnitZ();
    if (std::abs(d.normalized().dot(pose.up_P)) > 0.999)
      pose.up_P = std::abs(d.normalized().z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
    pose.fov_y_rad = fov_or(req, kDefaultFovDeg);
    return pose;
  }
  if (req.vessel.empty())
    throw RenderError("camera '" + std::string(to_string(req.mode)) + "' needs a vessel");
  const VesselSnapshot& v = need_vessel(scene, req.vessel);
  switch (req.mode) {
    case M::Chase:
      return chase(v, req);
    case M::Target:
      return target(v, req);
    case M::Ground:
      return ground(scene, v, req);
    case M::Orbit:
      return orbit(v, req);
    case M::Free:
      break;
  }
  return chase(v, req);
}

}  // namespace drm1::render
