// The DRM1 classes as meshes, from the manual's dimensions and the world's part positions:
// 10 m biconic aeroshell, backplate and connector, four 50 m parachutes, the lander on its legs
// with its four hover engines, and the surface and orbital vehicles still to come.
#include <algorithm>
#include <cmath>

#include "render/mesh.hpp"

namespace drm1::render {
namespace {

const Rgb kShell{0.60, 0.50, 0.40};
const Rgb kWhite{0.90, 0.90, 0.88};
const Rgb kGrey{0.55, 0.55, 0.57};
const Rgb kDark{0.16, 0.16, 0.18};
const Rgb kFoil{0.86, 0.66, 0.26};
const Rgb kChuteOrange{0.95, 0.42, 0.10};
const Rgb kChuteWhite{0.96, 0.94, 0.90};
const Rgb kPanel{0.10, 0.14, 0.32};
const Rgb kFlame{1.00, 0.62, 0.32};

// The lander's visible configuration, from the states its part carries (world/vessels/
// drm1_lander_describe.cpp names them); the defaults are a lander in its shell, all stowed.
struct LanderConfig {
  int aeroshell = 1;  // 0 released, 1 attached, 2 attached with the connector ring
  bool backplate_attached = true;
  bool legs_deployed = false;
  bool habitat = false;  // DRM1_habitat rather than DRM1_cargo
  bool rover_stowed = true;
  bool mav_stowed = true;
  bool wheels_stowed = true;
  bool passage_stowed = true;
};

LanderConfig lander_config(const RenderPart& p) {
  LanderConfig c;
  c.aeroshell = static_cast<int>(p.state("aeroshell", 1.0));
  c.backplate_attached = p.state("backplate", 1.0) != 0.0;
  c.legs_deployed = p.state("legs") != 0.0;
  c.habitat = p.mesh == "DRM1_habitat" || p.state("habitat") != 0.0;
  c.rover_stowed = p.state("rover_stowed", 1.0) != 0.0;
  c.mav_stowed = p.state("mav_stowed", 1.0) != 0.0;
  c.wheels_stowed = p.state("wheels_stowed", 1.0) != 0.0;
  c.passage_stowed = p.state("passage_stowed", 1.0) != 0.0;
  return c;
}

// Composite (aeroshell) axes, as world/vessels/drm1_lander.cpp: x toward the nose, z toward the
// heat shield. The biconic is 10 m across its base and ~12 m long (the manual's 110 m^2 side
// area); the backplate closes the base, the connector ring sits behind it.
constexpr double kNoseX = 6.4;
constexpr double kKneeX = 1.4;
constexpr double kBaseX = -5.0;
constexpr double kBaseRadius = 5.0;
constexpr double kBackplateX = -6.1;
constexpr double kConnectorX = -7.2;

void aeroshell_shell(const VesselSnapshot& v, VesselMesh& m) {
  const auto first = m.solid.vertices.size();
  Shapes s(m.solid);
  s.sphere(Vec3(kNoseX - 0.55, 0, 0), 0.7, kShell, 16);
  s.frustum(Vec3(kNoseX - 0.55, 0, 0), Vec3(kKneeX, 0, 0), 0.68, 3.1, kShell, 32, false);
  s.frustum(Vec3(kKneeX, 0, 0), Vec3(kBaseX, 0, 0), 3.1, kBaseRadius, kShell, 40, false);
  // The base ring, visible once the backplate is gone.
  s.frustum(Vec3(kBaseX, 0, 0), Vec3(kBaseX - 0.15, 0, 0), kBaseRadius, kBaseRadius - 0.3, kDark,
            40, false);
  if (v.glow <= 0.0) return;
  // Surfaces facing the oncoming air glow with the heating; the lee side stays dark.
  const Vec3 flow = flow_direction_B(v);
  for (auto i = first; i < m.solid.vertices.size(); ++i) {
    MeshVertex& mv = m.solid.vertices[i];
    const double facing = std::max(0.0, flow.dot(Vec3(mv.n[0], mv.n[1], mv.n[2])));
    const double g = v.glow * facing;
    mv.c[0] = static_cast<float>(mv.c[0] + g * (1.00 - mv.c[0]));
    mv.c[1] = static_cast<float>(mv.c[1] + g * (0.55 - mv.c[1]));
    mv.c[2] = static_cast<float>(mv.c[2] + g * (0.25 - mv.c[2]));
    mv.emissive = static_cast<float>(0.8 * g);
  }
}

void entry_glow(const VesselSnapshot& v, VesselMesh& m, double size) {
  if (v.glow <= 0.0) return;
  const Vec3 flow = flow_direction_B(v);
  if (flow.isZero()) return;
  Shapes g(m.glow);
  // Bow shock standing ahead of the shell, and the hot wake streaming behind it.
  g.shock(flow * (0.9 * size), -flow, 2.2 * size, 1.5 * size, {1.0, 0.45, 0.30}, v.glow);
  g.plume(-flow * (0.2 * size), -flow, 2.5 * size, 0.8 * size, 1.1 * size, {0.9, 0.30, 0.22},
          0.5 * v.glow);
}

void backplate(Shapes& s) {
  s.frustum(Vec3(kBaseX - 0.1, 0, 0), Vec3(kBackplateX, 0, 0), kBaseRadius - 0.1, 2.8, kWhite, 40,
            false);
  s.frustum(Vec3(kBackplateX, 0, 0), Vec3(kBackplateX - 0.15, 0, 0), 2.8, 2.5, kWhite, 24, true);
}

void connector(const VesselSnapshot& v, Shapes& s, VesselMesh& m) {
  s.frustum(Vec3(kBackplateX - 0.1, 0, 0), Vec3(kConnectorX, 0, 0), 2.7, 2.7, kGrey, 24, true);
  for (const ThrusterSnapshot& t : v.thrusters) {
    if (t.group != ThrusterSnapshot::Group::Main) continue;
    const Vec3 exit = t.position_B - t.direction_B * 0.4;
    s.frustum(t.position_B + t.direction_B * 0.3, exit, 0.15, 0.35, kDark, 10, false);
    if (t.level > 0.01)
      Shapes(m.glow).plume(exit, -t.direction_B, 3.0 + 10.0 * t.level, 0.3, 1.4, kFlame, t.level);
  }
}

// The four 50 m canopies trail downstream of the shell on ~60 m of risers, filling over the
// 4 s inflation.
constexpr double kChuteRadius = 25.0;
double chute_reach(double inflation) {
  const double lines = 30.0 + 40.0 * inflation;
  const double r = kChuteRadius * (0.15 + 0.85 * inflation);
  return 7.0 + lines + 0.6 * r + 20.0 * (1.0 - inflation) + 1.5 * r;
}

void chutes(const VesselSnapshot& v, const RenderPart& part, VesselMesh& m) {
  Vec3 down = -flow_direction_B(v);  // downstream
  if (down.isZero()) down = v.q_PB.conjugate() * v.r_P.normalized();
  const double inf = part.state("inflation", 1.0);
  const double r = kChuteRadius * (0.15 + 0.85 * inf);
  const double depth = 0.6 * r + 20.0 * (1.0 - inf);  // a streamer before it fills
  const double lines = 30.0 + 40.0 * inf;
  const Vec3 confluence = down * 7.0;
  const Vec3 a = std::abs(down.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = down.cross(a).normalized(), e2 = down.cross(e1);
  Shapes s(m.solid), l(m.lines);
  for (int i = 0; i < 4; ++i) {
    const double ang = kPi / 4 + i * kPi / 2;
    const Vec3 side = std::cos(ang) * e1 + std::sin(ang) * e2;
    const Vec3 skirt = confluence + down * lines + side * (1.05 * r);
    const Vec3 axis = (skirt - confluence).normalized();
    s.canopy(skirt, axis, r, depth, kChuteOrange, kChuteWhite, 16);
    Vec3 f1 = axis.cross(a);
    if (f1.norm() < 1e-6) f1 = axis.cross(Vec3::UnitZ());
    f1.normalize();
    const Vec3 f2 = axis.cross(f1);
    for (int k = 0; k < 8; ++k) {
      const double t = kTwoPi * k / 8;
      l.line(confluence, skirt + r * (std::cos(t) * f1 + std::sin(t) * f2), {0.85, 0.85, 0.8});
    }
  }
}

// ---- the lander out of its shell: lander axes x forward, y right, z down ------------------
// Deck 6 m across, 1.8 m of hull below the centre of mass, feet at the corners of a 5 m square
// 3 m below it (world: contact_shape), hover engines at 3 m radius, 2 m down.
void lander_body(const VesselSnapshot& v, const LanderConfig& c, Shapes& s, VesselMesh& m,
                 bool draw_plumes) {
  s.frustum(Vec3(0, 0, 1.2), Vec3(0, 0, -0.6), 3.0, 3.0, kFoil, 8, true);
  s.frustum(Vec3(0, 0, -0.6), Vec3(0, 0, -1.0), 3.0, 2.8, kWhite, 8, true);
  if (c.habitat) {
    // Two-deck habitat drum with a window band; wheels and passageway when deployed.
    s.cylinder(Vec3(0, 0, -1.0), Vec3(0, 0, -5.6), 3.3, kWhite, 32);
    s.frustum(Vec3(0, 0, -3.4), Vec3(0, 0, -3.9), 3.32, 3.32, kDark, 32, false);
    s.frustum(Vec3(0, 0, -5.6), Vec3(0, 0, -6.4), 3.3, 1.6, kWhite, 32, true);
    if (!c.passage_stowed) s.cylinder(Vec3(3.2, 0, -2.2), Vec3(9.0, 0, -2.2), 1.0, kGrey, 16);
    if (!c.wheels_stowed)
      for (double x : {-2.6, 2.6})
        for (double y : {-3.4, 3.4})
          s.cylinder(Vec3(x, y * 0.92, 2.0), Vec3(x, y, 2.0), 0.9, kDark, 16);
  } else {
    if (c.mav_stowed) {
      // Mars Ascent Vehicle: stage, capsule and nose on the deck.
      s.cylinder(Vec3(1.0, 0, -1.0), Vec3(1.0, 0, -5.0), 1.4, kWhite, 20);
      s.frustum(Vec3(1.0, 0, -5.0), Vec3(1.0, 0, -7.0), 1.4, 0.5, kGrey, 20, true);
    }
    if (c.rover_stowed) {
      s.box(Vec3(-1.6, 0, -2.0), Vec3(1.1, 2.3, 1.0), kWhite);
      s.box(Vec3(-1.6, 0, -2.0), Vec3(1.12, 1.2, 0.3), kDark);
    }
  }
  // Legs: struts from the hull to the feet, folded against it until deployed.
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0}) {
      const Vec3 top(2.0 * x, 2.0 * y, 0.4);
      const Vec3 foot = c.legs_deployed ? Vec3(2.5 * x, 2.5 * y, 2.9) : Vec3(2.6 * x, 2.6 * y, 1.4);
      s.strut(top, foot, 0.12, kGrey);
      s.strut(Vec3(1.2 * x, 1.2 * y, 1.2), foot, 0.08, kGrey);
      s.frustum(foot, foot + Vec3(0, 0, 0.12), 0.4, 0.4, kGrey, 12, true);
    }
  for (const ThrusterSnapshot& t : v.thrusters) {
    if (t.group != ThrusterSnapshot::Group::Hover) continue;
    const Vec3 exhaust = -t.direction_B.normalized();
    s.frustum(t.position_B - exhaust * 0.8, t.position_B, 0.25, 0.55, kDark, 12, false);
    if (draw_plumes && t.level > 0.01) {
      Shapes g(m.glow);
      g.plume(t.position_B, exhaust, 4.0 + 14.0 * t.level, 0.5, 2.2, kFlame, 0.9 * t.level);
      g.plume(t.position_B, exhaust, 2.0 + 5.0 * t.level, 0.35, 0.6, {0.8, 0.85, 1.0}, t.level);
    }
  }
}

// Lander axes inside the composite (world: R_composite_lander): its x along the composite's z,
// its z (down, engines) toward the backplate.
Mat3 lander_in_composite() {
  Mat3 M;
  M.col(0) = Vec3(0, 0, 1);
  M.col(1) = Vec3(0, 1, 0);
  M.col(2) = Vec3(-1, 0, 0);
  return M;
}

void drm1_lander(const VesselSnapshot& v, const RenderPart& part, VesselMesh& m) {
  const LanderConfig c = lander_config(part);
  if (c.aeroshell == 0) {
    Shapes s(m.solid);
    lander_body(v, c, s, m, true);
    return;
  }
  aeroshell_shell(v, m);
  Shapes s(m.solid);
  if (c.backplate_attached) {
    backplate(s);
  } else {
    Shapes inner(m.solid, lander_in_composite(), Vec3(-1.0, 0, 0));
    lander_body(v, c, inner, m, false);
  }
  if (c.aeroshell == 2)
    connector(v, s, m);
  else
    for (const ThrusterSnapshot& t : v.thrusters)  // retro rockets fire through the backplate
      if (t.group == ThrusterSnapshot::Group::Main && t.level > 0.01)
        Shapes(m.glow).plume(t.position_B, -t.direction_B, 3.0 + 10.0 * t.level, 0.3, 1.4, kFlame,
                             t.level);
  entry_glow(v, m, 7.0);
}

double lander_radius(const VesselSnapshot&, const RenderPart& part) {
  return lander_config(part).aeroshell == 0 ? 7.5 : 8.5;
}

// ---- surface and orbital vehicles of the manual that the world does not fly yet -------------

void wheels(Shapes& s, double x_half, double y_half, double z, double r, int per_side) {
  for (int i = 0; i < per_side; ++i) {
    const double x = per_side == 1 ? 0.0 : -x_half + 2.0 * x_half * i / (per_side - 1);
    for (double y : {-y_half, y_half})
      s.cylinder(Vec3(x, y * 0.9, z), Vec3(x, y * 1.1, z), r, kDark, 14);
  }
}

void pressurised_rover(const VesselSnapshot&, VesselMesh& m) {
  Shapes s(m.solid);
  s.box(Vec3(0, 0, -1.6), Vec3(3.0, 1.4, 1.0), kWhite);
  s.box(Vec3(2.3, 0, -2.0), Vec3(0.72, 1.2, 0.4), kDark);    // windows
  s.box(Vec3(-0.5, 0, -2.72), Vec3(1.5, 1.2, 0.1), kPanel);  // roof panels
  wheels(s, 2.2, 1.5, -0.55, 0.55, 3);
}

void telerover(const VesselSnapshot&, VesselMesh& m) {
  Shapes s(m.solid);
  s.box(Vec3(0, 0, -0.6), Vec3(0.7, 0.45, 0.25), kWhite);
  s.cylinder(Vec3(0.4, 0, -0.85), Vec3(0.4, 0, -1.6), 0.05, kGrey, 8);
  s.box(Vec3(0.4, 0, -1.7), Vec3(0.1, 0.2, 0.1), kDark);
  wheels(s, 0.5, 0.5, -0.25, 0.25, 2);
}

void mav(const VesselSnapshot& v, VesselMesh& m) {
  // Standing on the ground (body z down): ascent stage, capsule and ladder.
  Shapes s(m.solid);
  s.cylinder(Vec3(0, 0, 0), Vec3(0, 0, -4.5), 1.4, kWhite, 24);
  s.frustum(Vec3(0, 0, -4.5), Vec3(0, 0, -6.5), 1.4, 0.5, kGrey, 24, true);
  s.strut(Vec3(1.5, 0, 0), Vec3(1.5, 0, -4.0), 0.05, kGrey);
  for (const ThrusterSnapshot& t : v.thrusters)
    if (t.level > 0.01)
      Shapes(m.glow).plume(t.position_B, -t.direction_B, 4.0 + 12.0 * t.level, 0.4, 1.8, kFlame,
                           t.level);
}

void balloon(const VesselSnapshot&, VesselMesh& m, const Rgb& envelope) {
  Shapes s(m.solid), l(m.lines);
  s.ellipsoid(Vec3(0, 0, -18.0), Vec3(10.0, 10.0, 12.0), envelope, 24);
  s.box(Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.4), kWhite);  // gondola
  for (int k = 0; k < 4; ++k) {
    const double a = kPi / 4 + k * kPi / 2;
    l.line(Vec3(0.4 * std::cos(a), 0.4 * std::sin(a), -0.4),
           Vec3(7.0 * std::cos(a), 7.0 * std::sin(a), -9.0), {0.8, 0.8, 0.8});
  }
}

