// The vessel interface, modelled on Orbiter's VESSEL2 callbacks (class caps, load/save state,
// pre/post step, buffered key, dock event), and the 6-DOF rigid body every vessel carries.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "world/gnc/nav_modes.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"
#include "world/physics/surface_contact.hpp"
#include "world/vessels/cargo.hpp"
#include "world/vessels/crew.hpp"
#include "world/vessels/description.hpp"
#include "world/vessels/joints.hpp"
#include "world/vessels/kept.hpp"
#include "world/vessels/keys.hpp"
#include "world/vessels/parts.hpp"

namespace drm1 {

/// Longest coast chunk the world takes; shorter when a vessel's max_coast_step_s asks.
inline constexpr double kMaxCoastChunkS = 10.0;

namespace mars {
class AtmosphereModel;
class WindModel;
}  // namespace mars
class Vessel;
class World;
class Effector;
class Dispersible;
class WindProfile;
struct HudPanel;

enum class FlightStatus { Landed, Orbiting, Flying, Crashed };
std::string_view to_string(FlightStatus s);

/// Translational and rotational state: body B relative to the inertial frame N.
struct RigidState {
  Vec3 r_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Quat q_NB = Quat::Identity();  // rotates body components into N components
  Vec3 w_B = Vec3::Zero();       // angular rate of B relative to N, body components
};

/// Where a landed vessel stands: it rides the planet's rotation until it lifts off.
struct SurfaceFix {
  double lon_rad = 0.0;
  double lat_rad = 0.0;
  double heading_rad = 0.0;  // direction of the body x axis, from north, east positive
};

/// Air data a vessel's aerodynamic model sees.
struct AeroInput {
  Vec3 airspeed_B = Vec3::Zero();  // velocity of the vessel through the air, body axes
  /// Velocity over the ground, body axes: airspeed_B plus the wind (a lander whose parachutes'
  /// wind option is off flies its canopies on it, as in still air).
  Vec3 ground_velocity_B = Vec3::Zero();
  double density_kgm3 = 0.0;
  double speed_of_sound_mps = 1.0;
  double dynamic_pressure_pa = 0.0;
  double mach = 0.0;
  Vec3 w_B = Vec3::Zero();            // body rates, for aerodynamic damping
  Vec3 up_B = Vec3::Zero();           // local vertical in body axes
  Mat3 inertia_B = Mat3::Identity();  // the vessel's, this step (no need to sum the parts again)
};
struct AeroForces {
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();  // about the centre of mass
};

/// Derived quantities after each step: what instruments read, what reports print.
struct Telemetry {
  mars::Geo geo;
  double agl_m = 0.0;
  double v_vertical_mps = 0.0;      // relative to the surface, up positive
  double v_horizontal_mps = 0.0;    // relative to the surface
  Vec3 v_surface_H = Vec3::Zero();  // north, east, up
  double airspeed_mps = 0.0;
  double dynamic_pressure_pa = 0.0;
  double mach = 0.0;
  double acceleration_g = 0.0;  // non-gravitational, as an accelerometer reads it
  Vec3 accel_nongrav_N = Vec3::Zero();
  double peak_g = 0.0;  // the largest acceleration_g so far
  double peak_g_t_s = 0.0;
};

struct WorldEvent {
  double t_s = 0.0;
  std::string vessel;
  std::string event;
  double alt_m = 0.0;
  double agl_m = 0.0;
  double speed_mps = 0.0;  // relative to the surface
  std::string other;       // the second vessel of an attach, detach, dock or undock, or an EVA
  std::string crew;        // the crew member a crew event is about
  std::string reason;      // why, where the event says (crew_died)
};

/// What a vessel may ask of the world while it steps.
class WorldServices {
 public:
  virtual ~WorldServices() = default;
  virtual double mission_time_s() const = 0;
  virtual double mjd() const = 0;
  virtual const mars::MarsFrames& frames() const = 0;
  virtual const mars::AtmosphereModel& atmosphere() const = 0;
  /// The truth wind the effectors fly in (classes that model their own air loads read it).
  virtual const mars::WindModel& wind() const = 0;
  virtual void emit_event(const Vessel& v, std::string_view event) = 0;
  /// Undocks every port of `v` (Orbiter's ctrl+D); returns how many were undocked.
  virtual int undock_all(Vessel& v) = 0;
  virtual Vessel* find_vessel(std::string_view name) = 0;
  virtual const Vessel* vessel_named(std::string_view name) const = 0;
  /// Adds a vessel (a jettisoned part) at the end of the current step.
  virtual void spawn(std::unique_ptr<Vessel> v) = 0;
  /// An event about a crew member (`other`: the second vessel, if any).
  virtual void emit_crew_event(const Vessel& v, std::string_view event, std::string_view crew,
                               std::string_view other = {}, std::string_view reason = {}) = 0;
  /// The crew actions a key asks for (world_crew.cpp), answered as UMMu does.
  virtual CrewResult crew_add(Vessel& v, const CrewMember& m) = 0;
  virtual CrewResult set_airlock(Vessel& v, bool open) = 0;
  virtual CrewResult crew_eva(Vessel& from, std::string_view member) = 0;
  virtual CrewResult crew_board_nearest(Vessel& walker) = 0;
  virtual CrewResult crew_refill(Vessel& walker) = 0;
  /// The cargo actions a key asks for (world_cargo.cpp), answered as UCGO does. An empty `item`
  /// means the nearest item (grapple) or the last one grappled (release).
  virtual ActionResult cargo_add(Vessel& at, std::string_view catalogue_id) = 0;
  virtual ActionResult grapple(Vessel& carrier, std::string_view item) = 0;
  virtual ActionResult cargo_release(Vessel& carrier, std::string_view item) = 0;
  /// Lets a held vessel go and stands it on the ground at (lon, lat), facing `heading` (a rover
  /// deployed from its lander); `detached` and `set_down`.
  virtual ActionResult set_down(Vessel& child, double lon_rad, double lat_rad,
                                double heading_rad) = 0;
  /// Adds a new vessel standing on the ground at (lon, lat) now (`created`): what a vessel
  /// releases onto the surface (a habitat's cargo wheels). Throws for a taken name.
  virtual Vessel& add_on_ground(std::unique_ptr<Vessel> v, double lon_rad, double lat_rad,
                                double heading_rad) = 0;
};

struct StepContext {
  WorldServices& world;
  double dt_s = 0.0;
};

/// Refusal of a scenario line by a vessel class; the loader adds file and line.
struct StateLineError {
  std::string message;
};

class Vessel {
 public:
  explicit Vessel(std::string name);
  virtual ~Vessel();
  Vessel(const Vessel&) = delete;
  Vessel& operator=(const Vessel&) = delete;

