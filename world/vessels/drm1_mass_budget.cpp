// Section 6's fuel rule for the cargo lander.
#include "world/vessels/drm1_mass_budget.hpp"

#include <algorithm>

namespace drm1::budget {

double cargo_lander_fuel_kg(double cargo_kg, bool rover_aboard, bool mav_aboard) {
  const double dry = kCargoLanderDryKg + (rover_aboard ? kPressurisedRoverKg : 0.0) +
                     (mav_aboard ? kMavKg : 0.0) + std::clamp(cargo_kg, 0.0, kCargoMaxKg);
  return std::clamp(kCargoLanderTotalKg - dry, 0.0, kCargoLanderPropellantMaxKg);
}

}  // namespace drm1::budget
