// Vessel::controls_held_s: a vessel whose flight software decides nothing for a while, though its
// jets fire, is stepped by the world in chunks of fixed steps without its pre_step. The chunks
// must change nothing: the same steps, the same state bit for bit, each decision on its step.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "tests/world/shipped_scenario.hpp"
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

TEST(HeldControls, TheCoastWithAJetFiringIsChunkedToTheSameStateBitForBit) {
  // Both worlds alike to the end of the deorbit burn; then one is stepped one step at a time
  // (World::advance of one step never chunks) and the other in 10 s slices.
  auto stepped = tutorial();
  auto chunked = tutorial();
  const Vessel& a = *stepped->find_vessel("cargo_lander1");
  const Vessel& b = *chunked->find_vessel("cargo_lander1");
  for (World* w : {stepped.get(), chunked.get()})
    while (!find_event(*w, "deorbit_burn_end") && w->mission_time_s() < 6000.0) w->advance(10.0);
  ASSERT_TRUE(find_event(*chunked, "deorbit_burn_end"));
  ASSERT_EQ(stepped->step_count(), chunked->step_count());
  constexpr double kAfterEntryS = 6300.0;  // the tutorial enters at about 6229 s
  while (stepped->mission_time_s() < kAfterEntryS - 1e-9) stepped->advance(0.02);
  double longest_held_firing_s = 0.0;
  while (chunked->mission_time_s() < kAfterEntryS - 1e-9) {
    if (b.under_thrust())
      longest_held_firing_s =
          std::max(longest_held_firing_s, b.controls_held_s(chunked->mission_time_s()));
    chunked->advance(10.0);
  }
  // The burn leaves a jet firing through the coast, and the world was told it may chunk it.
  EXPECT_GT(longest_held_firing_s, 10.0);
  ASSERT_EQ(stepped->step_count(), chunked->step_count());
  const WorldEvent* ei_a = find_event(*stepped, "entry_interface");
  const WorldEvent* ei_b = find_event(*chunked, "entry_interface");
  ASSERT_TRUE(ei_a && ei_b);
  EXPECT_EQ(ei_a->t_s, ei_b->t_s);
  EXPECT_EQ(ei_a->alt_m, ei_b->alt_m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.state().r_N[i], b.state().r_N[i]);
    EXPECT_EQ(a.state().v_N[i], b.state().v_N[i]);
    EXPECT_EQ(a.state().w_B[i], b.state().w_B[i]);
  }
  EXPECT_EQ(a.state().q_NB.coeffs(), b.state().q_NB.coeffs());
  ASSERT_EQ(a.tanks().size(), b.tanks().size());
  for (std::size_t i = 0; i < a.tanks().size(); ++i)
    EXPECT_EQ(a.tanks()[i].mass_kg, b.tanks()[i].mass_kg) << "tank " << i;
}

TEST(HeldControls, NothingIsHeldOnceTheEntryBegins) {
  auto w = tutorial();
  const Vessel& v = *w->find_vessel("cargo_lander1");
  while (!find_event(*w, "entry_interface") && w->mission_time_s() < 7000.0) w->advance(1.0);
  ASSERT_TRUE(find_event(*w, "entry_interface"));
  // From the entry interface the attitude loop acts every step.
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(v.controls_held_s(w->mission_time_s()), 0.0);
    w->advance(1.0);
  }
}

}  // namespace
}  // namespace drm1
