// Orbiter's 2006 Mars atmosphere, its seeded dispersions, and the on-board exponential model.
#include "world/mars/atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "world/math.hpp"

namespace drm1::mars {

namespace {

// Only the layer boundaries, the lapse rates and the surface state are taken from the table; the
// base pressure and density of each upper layer follow by integration, so the profile is
// continuous by construction rather than by the precision of a printed figure.
constexpr std::array<double, OrbiterMarsAtmosphere::kLayerCount> kLayerBaseM = {
    0.0, 2000.0, 4000.0, 14000.0, 20000.0, 30000.0};
constexpr std::array<double, OrbiterMarsAtmosphere::kLayerCount> kLayerLapseKpm = {
    2.5e-3, 0.0, -2.0e-3, 0.0, -1.5e-3, 0.0};

// The factor never falls below this, so a large sigma cannot make the air vanish or go negative.
constexpr double kMinNoiseFactor = 0.2;
// Keeps the product positive whatever a scenario file says.
constexpr double kMinDensityScale = 1e-6;

struct GasState {
  double temperature_k;
  double pressure_pa;
  double density_kgm3;
};

GasState layer_state(const AtmosphereLayer& layer, double h_m) {
  const double dh = h_m - layer.base_geopotential_m;
  if (layer.lapse_rate_kpm == 0.0) {
    const double f = std::exp(-kG0OverR * dh / layer.base_temperature_k);
    return {layer.base_temperature_k, layer.base_pressure_pa * f, layer.base_density_kgm3 * f};
  }
  const double t = layer.base_temperature_k + layer.lapse_rate_kpm * dh;
  const double ratio = t / layer.base_temperature_k;
  const double f = std::pow(ratio, -kG0OverR / layer.lapse_rate_kpm);
  return {t, layer.base_pressure_pa * f, layer.base_density_kgm3 * f / ratio};
}

std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// The noise table's nodes are this fraction of the correlation length apart. Its highest
// wavenumber is 2 / L, so the cubic Hermite error (h^4 / 384 times the fourth derivative, at
// most 12 (2 / L)^4) stays below 4e-10 of a term's amplitude: 4e-12 of the density at 3 %
// noise, far under any figure the flight depends on, for a few operations a sample instead of
// twelve cosines.
constexpr double kNodeSpacingPerCorrelation = 1.0 / 200.0;
// Above this the air is a vacuum to every vessel; the rare sample up there is summed exactly.
constexpr double kNoiseTableTopM = 500000.0;
// A correlation length so short that the table would be large is summed exactly instead.
constexpr std::size_t kMaxNoiseNodes = std::size_t{1} << 16;

}  // namespace

AtmosphereModel::~AtmosphereModel() = default;

OrbiterMarsAtmosphere::OrbiterMarsAtmosphere(AtmosphereDispersion d) : dispersion_(d) {
  AtmosphereLayer base{kLayerBaseM[0], kSurfaceTemperatureK, kLayerLapseKpm[0], kSurfacePressurePa,
                       kSurfaceDensityKgM3};
  layers_[0] = base;
  for (std::size_t i = 1; i < kLayerCount; ++i) {
    const GasState top = layer_state(layers_[i - 1], kLayerBaseM[i]);
    layers_[i] = {kLayerBaseM[i], top.temperature_k, kLayerLapseKpm[i], top.pressure_pa,
                  top.density_kgm3};
  }

  if (!(dispersion_.density_scale >= kMinDensityScale)) {
    dispersion_.density_scale = kMinDensityScale;
  }
  if (!(dispersion_.noise_sigma > 0.0) || !std::isfinite(dispersion_.noise_sigma)) {
    dispersion_.noise_sigma = 0.0;
  }
  if (!(dispersion_.noise_correlation_m >= 1.0)) dispersion_.noise_correlation_m = 1.0;

  // A sum of equal sinusoids with random phases: each carries variance a^2/2, so a = sigma
  // sqrt(2/N) gives variance sigma^2. Spreading the wavenumbers over [0.5, 2]/L (one per
  // stratum, jittered) makes the autocorrelation fall to about 1/e near one correlation length
  // and keeps very long waves out, which would otherwise look like a constant density bias.
  std::uint64_t state = dispersion_.seed;
  const double n = static_cast<double>(kNoiseTerms);
  noise_amplitude_ = dispersion_.noise_sigma * std::sqrt(2.0 / n);
  const double spacing = kNodeSpacingPerCorrelation * dispersion_.noise_correlation_m;
  if ((kNoiseTableTopM - kMinAltitudeM) / spacing < static_cast<double>(kMaxNoiseNodes)) {
    node_spacing_m_ = spacing;
  }
  for (std::size_t i = 0; i < kNoiseTerms; ++i) {
    const double jitter = unit_interval(splitmix64(state));
    const double stratum = (static_cast<double>(i) + jitter) / n;
    noise_wavenumber_rad_per_m_[i] = (0.5 + 1.5 * stratum) / dispersion_.noise_correlation_m;
    noise_phase_rad_[i] = kTwoPi * unit_interval(splitmix64(state));
  }
}

double OrbiterMarsAtmosphere::geopotential_altitude_m(double alt_m) {
  // Written as R (1 - R / (R + z)) so that an infinite altitude gives R rather than inf/inf.
  constexpr double r = kAtmosphereModelRadiusM;
  return r * (1.0 - r / (r + alt_m));
}

std::array<double, 2> OrbiterMarsAtmosphere::noise_sum(double z_m) const {
  std::array<double, 2> sum{0.0, 0.0};
  for (std::size_t i = 0; i < kNoiseTerms; ++i) {
    const double k = noise_wavenumber_rad_per_m_[i];
    const double phase = k * z_m + noise_phase_rad_[i];
    sum[0] += std::cos(phase);
    sum[1] -= k * std::sin(phase);
  }
  return sum;
}

double OrbiterMarsAtmosphere::interpolated_noise_sum(double z_m) const {
  const double h = node_spacing_m_;
  if (!(h > 0.0) || !(z_m < kNoiseTableTopM)) return noise_sum(z_m)[0];
  const double x = (z_m - kMinAltitudeM) / h;
  if (noise_nodes_.empty()) {
    const auto count = static_cast<std::size_t>((kNoiseTableTopM - kMinAltitudeM) / h) + 2;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    noise_nodes_.assign(count, {nan, nan});
  }
  const auto i = static_cast<std::size_t>(x);
  const auto node = [&](std::size_t j) -> const std::array<double, 2>& {
    std::array<double, 2>& n = noise_nodes_[j];
    if (std::isnan(n[0])) n = noise_sum(kMinAltitudeM + static_cast<double>(j) * h);
    return n;
  };
  const std::array<double, 2>& a = node(i);
  const std::array<double, 2>& b = node(i + 1);
  const double s = x - static_cast<double>(i);
  const double s2 = s * s;
  const double r = 1.0 - s;
  return (1.0 + 2.0 * s) * r * r * a[0] + s * r * r * h * a[1] + s2 * (3.0 - 2.0 * s) * b[0] -
         s2 * r * h * b[1];
}

template <class NoiseSum>
double OrbiterMarsAtmosphere::factor(double alt_m, NoiseSum&& noise_sum_at) const {
  const double z = std::max(alt_m, kMinAltitudeM);
  const double noise = noise_amplitude_ > 0.0 ? noise_amplitude_ * noise_sum_at(z) : 0.0;
  return dispersion_.density_scale * std::max(kMinNoiseFactor, 1.0 + noise);
}

double OrbiterMarsAtmosphere::density_factor(double alt_m) const {
  return factor(alt_m, [&](double z) { return interpolated_noise_sum(z); });
}

double OrbiterMarsAtmosphere::exact_density_factor(double alt_m) const {
  return factor(alt_m, [&](double z) { return noise_sum(z)[0]; });
}

AtmosphereSample OrbiterMarsAtmosphere::at_altitude(double alt_m) const {
  const double z = std::max(alt_m, kMinAltitudeM);
  const double h = geopotential_altitude_m(z);
  std::size_t i = kLayerCount - 1;
  while (i > 0 && h < layers_[i].base_geopotential_m) --i;
  const GasState s = layer_state(layers_[i], h);
  const double f = density_factor(z);
  return {s.temperature_k, s.pressure_pa * f, s.density_kgm3 * f,
          std::sqrt(kHeatCapacityRatio * kGasConstant * s.temperature_k)};
}

AtmosphereSample OrbiterMarsAtmosphere::sample(double alt_m, double /*lon_rad*/,
                                               double /*lat_rad*/) const {
  return at_altitude(alt_m);
}

OnboardExponentialAtmosphere::OnboardExponentialAtmosphere(double surface_density_kgm3,
                                                           double scale_height_m)
    : rho0_(surface_density_kgm3), scale_height_m_(scale_height_m) {}

double OnboardExponentialAtmosphere::density_kgm3(double alt_m) const {
  // The manual prints rho = exp(-z/H), which lacks the surface density rho0: without it the
  // formula is not even a density, so rho0 is restored here.
  return rho0_ * std::exp(-alt_m / scale_height_m_);
}

}  // namespace drm1::mars
