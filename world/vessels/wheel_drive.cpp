// The drive control of wheeled vessels, within power, grip, top speed and charge.
#include "world/vessels/wheel_drive.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"

namespace drm1 {
namespace {

/// Below this the power limit gives way to the grip limit (a motor's stall torque).
constexpr double kPowerLimitFromMps = 0.5;

}  // namespace

WheelDrive::WheelDrive(const WheelDriveSpec& spec)
    : spec_(spec), energy_j_(spec.battery_kwh * 3.6e6) {}

KeyResult WheelDrive::set(double throttle, double steer, double brake) {
  if (throttle != 0.0 && has_battery() && energy_j_ <= 0.0)
    return KeyResult::refused("the battery is flat");
  throttle_ = std::clamp(throttle, -1.0, 1.0);
  steer_ = std::clamp(steer, -1.0, 1.0);
  brake_ = std::clamp(brake, 0.0, 1.0);
  return KeyResult::ok();
}

double WheelDrive::force_n(double speed_mps, double weight_n) const {
  if (throttle_ == 0.0 || (has_battery() && energy_j_ <= 0.0)) return 0.0;
  if (speed_mps >= spec_.top_speed_mps) return 0.0;
  const double grip = spec_.traction_share * weight_n;
  const double power = spec_.power_w / std::max(speed_mps, kPowerLimitFromMps);
  return throttle_ * std::min(grip, power);
}

WheelControls WheelDrive::controls(double speed_mps, double weight_n) const {
  WheelControls c;
  c.drive_force_n = force_n(speed_mps, weight_n);
  c.steer_rad = steer_ * spec_.max_steer_rad;
  // Rolling resistance always; the brakes on top.
  c.brake_force_n = (spec_.rolling_resistance + brake_ * spec_.brake_share) * weight_n;
  return c;
}

void WheelDrive::spend(double speed_mps, double weight_n, double dt_s) {
  if (!has_battery()) return;
  const double work = std::abs(force_n(speed_mps, weight_n)) * speed_mps * dt_s / spec_.efficiency;
  energy_j_ = std::max(0.0, energy_j_ - work);
  if (energy_j_ <= 0.0) throttle_ = 0.0;
}

std::optional<double> WheelDrive::range_km(double weight_n) const {
  if (!has_battery()) return std::nullopt;
  const double per_m = spec_.rolling_resistance * weight_n / spec_.efficiency;
  return per_m > 0.0 ? energy_j_ / per_m / 1000.0 : 0.0;
}

bool WheelDrive::load_state_line(std::string_view key, std::string_view value,
                                 std::optional<std::string>& error) {
  if (scenario::key_equals(key, "DRIVE")) {
    double throttle = 0, steer = 0, brake = 0, energy = energy_j_;
    error = scenario::read_record(
        "DRIVE", value, [&](scenario::StateIo& io) { io.values(throttle, steer, brake, energy); });
    if (!error &&
        (std::abs(throttle) > 1.0 || std::abs(steer) > 1.0 || brake < 0.0 || brake > 1.0 ||
         (has_battery() && !(energy >= 0.0 && energy <= spec_.battery_kwh * 3.6e6))))
      error = "DRIVE: expected throttle and steer in -1..1, brake 0..1 and the charge in J";
    if (!error) {
      throttle_ = throttle;
      steer_ = steer;
      brake_ = brake;
      if (has_battery()) energy_j_ = energy;
    }
    return true;
  }
  if (!has_battery() || !scenario::key_equals(key, "ENERGY")) return false;
  std::istringstream in{std::string(value)};
  double kwh = -1.0;
  if (!(in >> kwh) || !(in >> std::ws).eof() || !std::isfinite(kwh) || kwh < 0.0 ||
      kwh > spec_.battery_kwh) {
    std::ostringstream msg;
    msg << "ENERGY: expected the battery's charge in kWh, 0 to " << spec_.battery_kwh << ", got '"
        << value << "'";
    error = msg.str();
  } else {
    set_energy_kwh(kwh);
  }
  return true;
}

void WheelDrive::save_state_lines(std::vector<std::pair<std::string, std::string>>& lines) const {
  if (has_battery()) {
    std::ostringstream o;
    o.precision(17);
    o << energy_kwh();
    lines.emplace_back("ENERGY", o.str());
  }
  // After ENERGY, which it refines.
  double throttle = throttle_, steer = steer_, brake = brake_, energy = energy_j_;
  lines.emplace_back("DRIVE", scenario::record_text([&](scenario::StateIo& io) {
                       io.values(throttle, steer, brake, energy);
                     }));
}

void WheelDrive::add_extras(std::vector<ReportExtra>& out, double speed_mps,
                            double weight_n) const {
  out.push_back({"throttle", throttle_});
  out.push_back({"steer", steer_});
  out.push_back({"brake", brake_});
  out.push_back({"speed_mps", speed_mps});
  out.push_back({"drive_force_n", force_n(speed_mps, weight_n)});
  if (has_battery()) {
    out.push_back({"energy_kwh", energy_kwh()});
    out.push_back({"range_km", *range_km(weight_n)});
  }
}

}  // namespace drm1
