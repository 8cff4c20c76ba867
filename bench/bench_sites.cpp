// A base as one surface site: 25 landers and 60 boxes standing in one Bullet world. One 0.02 s
// world step with all of it asleep (only the planet's rotation moves it) and with six boxes
// sliding to and fro under thrust (Bullet steps the site; the sleeping bodies stay asleep).
#include <benchmark/benchmark.h>

#include <cmath>

#include "tests/world/box_vessel.hpp"
#include "world/scenario/scenario_world.hpp"

using namespace drm1;

namespace {

constexpr double kLon = 85.891 * kDegToRad;
constexpr double kLat = 2.59 * kDegToRad;
constexpr int kMovingBoxes = 6;

// Landers on a 5 x 5 grid 20 m apart; boxes four to a square between them (15 squares), all
// landed.
std::unique_ptr<World> base_world() {
  std::string ships;
  const double m_per_deg = mars::kReferenceRadiusM * kDegToRad;
  auto pos = [&](double east_m, double north_m) {
    return std::to_string(kLon * kRadToDeg + east_m / (m_per_deg * std::cos(kLat))) + " " +
           std::to_string(kLat * kRadToDeg + north_m / m_per_deg);
  };
  for (int i = 0; i < 25; ++i) {
    ships += "l" + std::to_string(i) + ":DRM1_cargo\n  STATUS Landed Mars\n  POS " +
             pos(20.0 * (i % 5), 20.0 * (i / 5)) + "\n  CARGO 1 1 1 0\nEND\n";
  }
  auto w = scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\n"
      "BEGIN_SHIPS\n" +
          ships + "END_SHIPS\n",
      "base.scn");
  for (int i = 0; i < 60; ++i) {
    const int square = i / 4, corner = i % 4;
    const double east = 10.0 + 20.0 * (square % 4) + (corner % 2 ? 2.5 : -2.5);
    const double north = 10.0 + 20.0 * (square / 4) + (corner / 2 ? 2.5 : -2.5);
    auto box = std::make_unique<fixtures::BoxVessel>("b" + std::to_string(i));
    Vessel& b = w->add_vessel(std::move(box));
    w->land_vessel(b, kLon + east / (mars::kReferenceRadiusM * std::cos(kLat)),
                   kLat + north / mars::kReferenceRadiusM, 0.0);
  }
  return w;
}

void BM_BaseAtRestStep(benchmark::State& state) {
  auto w = base_world();
  w->advance(10.0);
  for (auto _ : state) w->step();
  state.counters["sites"] = static_cast<double>(w->site_count());
}
BENCHMARK(BM_BaseAtRestStep)->Unit(benchmark::kMicrosecond);

void BM_BaseSixMovingStep(benchmark::State& state) {
  auto w = base_world();
  std::vector<Vessel*> movers;
  for (int i = 0; i < kMovingBoxes; ++i) {
    Vessel& b = *w->find_vessel("b" + std::to_string(i * 10));
    // Beyond the box's friction (0.8 g) by half a g; the direction flips every second. The tank
    // is a token 10 kg that lasts days at this Isp.
    b.tanks().push_back({"push", 10.0, 10.0});
    b.thrusters().push_back({"push", ThrusterGroup::Main, 0, Vec3::Zero(), Vec3::UnitY(),
                             b.mass_kg() * 1.3 * 3.71, 1e7, 1.0});
    movers.push_back(&b);
  }
  std::int64_t n = 0;
  for (auto _ : state) {
    if (++n % 50 == 0) {
      for (Vessel* b : movers) b->thrusters().back().direction_B *= -1.0;
    }
    w->step();
  }
}
BENCHMARK(BM_BaseSixMovingStep)->Unit(benchmark::kMicrosecond);

}  // namespace