  // ---- the callbacks a vessel class implements -------------------------------------------
  virtual std::string_view class_name() const = 0;
  /// Defines parts, tanks, thrusters, RCS. Called once, before any state is loaded.
  virtual void set_class_caps() {}
  /// Consumes a class-specific scenario line (CARGO, CONFIG ...). Returns false when the key is
  /// not the class's; sets `error` when the key is the class's but the value is bad.
  virtual bool load_state_line(std::string_view key, std::string_view value,
                               std::optional<StateLineError>& error);
  /// Called when every line of the vessel's block has been read.
  virtual void finish_load() {}
  /// PRPLEVEL: fill tank `tank` to `level` (0..1) of its capacity. Classes may veto.
  virtual void set_propellant_level(int tank, double level);
  /// Appends the class-specific lines to a save.
  virtual void save_state(std::vector<std::pair<std::string, std::string>>& lines) const;
  virtual void pre_step(StepContext& ctx);
  virtual void post_step(StepContext& ctx);
  /// A port docked (mate set) or undocked (mate null).
  virtual void dock_event(int port, Vessel* mate);
  /// A child was attached at (child set) or detached from (child null) one of the class's child
  /// points.
  virtual void attachment_event(int point, Vessel* child);
  /// Called once the vessel is in a world with the rest of its scenario: a class creates the
  /// vessels it carries (a stowed rover) unless the scenario already holds them.
  virtual void populate(World& world);
  /// Legs or wheels for the Bullet contact model; nothing means the simple touchdown check.
  virtual std::optional<ContactBodyShape> contact_shape() const { return std::nullopt; }
  /// First touch of the ground (a contact light): engines usually stop here.
  virtual void on_ground_contact(StepContext& ctx);
  /// The world found the vessel on the ground: `impact` holds the speeds it arrived with.
  virtual void on_touchdown(bool crashed, const Telemetry& impact, StepContext& ctx);
  /// The class's own keys, consulted before Orbiter's default flight keys.
  virtual std::span<const KeyBinding> class_keys() const { return {}; }
  virtual AeroForces aerodynamics(const AeroInput& in) const;
  /// Height of the centre of mass above flat ground when the vessel stands on it.
  virtual double contact_height_m() const { return 2.0; }
  /// Touchdown speed (m/s, relative to the ground) above which a landing is a crash.
  virtual double crash_speed_mps() const { return 5.0; }
  /// Longest coast the vessel's own logic tolerates from mission time `now_s`: its next
  /// decision, so that each decision falls on the same step however the world is advanced.
  virtual double max_coast_step_s(double now_s) const;

