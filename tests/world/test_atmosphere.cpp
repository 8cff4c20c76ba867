// Tests of the Mars atmosphere models against Orbiter's 2006 table and the manual's on-board model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "world/mars/atmosphere.hpp"
#include "world/mars/constants.hpp"

namespace drm1::mars {
namespace {

// Geometric altitude whose geopotential altitude is h (inverse of h = z R / (R + z)).
double geometric_from_geopotential(double h_m) {
  constexpr double r = kAtmosphereModelRadiusM;
  return h_m * r / (r - h_m);
}

struct TableRow {
  double h_m;
  double t_k;
  double p_pa;
  double rho_kgm3;
};

// Orbiter's printed layer bases (reference/orbiter-mars.md).
constexpr TableRow kTable[] = {
    {0.0, 195.0, 610.0, 0.02},
    {2000.0, 200.0, 499.534, 1.59687e-2},
    {4000.0, 200.0, 410.1, 1.31097e-2},
    {14000.0, 180.0, 145.061, 5.1524e-3},
    {20000.0, 180.0, 75.1564, 2.66947e-3},
    {30000.0, 165.0, 23.9322, 9.27323e-4},
};

TEST(AtmosphereTable, IntegratedLayerBasesMatchOrbiterTable) {
  const OrbiterMarsAtmosphere atm;
  const auto layers = atm.layers();
  ASSERT_EQ(layers.size(), std::size(kTable));
  for (std::size_t i = 0; i < layers.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_DOUBLE_EQ(layers[i].base_geopotential_m, kTable[i].h_m);
    EXPECT_NEAR(layers[i].base_temperature_k, kTable[i].t_k, 1e-9);
    EXPECT_NEAR(layers[i].base_pressure_pa / kTable[i].p_pa, 1.0, 1e-3);
    EXPECT_NEAR(layers[i].base_density_kgm3 / kTable[i].rho_kgm3, 1.0, 1e-3);
  }
}

TEST(AtmosphereTable, SamplesAtLayerBasesMatchTable) {
  const OrbiterMarsAtmosphere atm;
  for (const TableRow& row : kTable) {
    SCOPED_TRACE(row.h_m);
    const AtmosphereSample s = atm.sample(geometric_from_geopotential(row.h_m), 0.3, -0.2);
    EXPECT_NEAR(s.temperature_k, row.t_k, 1e-6);
    EXPECT_NEAR(s.pressure_pa / row.p_pa, 1.0, 1e-3);
    EXPECT_NEAR(s.density_kgm3 / row.rho_kgm3, 1.0, 1e-3);
  }
}

TEST(AtmosphereTable, MidLayerFollowsPowerLawAndExponential) {
  const OrbiterMarsAtmosphere atm;
  // 1 km geopotential, inside the 2.5 K/km gradient layer.
  {
    const double t = 195.0 + 2.5e-3 * 1000.0;
    const double expo = kG0OverR / 2.5e-3;
    const double p = 610.0 * std::pow(t / 195.0, -expo);
    const double rho = 0.02 * std::pow(t / 195.0, -expo - 1.0);
    const AtmosphereSample s = atm.at_altitude(geometric_from_geopotential(1000.0));
    EXPECT_NEAR(s.temperature_k, t, 1e-9);
    EXPECT_NEAR(s.pressure_pa / p, 1.0, 1e-9);
    EXPECT_NEAR(s.density_kgm3 / rho, 1.0, 1e-9);
  }
  // 50 km geopotential, in the isothermal top layer, from the printed 30 km base.
  {
    const double f = std::exp(-kG0OverR * 20000.0 / 165.0);
    const AtmosphereSample s = atm.at_altitude(geometric_from_geopotential(50000.0));
    EXPECT_NEAR(s.temperature_k, 165.0, 1e-9);
    EXPECT_NEAR(s.pressure_pa / (23.9322 * f), 1.0, 1e-3);
    EXPECT_NEAR(s.density_kgm3 / (9.27323e-4 * f), 1.0, 1e-3);
  }
}

TEST(AtmosphereTable, GeopotentialAltitude) {
  const double z = 30000.0;
  EXPECT_NEAR(OrbiterMarsAtmosphere::geopotential_altitude_m(z),
              z * kAtmosphereModelRadiusM / (kAtmosphereModelRadiusM + z), 1e-6);
  EXPECT_DOUBLE_EQ(OrbiterMarsAtmosphere::geopotential_altitude_m(0.0), 0.0);
  EXPECT_NEAR(OrbiterMarsAtmosphere::geopotential_altitude_m(INFINITY), kAtmosphereModelRadiusM,
              1e-6);
}

TEST(AtmosphereProfile, DensityAndPressureDecreaseMonotonically) {
  const OrbiterMarsAtmosphere atm;
  AtmosphereSample prev = atm.at_altitude(-5000.0);
  for (double z = -4990.0; z <= 1.0e6; z += 10.0) {
    const AtmosphereSample s = atm.at_altitude(z);
    ASSERT_LT(s.density_kgm3, prev.density_kgm3) << z;
    ASSERT_LT(s.pressure_pa, prev.pressure_pa) << z;
    prev = s;
  }
}

TEST(AtmosphereProfile, PositiveAndFiniteEverywhere) {
  const OrbiterMarsAtmosphere atm;
  const AtmosphereDispersion wild{3.0, 42, 0.8, 2000.0};
  const OrbiterMarsAtmosphere dispersed(wild);
  std::vector<double> alts = {-1.0e9, -1.0e5, -10000.0, -4109.0, 0.0,
                              1.5e5,  1.0e6,  1.0e7,    1.0e9,   INFINITY};
  for (double z = -20000.0; z <= 1.0e6; z += 97.0) alts.push_back(z);
  for (const OrbiterMarsAtmosphere* model : {&atm, &dispersed}) {
    for (double z : alts) {
      const AtmosphereSample s = model->at_altitude(z);
      for (double v : {s.temperature_k, s.pressure_pa, s.density_kgm3, s.speed_of_sound_mps}) {
        ASSERT_TRUE(std::isfinite(v)) << z;
        ASSERT_GT(v, 0.0) << z;
      }
    }
  }
}

TEST(AtmosphereProfile, BelowFloorIsClampedAndAboveSurfaceIsExtrapolated) {
  const OrbiterMarsAtmosphere atm;
  // Isidis base: the bottom gradient layer runs on below the sphere.
  const AtmosphereSample isidis = atm.at_altitude(-4109.0);
  const double h = OrbiterMarsAtmosphere::geopotential_altitude_m(-4109.0);
  EXPECT_NEAR(isidis.temperature_k, 195.0 + 2.5e-3 * h, 1e-9);
  EXPECT_GT(isidis.density_kgm3, 0.02);
  const AtmosphereSample floor = atm.at_altitude(OrbiterMarsAtmosphere::kMinAltitudeM);
  const AtmosphereSample deep = atm.at_altitude(-50000.0);
  EXPECT_DOUBLE_EQ(deep.density_kgm3, floor.density_kgm3);
  EXPECT_DOUBLE_EQ(deep.temperature_k, floor.temperature_k);
}

TEST(AtmosphereProfile, ContinuousAtLayerBoundaries) {
  const OrbiterMarsAtmosphere atm;
  for (const TableRow& row : kTable) {
    if (row.h_m == 0.0) continue;
    SCOPED_TRACE(row.h_m);
    const double z = geometric_from_geopotential(row.h_m);
    // Far below any scale height, so a smooth profile moves by ~1e-10 across it.
    const double dz = 1e-6;
    const AtmosphereSample lo = atm.at_altitude(z - dz);
    const AtmosphereSample hi = atm.at_altitude(z + dz);
    EXPECT_LT(std::abs(hi.temperature_k / lo.temperature_k - 1.0), 1e-9);
    EXPECT_LT(std::abs(hi.pressure_pa / lo.pressure_pa - 1.0), 1e-9);
    EXPECT_LT(std::abs(hi.density_kgm3 / lo.density_kgm3 - 1.0), 1e-9);
    EXPECT_LT(std::abs(hi.speed_of_sound_mps / lo.speed_of_sound_mps - 1.0), 1e-9);
  }
}

TEST(AtmosphereProfile, SpeedOfSoundAndGasLaw) {
  const OrbiterMarsAtmosphere nominal;
  const OrbiterMarsAtmosphere dispersed({1.3, 7, 0.1, 4000.0});
  for (const OrbiterMarsAtmosphere* atm : {&nominal, &dispersed}) {
    for (double z = -8000.0; z <= 200000.0; z += 1234.5) {
      const AtmosphereSample s = atm->at_altitude(z);
      EXPECT_NEAR(
          s.speed_of_sound_mps / std::sqrt(kHeatCapacityRatio * kGasConstant * s.temperature_k),
          1.0, 1e-12);
      EXPECT_NEAR(s.pressure_pa / (s.density_kgm3 * OrbiterMarsAtmosphere::kDensityGasConstant *
                                   s.temperature_k),
                  1.0, 1e-9)
          << z;
    }
  }
  // Orbiter's density constant sits about 21 % below the gas constant: the table's own quirk.
  EXPECT_NEAR(OrbiterMarsAtmosphere::kDensityGasConstant, 156.41, 0.01);
}

TEST(AtmosphereOnboard, ExponentialModelTracksTruthAt30km) {
  const OnboardExponentialAtmosphere onboard;
  EXPECT_DOUBLE_EQ(onboard.density_kgm3(0.0), kSurfaceDensityKgM3);
  EXPECT_NEAR(onboard.density_kgm3(30000.0), 9.96e-4, 0.01e-4);
  const OrbiterMarsAtmosphere truth;
  const double rho_truth = truth.at_altitude(geometric_from_geopotential(30000.0)).density_kgm3;
  EXPECT_NEAR(rho_truth, 9.27e-4, 0.01e-4);
  EXPECT_LT(std::abs(onboard.density_kgm3(30000.0) / rho_truth - 1.0), 0.10);
  const OnboardExponentialAtmosphere custom(0.015, 11000.0);
  EXPECT_NEAR(custom.density_kgm3(11000.0), 0.015 / std::exp(1.0), 1e-15);
  EXPECT_DOUBLE_EQ(custom.scale_height_m(), 11000.0);
}

TEST(AtmosphereDispersionTest, DensityScaleMultipliesDensityAndPressureOnly) {
  const OrbiterMarsAtmosphere nominal;
  const OrbiterMarsAtmosphere scaled({1.15, 0, 0.0, 5000.0});
  for (double z : {-3000.0, 0.0, 9500.0, 45000.0, 120000.0}) {
    const AtmosphereSample a = nominal.at_altitude(z);
    const AtmosphereSample b = scaled.at_altitude(z);
    EXPECT_NEAR(b.density_kgm3 / a.density_kgm3, 1.15, 1e-12);
    EXPECT_NEAR(b.pressure_pa / a.pressure_pa, 1.15, 1e-12);
    EXPECT_DOUBLE_EQ(b.temperature_k, a.temperature_k);
    EXPECT_DOUBLE_EQ(b.speed_of_sound_mps, a.speed_of_sound_mps);
  }
}

TEST(AtmosphereDispersionTest, SeededNoiseIsDeterministicAndSeedDependent) {
  const AtmosphereDispersion d{1.0, 12345, 0.1, 5000.0};
  const OrbiterMarsAtmosphere a(d);
  const OrbiterMarsAtmosphere b(d);
  AtmosphereDispersion other = d;
  other.seed = 12346;
  const OrbiterMarsAtmosphere c(other);
  int differing = 0;
  int samples = 0;
  for (double z = 0.0; z <= 150000.0; z += 500.0) {
    EXPECT_EQ(a.at_altitude(z).density_kgm3, b.at_altitude(z).density_kgm3);
    if (std::abs(a.density_factor(z) - c.density_factor(z)) > 1e-3) ++differing;
    ++samples;
  }
  EXPECT_GT(differing, samples * 8 / 10);
}

TEST(AtmosphereDispersionTest, NoiseHasRequestedSpreadAndIsSmooth) {
  constexpr double sigma = 0.08;
  constexpr double corr = 5000.0;
  for (std::uint64_t seed : {1ULL, 2ULL, 99ULL, 0xDEADBEEFULL}) {
    SCOPED_TRACE(seed);
    const OrbiterMarsAtmosphere atm({1.0, seed, sigma, corr});
    double sum = 0.0;
    double sum2 = 0.0;
    double max_step = 0.0;
    int n = 0;
    double prev = atm.density_factor(0.0) - 1.0;
    for (double z = 10.0; z <= 400000.0; z += 10.0) {
      const double x = atm.density_factor(z) - 1.0;
      sum += x;
      sum2 += x * x;
      max_step = std::max(max_step, std::abs(x - prev));
      prev = x;
      ++n;
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_LT(std::abs(mean), 0.3 * sigma);
    EXPECT_GT(sd, 0.7 * sigma);
    EXPECT_LT(sd, 1.3 * sigma);
    // Smooth in altitude: 10 m is a small fraction of the correlation length.
    EXPECT_LT(max_step, 0.05 * sigma);
    // Correlated at a tenth of the correlation length: nearby values stay close on average.
    double diff2 = 0.0;
    int m = 0;
    for (double z = 0.0; z <= 400000.0; z += 777.0) {
      const double dx = atm.density_factor(z + corr / 10.0) - atm.density_factor(z);
      diff2 += dx * dx;
      ++m;
    }
    EXPECT_LT(std::sqrt(diff2 / m), 0.4 * sigma);
  }
}

TEST(AtmosphereDispersionTest, InterpolatedNoiseIsTheSumOfItsTerms) {
  // The noise is read from a table for speed; it must be the model's sum of cosines to far
  // below anything a flight could notice, across the whole column and between the nodes.
  for (const double corr : {5000.0, 800.0}) {
    for (std::uint64_t seed : {1ULL, 7ULL, 0xDEADBEEFULL}) {
      const OrbiterMarsAtmosphere atm({1.0, seed, 0.03, corr});
      double worst = 0.0;
      for (double z = -10000.0; z <= 499000.0; z += 3.7)
        worst = std::max(worst, std::abs(atm.density_factor(z) - atm.exact_density_factor(z)));
      EXPECT_LT(worst, 1e-11) << "correlation " << corr << " seed " << seed;
    }
  }
  // Above the table, and for a correlation too short to tabulate, the sum is exact.
  const OrbiterMarsAtmosphere fine({1.0, 3, 0.03, 1.0});
  EXPECT_EQ(fine.density_factor(1234.5), fine.exact_density_factor(1234.5));
  const OrbiterMarsAtmosphere high({1.0, 3, 0.03, 5000.0});
  EXPECT_EQ(high.density_factor(600000.0), high.exact_density_factor(600000.0));
}

TEST(AtmosphereDispersionTest, FactorNeverBelowFloor) {
  const OrbiterMarsAtmosphere atm({1.0, 5, 2.0, 3000.0});
  for (double z = -10000.0; z <= 300000.0; z += 50.0) {
    ASSERT_GE(atm.density_factor(z), 0.2 - 1e-15) << z;
  }
}

}  // namespace
}  // namespace drm1::mars
