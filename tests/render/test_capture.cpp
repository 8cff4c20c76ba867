// capture_scene: the lander's visible configuration through the tutorial, and the HUD text
// only when asked.
#include <gtest/gtest.h>

#include "render_fixtures.hpp"

using namespace drm1;
using namespace drm1::render;
using namespace drm1::render::testing;

TEST(CaptureScene, LanderConfigurationThroughTheTutorial) {
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 1.0; });
  SceneSnapshot s = capture_scene(*w);
  const VesselSnapshot* v = s.find(kLander);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->class_name, "DRM1_cargo");
  EXPECT_EQ(v->status, VesselStatus::Orbiting);
  const RenderPart* body = v->part("DRM1_cargo");
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->state("aeroshell"), 1.0);
  EXPECT_EQ(body->state("backplate"), 1.0);
  EXPECT_FALSE(v->under_chutes());
  ASSERT_TRUE(v->target);
  EXPECT_EQ(v->target->name, "Isidis Highlands DRM1 base");
  EXPECT_TRUE(v->hud_text.empty());
  EXPECT_NEAR((s.R_NP * v->r_P - v->r_N).norm(), 0.0, 1e-3);
  EXPECT_NEAR(s.sun_P.norm(), 1.0, 1e-12);
  EXPECT_EQ(s.bases.size(), 3u);

  s = capture_scene(*w, CaptureOptions{.hud_for = kLander});
  EXPECT_NE(s.find(kLander)->hud_text.find("Deorbit program"), std::string::npos);

  // On through the entry (one flight: the steps below stop at successive events).
  while (!has_event(*w, "backplate_jettison")) w->advance(1.0);
  s = capture_scene(*w);
  v = s.find(kLander);
  body = v->part("DRM1_cargo");
  EXPECT_EQ(body->state("flipped"), 1.0);
  EXPECT_DOUBLE_EQ(body->state("flip_fraction"), 1.0);
  EXPECT_TRUE(v->under_chutes());
  EXPECT_EQ(body->state("backplate"), 0.0);
  EXPECT_NE(s.find("cargo_lander1_backplate"), nullptr);

  while (!has_event(*w, "engines_ignite")) w->advance(1.0);
  s = capture_scene(*w);
  v = s.find(kLander);
  body = v->part("DRM1_cargo");
  EXPECT_EQ(body->state("aeroshell"), 0.0);
  EXPECT_EQ(body->state("legs"), 1.0);
  EXPECT_FALSE(v->under_chutes());  // they went with the aeroshell
  const VesselSnapshot* shell = s.find("cargo_lander1_aeroshell");
  ASSERT_NE(shell, nullptr);
  EXPECT_NE(shell->part("DRM1_aeroshell"), nullptr);
  EXPECT_TRUE(shell->under_chutes());
}

TEST(CaptureScene, EntryHeatingMakesTheGlow) {
  EXPECT_EQ(entry_glow(0.0), 0.0);
  EXPECT_EQ(entry_glow(stagnation_heat_flux_wm2(10.0, 100.0)), 0.0);
  // Near the tutorial's peak: q ~ 10 kPa at 3.5 km/s.
  EXPECT_GT(entry_glow(stagnation_heat_flux_wm2(1e4, 3500.0)), 0.9);
}
