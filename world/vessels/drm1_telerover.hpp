// The tele-operated rover (DRM1_telerover, manual sections 1 and 13): unpacked from its cargo
// item on the ground, driven remotely by whoever claims it (no crew), on four wheels from a
// battery. It carries sounding rockets (DRM1_sounding_rocket) and fires them off a rail at its
// back: keys 1/2 lower and raise the rail's launch angle, 3 launches, 4 counts down 20 s to a
// launch (4 again cancels), 5 loads the next rocket onto the rail.
#pragma once

#include <optional>

#include "world/vessels/wheeled_vessel.hpp"

namespace drm1 {

class Drm1Telerover final : public WheeledVessel {
 public:
  /// Ours (the manual gives none): a 400 kg rover at walking pace on 2 kW and 20 kWh.
  static constexpr double kMassKg = 400.0;
  static constexpr WheelDriveSpec kDrive{1.0, 2e3, 20.0, 0.05, 0.8, 30.0 * kDegToRad, 0.6, 0.6};
  static constexpr FourWheels kWheels{0.8, 0.6, 0.5, 0.25, 0.15, 0.2};
  /// Four rockets: one on the rail and three in the magazine as it is unpacked (4 x 12 kg and
  /// the rover make the cargo item's 450 kg, less its packing).
  static constexpr int kRocketsCarried = 4;
  /// The rail's elevation above the horizon, in steps of 5 deg from 30 to 85 deg: never straight
  /// up over the rover.
  static constexpr double kAngleMinDeg = 30.0;
  static constexpr double kAngleMaxDeg = 85.0;
  static constexpr double kAngleStepDeg = 5.0;
  static constexpr double kAngleDefaultDeg = 75.0;
  static constexpr double kCountdownS = 20.0;
  /// Faster than this over the ground (or under power) the rover is moving: no launch.
  static constexpr double kStillMps = 0.05;
  /// The rail's middle, body axes (z down): at the back, 0.8 m over the centre of mass.
  static inline const Vec3 kRailB{-0.5, 0.0, -0.8};

  explicit Drm1Telerover(std::string name) : WheeledVessel(std::move(name), kDrive) {}
  std::string_view class_name() const override { return "DRM1_telerover"; }
  void set_class_caps() override;
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;
  std::optional<ContactBodyShape> contact_shape() const override;
  double contact_height_m() const override { return kWheels.com_height_m; }
  std::span<const KeyBinding> class_keys() const override;
  void pre_step(StepContext& ctx) override;
  void post_step(StepContext& ctx) override;
  double max_coast_step_s(double now_s) const override;
  std::vector<HudPanel> hud_panels(const WorldServices& world) const override;
  std::vector<ReportExtra> report_extras() const override;
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  std::optional<ReferenceError> resolve_references(WorldServices& world) override;

  /// Keys 1 and 2: the launch angle one step down or up (refused at the limits and while a
  /// countdown runs).
  KeyResult change_angle(double step_deg);
  /// Key 3: fires the rocket on the rail (refused with the reason).
  KeyResult launch(StepContext& ctx);
  /// Key 4: starts the countdown (refused as a launch would be), or cancels the one running.
  KeyResult countdown(StepContext& ctx);
  /// Key 5: the next rocket from the magazine onto the rail.
  KeyResult load_rocket(StepContext& ctx);

  double launch_angle_deg() const { return angle_deg_; }
  bool rocket_loaded() const { return loaded_; }
  int rockets_stowed() const { return stowed_; }
  int rockets_fired() const { return fired_; }
  /// Seconds to the countdown's zero at mission time `now_s`; nothing when none runs.
  std::optional<double> countdown_left_s(double now_s) const;
  /// The name of the rocket fired last (empty before the first).
  const std::string& last_rocket() const { return last_rocket_; }
  static double rocket_mass_kg();

 private:
  /// Why a launch cannot go now; nothing when it can.
  std::optional<std::string> launch_refusal() const;
  void update_rocket_mass();
  std::string countdown_text() const;

  double angle_deg_ = kAngleDefaultDeg;
  int stowed_ = kRocketsCarried - 1;
  bool loaded_ = true;
  int fired_ = 0;
  std::optional<double> countdown_end_s_;      // mission time of the countdown's zero
  std::optional<double> pending_countdown_s_;  // read from a scenario, until the clock is known
  double now_s_ = 0.0;                         // mission time when last stepped or keyed
  std::string last_rocket_;
  std::optional<std::pair<double, double>> rail_clock_;  // RAIL_CLOCK, until the clock is known
};

}  // namespace drm1
