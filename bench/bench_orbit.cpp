// Benchmarks of the coast propagator at the call sizes the world makes: one tick, and full warp.
#include <benchmark/benchmark.h>

#include "world/mars/constants.hpp"
#include "world/math.hpp"
#include "world/physics/gravity.hpp"
#include "world/physics/orbit.hpp"
#include "world/physics/propagator.hpp"

namespace {

using drm1::KeplerState;
using drm1::Vec3;

constexpr double kLowOrbitA = drm1::mars::kJ2RadiusM + 200e3;

KeplerState low_orbit() {
  const drm1::OrbitalElements el{
      kLowOrbitA, 0.01, 30 * drm1::kDegToRad, 40 * drm1::kDegToRad, 60 * drm1::kDegToRad, 0.0};
  KeplerState s;
  drm1::state_from_elements(el, s.r, s.v);
  return s;
}

// One 20 ms physics tick of a vessel in orbit.
void BM_CoastStep20ms(benchmark::State& state) {
  KeplerState s = low_orbit();
  for (auto _ : state) {
    s = drm1::propagate_coast(s.r, s.v, 0.02);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CoastStep20ms);

// Ten 200 km orbits with J2 in 1 s chunks, as the world calls it under full time warp.
void BM_TenOrbitsCoast(benchmark::State& state) {
  const KeplerState s0 = low_orbit();
  const auto chunks = static_cast<int>(10.0 * drm1::orbital_period_s(kLowOrbitA));
  drm1::CoastStats stats;
  for (auto _ : state) {
    KeplerState s = s0;
    for (int k = 0; k < chunks; ++k) s = drm1::propagate_coast(s.r, s.v, 1.0, {}, &stats);
    benchmark::DoNotOptimize(s);
  }
  state.counters["calls"] = chunks;
  state.counters["steps_per_call"] =
      static_cast<double>(stats.steps) /
      (static_cast<double>(chunks) * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_TenOrbitsCoast)->Unit(benchmark::kMillisecond);

// The same ten orbits in one call, for the adaptive step's own cost.
void BM_TenOrbitsCoastOneCall(benchmark::State& state) {
  const KeplerState s0 = low_orbit();
  const double dt = 10.0 * drm1::orbital_period_s(kLowOrbitA);
  drm1::CoastStats stats;
  for (auto _ : state) {
    benchmark::DoNotOptimize(drm1::propagate_coast(s0.r, s0.v, dt, {}, &stats));
  }
  state.counters["steps_per_orbit"] =
      static_cast<double>(stats.steps) / (10.0 * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_TenOrbitsCoastOneCall)->Unit(benchmark::kMicrosecond);

void BM_KeplerPropagate(benchmark::State& state) {
  const KeplerState s0 = low_orbit();
  double dt = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(drm1::kepler_propagate(s0.r, s0.v, dt));
    dt += 37.0;  // walk round the orbit so every anomaly is solved
  }
}
BENCHMARK(BM_KeplerPropagate);

void BM_GravityJ2(benchmark::State& state) {
  Vec3 r = low_orbit().r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(drm1::gravity_accel(r));
    r.x() += 1e-3;
  }
}
BENCHMARK(BM_GravityJ2);

}  // namespace
