// What the pictures must show (issue 5), checked on the pixels.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/mesh.hpp"
#include "render/png.hpp"
#include "render/renderer.hpp"
#include "render_fixtures.hpp"
#include "world/mars/mars_time.hpp"
#include "world/mars/sites.hpp"

using namespace drm1;
using namespace drm1::render;
using namespace drm1::render::testing;

namespace {

constexpr int kW = 320, kH = 240;

SceneSnapshot without_vessels(SceneSnapshot s) {
  s.vessels.clear();
  return s;
}

// A scene of an empty world at `mjd`, and a free camera at the DRM1 base looking 40 deg up,
// away from the sun's azimuth, at `height` above the pad.
struct SkyShot {
  SceneSnapshot scene;
  CameraRequest camera;
};
SkyShot sky_at(double mjd, double height_m, double elevation_deg) {
  World w(mjd);
  SkyShot shot{capture_scene(w), {}};
  const mars::Site* site = mars::find_site("Isidis Highlands DRM1 base");
  const double lon = site->lon_deg * kDegToRad, lat = site->lat_deg * kDegToRad;
  const Mat3 H = mars::R_PH(lon, lat);
  const Vec3 eye_P = mars::fixed_from_geo({lon, lat, site->elevation_m + height_m});
  Vec3 away = -(shot.scene.sun_P - shot.scene.sun_P.dot(H.col(2)) * H.col(2));
  away = away.norm() > 1e-6 ? Vec3(away.normalized()) : Vec3(H.col(0));
  const double e = elevation_deg * kDegToRad;
  const Vec3 dir = std::cos(e) * away + std::sin(e) * H.col(2);
  shot.camera.mode = CameraRequest::Mode::Free;
  shot.camera.position_N = shot.scene.R_NP * eye_P;
  shot.camera.look_at_N = shot.scene.R_NP * (eye_P + dir * 1000.0);
  shot.camera.fov_deg = 30.0;
  return shot;
}

// Noon and midnight at the base, the sol after the tutorial's epoch.
double local_time_mjd(double hour) {
  const mars::Site* site = mars::find_site("Isidis Highlands DRM1 base");
  double best = 54613.125, best_err = 1e9;
  for (double m = 54613.125; m < 54614.2; m += 0.0005) {
    const double err = std::abs(mars::local_true_solar_time_h(m, site->lon_deg) - hour);
    if (err < best_err) best_err = err, best = m;
  }
  return best;
}

}  // namespace

TEST(Pictures, ChaseViewShowsTheVesselNearTheCentre) {
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 60.0; });
  const SceneSnapshot scene = capture_scene(*w);
  Renderer r;
  CameraRequest chase;
  chase.vessel = kLander;
  const CameraRequest same_view = free_camera_like(scene, chase);
  const Image with = r.render(scene, chase, kW, kH, false);
  const Image without = r.render(without_vessels(scene), same_view, kW, kH, false);
  // The centre tenth of the picture is the shell; a border strip is not.
  const int cx0 = kW * 9 / 20, cx1 = kW * 11 / 20, cy0 = kH * 9 / 20, cy1 = kH * 11 / 20;
  const int centre = differing(with, without, cx0, cy0, cx1, cy1);
  EXPECT_GT(centre, (cx1 - cx0) * (cy1 - cy0) * 9 / 10);
  const int border = differing(with, without, 0, 0, kW, kH / 10) + differing(with, without, 0, kH * 9 / 10, kW, kH);
  EXPECT_LT(border, kW * kH / 50);
}

TEST(Pictures, ChaseViewOfTheLandedLanderAtTheBase) {
  auto w = tutorial_until([](const World&) { return false; });
  ASSERT_TRUE(has_event(*w, "touchdown"));
  const SceneSnapshot scene = capture_scene(*w);
  Renderer r;
  CameraRequest chase;
  chase.vessel = kLander;
  const Image with = r.render(scene, chase, kW, kH, false);
  SceneSnapshot empty = scene;
  std::erase_if(empty.vessels, [](const VesselSnapshot& v) { return v.name == kLander; });
  const Image without = r.render(empty, free_camera_like(scene, chase), kW, kH, false);
  const int n = differing(with, without, kW * 2 / 5, kH * 2 / 5, kW * 3 / 5, kH * 3 / 5);
  EXPECT_GT(n, (kW / 5) * (kH / 5) / 2);
}

