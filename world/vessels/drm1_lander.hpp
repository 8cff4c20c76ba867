// The DRM1 landers (cargo lander DRM1_cargo, habitat lander DRM1_habitat) in their 10 m biconic
// aeroshells: parts and mass budgets of the manual's section 4, configuration keys and fuel
// rules of its section 6, retro rockets, hover engines and RCS.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "world/gnc/nav_state.hpp"
#include "world/gnc/wind_profile.hpp"
#include "world/vessels/dispersible.hpp"
#include "world/vessels/vessel.hpp"
#include "world/vessels/wheel_drive.hpp"

namespace drm1 {

class EdlAutopilot;
namespace scenario {
class StateIo;
}

/// Fourth CARGO value of the cargo lander, third of the habitat: section 6.
enum class AeroshellState { Released = 0, Attached = 1, WithConnector = 2 };

/// Where a lander means to land: a named base or vessel, or a longitude and latitude.
struct LandingTarget {
  std::string name;  // empty when given by coordinates
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  bool resolved = false;  // coordinates known (a vessel target is resolved by the world)
};

/// What the arrow keys change (key w cycles): section 8 and 9 of the manual.
enum class ArrowFunction {
  Camera,
  CentreOfMass,
  ChuteAltitude,
  DescentRate,
  TargetBase,
  TargetVessel
};
std::string_view to_string(ArrowFunction f);

class Drm1Lander : public Vessel, public Dispersible {
 public:
  // Tank indices, as PRPLEVEL numbers them.
  static constexpr int kLanderTank = 0;
  static constexpr int kAeroshellTank = 1;

  explicit Drm1Lander(std::string name);
  ~Drm1Lander() override;

  void pre_step(StepContext& ctx) override;
  void on_touchdown(bool crashed, const Telemetry& impact, StepContext& ctx) override;
  void on_ground_contact(StepContext& ctx) override;
  std::optional<ContactBodyShape> contact_shape() const override;
  double max_coast_step_s(double now_s) const override;

  // ---- EDL hardware ------------------------------------------------------------------------
  /// Centre-of-mass shift along the heat shield (m): it sets the aerodynamic trim angle.
  double com_offset_m() const { return com_offset_m_; }
  void set_com_offset(double m);
  /// Trim angle of attack for the current CoM shift (about 40 deg at the nominal -0.2 m).
  double trim_aoa_rad() const;
  static double trim_aoa_for_com(double com_offset_m);
  static double com_for_trim_aoa(double aoa_rad);
  bool flipping() const { return flip_started_s_ >= 0.0 && !flipped_; }
  bool flipped() const { return flipped_; }
  bool chutes_deployed() const { return chute_deployed_s_ >= 0.0; }
  /// The manual's parachute wind option (the entry HUD's `wind`, key shift-k, CHUTE_WIND): on
  /// (the default), the canopies pull against the air's velocity, so they drift with the wind;
  /// off, against the velocity over the ground, as in still air. The shell is always in the wind.
  bool chute_wind() const { return chute_wind_; }
  KeyResult toggle_chute_wind();
  /// The entry program's wind profile (control `wind_profile`, WIND_PROFILE lines); null: none.
  const WindProfile* wind_profile() const;
  KeyResult set_wind_profile(const WindProfile* profile) override;
  bool backplate_attached() const;
  bool legs_deployed() const { return legs_deployed_; }
  /// Each press of j jettisons the next item: connector, backplate, aeroshell (releasing the
  /// lander), then deploys the legs.
  KeyResult jettison_next(StepContext& ctx);
  KeyResult start_backflip(StepContext& ctx);
  KeyResult deploy_chutes(StepContext& ctx);
  KeyResult jettison_connector(StepContext& ctx);
  KeyResult jettison_backplate(StepContext& ctx);
  KeyResult release_lander(StepContext& ctx);
  KeyResult deploy_legs(StepContext& ctx);
  /// Key 6 (the manual's "deploy pressurised rover, deploy habitat wheels").
  virtual KeyResult surface_deploy(StepContext& ctx);
  /// Key j once the legs are down (the habitat releases its cargo wheels).
  virtual KeyResult jettison_after_legs(StepContext& ctx);
  /// Key 0 (the manual's "launch MAV, extend habitat passage"): the habitat's passageway.
  virtual KeyResult toggle_passage(StepContext& ctx);

