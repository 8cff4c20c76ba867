// Mars atmosphere: Orbiter's 2006 layered truth model with dispersions, and the on-board model.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "world/mars/constants.hpp"

namespace drm1::mars {

struct AtmosphereSample {
  double temperature_k;
  double pressure_pa;
  double density_kgm3;
  double speed_of_sound_mps;
};

/// The truth-side atmosphere interface; alt_m is height above the reference sphere
/// (kReferenceRadiusM), so a sample needs no terrain.
class AtmosphereModel {
 public:
  AtmosphereModel() = default;
  AtmosphereModel(const AtmosphereModel&) = default;
  AtmosphereModel& operator=(const AtmosphereModel&) = default;
  virtual ~AtmosphereModel();
  virtual AtmosphereSample sample(double alt_m, double lon_rad, double lat_rad) const = 0;
};

/// Monte Carlo knobs. The perturbation multiplies density and pressure alike, so temperature
/// and speed of sound stay those of the nominal model and the gas law still holds.
struct AtmosphereDispersion {
  double density_scale = 1.0;
  std::uint64_t seed = 0;
  double noise_sigma = 0.0;             // standard deviation of the relative perturbation
  double noise_correlation_m = 5000.0;  // altitude over which the perturbation decorrelates
};

/// One layer of the 2006 model; the base state is the top of the layer below.
struct AtmosphereLayer {
  double base_geopotential_m;
  double base_temperature_k;
  double lapse_rate_kpm;  // dT/dh, zero for an isothermal layer
  double base_pressure_pa;
  double base_density_kgm3;
};

/// Orbiter's "2006 Mars model" (MarsAtm2006): the atmosphere the DRM1 add-on was tuned in.
/// Orbiter cuts this module at 100 km; here the top isothermal layer runs on without a cut, so
/// drag fades away instead of stepping to zero, and every value stays positive and finite.
class OrbiterMarsAtmosphere final : public AtmosphereModel {
 public:
  static constexpr std::size_t kLayerCount = 6;
  /// Below this the bottom layer is not extrapolated further: deep enough for any basin floor.
  static constexpr double kMinAltitudeM = -10000.0;
  /// Temperature at the base of the bottom layer (h = 0).
  static constexpr double kSurfaceTemperatureK = 195.0;
  /// Orbiter's density is rho0 * (p / p0) * (T0 / T), and its rho0 (0.020) is about 21 % above
  /// p0 / (kGasConstant T0). So the table obeys the gas law with this constant, not with
  /// kGasConstant; kGasConstant (with gamma) still sets the speed of sound.
  static constexpr double kDensityGasConstant =
      kSurfacePressurePa / (kSurfaceDensityKgM3 * kSurfaceTemperatureK);

  explicit OrbiterMarsAtmosphere(AtmosphereDispersion d = {});

  /// The model is spherically symmetric: longitude and latitude do not matter.
  AtmosphereSample sample(double alt_m, double lon_rad, double lat_rad) const override;
  AtmosphereSample at_altitude(double alt_m) const;

  /// The multiplier the dispersion applies to density and pressure at this altitude.
  double density_factor(double alt_m) const;
  /// The same factor with its noise summed term by term, which density_factor interpolates.
  double exact_density_factor(double alt_m) const;

  std::span<const AtmosphereLayer> layers() const { return layers_; }
  /// As applied: a non-positive scale, sigma or correlation length is raised to a safe minimum.
  const AtmosphereDispersion& dispersion() const { return dispersion_; }

  /// h = z R / (R + z) with R = kAtmosphereModelRadiusM.
  static double geopotential_altitude_m(double alt_m);

 private:
  static constexpr std::size_t kNoiseTerms = 12;

  /// The sum of the noise terms (before the amplitude) and its slope with altitude, exactly.
  std::array<double, 2> noise_sum(double z_m) const;
  /// The same sum from its cubic Hermite interpolant between nodes a small fraction of the
  /// correlation length apart, filled as altitudes are first flown through.
  double interpolated_noise_sum(double z_m) const;
  /// The dispersion's factor at an altitude, with the noise sum that `noise_sum_at` gives.
  template <class NoiseSum>
  double factor(double alt_m, NoiseSum&& noise_sum_at) const;

  std::array<AtmosphereLayer, kLayerCount> layers_{};
  AtmosphereDispersion dispersion_;
  double noise_amplitude_ = 0.0;
  std::array<double, kNoiseTerms> noise_wavenumber_rad_per_m_{};
  std::array<double, kNoiseTerms> noise_phase_rad_{};
  double node_spacing_m_ = 0.0;                             // zero: no table, every sum is exact
  mutable std::vector<std::array<double, 2>> noise_nodes_;  // NaN until first needed
};

/// The flight software's model (DRM1 manual section 11.2): guidance uses this, never the truth.
class OnboardExponentialAtmosphere {
 public:
  explicit OnboardExponentialAtmosphere(double surface_density_kgm3 = kSurfaceDensityKgM3,
                                        double scale_height_m = 10000.0);

  double density_kgm3(double alt_m) const;
  double surface_density_kgm3() const { return rho0_; }
  double scale_height_m() const { return scale_height_m_; }

 private:
  double rho0_;
  double scale_height_m_;
};

}  // namespace drm1::mars