TEST(Pictures, SurfaceSkyByDayDiffersFromNightAndFromOrbit) {
  Renderer r;
  const double noon = local_time_mjd(12.0), midnight = local_time_mjd(0.0);
  const SkyShot day = sky_at(noon, 2.0, 40.0), night = sky_at(midnight, 2.0, 40.0);
  const SkyShot orbit = sky_at(noon, 400e3, 40.0);
  const auto sky = [&](const SkyShot& s) {
    const Image img = r.render(s.scene, s.camera, kW, kH, false);
    return mean_colour(img, kW / 4, 0, kW * 3 / 4, kH / 4);  // the top of a view 40 deg up
  };
  const Rgbf d = sky(day), n = sky(night), o = sky(orbit);
  // Butterscotch by day: bright, red over green over blue.
  EXPECT_GT(d.r, 110.0);
  EXPECT_GT(d.r, d.g + 15.0);
  EXPECT_GT(d.g, d.b + 15.0);
  EXPECT_LT(n.luma(), 0.15 * d.luma());
  EXPECT_LT(o.luma(), 0.15 * d.luma());
}

TEST(Pictures, DeployedParachutesAppearAboveTheLander) {
  // Open, and descending steeply enough that the canopies stand above the lander, not behind.
  auto w = tutorial_until([](const World& world) {
    const Telemetry& t = world.vessel_named(kLander)->telemetry();
    return has_event(world, "parachutes_deploy") && t.v_vertical_mps < -1.5 * t.v_horizontal_mps;
  });
  const SceneSnapshot scene = capture_scene(*w);
  const VesselSnapshot* lander = scene.find(kLander);
  ASSERT_NE(lander, nullptr);
  ASSERT_TRUE(lander->under_chutes());
  EXPECT_DOUBLE_EQ(lander->part("DRM1_parachutes")->state("inflation"), 1.0);
  SceneSnapshot packed = scene;
  for (auto& v : packed.vessels)
    if (v.name == kLander)
      std::erase_if(v.parts, [](const RenderPart& p) { return p.mesh == "DRM1_parachutes"; });
  Renderer r;
  // The chase camera, and a level free camera 250 m to the north of the lander.
  CameraRequest chase;
  chase.vessel = kLander;
  CameraRequest level;
  level.mode = CameraRequest::Mode::Free;
  const Mat3 H = mars::R_PH(lander->geo.lon_rad, lander->geo.lat_rad);
  level.position_N = scene.R_NP * (lander->r_P + 250.0 * H.col(0));
  level.look_at_N = lander->r_N;
  level.fov_deg = 50.0;
  for (const CameraRequest& cam : {free_camera_like(scene, chase), level}) {
    SCOPED_TRACE(cam.position_N.transpose());
    const CameraRequest& same = cam;
    const Image out = r.render(scene, same, kW, kH, false);
    const Image in = r.render(packed, same, kW, kH, false);
    // The lander is at the centre; its canopies change the picture above it, hardly below.
    const int above = differing(out, in, 0, 0, kW, kH / 2 - 4);
    const int below = differing(out, in, 0, kH / 2 + 8, kW, kH);
    EXPECT_GT(above, kW * kH / 40);
    EXPECT_GT(above, 4 * below);
  }
}

TEST(Pictures, EntryGlowAtPeakHeating) {
  auto w = tutorial_until([](const World& world) {
    const Vessel* v = world.vessel_named(kLander);
    return stagnation_heat_flux_wm2(v->telemetry().dynamic_pressure_pa, v->telemetry().airspeed_mps) > 9e4;
  });
  const SceneSnapshot scene = capture_scene(*w);
  const VesselSnapshot* v = scene.find(kLander);
  ASSERT_GT(v->glow, 0.9);
  SceneSnapshot cold = scene;
  for (auto& c : cold.vessels) c.glow = 0.0;
  Renderer r;
  CameraRequest chase;
  chase.vessel = kLander;
  const Rgbf hot = mean_colour(r.render(scene, chase, kW, kH, false), kW / 3, kH / 3, kW * 2 / 3, kH * 2 / 3);
  const Rgbf plain = mean_colour(r.render(cold, chase, kW, kH, false), kW / 3, kH / 3, kW * 2 / 3, kH * 2 / 3);
  EXPECT_GT(hot.r, plain.r + 15.0);
}