  // ---- attitude during entry and descent ---------------------------------------------------
  /// Current angle of attack and bank (lift to the right positive) against the air.
  double angle_of_attack_rad() const;
  double bank_angle_rad() const;
  /// Holds a bank angle about the air-relative velocity with the RCS (entry guidance).
  void set_bank_command(std::optional<double> bank_rad) { bank_command_ = bank_rad; }
  const std::optional<double>& bank_command() const { return bank_command_; }
  /// Holds an attitude with the RCS (powered descent).
  void set_attitude_command(std::optional<Quat> q_NB) { attitude_command_ = q_NB; }
  /// Lateral RCS translation request (entry programme 3), -1..1 along body y.
  void set_lateral_rcs(double u) { lateral_rcs_ = u; }

  // ---- flight computers --------------------------------------------------------------------
  EdlAutopilot& autopilot() { return *autopilot_; }
  const EdlAutopilot& autopilot() const { return *autopilot_; }
  ArrowFunction arrow_function() const { return arrow_function_; }
  void cycle_arrow_function();
  /// Arrow keys: +1 up/right, -1 down/left.
  KeyResult arrow(int direction, bool horizontal, StepContext& ctx);
  /// Which HUD the lander shows: 'q' deorbit, 'e' entry/descent, 0 none.
  char hud_page() const { return hud_page_; }
  void set_hud_page(char page) { hud_page_ = page; }
  /// What the flight computer believes the lander and what it carries weigh, and how they are
  /// spread: its mass table (each part's budget; it cannot weigh them), the propellant it gauges,
  /// and its children as loaded. Never the truth parts a Monte Carlo disperses.
  MassProperties flight_computer_mass_properties() const;
  /// The bank its deorbit plans the entry on: lift held in reserve, so that guidance can
  /// stretch a steep entry in dense air as well as shorten a shallow one by banking.
  virtual double deorbit_planning_bank_rad() const = 0;
  /// Target as the flight software sees it: coordinates and the ground elevation there.
  std::optional<GroundTarget> ground_target(const WorldServices& world) const;

  // ---- Dispersible: Monte Carlo's handle on the truth vehicle -------------------------------
  void apply_dispersion(const VehicleDispersion& d) override;
  const VehicleDispersion& dispersion() const override { return dispersion_; }
  bool in_guided_entry() const override;
  double chute_agl_m() const override;
  double landing_propellant_kg() const override { return tanks()[kLanderTank].mass_kg; }
  Dispersible* dispersible() override { return this; }

  // ---- how the lander describes itself (drm1_lander_describe.cpp) --------------------------
  std::vector<HudPanel> hud_panels(const WorldServices& world) const override;
  LandingReport landing_report(const WorldServices& world) const override;
  std::vector<ReportExtra> report_extras() const override;
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;
  /// A TARGET naming a base gets its coordinates; one naming neither a base nor a vessel of
  /// the scenario is refused.
  std::optional<ReferenceError> resolve_references(WorldServices& world) override;

  // ---- what the run report adds for a lander -----------------------------------------------
  std::optional<double> release_miss_m() const { return release_miss_m_; }
  /// Where the lander was released (longitude, latitude, altitude).
  const std::optional<mars::Geo>& release_geo() const { return release_geo_; }
  const std::optional<TouchdownRecord>& touchdown_record() const { return touchdown_; }

