// What a vessel class tells the layers above the world (server, renderer, scenario loader) about
// itself, as plain data: they never name a concrete class (DESIGN.md, "Vessels describe
// themselves"). JSON-free on purpose: world/ does not know the wire format, protocol/ converts.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "world/mars/frames.hpp"
#include "world/math.hpp"

namespace drm1 {

/// Where a vessel means to land, as the vessel record and the target camera show it.
struct LandingAim {
  std::string name;  // empty when given by coordinates
  /// Coordinates and ground elevation there; empty while a vessel target is not in the world.
  std::optional<double> lon_rad, lat_rad;
  double elevation_m = 0.0;
};

/// Where the lander stands when it reaches the ground, for the run report.
struct TouchdownRecord {
  double miss_m = 0.0;
  double v_vertical_mps = 0.0;
  double v_horizontal_mps = 0.0;
  bool crashed = false;
};

/// The landing figures of the vessel record (`target`, `release_miss_m`, `touchdown`); each is
/// empty for a class that does not land on a target.
struct LandingReport {
  std::optional<LandingAim> target;
  std::optional<double> release_miss_m;
  std::optional<mars::Geo> release_geo;  // where the lander left its aeroshell
  std::optional<TouchdownRecord> touchdown;
};

/// One class-specific value of the vessel record's `extras`. A std::string, never a bare
/// string literal: a `const char*` would convert to bool.
using ExtraValue = std::variant<double, std::string, bool>;
struct ReportExtra {
  std::string name;
  ExtraValue value;
};

/// One thing the renderer draws for a vessel. Either a mesh the renderer knows by name, with the
/// named states it reads (aeroshell, legs, chute inflation ...), or a primitive any class can
/// use without a change in render/: a new class made of boxes and cylinders just lists them.
struct RenderPart {
  enum class Shape { Mesh, Box, Cylinder, Cone };
  Shape shape = Shape::Box;
  std::string mesh;                                    // Shape::Mesh only
  std::vector<std::pair<std::string, double>> states;  // Shape::Mesh only
  /// Box: edge lengths along the part's x, y, z. Cylinder and cone: diameter (x) and length
  /// along the part's z (a cone's base at -z/2, its tip at +z/2).
  Vec3 size_m = Vec3::Ones();
  Vec3 position_B = Vec3::Zero();    // centre, in body axes
  Quat q_BP = Quat::Identity();      // part axes into body axes
  double r = 0.6, g = 0.6, b = 0.6;  // colour, 0..1

  /// A box, cylinder or cone of `size` centred `at` (body axes), coloured `rgb`.
  static RenderPart primitive(Shape shape, const Vec3& size, const Vec3& at, const Vec3& rgb,
                              const Quat& q_BP = Quat::Identity()) {
    RenderPart p;
    p.shape = shape;
    p.size_m = size;
    p.position_B = at;
    p.q_BP = q_BP;
    p.r = rgb.x();
    p.g = rgb.y();
    p.b = rgb.z();
    return p;
  }
  static RenderPart named(std::string mesh_name) {
    RenderPart p;
    p.shape = Shape::Mesh;
    p.mesh = std::move(mesh_name);
    return p;
  }
  /// A named state, or `fallback` when the part does not set it.
  double state(std::string_view name, double fallback = 0.0) const {
    for (const auto& [k, v] : states)
      if (k == name) return v;
    return fallback;
  }
};

}  // namespace drm1
