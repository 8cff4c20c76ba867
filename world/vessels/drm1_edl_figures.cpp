// Parachute inflation law and the back-flip's schedule.
#include "world/vessels/drm1_edl_figures.hpp"

#include <algorithm>

namespace drm1::edl {

double chute_drag_area_m2(double t) {
  const double f = std::clamp(t / kChuteInflationS, 0.0, 1.0);
  return kChuteDragAreaM2 * f * f * f;
}

double backflip_progress(double t) {
  return std::clamp(t / kBackflipDurationS, 0.0, 1.0);
}

double backflip_trim_rad(double trim_aoa_rad, double progress) {
  return trim_aoa_rad + progress * (kPi - trim_aoa_rad);
}

}  // namespace drm1::edl