  void set_class_caps() override;
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void finish_load() override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  std::span<const KeyBinding> class_keys() const override;
  AeroForces aerodynamics(const AeroInput& in) const override;
  double contact_height_m() const override;
  double crash_speed_mps() const override;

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
  /// The largest value the `i`-th CARGO value takes (the aeroshell's 2, the flags' 1).
  virtual int config_value_max(int i) const { return i == config_value_count() - 1 ? 2 : 1; }
  virtual void apply_config(const std::array<int, 4>& values) = 0;
  virtual std::array<int, 4> current_config() const = 0;
  virtual void add_payload_parts() = 0;
  /// Propellant capacity of the lander's own tank under the current configuration.
  virtual double lander_tank_capacity_kg() const = 0;

  std::string config_keyword_ = "CARGO";  // the manual uses both CARGO and CONFIG

 private:
  std::string part_name(std::string_view suffix, WorldServices& world) const;
  void spawn_part(int kind, std::string_view suffix, const Vec3& dv_B, StepContext& ctx);
  /// After release the lander's own axes become the body axes (engines down, along -z);
  /// `rotate_state` also turns the attitude (in flight; a loaded vessel gets its own).
  void rebase_to_lander_axes(bool rotate_state);
  void control_attitude(StepContext& ctx);
  /// The EDL_STATE record: the shell's flip and canopies, the attitude commands, the HUD's
  /// selections and the landing figures.
  void exchange_edl_state(scenario::StateIo& io);
  /// A lander loaded on the surface out of its shell stands on its legs.
  void legs_deployed_on_load() { legs_deployed_ = true; }

  AeroshellState aeroshell_ = AeroshellState::Attached;
  bool doors_open_ = false;
  std::optional<LandingTarget> target_;
  double com_offset_m_ = -0.2;
  double flip_started_s_ = -1.0;
  bool flipped_ = false;
  double chute_deployed_s_ = -1.0;
  bool chute_wind_ = true;
  std::vector<WindProfileSample> loaded_profile_;  // WIND_PROFILE lines until finish_load
  std::string wind_profile_error_;                 // why they made no profile (resolve_references)
  double now_s_ = 0.0;  // mission time at the start of the step (aerodynamics reads it)
  bool legs_deployed_ = false;
  std::optional<double> bank_command_;
  std::optional<Quat> attitude_command_;
  double lateral_rcs_ = 0.0;
  std::unique_ptr<EdlAutopilot> autopilot_;
  ArrowFunction arrow_function_ = ArrowFunction::Camera;
  char hud_page_ = 0;
  std::optional<double> release_miss_m_;
  std::optional<mars::Geo> release_geo_;
  std::optional<TouchdownRecord> touchdown_;
  VehicleDispersion dispersion_;
  std::optional<VehicleDispersion> loaded_dispersion_;  // a DISPERSION line, until finish_load
  /// The parts' budgets as built, by part name, kept when a dispersion changes the truth parts.
  std::vector<std::pair<std::string, double>> mass_table_kg_;
  mutable Kept<MassProperties> flight_computer_mass_;  // by mass_version()
  mutable Kept<MassSum> flight_computer_parts_;        // the table's parts, by parts_generation()
  mutable Kept<std::pair<double, double>> trim_cos_sin_;  // by the trim angle's bits
};

class Drm1CargoLander final : public Drm1Lander {
 public:
  using Drm1Lander::Drm1Lander;
  std::string_view class_name() const override { return "DRM1_cargo"; }
  /// Lift-up, about 3 % of its Monte Carlo landings (entries 0.16-0.22 deg steep) fell 10-130 km
  /// short; 15 and 25 deg still left some short, 35 none in 200 (README, Monte Carlo).
  double deorbit_planning_bank_rad() const override { return 35.0 * kDegToRad; }
  bool fuel_flag() const { return fuel_flag_; }
  bool rover_stowed() const { return rover_stowed_; }
  bool mav_stowed() const { return mav_stowed_; }
  double cargo_kg() const { return cargo_kg_; }
  void finish_load() override;
  void attachment_event(int point, Vessel* child) override;
  /// Creates the stowed MAV and rover (attached) or the deployed rover (parked beside), unless
  /// the scenario holds them already.
  void populate(World& world) override;
  KeyResult surface_deploy(StepContext& ctx) override;
  /// Child points, in the order the scenario's ATTACHED lines number them.
  static constexpr int kRoverPoint = 0;
  static constexpr int kMavPoint = 1;
  /// How far to the side a deployed rover is parked.
  static constexpr double kRoverParkingM = 14.0;
  /// Where the deployed rover parks: level beside the lander, off its right-hand legs.
  SurfaceFix rover_parking() const;
  /// CARGO's fuel flag 0 means no fuel, whatever PRPLEVEL says.
  void set_propellant_level(int tank, double level) override;
  std::vector<ReportExtra> report_extras() const override;
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;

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
  /// Ours (the manual gives none): the wheel frame's share of the habitat's dry mass, and how
  /// the habitat drives on it, slowly, on the base's power.
  static constexpr double kWheelsKg = 1500.0;
  static constexpr WheelDriveSpec kDrive{0.5, 20e3, 0.0, 0.05, 0.8, 20.0 * kDegToRad, 0.6, 0.6};
  /// The connecting passageway (ours; the manual shows it but gives no figures): a 2 m tube
  /// from the upper deck out along the nose, its seal 9 m from the centre of mass, so that two
  /// habitats nose to nose 18 m apart meet. A flexible bellows: it seals within 0.5 m and 10
  /// degrees of its mate, at rest or closing at up to 0.2 m/s (the default docking speed).
  static constexpr double kPassageReachM = 9.0;
  static constexpr double kPassageDeckM = 2.2;  // over the centre of mass (the renderer's tube)
  static constexpr int kPassagePort = 0;

