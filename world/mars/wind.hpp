// Winds: the air's velocity relative to the rotating surface, as a truth model the world applies
// to every vessel's aerodynamics (the flight software never reads it).
#pragma once

#include <cstdint>
#include <memory>

#include "world/math.hpp"

namespace drm1::mars {

class WindModel {
 public:
  WindModel() = default;
  WindModel(const WindModel&) = default;
  WindModel& operator=(const WindModel&) = default;
  virtual ~WindModel();
  /// Wind at a point: north, east, up components (m/s), relative to the ground.
  virtual Vec3 wind_H(double alt_above_ground_m, double lon_rad, double lat_rad,
                      double t_s) const = 0;
  /// Still air everywhere: a caller may skip working out where to ask.
  virtual bool calm() const { return false; }
};

/// Still air.
class CalmWind final : public WindModel {
 public:
  Vec3 wind_H(double, double, double, double) const override { return Vec3::Zero(); }
  bool calm() const override { return true; }
};

/// A seeded low-level wind for dispersions: a horizontal wind whose speed and direction vary
/// smoothly with height, from nothing above `ceiling_m` to at most `max_speed_mps` near the
/// ground, plus slow gusts. Same seed, same wind.
class DispersedLowWind final : public WindModel {
 public:
  DispersedLowWind(std::uint64_t seed, double max_speed_mps = 30.0, double ceiling_m = 10000.0);
  Vec3 wind_H(double alt_above_ground_m, double lon_rad, double lat_rad, double t_s) const override;
  double surface_speed_mps() const { return speed_; }

 private:
  double speed_;
  double direction_rad_;
  double veer_rad_;  // how far the direction turns from the ground to the ceiling
  double gust_phase_;
  double ceiling_m_;
};

/// Another model's wind times a factor (the Monte Carlo's climate wind, README "Monte Carlo").
class ScaledWind final : public WindModel {
 public:
  ScaledWind(std::unique_ptr<WindModel> inner, double factor)
      : inner_(std::move(inner)), factor_(factor) {}
  Vec3 wind_H(double alt_above_ground_m, double lon_rad, double lat_rad,
              double t_s) const override {
    return factor_ * inner_->wind_H(alt_above_ground_m, lon_rad, lat_rad, t_s);
  }
  const WindModel& inner() const { return *inner_; }
  double factor() const { return factor_; }

 private:
  std::unique_ptr<WindModel> inner_;
  double factor_;
};

}  // namespace drm1::mars
