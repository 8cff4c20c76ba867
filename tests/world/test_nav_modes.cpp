// Each of Orbiter's navigation modes, flown closed loop through a lander's RCS, settles.
#include <gtest/gtest.h>

#include "world/gnc/nav_modes.hpp"
#include "world/mars/constants.hpp"
#include "world/scenario/scenario_world.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> orbiting_lander() {
  return scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n"
      "c:DRM1_cargo\n  STATUS Orbiting Mars\n  ELEMENTS 3590000 0.002 18.5 40 60 100 54613.125\n"
      "  AROT 37 -121 64\n  VROT 0.4 -0.3 0.2\nEND\nEND_SHIPS\n",
      "nav.scn");
}

NavInput input_of(const Vessel& v) {
  NavInput in;
  in.q_NB = v.state().q_NB;
  in.w_B = v.state().w_B;
  in.r_N = v.state().r_N;
  in.v_N = v.state().v_N;
  in.v_surface_N = v.state().v_N - Vec3(0, 0, mars::kSiderealRateRadS).cross(v.state().r_N);
  return in;
}

}  // namespace

class NavModeSettles : public ::testing::TestWithParam<NavMode> {};

TEST_P(NavModeSettles, WithinTenMinutesAndHolds) {
  auto w = orbiting_lander();
  Vessel& v = *w->find_vessel("c");
  const NavMode mode = GetParam();
  ASSERT_GT(nav_error(mode, input_of(v)).rate_rad_s, 1e-3);
  v.set_nav_mode(mode);
  const double prop0 = v.propellant_kg();
  double settled_at = -1;
  for (int i = 0; i < 600 && settled_at < 0; ++i) {
    w->advance(1.0);
    if (nav_settled(mode, input_of(v))) settled_at = w->mission_time_s();
  }
  ASSERT_GT(settled_at, 0) << "not settled: error " << nav_error(mode, input_of(v)).angle_rad * kRadToDeg
                           << " deg, rate " << nav_error(mode, input_of(v)).rate_rad_s * kRadToDeg << " deg/s";
  // It holds while the orbit turns the target attitude under it.
  w->advance(300.0);
  const NavError e = nav_error(mode, input_of(v));
  EXPECT_LT(e.angle_rad * kRadToDeg, 1.0);
  EXPECT_LT(e.rate_rad_s * kRadToDeg, 0.2);
  // The RCS paid for it, but not a fortune.
  EXPECT_LT(v.propellant_kg(), prop0);
  EXPECT_GT(v.propellant_kg(), prop0 - 400.0);
}

INSTANTIATE_TEST_SUITE_P(AllModes, NavModeSettles,
                         ::testing::Values(NavMode::KillRotation, NavMode::Prograde,
                                           NavMode::Retrograde, NavMode::NormalPlus,
                                           NavMode::NormalMinus, NavMode::RadialPlus,
                                           NavMode::RadialMinus, NavMode::HoldLevel),
                         [](const auto& param_info) {
                           std::string n(to_string(param_info.param));
                           for (auto& c : n)
                             if (c == '+') c = 'P'; else if (c == '-') c = 'M';
                           return n;
                         });

TEST(NavModes, TargetsPointWhereTheirNamesSay) {
  NavInput in;
  in.r_N = Vec3(3.6e6, 0, 0);
  in.v_N = Vec3(0, 3400, 100);
  in.v_surface_N = in.v_N;
  const auto pro = *nav_target_attitude(NavMode::Prograde, in);
  EXPECT_NEAR((pro * Vec3::UnitX()).dot(in.v_N.normalized()), 1.0, 1e-12);
  const auto retro = *nav_target_attitude(NavMode::Retrograde, in);
  EXPECT_NEAR((retro * Vec3::UnitX()).dot(in.v_N.normalized()), -1.0, 1e-12);
  const auto nplus = *nav_target_attitude(NavMode::NormalPlus, in);
  EXPECT_NEAR((nplus * Vec3::UnitX()).dot(in.r_N.cross(in.v_N).normalized()), 1.0, 1e-12);
  const auto rplus = *nav_target_attitude(NavMode::RadialPlus, in);
  EXPECT_NEAR((rplus * Vec3::UnitX()).dot(Vec3::UnitX()), 1.0, 1e-12);
  const auto level = *nav_target_attitude(NavMode::HoldLevel, in);
  EXPECT_NEAR((level * Vec3::UnitZ()).dot(-Vec3::UnitX()), 1.0, 1e-12);  // belly down
  EXPECT_NEAR((level * Vec3::UnitX()).dot(Vec3::UnitX()), 0.0, 1e-12);   // nose on the horizon
  EXPECT_FALSE(nav_target_attitude(NavMode::KillRotation, in));
  EXPECT_EQ(nav_mode_from_string("normal+"), NavMode::NormalPlus);
  EXPECT_FALSE(nav_mode_from_string("sideways"));
}

TEST(NavModes, DefaultKeysToggleModes) {
  auto w = orbiting_lander();
  ASSERT_TRUE(w->press_key("c", {"["}).accepted);
  EXPECT_EQ(w->find_vessel("c")->nav_mode(), NavMode::Prograde);
  ASSERT_TRUE(w->press_key("c", {"["}).accepted);
  EXPECT_EQ(w->find_vessel("c")->nav_mode(), NavMode::None);
  ASSERT_TRUE(w->press_key("c", {"num5"}).accepted);
  EXPECT_EQ(w->find_vessel("c")->nav_mode(), NavMode::KillRotation);
  ASSERT_TRUE(w->press_key("c", {"l"}).accepted);
  EXPECT_EQ(w->find_vessel("c")->nav_mode(), NavMode::HoldLevel);
}