TEST(Pictures, SameSnapshotTwiceGivesTheSameImage) {
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 30.0; });
  const SceneSnapshot scene = capture_scene(*w, CaptureOptions{.hud_for = kLander});
  CameraRequest chase;
  chase.vessel = kLander;
  Renderer a;
  const Image first = a.render(scene, chase, kW, kH, true);
  const Image second = a.render(scene, chase, kW, kH, true);
  EXPECT_EQ(first.rgba, second.rgba);
  Renderer b;  // a fresh context and empty caches draw it the same
  EXPECT_EQ(b.render(scene, chase, kW, kH, true).rgba, first.rgba);
  EXPECT_EQ(encode_png(first), encode_png(second));
}

TEST(Pictures, EveryCameraModeDraws) {
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 30.0; });
  const SceneSnapshot scene = capture_scene(*w);
  Renderer r;
  for (const char* name : {"chase", "target", "ground", "orbit"}) {
    SCOPED_TRACE(name);
    CameraRequest cam;
    cam.mode = *parse_camera_mode(name);
    cam.vessel = kLander;
    const Image img = r.render(scene, cam, 160, 90, true);
    EXPECT_EQ(img.rgba.size(), 160u * 90u * 4u);
    // Not a blank picture.
    const Rgbf a = mean_colour(img, 0, 0, 160, 45), b = mean_colour(img, 0, 45, 160, 90);
    EXPECT_GT(std::abs(a.luma() - b.luma()) + a.luma(), 3.0);
  }
}

TEST(Pictures, RefusalsSayWhatWasWrong) {
  World w(54613.125);
  const SceneSnapshot scene = capture_scene(w);
  Renderer r;
  CameraRequest cam;
  cam.vessel = "nobody";
  try {
    r.render(scene, cam, 64, 64, false);
    FAIL() << "an unknown vessel must be refused";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown vessel 'nobody'"), std::string::npos) << e.what();
  }
  CameraRequest free;
  free.mode = CameraRequest::Mode::Free;
  free.position_N = Vec3(4e6, 0, 0);
  free.look_at_N = Vec3::Zero();
  EXPECT_THROW(r.render(scene, free, 1921, 1080, false), RenderError);
  EXPECT_THROW(r.render(scene, free, 0, 10, false), RenderError);
  EXPECT_NO_THROW(r.render(scene, free, 1920, 1080, false));
  free.look_at_N = free.position_N;
  EXPECT_THROW(r.render(scene, free, 64, 64, false), RenderError);
  EXPECT_FALSE(parse_camera_mode("side"));
  EXPECT_EQ(parse_camera_mode("orbit"), CameraRequest::Mode::Orbit);
  EXPECT_EQ(r.profile(), "core");  // Mesa 22's llvmpipe offers one
}

TEST(Pictures, AMeshAddedLaterIsDrawnByName) {
  int built = 0;
  MeshRegistry::instance().add(
      "TEST_cube",
      [&built](const VesselSnapshot&, const RenderPart&, VesselMesh& m) {
        ++built;
        Shapes(m.solid).box(Vec3::Zero(), Vec3(5, 5, 5), {0.1, 0.9, 0.1});
      },
      [](const VesselSnapshot&, const RenderPart&) { return 9.0; });
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 10.0; });
  SceneSnapshot scene = capture_scene(*w);
  scene.vessels[0].parts = {RenderPart::named("TEST_cube")};
  Renderer r;
  CameraRequest chase;
  chase.vessel = kLander;
  const Image img = r.render(scene, chase, kW, kH, false);
  EXPECT_GE(built, 1);
  const Rgbf c = mean_colour(img, kW / 2 - 5, kH / 2 - 5, kW / 2 + 5, kH / 2 + 5);
  EXPECT_GT(c.g, c.r + 20.0);  // the green cube, not a shell
}

TEST(Pictures, PngRoundTrip) {
  Image img;
  img.width = 37;
  img.height = 11;
  img.rgba.resize(37 * 11 * 4);
  for (std::size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = static_cast<std::uint8_t>(i % 4 == 3 ? 255 : i * 7);
  const Image back = decode_png(encode_png(img));
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.rgba, img.rgba);
}
