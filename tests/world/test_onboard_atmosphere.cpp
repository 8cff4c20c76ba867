// The entry software's stored atmosphere against the nominal profile it was sampled from.
#include <gtest/gtest.h>

#include <cmath>

#include "world/gnc/onboard_atmosphere.hpp"
#include "world/mars/atmosphere.hpp"

using namespace drm1;

TEST(OnboardAtmosphere, TracksTheNominalProfileBetweenItsKnots) {
  const mars::OrbiterMarsAtmosphere nominal;
  double worst = 0.0;
  // Odd steps, so most samples fall between knots, where interpolation error is largest.
  for (double h = -7900.0; h <= 129000.0; h += 333.0) {
    const double truth = nominal.sample(h, 0.0, 0.0).density_kgm3;
    worst = std::max(worst, std::abs(OnboardAtmosphere::density_kgm3(h) / truth - 1.0));
  }
  EXPECT_LT(worst, 0.005);
  // The manual's single exponential, for scale, is several per cent off low down.
  const mars::OnboardExponentialAtmosphere manual;
  EXPECT_GT(std::abs(manual.density_kgm3(8000.0) / nominal.sample(8000.0, 0.0, 0.0).density_kgm3 - 1.0),
            2.0 * worst);
}

TEST(OnboardAtmosphere, ExtendsItsEndsAndSurvivesNonsense) {
  // Beyond the knots the end intervals' slopes go on: still falling with height, still finite.
  EXPECT_GT(OnboardAtmosphere::density_kgm3(-9000.0), OnboardAtmosphere::density_kgm3(-8000.0));
  EXPECT_LT(OnboardAtmosphere::density_kgm3(150000.0), OnboardAtmosphere::density_kgm3(130000.0));
  EXPECT_GT(OnboardAtmosphere::density_kgm3(150000.0), 0.0);
  EXPECT_TRUE(std::isfinite(OnboardAtmosphere::density_kgm3(-9000.0)));
  const double nan_density = OnboardAtmosphere::density_kgm3(std::nan(""));
  EXPECT_TRUE(std::isnan(nan_density));  // no out-of-range read; the NaN propagates
}
