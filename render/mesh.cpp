// Mesh primitives, the registry of named vessel meshes, and a vessel drawn from its render parts.
#include "render/mesh.hpp"

#include <algorithm>
#include <cmath>

namespace drm1::render {
namespace {

// Two unit vectors completing `u` (unit) to a right-handed basis.
void basis(const Vec3& u, Vec3& e1, Vec3& e2) {
  const Vec3 a = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = u.cross(a).normalized();
  e2 = u.cross(e1);
}

float f(double x) {
  return static_cast<float>(x);
}

}  // namespace

std::uint32_t Mesh::add_vertex(const Vec3& p, const Vec3& n, const Rgb& c, double emissive) {
  vertices.push_back({{f(p.x()), f(p.y()), f(p.z())},
                      {f(n.x()), f(n.y()), f(n.z())},
                      {f(c.r), f(c.g), f(c.b)},
                      f(emissive)});
  return static_cast<std::uint32_t>(vertices.size() - 1);
}

void Mesh::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  // Front faces are counter-clockwise seen from the side the normals point to, so that the
  // shader can light both sides of thin shells (canopies) from gl_FrontFacing.
  const auto pos = [&](std::uint32_t i) {
    const float* p = vertices[i].p;
    return Vec3(p[0], p[1], p[2]);
  };
  const auto nrm = [&](std::uint32_t i) {
    const float* n = vertices[i].n;
    return Vec3(n[0], n[1], n[2]);
  };
  const Vec3 face = (pos(b) - pos(a)).cross(pos(c) - pos(a));
  if (face.dot(nrm(a) + nrm(b) + nrm(c)) < 0.0) std::swap(b, c);
  indices.insert(indices.end(), {a, b, c});
}

void Mesh::add_ring_strip(std::uint32_t first, int rings, int segments) {
  const auto seg = static_cast<std::uint32_t>(segments);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(rings); ++i)
    for (std::uint32_t k = 0; k < seg; ++k) {
      const std::uint32_t a = first + i * seg + k, b = first + i * seg + (k + 1) % seg;
      add_triangle(a, b, a + seg);
      add_triangle(b, b + seg, a + seg);
    }
}

void Mesh::add_fan(std::uint32_t centre, std::uint32_t first, int segments) {
  const auto seg = static_cast<std::uint32_t>(segments);
  for (std::uint32_t k = 0; k < seg; ++k) add_triangle(centre, first + k, first + (k + 1) % seg);
}

void Mesh::append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void Shapes::frustum(const Vec3& a0, const Vec3& b0, double ra, double rb, const Rgb& c,
                     int segments, bool caps, double emissive) {
  const Vec3 a = to_owner(a0), b = to_owner(b0);
  const double len = (b - a).norm();
  if (len < 1e-9) return;
  const Vec3 u = (b - a) / len;
  Vec3 e1, e2;
  basis(u, e1, e2);
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int k = 0; k < segments; ++k) {
    const double t = kTwoPi * k / segments;
    const Vec3 radial = std::cos(t) * e1 + std::sin(t) * e2;
    const Vec3 n = (radial + u * ((ra - rb) / len)).normalized();
    mesh_.add_vertex(a + ra * radial, n, c, emissive);
    mesh_.add_vertex(b + rb * radial, n, c, emissive);
  }
  const auto seg = static_cast<std::uint32_t>(segments);
  for (std::uint32_t k = 0; k < seg; ++k) {
    const std::uint32_t i0 = first + 2 * k, i1 = first + 2 * ((k + 1) % seg);
    mesh_.add_triangle(i0, i1, i0 + 1);
    mesh_.add_triangle(i1, i1 + 1, i0 + 1);
  }
  if (!caps) return;
  for (int end = 0; end < 2; ++end) {
    const double r = end == 0 ? ra : rb;
    if (r < 1e-6) continue;
    const Vec3 centre = end == 0 ? a : b;
    const Vec3 n = end == 0 ? Vec3(-u) : u;
    const std::uint32_t ci = mesh_.add_vertex(centre, n, c, emissive);
    const auto ring = static_cast<std::uint32_t>(mesh_.vertices.size());
    for (int k = 0; k < segments; ++k) {
      const double t = kTwoPi * k / segments;
      mesh_.add_vertex(centre + r * (std::cos(t) * e1 + std::sin(t) * e2), n, c, emissive);
    }
    mesh_.add_fan(ci, ring, segments);
  }
}

