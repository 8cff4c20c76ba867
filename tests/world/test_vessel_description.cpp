// What the landers tell server, renderer and scenario loader through the Vessel interface
// (world/vessels/description.hpp), and what a class that says nothing gets by default.
#include <gtest/gtest.h>

#include <algorithm>

#include "world/gnc/hud.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/dispersible.hpp"
#include "world/vessels/jettisoned_part.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> world_with(const std::string& ships) {
  return scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n" + ships +
          "END_SHIPS\n",
      "test.scn");
}

const ExtraValue* extra(const std::vector<ReportExtra>& extras, std::string_view name) {
  const auto it = std::find_if(extras.begin(), extras.end(),
                               [&](const ReportExtra& e) { return e.name == name; });
  return it == extras.end() ? nullptr : &it->value;
}

}  // namespace

TEST(VesselDescription, TheCargoLanderDescribesItself) {
  auto w = world_with(
      "c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.9 2.6\n  TARGET Isidis Highlands DRM1 "
      "base\nEND\n");
  Vessel& v = *w->find_vessel("c");
  // The TARGET naming a base was resolved once the scenario was in.
  const LandingReport landing = v.landing_report(*w);
  ASSERT_TRUE(landing.target);
  EXPECT_EQ(landing.target->name, "Isidis Highlands DRM1 base");
  EXPECT_TRUE(landing.target->lon_rad && landing.target->lat_rad);
  EXPECT_FALSE(landing.touchdown);
  const auto extras = v.report_extras();
  ASSERT_NE(extra(extras, "aeroshell"), nullptr);
  EXPECT_EQ(std::get<std::string>(*extra(extras, "aeroshell")), "attached");
  EXPECT_EQ(std::get<bool>(*extra(extras, "rover_stowed")), true);
  EXPECT_EQ(extra(extras, "wheels_stowed"), nullptr);  // the habitat's
  EXPECT_FALSE(v.hud_panels(*w).empty());
  ASSERT_NE(v.dispersible(), nullptr);
  EXPECT_EQ(v.dispersible()->dispersion().mass_scale, 1.0);
  const auto parts = v.render_parts(*w);
  ASSERT_EQ(parts.size(), 1u);  // no canopies yet
  EXPECT_EQ(parts[0].mesh, "DRM1_cargo");
  EXPECT_EQ(parts[0].state("aeroshell"), 1.0);
}

TEST(VesselDescription, AClassThatSaysNothingGetsTheDefaults) {
  World w(54613.125);
  JettisonedPart part("p", JettisonedPart::Kind::Backplate);
  EXPECT_TRUE(part.hud_panels(w).empty());
  EXPECT_TRUE(part.report_extras().empty());
  EXPECT_FALSE(part.landing_report(w).target);
  EXPECT_EQ(part.dispersible(), nullptr);
  EXPECT_FALSE(part.resolve_references(w));
  const auto parts = part.render_parts(w);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].shape, RenderPart::Shape::Mesh);
  EXPECT_EQ(parts[0].mesh, "DRM1_backplate");
}