  // ---- how the class describes itself to server, renderer and scenario loader ------------
  // (world/vessels/description.hpp): they never name a concrete class.
  /// The HUD panels the class shows now; none: the class has no HUD.
  virtual std::vector<HudPanel> hud_panels(const WorldServices& world) const;
  /// The vessel record's landing figures (target, release miss, touchdown); empty by default.
  virtual LandingReport landing_report(const WorldServices& world) const;
  /// The vessel record's class-specific `extras`, in the order the class lists them.
  virtual std::vector<ReportExtra> report_extras() const { return {}; }
  /// What the renderer draws now; by default the mesh it knows under the class name (or its
  /// generic box when it knows none).
  virtual std::vector<RenderPart> render_parts(const WorldServices& world) const;
  /// A refusal by `resolve_references`: `key` names the scenario line it is about.
  struct ReferenceError {
    std::string key;
    std::string message;
  };
  /// Called once every vessel of a scenario is in the world: names of other vessels or of
  /// sites (a landing target) can be resolved now.
  virtual std::optional<ReferenceError> resolve_references(WorldServices& world);
  /// The truth-model dispersions Monte Carlo may apply; null when the class takes none.
  virtual Dispersible* dispersible() { return nullptr; }

  // ---- crew (world/vessels/crew.hpp) ---------------------------------------------------------
  /// The seats and airlock the class declared (enable_cabin); null for one that carries nobody.
  const CrewCabin* cabin() const { return cabin_ ? &*cabin_ : nullptr; }
  /// The crew's weight is in the mass: this accessor marks the sum stale, as parts() does.
  CrewCabin* cabin() {
    ++mass_generation_;
    return cabin_ ? &*cabin_ : nullptr;
  }
  /// The stores it is declared with are in the class's dry mass: a change in them (consumption,
  /// a draw from cargo) changes the vessel's mass.
  void enable_cabin(CrewCabin c) {
    c.stores_baseline_kg = c.stores_kg();
    cabin_ = std::move(c);
  }
  /// The member a walker is (a crew member on EVA); null for every other class.
  virtual const CrewMember* on_foot() const { return nullptr; }
  /// A kinematic body that moves itself over the ground (a walker): it stands in a surface
  /// site without a Bullet body.
  virtual bool walks() const { return false; }
  /// The pilot's `walk` control: forward and turn, each -1..1. Refused by classes that do not walk.
  virtual KeyResult walk(double forward, double turn);
  /// Moving over the ground under its own power: the server keeps the warp down meanwhile, and
  /// its site stays awake.
  virtual bool moving_on_surface() const { return false; }
  /// The pilot's `drive` control: throttle -1..1, steer -1..1 (right positive), brake 0..1.
  /// Refused by classes that do not drive.
  virtual KeyResult drive(double throttle, double steer, double brake);
  /// The `control` field `wind_profile`: a measured or forecast wind for the class's flight
  /// computer (null: forget it). Refused by classes that fly no entry program.
  virtual KeyResult set_wind_profile(const WindProfile* profile);
  /// What a wheeled class tells its wheels this step (SurfaceContact's raycast vehicle); nothing
  /// for a class without wheels down.
  virtual std::optional<WheelControls> wheel_controls() const { return std::nullopt; }
  /// The class's HUD panels, and the crew page when key b asked for it.
  std::vector<HudPanel> hud(const WorldServices& world) const;
  /// Adds the crew aboard to a mass sum about the vessel's origin.
  void add_crew_mass(MassSum& sum) const;
  /// The crew keys (m b 7 8 9 p) every vessel with a cabin has.
  static std::span<const KeyBinding> cabin_keys();