void Shapes::ellipsoid(const Vec3& centre, const Vec3& radii, const Rgb& c, int segments,
                       double emissive) {
  const int rings = std::max(4, segments / 2);
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int i = 0; i <= rings; ++i) {
    const double th = kPi * i / rings;
    for (int k = 0; k < segments; ++k) {
      const double ph = kTwoPi * k / segments;
      const Vec3 unit(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      const Vec3 p = centre + unit.cwiseProduct(radii);
      const Vec3 n = unit.cwiseQuotient(radii).normalized();
      mesh_.add_vertex(to_owner(p), dir_to_owner(n), c, emissive);
    }
  }
  mesh_.add_ring_strip(first, rings, segments);
}

void Shapes::box(const Vec3& centre, const Vec3& half, const Rgb& c) {
  box(centre, Mat3::Identity(), half, c);
}

void Shapes::box(const Vec3& centre, const Mat3& axes, const Vec3& half, const Rgb& c) {
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const Vec3 n = axes.col(axis) * sign;
      const Vec3 u = axes.col((axis + 1) % 3) * half[(axis + 1) % 3];
      const Vec3 v = axes.col((axis + 2) % 3) * half[(axis + 2) % 3];
      const Vec3 fc = centre + n * half[axis];
      const Vec3 nw = dir_to_owner(n);
      const std::uint32_t i0 = mesh_.add_vertex(to_owner(fc - u - v), nw, c);
      const std::uint32_t i1 = mesh_.add_vertex(to_owner(fc + u - v), nw, c);
      const std::uint32_t i2 = mesh_.add_vertex(to_owner(fc + u + v), nw, c);
      const std::uint32_t i3 = mesh_.add_vertex(to_owner(fc - u + v), nw, c);
      mesh_.add_triangle(i0, i1, i2);
      mesh_.add_triangle(i0, i2, i3);
    }
}

void Shapes::strut(const Vec3& a, const Vec3& b, double half_width, const Rgb& c) {
  const Vec3 d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return;
  Mat3 axes;
  axes.col(0) = d / len;
  Vec3 e1, e2;
  basis(axes.col(0), e1, e2);
  axes.col(1) = e1;
  axes.col(2) = e2;
  box(0.5 * (a + b), axes, Vec3(0.5 * len, half_width, half_width), c);
}

void Shapes::canopy(const Vec3& skirt0, const Vec3& axis0, double radius, double depth,
                    const Rgb& ca, const Rgb& cb, int gores) {
  const Vec3 skirt = to_owner(skirt0);
  const Vec3 w = dir_to_owner(axis0).normalized();
  Vec3 e1, e2;
  basis(w, e1, e2);
  constexpr int kRows = 6;
  constexpr int kPerGore = 2;  // columns per gore, so the dome is round between seams
  const auto point = [&](double t, double ang) {
    const double s = std::sin(0.5 * kPi * t), h = std::cos(0.5 * kPi * t);
    return Vec3(skirt + w * (depth * h) + radius * s * (std::cos(ang) * e1 + std::sin(ang) * e2));
  };
  for (int g = 0; g < gores; ++g) {
    const Rgb& col = (g % 2 == 0) ? ca : cb;
    const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
    for (int i = 0; i <= kRows; ++i) {
      const double t = static_cast<double>(i) / kRows;
      for (int j = 0; j <= kPerGore; ++j) {
        const double ang = kTwoPi * (g + static_cast<double>(j) / kPerGore) / gores;
        const Vec3 p = point(t, ang);
        // Outward normal from the local tangents (at the apex the radial one degenerates).
        const double dt = 1e-3, da = 1e-3;
        const Vec3 tt = point(std::min(1.0, t + dt), ang) - point(std::max(0.0, t - dt), ang);
        const Vec3 ta = point(std::max(t, 0.02), ang + da) - point(std::max(t, 0.02), ang - da);
        Vec3 n = ta.cross(tt);
        if (n.dot(p - (skirt - w * radius)) < 0.0) n = -n;
        mesh_.add_vertex(p, n.normalized(), col);
      }
    }
    const std::uint32_t cols = kPerGore + 1;
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(kRows); ++i)
      for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(kPerGore); ++j) {
        const std::uint32_t a = first + i * cols + j;
        mesh_.add_triangle(a, a + 1, a + cols);
        mesh_.add_triangle(a + 1, a + cols + 1, a + cols);
      }
  }
}

