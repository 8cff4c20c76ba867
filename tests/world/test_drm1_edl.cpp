// The lander's EDL hardware through its keys: trim by centre of mass, bank, back-flip,
// parachutes, the jettison sequence, parts that fly on as vessels of their own.
#include <gtest/gtest.h>

#include <cmath>

#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_edl_figures.hpp"
#include "world/vessels/drm1_lander.hpp"
#include "world/vessels/registry.hpp"
#include "tests/world/flight_fixtures.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> entry_world(double agl, double speed, double fpa_deg = -3.0) {
  return fixtures::lander_in_flight(agl, speed, fpa_deg);
}
using fixtures::lander;

}  // namespace

TEST(Drm1Edl, TrimAngleFollowsTheCentreOfMass) {
  auto w = entry_world(30e3, 3000.0);
  Drm1Lander& l = lander(*w);
  w->advance(40.0);
  EXPECT_NEAR(l.angle_of_attack_rad() * kRadToDeg, 40.0, 2.0);
  // w selects the CoM for the arrow keys; up shifts it +0.1 m: 3 deg more trim.
  ASSERT_TRUE(w->press_key("lander", {"w"}).accepted);
  ASSERT_EQ(l.arrow_function(), ArrowFunction::CentreOfMass);
  ASSERT_TRUE(w->press_key("lander", {"up"}).accepted);
  EXPECT_NEAR(l.com_offset_m(), -0.1, 1e-12);
  w->advance(30.0);
  EXPECT_NEAR(l.angle_of_attack_rad() * kRadToDeg, 43.0, 2.0);
}

TEST(Drm1Edl, BankCommandIsHeldByTheRcs) {
  auto w = entry_world(30e3, 3000.0);
  Drm1Lander& l = lander(*w);
  w->advance(20.0);
  l.set_bank_command(30.0 * kDegToRad);
  w->advance(30.0);
  EXPECT_NEAR(l.bank_angle_rad() * kRadToDeg, 30.0, 3.0);
  EXPECT_NEAR(l.angle_of_attack_rad() * kRadToDeg, 40.0, 3.0);
}

TEST(Drm1Edl, BackflipTakesAboutTwentyFiveSecondsAndKillsTheLift) {
  auto w = entry_world(12.5e3, 1100.0, -8.0);
  Drm1Lander& l = lander(*w);
  ASSERT_TRUE(w->press_key("lander", {"o"}).accepted);
  EXPECT_TRUE(l.flipping());
  EXPECT_FALSE(w->press_key("lander", {"o"}).accepted);  // only once
  w->advance(24.0);
  EXPECT_FALSE(l.flipped());
  w->advance(2.0);
  EXPECT_TRUE(l.flipped());
  w->advance(5.0);
  EXPECT_GT(std::abs(l.angle_of_attack_rad()) * kRadToDeg, 150.0);
}

TEST(Drm1Edl, ParachutesInflateOverFourSecondsWithAHardPull) {
  EXPECT_DOUBLE_EQ(edl::chute_drag_area_m2(0.0), 0.0);
  EXPECT_DOUBLE_EQ(edl::chute_drag_area_m2(4.0), 4 * 0.45 * kPi * 625.0);
  EXPECT_LT(edl::chute_drag_area_m2(2.0), 0.5 * edl::kChuteDragAreaM2);
  auto w = entry_world(10e3, 900.0, -12.0);
  Drm1Lander& l = lander(*w);
  ASSERT_TRUE(w->press_key("lander", {"o"}).accepted);
  w->advance(3.0);
  ASSERT_TRUE(w->press_key("lander", {"k"}).accepted);
  EXPECT_FALSE(w->press_key("lander", {"k"}).accepted);
  w->advance(20.0);
  EXPECT_GT(l.telemetry().peak_g, 8.0);
  EXPECT_LT(l.telemetry().peak_g, 30.0);
  EXPECT_LT(l.telemetry().v_surface_H.norm(), 250.0);
}

TEST(Drm1Edl, JettisonSequenceSpawnsPartsAndTheLanderKeepsItsName) {
  auto w = entry_world(10e3, 900.0, -12.0);
  Drm1Lander& l = lander(*w);
  // j before the chutes: the backplate must stay.
  EXPECT_FALSE(w->press_key("lander", {"j"}).accepted);
  ASSERT_TRUE(w->press_key("lander", {"o"}).accepted);
  ASSERT_TRUE(w->press_key("lander", {"k"}).accepted);
  w->advance(30.0);
  ASSERT_TRUE(w->press_key("lander", {"j"}).accepted);  // backplate
  ASSERT_NE(w->find_vessel("lander_backplate"), nullptr);
  EXPECT_EQ(w->find_vessel("lander_backplate")->class_name(), "DRM1_backplate");
  ASSERT_TRUE(w->press_key("lander", {"j"}).accepted);  // release
  ASSERT_NE(w->find_vessel("lander_aeroshell"), nullptr);
  EXPECT_EQ(l.aeroshell(), AeroshellState::Released);
  EXPECT_EQ(l.name(), "lander");
  EXPECT_NEAR(l.mass_kg(), 72890.0, 1e-6);  // lander 1 with full propellant and no cargo
  // Released: engines toward the ground, hover thrust points up.
  const Vec3 thrust_dir_N = l.state().q_NB * -Vec3::UnitZ();
  EXPECT_GT(thrust_dir_N.dot(l.state().r_N.normalized()), 0.5);
  ASSERT_TRUE(w->press_key("lander", {"j"}).accepted);  // legs
  EXPECT_TRUE(l.legs_deployed());
  EXPECT_FALSE(w->press_key("lander", {"j"}).accepted);
  // The parts fly on and come down: the shell under its chutes leaves them on the ground.
  for (int i = 0; i < 900 && !(w->find_vessel("lander_aeroshell")->landed() &&
                               w->find_vessel("lander_backplate")->landed());
       ++i)
    w->advance(1.0);
  EXPECT_EQ(w->find_vessel("lander_aeroshell")->status(), FlightStatus::Landed);
  EXPECT_EQ(w->find_vessel("lander_backplate")->status(), FlightStatus::Landed);
  w->advance(1.0);
  for (int i = 1; i <= 4; ++i)
    EXPECT_NE(w->find_vessel("lander_chute" + std::to_string(i)), nullptr) << i;
}

TEST(Drm1Edl, ConnectorGoesFirstWhenFitted) {
  auto w = entry_world(150e3, 3400.0, 0.0);
  Drm1Lander& l = lander(*w);
  l.set_aeroshell(AeroshellState::WithConnector);
  const double m0 = l.mass_kg();
  ASSERT_TRUE(w->press_key("lander", {"j"}).accepted);
  EXPECT_NEAR(m0 - l.mass_kg(), 300.0, 1e-9);
  ASSERT_NE(w->find_vessel("lander_connector"), nullptr);
  EXPECT_EQ(l.aeroshell(), AeroshellState::Attached);
}
