// Parachute inflation law.
#include "world/vessels/drm1_edl_figures.hpp"

#include <algorithm>

namespace drm1::edl {

double chute_drag_area_m2(double t) {
  const double f = std::clamp(t / kChuteInflationS, 0.0, 1.0);
  return kChuteDragAreaM2 * f * f * f;
}

}  // namespace drm1::edl
