// The DRM1 landers (cargo lander DRM1_cargo, habitat lander DRM1_habitat) in their 10 m biconic
// aeroshells: parts and mass budgets of the manual's section 4, configuration keys and fuel
// rules of its section 6, retro rockets, hover engines and RCS.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "world/vessels/vessel.hpp"

namespace drm1 {

/// Fourth CARGO value of the cargo lander, third of the habitat: section 6.
enum class AeroshellState { Released = 0, Attached = 1, WithConnector = 2 };

/// Where a lander means to land: a named base or vessel, or a longitude and latitude.
struct LandingTarget {
  std::string name;        // empty when given by coordinates
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  bool resolved = false;   // coordinates known (a vessel target is resolved by the world)
};

class Drm1Lander : public Vessel {
 public:
  // Tank indices, as PRPLEVEL numbers them.
  static constexpr int kLanderTank = 0;
  static constexpr int kAeroshellTank = 1;

  explicit Drm1Lander(std::string name) : Vessel(std::move(name)) {}

  void set_class_caps() override;
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void finish_load() override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  std::span<const KeyBinding> class_keys() const override;
  AeroForces aerodynamics(const AeroInput& in) const override;
  double contact_height_m() const override;
  double crash_speed_mps() const override { return 4.0; }

  AeroshellState aeroshell() const { return aeroshell_; }
  void set_aeroshell(AeroshellState s);
  bool engine_doors_open() const { return doors_open_; }
  void set_engine_doors(bool open);
  const std::optional<LandingTarget>& target() const { return target_; }
  void set_target(LandingTarget t) { target_ = std::move(t); }
  /// Refills every tank to capacity: the manual's "magic fuel tank refill" (key s).
  void refill_tanks();

 protected:
  /// The class's configuration values after the aeroshell flag, and how many there are.
  virtual int config_value_count() const = 0;
  virtual void apply_config(const std::array<int, 4>& values) = 0;
  virtual std::array<int, 4> current_config() const = 0;
  virtual void add_payload_parts() = 0;
  /// Propellant capacity of the lander's own tank under the current configuration.
  virtual double lander_tank_capacity_kg() const = 0;

  std::string config_keyword_ = "CARGO";  // the manual uses both CARGO and CONFIG

 private:
  AeroshellState aeroshell_ = AeroshellState::Attached;
  bool doors_open_ = false;
  std::optional<LandingTarget> target_;
};

class Drm1CargoLander final : public Drm1Lander {
 public:
  using Drm1Lander::Drm1Lander;
  std::string_view class_name() const override { return "DRM1_cargo"; }
  bool fuel_flag() const { return fuel_flag_; }
  bool rover_stowed() const { return rover_stowed_; }
  bool mav_stowed() const { return mav_stowed_; }
  double cargo_kg() const { return cargo_kg_; }
  void finish_load() override;
  /// CARGO's fuel flag 0 means no fuel, whatever PRPLEVEL says.
  void set_propellant_level(int tank, double level) override;

 protected:
  int config_value_count() const override { return 4; }
  void apply_config(const std::array<int, 4>& values) override;
  std::array<int, 4> current_config() const override;
  void add_payload_parts() override;
  double lander_tank_capacity_kg() const override;

 private:
  bool fuel_flag_ = true;
  bool rover_stowed_ = true;
  bool mav_stowed_ = true;
  double cargo_kg_ = 0.0;  // UCGO cargo on board (the catalogue comes with the cargo work)
};

class Drm1Habitat final : public Drm1Lander {
 public:
  using Drm1Lander::Drm1Lander;
  std::string_view class_name() const override { return "DRM1_habitat"; }
  bool wheels_stowed() const { return wheels_stowed_; }
  bool passage_stowed() const { return passage_stowed_; }

 protected:
  int config_value_count() const override { return 3; }
  void apply_config(const std::array<int, 4>& values) override;
  std::array<int, 4> current_config() const override;
  void add_payload_parts() override;
  double lander_tank_capacity_kg() const override;

 private:
  bool wheels_stowed_ = true;
  bool passage_stowed_ = true;
};

}  // namespace drm1
