// Flight-software benchmarks: one entry prediction, and one whole autopilot landing (the unit of
// a Monte Carlo run).
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "world/gnc/entry_predictor.hpp"
#include "world/mars/terrain.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_lander.hpp"

using namespace drm1;

namespace {

std::string tutorial_text() {
  std::ifstream in(std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The entry predictor from the entry interface (120 km) to the release under the chutes.
void BM_EntryPredictorFromEntryInterface(benchmark::State& state) {
  auto w = scenario::load_world(tutorial_text(), "tutorial");
  auto& l = static_cast<Drm1Lander&>(*w->find_vessel("cargo_lander1"));
  w->press_key("cargo_lander1", {"q"});
  w->press_key("cargo_lander1", {"u"});
  while (l.telemetry().geo.alt_m > 120e3 && w->mission_time_s() < 9000) w->advance(1.0);
  NavState nav;
  nav.t_s = w->mission_time_s();
  nav.mjd = w->mjd();
  nav.r_N = l.state().r_N;
  nav.v_N = l.state().v_N;
  nav.geo = l.telemetry().geo;
  nav.mass_kg = l.mass_kg();
  const GroundTarget target{85.891 * kDegToRad, 2.59 * kDegToRad,
                            mars::terrain_elevation_m(85.891 * kDegToRad, 2.59 * kDegToRad)};
  EntryPredictorConfig cfg;
  cfg.mass_kg = nav.mass_kg;
  cfg.alpha_rad = 40 * kDegToRad;
  cfg.bank_start_rad = cfg.bank_end_rad = 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(predict_entry(nav, w->frames(), target, cfg));
}
BENCHMARK(BM_EntryPredictorFromEntryInterface)->Unit(benchmark::kMicrosecond);

// q, u and the whole flight to touchdown, as one Monte Carlo run flies it.
void BM_TutorialAutopilotLanding(benchmark::State& state) {
  const std::string text = tutorial_text();
  for (auto _ : state) {
    auto w = scenario::load_world(text, "tutorial");
    auto& l = static_cast<Drm1Lander&>(*w->find_vessel("cargo_lander1"));
    w->press_key("cargo_lander1", {"q"});
    w->press_key("cargo_lander1", {"u"});
    while (!l.landed() && !l.crashed() && w->mission_time_s() < 20000) w->advance(1.0);
    benchmark::DoNotOptimize(l.touchdown_record());
  }
}
BENCHMARK(BM_TutorialAutopilotLanding)->Unit(benchmark::kMillisecond);

}  // namespace