void Shapes::plume(const Vec3& base0, const Vec3& dir0, double length, double r0, double r1,
                   const Rgb& colour, double intensity, int segments) {
  const Vec3 base = to_owner(base0);
  const Vec3 u = dir_to_owner(dir0).normalized();
  Vec3 e1, e2;
  basis(u, e1, e2);
  constexpr int kRows = 4;
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int i = 0; i <= kRows; ++i) {
    const double t = static_cast<double>(i) / kRows;
    const double r = r0 + (r1 - r0) * std::sqrt(t);
    const double k = intensity * (1.0 - t) * (1.0 - t);
    const Rgb c{colour.r * k, colour.g * k, colour.b * k};
    for (int s = 0; s < segments; ++s) {
      const double a = kTwoPi * s / segments;
      const Vec3 radial = std::cos(a) * e1 + std::sin(a) * e2;
      mesh_.add_vertex(base + u * (length * t) + r * radial, radial, c, 1.0);
    }
  }
  mesh_.add_ring_strip(first, kRows, segments);
  // A disc across the nozzle exit so the plume reads as solid looking up its axis.
  const std::uint32_t ci = mesh_.add_vertex(
      base, -u, {colour.r * intensity, colour.g * intensity, colour.b * intensity}, 1.0);
  mesh_.add_fan(ci, first, segments);
}

void Shapes::shock(const Vec3& apex0, const Vec3& dir0, double length, double r, const Rgb& colour,
                   double intensity, int segments) {
  const Vec3 apex = to_owner(apex0);
  const Vec3 u = dir_to_owner(dir0).normalized();
  Vec3 e1, e2;
  basis(u, e1, e2);
  constexpr int kRows = 6;
  const std::uint32_t tip = mesh_.add_vertex(
      apex, -u, {colour.r * intensity, colour.g * intensity, colour.b * intensity}, 1.0);
  const auto first = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int i = 1; i <= kRows; ++i) {
    const double t = static_cast<double>(i) / kRows;
    const double k = intensity * (1.0 - t);
    const Rgb c{colour.r * k, colour.g * k, colour.b * k};
    for (int s = 0; s < segments; ++s) {
      const double a = kTwoPi * s / segments;
      const Vec3 radial = std::cos(a) * e1 + std::sin(a) * e2;
      mesh_.add_vertex(apex + u * (length * t) + r * std::sqrt(t) * radial, radial, c, 1.0);
    }
  }
  mesh_.add_fan(tip, first, segments);
  mesh_.add_ring_strip(first, kRows - 1, segments);
}

void Shapes::line(const Vec3& a, const Vec3& b, const Rgb& c) {
  const std::uint32_t i = mesh_.add_vertex(to_owner(a), Vec3::Zero(), c, 0.7);
  const std::uint32_t j = mesh_.add_vertex(to_owner(b), Vec3::Zero(), c, 0.7);
  mesh_.indices.insert(mesh_.indices.end(), {i, j});
}

Vec3 flow_direction_B(const VesselSnapshot& v) {
  if (v.v_ground_P.norm() < 0.5) return Vec3::Zero();
  return (v.q_PB.conjugate() * v.v_ground_P).normalized();
}

// ---- registry -------------------------------------------------------------------------------

MeshRegistry::MeshRegistry() {
  fallback_.build = [](const VesselSnapshot&, const RenderPart&, VesselMesh& m) {
    Shapes(m.solid).box(Vec3::Zero(), Vec3(1.5, 1.5, 1.5), {0.6, 0.6, 0.62});
  };
  fallback_.radius = [](const VesselSnapshot&, const RenderPart&) { return 2.6; };
}

MeshRegistry& MeshRegistry::instance() {
  static MeshRegistry* registry = [] {
    auto* r = new MeshRegistry();  // never destroyed: render threads may outlive statics
    register_builtin_meshes(*r);
    return r;
  }();
  return *registry;
}

