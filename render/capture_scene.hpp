// Copies what a picture needs out of a World on the simulation thread (cheap, no rendering).
#pragma once

#include <string>

#include "render/scene_snapshot.hpp"

namespace drm1 {
class World;
}

namespace drm1::render {

struct CaptureOptions {
  /// Name of the lander whose HUD text to capture (formatting it costs more than the rest of the
  /// capture, so only the vessel a request asks for gets it); empty for none.
  std::string hud_for;
};

SceneSnapshot capture_scene(const World& world, const CaptureOptions& options = {});

/// Heat flux at the stagnation point by Sutton-Graves for CO2 (k = 1.9027e-4), 1 m nose radius,
/// from dynamic pressure and airspeed [W/m^2]; and the entry glow it makes (0..1).
double stagnation_heat_flux_wm2(double dynamic_pressure_pa, double airspeed_mps);
double entry_glow(double heat_flux_wm2);

}  // namespace drm1::render
