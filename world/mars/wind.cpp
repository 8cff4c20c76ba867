// The dispersed low-level wind profile.
#include "world/mars/wind.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace drm1::mars {

WindModel::~WindModel() = default;

DispersedLowWind::DispersedLowWind(std::uint64_t seed, double max_speed_mps, double ceiling_m)
    : ceiling_m_(ceiling_m) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Uniform in speed up to the maximum: the dispersions quote winds "to 30 m/s".
  speed_ = max_speed_mps * u(rng);
  direction_rad_ = kTwoPi * u(rng);
  veer_rad_ = (u(rng) - 0.5) * kPi;
  gust_phase_ = kTwoPi * u(rng);
}

Vec3 DispersedLowWind::wind_H(double agl, double, double, double t_s) const {
  if (agl >= ceiling_m_) return Vec3::Zero();
  const double h = std::clamp(agl / ceiling_m_, 0.0, 1.0);
  // Strongest a little above the ground, fading to nothing at the ceiling.
  const double profile = std::sin(kPi * (0.15 + 0.85 * h)) / std::sin(kPi * 0.575) * (1.0 - h * h);
  const double gust = 1.0 + 0.1 * std::sin(0.05 * t_s + gust_phase_);
  const double s = std::min(speed_, speed_ * std::clamp(profile, 0.0, 1.0) * gust);
  const double dir = direction_rad_ + veer_rad_ * h;
  // Direction the wind blows toward, from north.
  return {s * std::cos(dir), s * std::sin(dir), 0.0};
}

}  // namespace drm1::mars