  // ---- cargo (world/vessels/cargo.hpp) ------------------------------------------------------
  /// The slots the class declared (enable_cargo_bay); null for one that carries no cargo.
  const CargoBay* cargo_bay() const { return cargo_bay_ ? &*cargo_bay_ : nullptr; }
  CargoBay* cargo_bay() { return cargo_bay_ ? &*cargo_bay_ : nullptr; }
  /// Declares one slot at each position (body axes): a child point kCargoPointId whose items
  /// stand with their floor on it, their z along `down_B` and their x along `forward_B`.
  void enable_cargo_bay(std::span<const Vec3> slot_positions_B, const Vec3& down_B,
                        const Vec3& forward_B, double max_kg, double release_distance_m,
                        double release_bearing_rad);
  /// The item in slot `slot`, or null for a free (or no such) slot.
  const Vessel* in_slot(int slot) const;
  /// Every slot with what is in it (empty without a bay).
  std::vector<CargoSlotView> cargo_slots() const;
  double cargo_carried_kg() const;
  /// The cargo keys (8 9 shift+9 c shift+c); with `with_cabin`, 8 and 9 need ctrl, because the
  /// crew keys keep them.
  static std::span<const KeyBinding> cargo_keys(bool with_cabin);

  // ---- keys ------------------------------------------------------------------------------
  /// Orbiter's buffered-key callback: the tables of key_layers(), first match wins.
  KeyResult consume_key(const KeyPress& key, StepContext& ctx);
  static std::span<const KeyBinding> default_flight_keys();
  /// The class's keys, the crew keys (with a cabin), the cargo keys (with a bay), the default
  /// flight keys: the order a key press consults them, and the order `help` lists them.
  std::vector<std::span<const KeyBinding>> key_layers() const;

  // ---- identity and scenario bookkeeping -------------------------------------------------
  const std::string& name() const { return name_; }
  /// Stable integer id, given by the world when the vessel joins it (0 before).
  int id() const { return id_; }
  void set_id(int id) { id_ = id; }
  /// Lines of the scenario block nobody understood; written back unchanged.
  std::vector<std::pair<std::string, std::string>>& preserved_lines() { return preserved_; }
  const std::vector<std::pair<std::string, std::string>>& preserved_lines() const {
    return preserved_;
  }

  // ---- state -----------------------------------------------------------------------------
  const RigidState& state() const { return state_; }
  void set_state(const RigidState& s) { state_ = s; }
  bool landed() const { return landed_.has_value(); }
  const std::optional<SurfaceFix>& surface_fix() const { return landed_; }
  void set_landed(const SurfaceFix& fix) { landed_ = fix; }
  void lift_off() { landed_.reset(); }
  bool crashed() const { return crashed_; }
  void set_crashed() { crashed_ = true; }
  FlightStatus status() const;
  const Telemetry& telemetry() const { return telemetry_; }
  Telemetry& telemetry() { return telemetry_; }

  // ---- mass and propulsion ---------------------------------------------------------------
  // The mutable accessors of what the mass sum is made of (parts, tanks, held vessels, points
  // and ports) mark it stale: change them through the accessor, and keep no reference to them
  // past a call that reads the mass. Read them through a const reference (std::as_const), or
  // the sums kept are made again: a read on the step's path costs the whole cache.
  std::vector<MassPart>& parts() {
    ++mass_generation_;
    ++parts_generation_;
    return parts_;
  }
  const std::vector<MassPart>& parts() const { return parts_; }
  std::vector<PropellantTank>& tanks() {
    ++mass_generation_;
    return tanks_;
  }
  const std::vector<PropellantTank>& tanks() const { return tanks_; }
  std::vector<Thruster>& thrusters() { return thrusters_; }
  const std::vector<Thruster>& thrusters() const { return thrusters_; }
  RcsSystem& rcs() { return rcs_; }
  const RcsSystem& rcs() const { return rcs_; }
  Controls& controls() { return controls_; }
  const Controls& controls() const { return controls_; }
  /// The vessel's own parts and tanks.
  MassProperties own_mass_properties() const;
  /// The same summed about the vessel's origin (kept for the parts, which seldom change).
  MassSum own_mass_sum() const;
  /// Own parts plus every vessel attached or docked below it: what the vessel weighs and flies as.
  MassProperties mass_properties() const;
  /// `own` combined with every vessel held below this one, where each sits now.
  MassProperties with_children(const MassSum& own) const;
  /// Changes whenever anything the mass sum depends on may have changed, here or in a vessel
  /// held below (the mass is asked for several times a step and changes at most once).
  std::uint64_t mass_version() const;
  /// Changes whenever the parts may have changed.
  std::uint64_t parts_generation() const { return parts_generation_; }
  double mass_kg() const { return mass_properties().mass_kg; }
  double propellant_kg() const;
  /// Sets every thruster of a group to `level` (clamped to 0..1).
  void set_group_level(ThrusterGroup g, double level);
  double group_level(ThrusterGroup g) const;
  /// True while any engine or RCS jet is commanded: such a vessel cannot coast.
  bool under_thrust() const;

