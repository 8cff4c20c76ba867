// How a wheeled vessel's drive control becomes wheel force: the throttle's share of the power
// (or of the tyres' grip at low speed), none past the top speed or from a flat battery, the
// brakes and the rolling resistance, and the battery's charge spent on the wheels' work. The
// rover, the habitat on its wheels and the cargo wheels each hold one with their own figures.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "world/physics/surface_contact.hpp"
#include "world/vessels/description.hpp"
#include "world/vessels/keys.hpp"

namespace drm1 {

struct WheelDriveSpec {
  double top_speed_mps = 1.0;
  double power_w = 10e3;             // to the wheels
  double battery_kwh = 0.0;          // 0: powered from the base (no charge to spend)
  double rolling_resistance = 0.05;  // of the weight, on regolith
  double efficiency = 0.8;           // battery to wheels
  double max_steer_rad = 0.5;
  double traction_share = 0.6;  // grip before the tyres spin, of the weight
  double brake_share = 0.6;
};

class WheelDrive {
 public:
  explicit WheelDrive(const WheelDriveSpec& spec);
  const WheelDriveSpec& spec() const { return spec_; }
  /// The pilot's control, each clamped; refused with a flat battery.
  KeyResult set(double throttle, double steer, double brake);
  void stop() { throttle_ = 0.0; }
  bool powered() const { return throttle_ != 0.0; }
  /// The wheel force now, at `speed_mps` over the ground, for a vessel weighing `weight_n`.
  double force_n(double speed_mps, double weight_n) const;
  WheelControls controls(double speed_mps, double weight_n) const;
  /// Spends the charge for `dt_s` of the wheels' work.
  void spend(double speed_mps, double weight_n, double dt_s);
  bool has_battery() const { return spec_.battery_kwh > 0.0; }
  double energy_kwh() const { return energy_j_ / 3.6e6; }
  void set_energy_kwh(double kwh) { energy_j_ = kwh * 3.6e6; }
  /// How far the charge takes it on the level; nothing on base power.
  std::optional<double> range_km(double weight_n) const;
  /// The scenario lines `ENERGY kWh` (0 to the battery's size) and `DRIVE` (the controls held
  /// and the charge in joules, exactly); false for another key.
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<std::string>& error);
  void save_state_lines(std::vector<std::pair<std::string, std::string>>& lines) const;
  /// `throttle`, `steer`, `brake`, `speed_mps`, `drive_force_n`, and with a battery
  /// `energy_kwh` and `range_km`.
  void add_extras(std::vector<ReportExtra>& out, double speed_mps, double weight_n) const;

 private:
  WheelDriveSpec spec_;
  double throttle_ = 0.0;
  double steer_ = 0.0;
  double brake_ = 0.0;
  double energy_j_;
};

}  // namespace drm1
