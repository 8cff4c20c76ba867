// The entry flight software's stored atmosphere: the nominal Mars density profile as a table.
#pragma once

namespace drm1 {

/// Density the entry guidance and predictor assume before their filter scales it: ln(rho) of
/// the nominal profile (Orbiter's Mars 2006 model, no dispersion, no weather) at knots every
/// 2 km from -8 km to 130 km, interpolated linearly in ln(rho), so exponential within a knot
/// interval. Within 0.2 % of that profile between knots; the single exponential the manual's
/// glide simulation uses is 2-5 % off below 20 km, which is where the parachute decision falls.
/// Outside the table it extends its end intervals' slopes.
class OnboardAtmosphere {
 public:
  static double density_kgm3(double alt_m);
};

}  // namespace drm1