  using Drm1Lander::Drm1Lander;
  std::string_view class_name() const override { return "DRM1_habitat"; }
  /// Wheels down: six wheels where its legs stand; otherwise its legs.
  std::optional<ContactBodyShape> contact_shape() const override;
  KeyResult surface_deploy(StepContext& ctx) override;
  KeyResult jettison_after_legs(StepContext& ctx) override;
  KeyResult drive(double throttle, double steer, double brake) override;
  std::optional<WheelControls> wheel_controls() const override;
  bool moving_on_surface() const override;
  /// Key 0: extends the passageway, or undocks it and draws it in.
  KeyResult toggle_passage(StepContext& ctx) override;
  void dock_event(int port, Vessel* mate) override;
  /// The lander's lines and its wheels' DRIVE.
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  /// The vessel its passageway is sealed to; empty when none.
  const std::string& passage_mate() const { return passage_mate_; }
  void pre_step(StepContext& ctx) override;
  double max_coast_step_s(double now_s) const override;
  bool wheels_down() const { return !wheels_stowed_ && !wheels_released_; }
  bool wheels_released() const { return wheels_released_; }
  /// 35 deg, as the cargo lander: lift-up (the manual's plan) left 6 in 200 dispersed entries
  /// 40-134 km short. Its crashes on 35 deg were its powered descent's, since fixed (README).
  double deorbit_planning_bank_rad() const override { return 35.0 * kDegToRad; }
  bool wheels_stowed() const { return wheels_stowed_; }
  bool passage_stowed() const { return passage_stowed_; }
  std::vector<ReportExtra> report_extras() const override;
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;

 protected:
  int config_value_count() const override { return 3; }
  /// The wheels: 1 stowed, 0 down (the manual's), 2 released as the cargo wheels (ours).
  int config_value_max(int i) const override { return i == 1 ? 1 : 2; }
  void apply_config(const std::array<int, 4>& values) override;
  std::array<int, 4> current_config() const override;
  void add_payload_parts() override;
  double lander_tank_capacity_kg() const override;

 private:
  double weight_n() const;
  void set_passage(bool stowed);
  bool wheels_stowed_ = true;
  bool wheels_released_ = false;  // CARGO's first value 2 (ours): the frame drives on its own
  bool passage_stowed_ = true;
  std::string passage_mate_;
  WheelDrive drive_{kDrive};
};

}  // namespace drm1
