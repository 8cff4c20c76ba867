// Triangle meshes for vessels and structures, the shapes they are made of, and the registry of
// named meshes a vessel's render parts may ask for (primitive parts need no registration).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "render/scene_snapshot.hpp"

namespace drm1::render {

struct Rgb {
  double r = 1.0, g = 1.0, b = 1.0;
};

/// Position and normal in the owner's frame (a vessel's body axes: x forward, y right, z down),
/// colour, and how self-lit the surface is (0 sunlit paint .. 1 glowing).
struct MeshVertex {
  float p[3];
  float n[3];
  float c[3];
  float emissive;
};

struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles (or line pairs in VesselMesh::lines)
  bool empty() const { return indices.empty(); }
  void clear() {
    vertices.clear();
    indices.clear();
  }
  std::uint32_t add_vertex(const Vec3& p, const Vec3& n, const Rgb& c, double emissive = 0.0);
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
  /// Closes `rings` + 1 rings of `segments` vertices each, laid down one after the other from
  /// `first`, into a tube of quads (the ring index wraps round).
  void add_ring_strip(std::uint32_t first, int rings, int segments);
  /// A fan from `centre` to the ring of `segments` vertices that starts at `first`.
  void add_fan(std::uint32_t centre, std::uint32_t first, int segments);
  /// Appends another mesh's triangles (or lines).
  void append(const Mesh& other);
};

/// What one vessel looks like this frame: lit surfaces, additive glow (plumes, shock layer), and
/// thin lines (parachute risers).
struct VesselMesh {
  Mesh solid;
  Mesh glow;
  Mesh lines;
  void clear() {
    solid.clear();
    glow.clear();
    lines.clear();
  }
};

/// Shapes, written into a mesh under a rigid placement (rotation R, then offset).
class Shapes {
 public:
  explicit Shapes(Mesh& mesh) : mesh_(mesh) {}
  Shapes(Mesh& mesh, const Mat3& R, const Vec3& offset) : mesh_(mesh), R_(R), t_(offset) {}

  /// Truncated cone between centres a and b with radii ra and rb, closed with discs if `caps`.
  void frustum(const Vec3& a, const Vec3& b, double ra, double rb, const Rgb& c, int segments = 24,
               bool caps = true, double emissive = 0.0);
  void cylinder(const Vec3& a, const Vec3& b, double r, const Rgb& c, int segments = 16) {
    frustum(a, b, r, r, c, segments, true);
  }
  void sphere(const Vec3& centre, double r, const Rgb& c, int segments = 16,
              double emissive = 0.0) {
    ellipsoid(centre, Vec3(r, r, r), c, segments, emissive);
  }
  /// Axis-aligned (in the placement's frame) ellipsoid.
  void ellipsoid(const Vec3& centre, const Vec3& radii, const Rgb& c, int segments = 16,
                 double emissive = 0.0);
  /// Box with half extents, axes along the placement's.
  void box(const Vec3& centre, const Vec3& half, const Rgb& c);
  /// Oriented box: columns of `axes` are its edge directions.
  void box(const Vec3& centre, const Mat3& axes, const Vec3& half, const Rgb& c);
  /// Beam of square section between two points.
  void strut(const Vec3& a, const Vec3& b, double half_width, const Rgb& c);
  /// Parachute canopy: skirt circle of `radius` centred at `skirt`, dome of `depth` toward
  /// `axis` (unit), gores alternating between the two colours.
  void canopy(const Vec3& skirt, const Vec3& axis, double radius, double depth, const Rgb& a,
              const Rgb& b, int gores = 16);
  /// Glowing cone from `base` along `dir` (unit): bright at the base, fading to black at the tip
  /// (drawn additively, black adds nothing).
  void plume(const Vec3& base, const Vec3& dir, double length, double r0, double r1,
             const Rgb& colour, double intensity, int segments = 12);
  /// Additive glowing dome (bow shock): apex at `apex`, opening along `dir` to radius r at
  /// distance `length`, colour fading toward the rim.
  void shock(const Vec3& apex, const Vec3& dir, double length, double r, const Rgb& colour,
             double intensity, int segments = 20);
  void line(const Vec3& a, const Vec3& b, const Rgb& c);

  Vec3 to_owner(const Vec3& p) const { return R_ * p + t_; }
  Vec3 dir_to_owner(const Vec3& d) const { return R_ * d; }

 private:
  Mesh& mesh_;
  Mat3 R_ = Mat3::Identity();
  Vec3 t_ = Vec3::Zero();
};

/// Draws one named mesh of a vessel from its snapshot and the part's states, in body axes.
using VesselMeshFunction =
    std::function<void(const VesselSnapshot&, const RenderPart&, VesselMesh&)>;
/// Radius of a sphere around the body origin that holds everything the function draws now
/// (cameras frame the vessel with it).
using VesselRadiusFunction = std::function<double(const VesselSnapshot&, const RenderPart&)>;

/// The meshes the renderer knows by name (RenderPart::mesh). Primitive parts need none of it:
/// a vessel class made of boxes, cylinders and cones draws without registering anything.
class MeshRegistry {
 public:
  struct Entry {
    VesselMeshFunction build;
    VesselRadiusFunction radius;
  };

  /// The process-wide registry, with the DRM1 meshes already in it.
  static MeshRegistry& instance();

  /// Registers (or replaces) a named mesh.
  void add(std::string mesh_name, VesselMeshFunction build, VesselRadiusFunction radius);
  bool has(std::string_view mesh_name) const;
  /// The mesh's entry, or the generic one (a grey box) for a name nobody registered.
  Entry find(std::string_view mesh_name) const;
  std::vector<std::string> names() const;

 private:
  MeshRegistry();
  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;
  Entry fallback_;
};

/// Registers the built-in meshes: DRM1_cargo, DRM1_habitat (the landers, in or out of their
/// shells), DRM1_parachutes (four canopies in flight), DRM1_connector, DRM1_backplate,
/// DRM1_aeroshell, DRM1_parachute, and the classes still to come (DRM1_rover, DRM1_telerover,
/// DRM1_MAV, DRM1_solar_balloon, DRM1_gas_balloon, DRM1_ERV). Called by instance().
void register_builtin_meshes(MeshRegistry& registry);

/// Everything a vessel's parts draw, in body axes (a snapshot with no parts: the mesh named
/// after its class).
void build_vessel_mesh(const VesselSnapshot& v, VesselMesh& out);
/// Radius of a sphere around the body origin holding all of the vessel's parts.
double vessel_radius(const VesselSnapshot& v);

/// A base's structures (habitat drums, inflatable, solar field, mast, landing pad) in the
/// site's local frame: x north, y east, z down, origin on the ground at the site.
void build_base_mesh(const BaseSnapshot& base, Mesh& out);

/// Velocity through the air in body axes (unit vector), or zero when the vessel barely moves.
Vec3 flow_direction_B(const VesselSnapshot& v);

}  // namespace drm1::render
