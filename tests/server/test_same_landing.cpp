// The same landing however the world is advanced: the runner's slices, one step at a time, ten
// second chunks, and the server's tick loop at several warps and tick rates, including the
// uneven ticks of a loaded machine. Flight software that decides at chunk boundaries lands in
// different places under each (the Olympus habitat crashed 17 km long in 10 s chunks).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include "server/mission.hpp"
#include "server/runner.hpp"
#include "world/commands.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

namespace drm1::server {
namespace {

struct Touchdown {
  std::string status;
  double lon_deg = 0.0, lat_deg = 0.0;
};

struct Case {
  const char* scenario;
  const char* vessel;
};

std::string path_of(const char* scenario) {
  return std::string(DRM1_SOURCE_DIR) + "/scenarios/" + scenario;
}

std::unique_ptr<World> load(const Case& c, scenario::ScenarioDoc* doc_out = nullptr) {
  const std::string text = read_text_file(path_of(c.scenario));
  scenario::ScenarioDoc doc = scenario::parse_scenario(text, c.scenario);
  auto world = scenario::build_world(doc, c.scenario);
  if (doc_out) *doc_out = std::move(doc);
  return world;
}

double distance_m(const Touchdown& a, const Touchdown& b) {
  return mars::surface_distance_m(a.lon_deg * kDegToRad, a.lat_deg * kDegToRad,
                                  b.lon_deg * kDegToRad, b.lat_deg * kDegToRad);
}

bool down(const std::string& status) {
  return status == "landed" || status == "crashed";
}

Touchdown by_runner(const Case& c) {
  RunOptions o;
  o.scenario_path = path_of(c.scenario);
  o.until_landed = true;
  std::string error;
  for (const char* k : {"q", "u"})
    o.keys.push_back(*parse_key_spec(std::string(c.vessel) + ":" + k, error));
  const RunResult r = run_headless(o);
  for (const auto& v : r.report.vessels)
    if (v.name == c.vessel) return {v.status, v.lon_deg, v.lat_deg};
  return {};
}

/// The world alone, advanced by `slice_s` (from the mission's start) until the lander is down.
Touchdown by_world(const Case& c, double slice_s) {
  auto world = load(c);
  for (const char* k : {"q", "u"})
    EXPECT_TRUE(apply_command(*world, KeyCommand{c.vessel, {k}}).accepted);
  const Vessel& v = *world->find_vessel(c.vessel);
  while (!v.landed() && !v.crashed() && world->mission_time_s() < 20000.0) world->advance(slice_s);
  const Telemetry& t = v.telemetry();
  return {v.crashed()  ? "crashed"
          : v.landed() ? "landed"
                       : "flying",
          t.geo.lon_rad * kRadToDeg, t.geo.lat_rad * kRadToDeg};
}

/// The server's tick loop, driven tick by tick: `wall_dt_s(i)` is tick i's wall time, which the
/// mission turns into physics at the warp asked for (capped by its busy budget, which it measures).
Touchdown by_mission(const Case& c, double tick_hz, double warp,
                     const std::function<double(std::int64_t)>& wall_dt_s) {
  scenario::ScenarioDoc doc;
  auto world = load(c, &doc);
  MissionOptions o;
  o.tick_hz = tick_hz;
  o.autosave_period_s = 0.0;
  Mission m("main", std::move(world), std::move(doc), o);
  for (const char* k : {"q", "u"}) m.submit({WorldCommand{KeyCommand{c.vessel, {k}}}, "pilot", {}});
  m.submit({SetWarp{warp}, "pilot", {}});
  for (std::int64_t i = 0; i < 5'000'000; ++i) {
    m.tick_once(wall_dt_s(i));
    const protocol::VesselReport* r = m.snapshot()->find(c.vessel);
    if (!r) return {};
    if (down(r->status) || m.snapshot()->t_s > 20000.0) return {r->status, r->lon_deg, r->lat_deg};
  }
  return {};
}

void expect_same_landing(const Case& c) {
  const Touchdown ref = by_runner(c);
  ASSERT_EQ(ref.status, "landed");
  struct Way {
    std::string name;
    std::function<Touchdown()> fly;
  };
  std::mt19937_64 rng(7);
  const std::vector<Way> ways = {
      {"one step at a time", [&] { return by_world(c, 0.02); }},
      {"10 s chunks", [&] { return by_world(c, 10.0); }},
      {"ticks at 50 Hz, warp 10",
       [&] { return by_mission(c, 50.0, 10.0, [](std::int64_t) { return 0.02; }); }},
      {"ticks at 20 Hz, warp 1000",
       [&] { return by_mission(c, 20.0, 1000.0, [](std::int64_t) { return 0.05; }); }},
      // A loaded machine: ticks late by up to four periods, now and then a stall, at the
      // highest warp, whose busy cap follows the tick's measured cost.
      {"uneven ticks at 50 Hz, warp 100000",
       [&] {
         return by_mission(c, 50.0, 100000.0, [&](std::int64_t i) {
           std::uniform_real_distribution<double> late(0.0, 0.08);
           return i % 97 == 0 ? 0.3 : 0.02 + late(rng);
         });
       }},
  };
  for (const Way& w : ways) {
    SCOPED_TRACE(w.name);
    const Touchdown t = w.fly();
    EXPECT_EQ(t.status, "landed");
    EXPECT_LT(distance_m(t, ref), 1.0) << "runner " << ref.lon_deg << ", " << ref.lat_deg
                                       << "; this " << t.lon_deg << ", " << t.lat_deg;
  }
}

TEST(SameLanding, TheTutorialLandsOnOnePointHoweverTheWorldIsAdvanced) {
  expect_same_landing({"deorbit-autopilot.scn", "cargo_lander1"});
}

TEST(SameLanding, TheOlympusHabitatLandsOnOnePointHoweverTheWorldIsAdvanced) {
  expect_same_landing({"olympus-base.scn", "habitat1"});
}

}  // namespace
}  // namespace drm1::server