void solar_balloon(const VesselSnapshot& v, VesselMesh& m) {
  balloon(v, m, {0.12, 0.11, 0.10});
}
void gas_balloon(const VesselSnapshot& v, VesselMesh& m) {
  balloon(v, m, {0.85, 0.86, 0.9});
}

void erv(const VesselSnapshot& v, VesselMesh& m) {
  // Earth Return Vehicle: propulsion stage, habitat, and its deployable solar panel.
  Shapes s(m.solid);
  s.cylinder(Vec3(-8.0, 0, 0), Vec3(0.0, 0, 0), 2.5, kFoil, 24);
  s.cylinder(Vec3(0.0, 0, 0), Vec3(7.0, 0, 0), 3.0, kWhite, 24);
  s.frustum(Vec3(7.0, 0, 0), Vec3(8.5, 0, 0), 3.0, 1.0, kGrey, 24, true);
  s.strut(Vec3(-2.0, 2.5, 0), Vec3(-2.0, 5.0, 0), 0.15, kGrey);
  s.box(Vec3(-2.0, 13.0, 0), Vec3(3.0, 8.0, 0.05), kPanel);
  for (const ThrusterSnapshot& t : v.thrusters)
    if (t.level > 0.01)
      Shapes(m.glow).plume(t.position_B, -t.direction_B, 6.0 + 15.0 * t.level, 0.8, 3.0, kFlame,
                           t.level);
}

