// World-level benchmarks: a lander step in the atmosphere, a coast step, ten orbits at full warp.
#include <benchmark/benchmark.h>

#include "world/mars/constants.hpp"
#include "world/physics/orbit.hpp"
#include "world/scenario/scenario_world.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> lander_world(const char* state_lines) {
  return scenario::load_world(std::string("BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\n"
                                          "BEGIN_SHIPS\nc:DRM1_cargo\n  STATUS Orbiting Mars\n") +
                                  state_lines + "END\nEND_SHIPS\n",
                              "bench.scn");
}

// A lander at 50 km, 3.4 km/s, descending: RK4 with aerodynamics, gravity with J2, RCS holding
// attitude. One iteration is one 0.02 s physics step of one vessel.
void BM_VesselStepInAtmosphere(benchmark::State& state) {
  auto w = lander_world("  RPOS 3440000 0 0\n  RVEL 0 -100 3400\n  NAVMODE 2\n");
  for (auto _ : state) {
    w->step();
    if (w->find_vessel("c")->telemetry().geo.alt_m < 20e3) {
      state.PauseTiming();
      w = lander_world("  RPOS 3440000 0 0\n  RVEL 0 -100 3400\n  NAVMODE 2\n");
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_VesselStepInAtmosphere);

// An orbiting lander coasting: one 0.02 s step (as at 1x warp).
void BM_CoastStep(benchmark::State& state) {
  auto w = lander_world("  ELEMENTS 3590000 0.001 18.5 0 0 0 54613.125\n");
  for (auto _ : state) w->step();
}
BENCHMARK(BM_CoastStep);

// Ten 200 km orbits as full warp runs them: the whole mission-time span in one advance().
void BM_TenOrbitsFullWarp(benchmark::State& state) {
  const double period = orbital_period_s(3590000);
  for (auto _ : state) {
    state.PauseTiming();
    auto w = lander_world("  ELEMENTS 3590000 0.001 18.5 0 0 0 54613.125\n");
    state.ResumeTiming();
    w->advance(10 * period);
    benchmark::DoNotOptimize(w->find_vessel("c")->state().r_N);
  }
  state.counters["warp_x"] = benchmark::Counter(10 * period * static_cast<double>(state.iterations()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TenOrbitsFullWarp)->Unit(benchmark::kMillisecond);

}  // namespace
