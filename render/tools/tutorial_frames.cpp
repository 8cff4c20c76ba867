// drm1-tutorial-frames: flies the manual's tutorial (q, u on cargo_lander1 at t = 0) and writes
// example frames of its phases: orbit, entry glow, parachutes, touchdown at the base.
//
//   drm1-tutorial-frames [OUT_DIR] [WIDTHxHEIGHT]     (default docs/frames, 800x450)
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "render/capture_scene.hpp"
#include "render/png.hpp"
#include "render/renderer.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

using namespace drm1;
using namespace drm1::render;

namespace {

const char* kLander = "cargo_lander1";

std::unique_ptr<World> tutorial_world() {
  const std::string path = std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn";
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  auto w = scenario::load_world(s.str(), path);
  w->press_key(kLander, {"q"});
  w->press_key(kLander, {"u"});
  return w;
}

double event_time(const World& w, const std::string& event) {
  for (const auto& e : w.events())
    if (e.vessel == kLander && e.event == event) return e.t_s;
  return -1.0;
}

struct Shot {
  std::string file;
  CameraRequest::Mode mode;
  bool hud;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : std::string(DRM1_SOURCE_DIR) + "/docs/frames";
  int width = 800, height = 450;
  if (argc > 2 && std::sscanf(argv[2], "%dx%d", &width, &height) != 2) {
    std::cerr << "size must read WIDTHxHEIGHT, e.g. 800x450\n";
    return 2;
  }

  // First flight: when the phases happen (peak heating, chutes, touchdown).
  double peak_t = 0.0, peak_q = 0.0;
  {
    auto w = tutorial_world();
    for (int i = 0; i < 20000; ++i) {
      w->advance(1.0);
      const Vessel* v = w->vessel_named(kLander);
      const double q = stagnation_heat_flux_wm2(v->telemetry().dynamic_pressure_pa, v->telemetry().airspeed_mps);
      if (q > peak_q) {
        peak_q = q;
        peak_t = w->mission_time_s();
      }
      if (v->landed() || v->crashed()) break;
    }
    const double chutes = event_time(*w, "parachutes_deploy");
    const double touchdown = event_time(*w, "touchdown");
    std::printf("peak heating %.1f W/cm^2 at %.0f s, chutes at %.1f s, touchdown at %.1f s\n", peak_q / 1e4,
                peak_t, chutes, touchdown);

    // Second flight: stop at each phase and draw it.
    struct Stop {
      double t;
      std::vector<Shot> shots;
    };
    const std::vector<Stop> stops = {
        {60.0, {{"01-orbit-chase.png", CameraRequest::Mode::Chase, true}, {"02-orbit-overview.png", CameraRequest::Mode::Orbit, false}}},
        {peak_t, {{"03-entry-glow.png", CameraRequest::Mode::Chase, true}}},
        {chutes + 9.0, {{"04-parachutes.png", CameraRequest::Mode::Chase, false}, {"05-parachutes-ground.png", CameraRequest::Mode::Ground, false}}},
        {touchdown + 5.0, {{"06-touchdown-base.png", CameraRequest::Mode::Ground, false}, {"07-touchdown-chase.png", CameraRequest::Mode::Chase, true}}},
    };
    Renderer renderer;
    std::printf("OSMesa %s profile: %s\n", renderer.profile().c_str(), renderer.gl_description().c_str());
    auto w2 = tutorial_world();
    for (const Stop& stop : stops) {
      if (stop.t < 0.0) continue;
      w2->advance(stop.t - w2->mission_time_s());
      const SceneSnapshot scene = capture_scene(*w2, CaptureOptions{.hud_for = kLander});
      for (const Shot& shot : stop.shots) {
        CameraRequest cam;
        cam.mode = shot.mode;
        cam.vessel = kLander;
        const Image img = renderer.render(scene, cam, width, height, shot.hud);
        const auto png = encode_png(img);
        std::ofstream f(out + "/" + shot.file, std::ios::binary);
        f.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
        if (!f) {
          std::cerr << "cannot write " << out << "/" << shot.file << "\n";
          return 1;
        }
        std::printf("%-28s t=%7.1f s  %6zu bytes\n", shot.file.c_str(), scene.t_s, png.size());
      }
    }
  }
  return 0;
}
