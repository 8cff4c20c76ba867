// One authoritative Mars world: its clock, its vessels, its models, and the fixed-step loop that
// advances them. Deterministic: same scenario and same key presses give the same trajectory.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "world/mars/atmosphere.hpp"
#include "world/mars/frames.hpp"
#include "world/mars/wind.hpp"
#include "world/physics/surface_contact.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

struct WorldOptions {
  /// Physics step. Warp only changes how many of these run per wall second.
  double dt_s = 0.02;
  std::uint64_t seed = 1;
  mars::AtmosphereDispersion atmosphere;
};

/// Above this altitude drag is below 3e-6 m/s^2 for any vessel here, so unpowered flight there
/// is vacuum coast and may be propagated in long exact chunks.
inline constexpr double kDragCeilingM = 150e3;
/// Longest coast chunk; short enough for events keyed to mission time and for flight software.
inline constexpr double kMaxCoastChunkS = 10.0;

class SurfaceSites;
class SurfaceSite;
struct SiteMember;

class World final : public WorldServices {
 public:
  explicit World(double epoch_mjd, WorldOptions options = {});
  ~World() override;

  // ---- WorldServices ---------------------------------------------------------------------
  double mission_time_s() const override { return static_cast<double>(step_count_) * options_.dt_s; }
  double mjd() const override { return frames_.epoch_mjd() + mission_time_s() / 86400.0; }
  const mars::MarsFrames& frames() const override { return frames_; }
  const mars::AtmosphereModel& atmosphere() const override { return *atmosphere_; }
  void emit_event(const Vessel& v, std::string_view event) override;
  Vessel* find_vessel(std::string_view name) override;
  const Vessel* vessel_named(std::string_view name) const override;
  void spawn(std::unique_ptr<Vessel> v) override;

  // ---- building --------------------------------------------------------------------------
  /// Adds a vessel; throws std::invalid_argument when the name is taken.
  Vessel& add_vessel(std::unique_ptr<Vessel> v);
  /// Places a vessel on the ground at (lon, lat) facing `heading`, riding the planet: one with a
  /// contact shape stands at rest on its contacts in a surface site (made there if none covers
  /// the place), one without is pinned there.
  void land_vessel(Vessel& v, double lon_rad, double lat_rad, double heading_rad);
  void set_atmosphere(std::unique_ptr<mars::AtmosphereModel> atm) { atmosphere_ = std::move(atm); }
  void set_wind(std::unique_ptr<mars::WindModel> wind) { wind_ = std::move(wind); }
  const mars::WindModel& wind() const { return *wind_; }

  // ---- running ---------------------------------------------------------------------------
  /// Presses a key on a vessel now (at the next step boundary).
  KeyResult press_key(std::string_view vessel, const KeyPress& key);
  /// Advances by whole steps covering `seconds` (rounded to the nearest step).
  void advance(double seconds);
  /// Exactly one fixed step for every vessel.
  void step();

  const WorldOptions& options() const { return options_; }
  std::int64_t step_count() const { return step_count_; }
  std::span<const std::unique_ptr<Vessel>> vessels() const { return vessels_; }
  const std::vector<WorldEvent>& events() const { return events_; }
  /// The surface site a vessel is a body of (it stands there, or is about to touch down), by
  /// name; nothing for a vessel in flight or one pinned to the ground without contact shape.
  std::optional<std::string> site_of(const Vessel& v) const;
  /// How many surface sites there are (each a Bullet world).
  std::size_t site_count() const;
  /// Refreshes every vessel's telemetry (after loading, before reporting).
  void update_telemetry();

  /// Engines firing this step, each at the level its tank can still feed for the whole step.
  struct Firing {
    Vec3 force_B = Vec3::Zero();
    Vec3 torque_B = Vec3::Zero();
    std::vector<double> burn_kg;  // per tank
  };

 private:
  /// What acts on a vessel over one step apart from gravity and the air.
  struct Loads {
    MassProperties mp;
    Firing firing;
    mars::Geo geo0;
    Vec3 wind_N = Vec3::Zero();
  };
  Loads loads_on(const Vessel& v, double h) const;
  AeroForces aero_on(const Vessel& v, const RigidState& s, const Loads& L) const;
  void burn_propellant(Vessel& v, const Loads& L);
  bool can_coast(const Vessel& v, double h) const;
  /// Returns the non-gravitational acceleration at the end of the step (accelerometer).
  Vec3 step_vessel_fixed(Vessel& v, double h);
  void coast_vessel(Vessel& v, double h);

  // ---- surface sites (world_surface.cpp) ---------------------------------------------------
  /// A vessel in flight with a contact shape: joins a site low down, gets a body there lower
  /// still, and gives it back (then leaves) higher up, with hysteresis. Null for the others.
  SiteMember* site_member_for(Vessel& v);
  /// Steps every site through the chunk: Bullet for one with a body awake, the planet's rotation
  /// alone for one whose bodies all sleep.
  void step_sites(std::int64_t steps);
  void step_site(SurfaceSite& site, double h);
  /// After a chunk: a member in flight touches down or crashes; a landed one refreshes its fix,
  /// or lifts off.
  void settle_contact(Vessel& v, SurfaceSite& site, SiteMember& m);
  void rest_in_site(Vessel& v, SurfaceSite& site, SiteMember& m);
  void place_in_site(Vessel& v, const ContactBodyShape& shape);
  /// A vessel's state in a site's frame (which turns with the planet), and back (R_NP: the
  /// planet's attitude at the time).
  ContactBodyState to_site(const RigidState& s, const SurfaceContact& site) const;
  RigidState from_site(const ContactBodyState& e, const SurfaceContact& site,
                       const Mat3& R_NP) const;
  /// The simple touchdown of a vessel without contact shape, and its pin to the ground.
  void hold_landed(Vessel& v);
  void check_ground_contact(Vessel& v);
  void update_telemetry(Vessel& v, const Vec3& accel_nongrav_N);
  void run_chunk(std::int64_t steps);

  WorldOptions options_;
  mars::MarsFrames frames_;
  std::unique_ptr<mars::AtmosphereModel> atmosphere_;
  std::unique_ptr<mars::WindModel> wind_;
  std::vector<std::unique_ptr<Vessel>> vessels_;
  std::vector<std::unique_ptr<Vessel>> spawned_;
  std::vector<WorldEvent> events_;
  std::int64_t step_count_ = 0;
  std::unique_ptr<SurfaceSites> sites_;
};

}  // namespace drm1