void jettisoned_connector(const VesselSnapshot& v, VesselMesh& m) {
  Shapes s(m.solid);
  connector(v, s, m);
}

void jettisoned_backplate(const VesselSnapshot&, VesselMesh& m) {
  Shapes s(m.solid);
  backplate(s);
}

void jettisoned_aeroshell(const VesselSnapshot& v, VesselMesh& m) {
  aeroshell_shell(v, m);
  entry_glow(v, m, 7.0);
}

void spent_parachute(const VesselSnapshot&, VesselMesh& m) {
  // A canopy lying collapsed on the ground: a low, wide dome.
  Shapes(m.solid).canopy(Vec3(0, 0, 0.45), Vec3(0, 0, -1), 14.0, 0.8, kChuteOrange, kChuteWhite,
                         16);
}

}  // namespace

void register_builtin_meshes(MeshRegistry& r) {
  // Meshes that read no part states take the snapshot alone.
  const auto plain = [&r](std::string name, void (*build)(const VesselSnapshot&, VesselMesh&),
                          double radius) {
    r.add(
        std::move(name),
        [build](const VesselSnapshot& v, const RenderPart&, VesselMesh& m) { build(v, m); },
        [radius](const VesselSnapshot&, const RenderPart&) { return radius; });
  };
  r.add("DRM1_cargo", drm1_lander, lander_radius);
  r.add("DRM1_habitat", drm1_lander, lander_radius);
  r.add("DRM1_parachutes", chutes, [](const VesselSnapshot&, const RenderPart& p) {
    return chute_reach(p.state("inflation", 1.0));
  });
  plain("DRM1_connector", jettisoned_connector, 8.0);
  plain("DRM1_backplate", jettisoned_backplate, 7.0);
  plain("DRM1_aeroshell", jettisoned_aeroshell, 7.5);
  plain("DRM1_parachute", spent_parachute, 14.0);
  plain("DRM1_rover", pressurised_rover, 3.8);
  plain("DRM1_telerover", telerover, 1.8);
  plain("DRM1_MAV", mav, 6.8);
  plain("DRM1_solar_balloon", solar_balloon, 30.0);
  plain("DRM1_gas_balloon", gas_balloon, 30.0);
  plain("DRM1_ERV", erv, 22.0);
}