  // ---- effectors -------------------------------------------------------------------------
  /// What pushes on the vessel, summed by the world each step: the world puts gravity, the
  /// engines and the air first; a class adds its own (buoyancy, wheels) in set_class_caps.
  std::vector<std::unique_ptr<Effector>>& effectors() { return effectors_; }
  const std::vector<std::unique_ptr<Effector>>& effectors() const { return effectors_; }

  // ---- joints ----------------------------------------------------------------------------
  std::vector<AttachmentPoint>& attachment_points() {
    ++mass_generation_;
    ++joint_generation_;
    return attachment_points_;
  }
  const std::vector<AttachmentPoint>& attachment_points() const { return attachment_points_; }
  std::vector<DockingPort>& docking_ports() {
    ++mass_generation_;
    ++joint_generation_;
    return docking_ports_;
  }
  const std::vector<DockingPort>& docking_ports() const { return docking_ports_; }
  /// The `index`-th point of one kind (to_parent or not), or null.
  const AttachmentPoint* attachment_point(bool to_parent, int index) const;
  /// A vessel held below this one, kept by the world from its relations (which it owns).
  struct Child {
    Vessel* vessel = nullptr;
    bool docked = false;
    int my_index = 0;                     // child point or port of this vessel
    int their_index = 0;                  // to-parent point or port of the child
    std::optional<RelativePose> held_at;  // a flexible dock's pose, kept from its capture
    mutable Kept<RelativePose> pose;      // pose_of's, by the joint's points
  };
  const std::vector<Child>& children() const { return children_; }
  std::vector<Child>& children() {
    ++mass_generation_;
    ++joint_generation_;
    return children_;
  }
  /// Where a child sits in this vessel's body frame, from the joint's points as they are now.
  RelativePose pose_of(const Child& c) const;

  // ---- attitude modes --------------------------------------------------------------------
  NavMode nav_mode() const { return nav_mode_; }
  void set_nav_mode(NavMode m) { nav_mode_ = m; }
  /// Orbiter's RCS mode: 0 off, 1 rotation, 2 translation.
  int rcs_mode() const { return rcs_mode_; }
  void set_rcs_mode(int m) { rcs_mode_ = m; }

  /// Orbiter's AFCMODE and NAVFREQ values, carried through saves.
  int afc_mode = 7;
  std::string navfreq = "0 0";

 protected:
  RigidState state_;

 private:
  std::string name_;
  int id_ = 0;
  std::vector<AttachmentPoint> attachment_points_;
  std::vector<DockingPort> docking_ports_;
  std::vector<Child> children_;
  std::vector<std::unique_ptr<Effector>> effectors_;
  std::optional<SurfaceFix> landed_;
  bool crashed_ = false;
  Telemetry telemetry_;
  std::vector<MassPart> parts_;
  std::vector<PropellantTank> tanks_;
  std::uint64_t mass_generation_ = 0;
  std::uint64_t parts_generation_ = 0;
  std::uint64_t joint_generation_ = 0;     // points, ports and held vessels
  mutable Kept<MassSum> parts_sum_;        // by the parts generation
  mutable Kept<MassSum> children_sum_;     // about this origin, by the joints and held vessels
  mutable Kept<MassProperties> mass_sum_;  // by mass_version()
  std::vector<Thruster> thrusters_;
  RcsSystem rcs_;
  Controls controls_;
  NavMode nav_mode_ = NavMode::None;
  int rcs_mode_ = 0;
  std::vector<std::pair<std::string, std::string>> preserved_;
  std::optional<CrewCabin> cabin_;
  std::optional<CargoBay> cargo_bay_;
};

}  // namespace drm1