void MeshRegistry::add(std::string mesh_name, VesselMeshFunction build,
                       VesselRadiusFunction radius) {
  std::lock_guard lock(mutex_);
  entries_[std::move(mesh_name)] = Entry{std::move(build), std::move(radius)};
}

bool MeshRegistry::has(std::string_view mesh_name) const {
  std::lock_guard lock(mutex_);
  return entries_.find(mesh_name) != entries_.end();
}

MeshRegistry::Entry MeshRegistry::find(std::string_view mesh_name) const {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(mesh_name);
  return it == entries_.end() ? fallback_ : it->second;
}

std::vector<std::string> MeshRegistry::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
  return out;
}

// ---- a vessel's parts -----------------------------------------------------------------------
namespace {

// The parts to draw: a snapshot nobody described draws the mesh named after its class.
std::vector<RenderPart> parts_of(const VesselSnapshot& v) {
  if (!v.parts.empty()) return v.parts;
  return {RenderPart::named(v.class_name)};
}

bool placed(const RenderPart& p) {
  return !p.position_B.isZero() || !p.q_BP.isApprox(Quat::Identity());
}

void place(Mesh& m, const Mat3& R, const Vec3& t) {
  for (MeshVertex& mv : m.vertices) {
    const Vec3 p = R * Vec3(mv.p[0], mv.p[1], mv.p[2]) + t;
    const Vec3 n = R * Vec3(mv.n[0], mv.n[1], mv.n[2]);
    for (int i = 0; i < 3; ++i) {
      mv.p[i] = static_cast<float>(p[i]);
      mv.n[i] = static_cast<float>(n[i]);
    }
  }
}

void primitive(const RenderPart& p, VesselMesh& out) {
  Shapes s(out.solid, p.q_BP.toRotationMatrix(), p.position_B);
  const Rgb c{p.r, p.g, p.b};
  const double rad = 0.5 * p.size_m.x(), half = 0.5 * p.size_m.z();
  switch (p.shape) {
    case RenderPart::Shape::Box:
      s.box(Vec3::Zero(), 0.5 * p.size_m, c);
      break;
    case RenderPart::Shape::Cylinder:
      s.cylinder(Vec3(0, 0, -half), Vec3(0, 0, half), rad, c, 24);
      break;
    case RenderPart::Shape::Cone:
      s.frustum(Vec3(0, 0, -half), Vec3(0, 0, half), rad, 0.0, c, 24, true);
      break;
    case RenderPart::Shape::Mesh:
      break;
  }
}

double primitive_radius(const RenderPart& p) {
  const double half_extent = p.shape == RenderPart::Shape::Box
                                 ? (0.5 * p.size_m).norm()
                                 : std::hypot(0.5 * p.size_m.x(), 0.5 * p.size_m.z());
  return p.position_B.norm() + half_extent;
}

}  // namespace

void build_vessel_mesh(const VesselSnapshot& v, VesselMesh& out) {
  const MeshRegistry& registry = MeshRegistry::instance();
  for (const RenderPart& p : parts_of(v)) {
    if (p.shape != RenderPart::Shape::Mesh) {
      primitive(p, out);
    } else if (!placed(p)) {
      registry.find(p.mesh).build(v, p, out);
    } else {
      // Built in its own axes, then moved: the named meshes draw about the body origin.
      VesselMesh m;
      registry.find(p.mesh).build(v, p, m);
      const Mat3 R = p.q_BP.toRotationMatrix();
      for (Mesh* part : {&m.solid, &m.glow, &m.lines}) place(*part, R, p.position_B);
      out.solid.append(m.solid);
      out.glow.append(m.glow);
      out.lines.append(m.lines);
    }
  }
}

double vessel_radius(const VesselSnapshot& v) {
  const MeshRegistry& registry = MeshRegistry::instance();
  double r = 0.0;
  for (const RenderPart& p : parts_of(v))
    r = std::max(r, p.shape == RenderPart::Shape::Mesh
                        ? p.position_B.norm() + registry.find(p.mesh).radius(v, p)
                        : primitive_radius(p));
  return r;
}

}  // namespace drm1::render
