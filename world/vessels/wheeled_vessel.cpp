// The wheeled vessels' drive, in one place.
#include "world/vessels/wheeled_vessel.hpp"

#include "world/physics/gravity.hpp"

namespace drm1 {

WheeledVessel::WheeledVessel(std::string name, const WheelDriveSpec& spec)
    : Vessel(std::move(name)), drive_(spec) {}

ContactBodyShape WheeledVessel::four_wheel_shape(const FourWheels& w) const {
  const MassProperties mp = mass_properties();
  ContactBodyShape s;
  s.mass_kg = mp.mass_kg;
  s.inertia_B = mp.inertia_B;
  for (double x : {w.wheelbase_half_m, -w.wheelbase_half_m})
    for (double y : {-w.track_half_m, w.track_half_m}) {
      s.feet_B.emplace_back(x, y, w.com_height_m);
      s.wheels.push_back({x > 0.0, true});
    }
  s.foot_radius_m = w.radius_m;
  s.wheel_travel_m = w.travel_m;
  s.leg_damping_ratio = 0.7;  // a car's suspension, not a crushable leg
  return s;
}

void WheeledVessel::add_wheel_parts(std::vector<RenderPart>& parts, const FourWheels& w) {
  const Quat axle(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()));
  for (double x : {-w.wheelbase_half_m, w.wheelbase_half_m})
    for (double y : {-w.track_half_m, w.track_half_m})
      parts.push_back(RenderPart::primitive(
          RenderPart::Shape::Cylinder, Vec3(2 * w.radius_m, 2 * w.radius_m, w.width_m),
          Vec3(x, y, w.com_height_m - w.radius_m), Vec3(0.2, 0.2, 0.2), axle));
}

double WheeledVessel::weight_n() const {
  return mass_kg() * gravity_accel(state_.r_N).norm();
}

std::optional<WheelControls> WheeledVessel::wheel_controls() const {
  if (!landed()) return std::nullopt;
  return drive_.controls(telemetry().v_horizontal_mps, weight_n());
}

KeyResult WheeledVessel::drive(double throttle, double steer, double brake) {
  if (!landed()) return KeyResult::refused("'" + name() + "' is not on the ground");
  return drive_.set(throttle, steer, brake);
}

bool WheeledVessel::moving_on_surface() const {
  return landed() && drive_.powered();
}

void WheeledVessel::pre_step(StepContext& ctx) {
  drive_.spend(telemetry().v_horizontal_mps, weight_n(), ctx.dt_s);
}

double WheeledVessel::max_coast_step_s(double now_s) const {
  if (moving_on_surface()) return 0.0;
  return Vessel::max_coast_step_s(now_s);
}

bool WheeledVessel::load_state_line(std::string_view key, std::string_view value,
                                    std::optional<StateLineError>& error) {
  std::optional<std::string> bad;
  const bool mine = drive_.load_state_line(key, value, bad);
  if (bad) error = StateLineError{*bad};
  return mine;
}

void WheeledVessel::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  drive_.save_state_lines(lines);
}

std::vector<ReportExtra> WheeledVessel::report_extras() const {
  std::vector<ReportExtra> out;
  drive_.add_extras(out, telemetry().v_horizontal_mps, weight_n());
  return out;
}

}  // namespace drm1