void build_base_mesh(const BaseSnapshot&, Mesh& out) {
  // Local frame x north, y east, z down; the landing pad is at the origin, the outpost ~60 m
  // north-east of it so a lander on the pad stands clear of it.
  Shapes s(out);
  const Rgb pad{0.62, 0.55, 0.47};
  s.frustum(Vec3(0, 0, 0.05), Vec3(0, 0, -0.03), 16.0, 16.0, pad, 40, true);
  for (int k = 0; k < 8; ++k) {
    const double a = kTwoPi * k / 8;
    const std::uint32_t first = static_cast<std::uint32_t>(out.vertices.size());
    s.box(Vec3(16.5 * std::cos(a), 16.5 * std::sin(a), -0.15), Vec3(0.3, 0.3, 0.15),
          {1.0, 0.9, 0.6});
    for (auto i = first; i < out.vertices.size(); ++i) out.vertices[i].emissive = 0.8f;
  }
  // Two habitat drums joined by a passageway, an inflatable module beside them.
  for (double y : {45.0, 62.0}) {
    s.cylinder(Vec3(55, y, 0), Vec3(55, y, -5.5), 3.75, kWhite, 32);
    s.frustum(Vec3(55, y, -5.5), Vec3(55, y, -6.5), 3.75, 1.8, kWhite, 32, true);
    s.frustum(Vec3(55, y, -3.0), Vec3(55, y, -3.6), 3.77, 3.77, kDark, 32, false);
    for (double x : {-2.6, 2.6})
      for (double dy : {-2.6, 2.6})
        s.strut(Vec3(55 + x, y + dy, 0), Vec3(55 + x * 0.7, y + dy * 0.7, -1.0), 0.12, kGrey);
  }
  s.cylinder(Vec3(55, 48.5, -2.2), Vec3(55, 58.5, -2.2), 1.0, kGrey, 16);
  s.ellipsoid(Vec3(70, 55, 0), Vec3(7.0, 7.0, 4.5), {0.92, 0.9, 0.84}, 32);
  // Solar array field and a communications mast with its dish.
  Mat3 tilt;
  tilt.col(0) = Vec3(std::cos(0.5), 0, std::sin(0.5));
  tilt.col(1) = Vec3(0, 1, 0);
  tilt.col(2) = tilt.col(0).cross(tilt.col(1));
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 6; ++col) {
      const Vec3 c(30.0 - 6.0 * row, 80.0 + 5.0 * col, -1.2);
      s.box(c, tilt, Vec3(1.6, 2.2, 0.05), kPanel);
      s.strut(c, Vec3(c.x(), c.y(), 0.0), 0.06, kGrey);
    }
  s.strut(Vec3(75, 30, 0), Vec3(75, 30, -14), 0.2, kGrey);
  s.canopy(Vec3(75, 30, -14.5), Vec3(-0.5, 0.3, -0.8), 1.6, 0.5, kWhite, kWhite, 8);
}

}  // namespace drm1::render
