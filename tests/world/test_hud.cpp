// The lander's HUD pages during the tutorial: every field the manual lists, sensible values,
// and the manual's bracketed text.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/world/shipped_scenario.hpp"
#include "world/gnc/edl_autopilot.hpp"
#include "world/gnc/hud.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_lander.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> tutorial() {
  return fixtures::shipped_scenario("deorbit-autopilot.scn");
}

double value(const HudPanel& p, const std::string& key) {
  const HudField* f = p.find(key);
  EXPECT_NE(f, nullptr) << key;
  return f ? f->value : 0.0;
}

}  // namespace

TEST(Hud, DeorbitPageAfterQ) {
  auto w = tutorial();
  auto& l = static_cast<Drm1Lander&>(*w->find_vessel("cargo_lander1"));
  ASSERT_TRUE(w->press_key("cargo_lander1", {"q"}).accepted);
  w->advance(60.0);
  const auto panels = lander_hud(l, *w);
  ASSERT_EQ(panels.size(), 1u);
  const HudPanel& p = panels[0];
  EXPECT_EQ(p.page, "deorbit");
  EXPECT_GT(value(p, "burn_at_km"), 1000.0);
  // ~3.26 km/s along the track on the reference sphere; the program last ran at the start of
  // the latest coast chunk (up to 10 s ago).
  EXPECT_GT(value(p, "so_far_km"), 45.0 * 3.26);
  EXPECT_LT(value(p, "so_far_km"), 61.0 * 3.26);
  EXPECT_NEAR(value(p, "to_go_km"), value(p, "burn_at_km") - value(p, "so_far_km"), 1.0);
  EXPECT_NEAR(value(p, "aoa_deg"), 40.0, 1e-9);
  EXPECT_NEAR(value(p, "lift_to_drag"), 0.28, 0.03);
  EXPECT_GT(value(p, "glide_km"), 1000.0);
  EXPECT_NEAR(value(p, "entry_velocity_mps"), 3480.0, 60.0);
  EXPECT_LT(value(p, "entry_angle_deg"), -1.0);
  const std::string text = format_hud(p);
  EXPECT_NE(text.find("Deorbit program"), std::string::npos);
  EXPECT_NE(text.find("burn@"), std::string::npos);
  EXPECT_NE(text.find("ent ang"), std::string::npos);
  EXPECT_NE(text.find(">Press U to activate autopilot"), std::string::npos) << text;
}

TEST(Hud, ApproachAndDescentPagesInFlight) {
  auto w = tutorial();
  auto& l = static_cast<Drm1Lander&>(*w->find_vessel("cargo_lander1"));
  ASSERT_TRUE(w->press_key("cargo_lander1", {"q"}).accepted);
  ASSERT_TRUE(w->press_key("cargo_lander1", {"u"}).accepted);
  while (l.telemetry().geo.alt_m > 30e3 && w->mission_time_s() < 9000) w->advance(1.0);
  ASSERT_TRUE(w->press_key("cargo_lander1", {"e"}).accepted);
  HudPanel p = lander_hud(l, *w)[0];
  EXPECT_EQ(p.page, "entry");
  for (const char* k :
       {"glide_km", "time_to_chute_s", "chute_lon_deg", "chute_lat_deg", "chute_offset_m",
        "target_lon_deg", "target_lat_deg", "crossrange_m", "downrange_m", "chute_agl_m", "max_g",
        "time_to_max_g_s", "aoa_deg", "com_offset_m", "lift_to_drag", "lon_deg", "lat_deg",
        "v_east_mps", "v_north_mps"})
    EXPECT_NE(p.find(k), nullptr) << k;
  EXPECT_EQ(p.find("target_name")->text, "Isidis Highlands DRM1 base");
  EXPECT_NEAR(value(p, "target_lon_deg"), 85.891, 1e-9);
  EXPECT_GT(value(p, "time_to_chute_s"), 10.0);
  EXPECT_LT(std::abs(value(p, "crossrange_m")), 20000.0);
  EXPECT_NE(format_hud(p).find("[Isidis Highlands DRM1 base]"), std::string::npos);
  EXPECT_NE(format_hud(p).find(">Landing autopilot on"), std::string::npos);

  while (!l.autopilot().descent_command() && w->mission_time_s() < 9000) w->advance(1.0);
  w->advance(10.0);
  p = lander_hud(l, *w)[0];
  EXPECT_EQ(p.page, "descent");
  for (const char* k : {"range_m", "target_heading_deg", "ship_heading_deg", "v_descent_mps",
                        "set_descent_rate_mps", "ignition_alt_m", "dist_east_m", "dist_north_m",
                        "v_east_mps", "v_north_mps"})
    EXPECT_NE(p.find(k), nullptr) << k;
  EXPECT_LT(value(p, "range_m"), 2000.0);
  EXPECT_GT(value(p, "v_descent_mps"), 5.0);
  EXPECT_GT(value(p, "ignition_alt_m"), 1000.0);
  EXPECT_NE(format_hud(p).find("eng ign@"), std::string::npos);
}
