// One 640x480 frame of the tutorial, with and without PNG encoding, and the snapshot capture
// the simulation thread pays for.
#include <benchmark/benchmark.h>

#include <memory>

#include "render/capture_scene.hpp"
#include "render/png.hpp"
#include "render/renderer.hpp"
#include "tests/render/render_fixtures.hpp"
#include "world/world.hpp"

using namespace drm1;
using namespace drm1::render;

namespace {

// The tests' flight to a phase of the tutorial: the bench draws the scenes the tests check.
using testing::kLander;
std::unique_ptr<World> tutorial_until(const std::string& event) {
  return testing::tutorial_until([&](const World& w) { return testing::has_event(w, event); });
}

// The touchdown at the base: terrain to the horizon, the outpost, the lander and its parts.
struct Fixture {
  std::unique_ptr<World> world = tutorial_until("touchdown");
  SceneSnapshot scene = capture_scene(*world, CaptureOptions{.hud_for = kLander});
  SceneSnapshot chutes = capture_scene(*tutorial_until("backplate_jettison"));
  Renderer renderer;
  CameraRequest chase = chase_camera();
  static CameraRequest chase_camera() {
    CameraRequest c;
    c.vessel = kLander;
    return c;
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_Frame640x480WithPng(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const Image img = f.renderer.render(f.scene, f.chase, 640, 480, true);
    bytes = encode_png(img).size();
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_Frame640x480WithPng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Frame640x480Only(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.render(f.scene, f.chase, 640, 480, true));
}
BENCHMARK(BM_Frame640x480Only)->Unit(benchmark::kMillisecond)->UseRealTime();

// A camera that moved: the terrain patch is built again (about 10,000 terrain samples).
void BM_Frame640x480ColdTerrain(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    f.renderer.clear_caches();
    benchmark::DoNotOptimize(f.renderer.render(f.scene, f.chase, 640, 480, false));
  }
}
BENCHMARK(BM_Frame640x480ColdTerrain)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Frame640x480Parachutes(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.render(f.chutes, f.chase, 640, 480, false));
}
BENCHMARK(BM_Frame640x480Parachutes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Png640x480Only(benchmark::State& state) {
  Fixture& f = fixture();
  const Image img = f.renderer.render(f.scene, f.chase, 640, 480, true);
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(img));
}
BENCHMARK(BM_Png640x480Only)->Unit(benchmark::kMillisecond)->UseRealTime();

// What the tick thread pays: a handful of vessels (lander and its jettisoned parts).
void BM_CaptureScene(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(capture_scene(*f.world));
  state.counters["vessels"] = static_cast<double>(f.world->vessels().size());
}
BENCHMARK(BM_CaptureScene)->Unit(benchmark::kMicrosecond);

void BM_CaptureSceneWithHud(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(capture_scene(*f.world, CaptureOptions{.hud_for = kLander}));
}
BENCHMARK(BM_CaptureSceneWithHud)->Unit(benchmark::kMicrosecond);

}  // namespace
