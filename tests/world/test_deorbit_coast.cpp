// The coast from the end of the deorbit burn to the entry interface (issue 17): the autopilot
// leaves no jet firing, the lander reaches the entry interface steady and heat shield forward,
// and the world coasts it as any coasting vessel, in exact chunks of up to 10 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tests/world/shipped_scenario.hpp"
#include "world/gnc/nav_modes.hpp"
#include "world/mars/constants.hpp"
#include "world/math.hpp"
#include "world/world.hpp"

namespace drm1 {
namespace {

std::unique_ptr<World> tutorial() {
  auto w = fixtures::shipped_scenario("deorbit-autopilot.scn");
  w->press_key("cargo_lander1", {"q"});
  w->press_key("cargo_lander1", {"u"});
  return w;
}

const WorldEvent* find_event(const World& w, const std::string& name) {
  for (const auto& e : w.events())
    if (e.vessel == "cargo_lander1" && e.event == name) return &e;
  return nullptr;
}

void fly_to_burn_end(World& w) {
  while (!find_event(w, "deorbit_burn_end") && w.mission_time_s() < 6000.0) w.advance(10.0);
}

double prograde_error_rad(const Vessel& v) {
  const Vec3 nose = v.state().q_NB * Vec3::UnitX();
  return std::acos(std::clamp(nose.dot(v.state().v_N.normalized()), -1.0, 1.0));
}

TEST(DeorbitCoast, NoJetFiresThroughTheCoastAndTheEntryStartsSteady) {
  auto w = tutorial();
  const Vessel& v = *w->find_vessel("cargo_lander1");
  fly_to_burn_end(*w);
  const WorldEvent* end = find_event(*w, "deorbit_burn_end");
  ASSERT_TRUE(end);
  const double end_t_s = end->t_s;  // the event list grows (and moves) as the flight goes on
  // Step by step to the entry interface: how long a jet fires, and the fastest spin.
  double firing_s = 0.0, last_firing_s = end_t_s, max_rate = 0.0;
  const Vec3 at_end = v.controls().rcs_rotation;
  std::printf("RCS rotation command at the burn's end: (%.4f, %.4f, %.4f), attitude mode %s\n",
              at_end.x(), at_end.y(), at_end.z(), std::string(to_string(v.nav_mode())).c_str());
  while (!find_event(*w, "entry_interface") && w->mission_time_s() < 7000.0) {
    if (v.controls().rcs_rotation.squaredNorm() > 0.0) {
      firing_s += w->options().dt_s;
      last_firing_s = w->mission_time_s();
    }
    max_rate = std::max(max_rate, v.state().w_B.norm());
    w->advance(w->options().dt_s);
  }
  const WorldEvent* ei = find_event(*w, "entry_interface");
  ASSERT_TRUE(ei);
  std::printf(
      "coast %.0f s: a jet fired %.1f s, the last at %.1f s after the burn; fastest "
      "spin %.4f rad/s; at the entry interface %.4f rad/s, %.1f deg off prograde\n",
      ei->t_s - end_t_s, firing_s, last_firing_s - end_t_s, max_rate, v.state().w_B.norm(),
      prograde_error_rad(v) / kDegToRad);
  // The turn to the entry attitude after the burn, then nothing until the entry interface.
  EXPECT_LT(last_firing_s - end_t_s, 300.0);
  EXPECT_LT(firing_s, 300.0);
  // Steady, and heat shield forward, as the coast ends.
  EXPECT_LT(max_rate, 3.0 * kDegToRad);
  EXPECT_LT(v.state().w_B.norm(), 0.5 * kDegToRad);
  EXPECT_LT(prograde_error_rad(v), 45.0 * kDegToRad);
}

TEST(DeorbitCoast, TheWorldCoastsItInChunksOfTenSeconds) {
  auto w = tutorial();
  const Vessel& v = *w->find_vessel("cargo_lander1");
  fly_to_burn_end(*w);
  ASSERT_TRUE(find_event(*w, "deorbit_burn_end"));
  const auto ten_s = std::llround(10.0 / w->options().dt_s);
  // Once the lander has turned to its entry attitude and let go of the jets, every chunk above
  // the drag ceiling's reach is a whole 10 s of exact coast.
  int chunked = 0, single = 0;
  while (!find_event(*w, "entry_interface") && w->mission_time_s() < 7000.0) {
    const auto n = w->next_chunk_steps(ten_s);
    if (v.nav_mode() == NavMode::None && v.state().r_N.norm() > mars::kReferenceRadiusM + 160e3) {
      EXPECT_FALSE(v.under_thrust()) << "at " << w->mission_time_s() << " s";
      (n == ten_s ? chunked : single) += 1;
    }
    w->advance(static_cast<double>(n) * w->options().dt_s);
  }
  ASSERT_TRUE(find_event(*w, "entry_interface"));
  std::printf("above 160 km, jets off: %d chunks of 10 s, %d shorter\n", chunked, single);
  EXPECT_GT(chunked, 60);  // the coast is some 20 minutes
  EXPECT_EQ(single, 0);
}

TEST(DeorbitCoast, ChunkedAndSteppedCoastsMeetAtTheEntryInterface) {
  // One world stepped a step at a time through the coast, the other in 10 s slices: the exact
  // coast of 10 s and 500 coasts of 0.02 s differ only in their rounding.
  auto stepped = tutorial();
  auto chunked = tutorial();
  for (World* w : {stepped.get(), chunked.get()}) fly_to_burn_end(*w);
  ASSERT_EQ(stepped->step_count(), chunked->step_count());
  while (!find_event(*stepped, "entry_interface") && stepped->mission_time_s() < 7000.0)
    stepped->advance(stepped->options().dt_s);
  while (!find_event(*chunked, "entry_interface") && chunked->mission_time_s() < 7000.0)
    chunked->advance(10.0);
  const WorldEvent* a = find_event(*stepped, "entry_interface");
  const WorldEvent* b = find_event(*chunked, "entry_interface");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->t_s, b->t_s);
  EXPECT_NEAR(a->alt_m, b->alt_m, 0.01);
}

}  // namespace
}  // namespace drm1
