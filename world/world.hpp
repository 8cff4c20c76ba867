// One authoritative Mars world: its clock, its vessels, its models, and the fixed-step loop that
// advances them. Deterministic: same scenario and same key presses give the same trajectory.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "world/mars/atmosphere.hpp"
#include "world/mars/frames.hpp"
#include "world/mars/wind.hpp"
#include "world/physics/effector.hpp"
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
/// Separation speed of two vessels undocking (Orbiter's default push is of this order).
inline constexpr double kUndockSpeedMps = 0.1;

class SurfaceSites;
class SurfaceSite;
class Drm1Walker;
struct SiteMember;

class World final : public WorldServices {
 public:
  explicit World(double epoch_mjd, WorldOptions options = {});
  ~World() override;

  // ---- WorldServices ---------------------------------------------------------------------
  double mission_time_s() const override {
    return static_cast<double>(step_count_) * options_.dt_s;
  }
  double mjd() const override { return frames_.epoch_mjd() + mission_time_s() / 86400.0; }
  const mars::MarsFrames& frames() const override { return frames_; }
  const mars::AtmosphereModel& atmosphere() const override { return *atmosphere_; }
  void emit_event(const Vessel& v, std::string_view event) override;
  void emit_event(const Vessel& v, std::string_view event, const Vessel& other);
  int undock_all(Vessel& v) override;
  Vessel* find_vessel(std::string_view name) override;
  const Vessel* vessel_named(std::string_view name) const override;
  void spawn(std::unique_ptr<Vessel> v) override;
  void emit_crew_event(const Vessel& v, std::string_view event, std::string_view crew,
                       std::string_view other = {}, std::string_view reason = {}) override;
  CrewResult crew_eva(Vessel& from, std::string_view member) override;
  CrewResult crew_board_nearest(Vessel& walker) override;
  CrewResult crew_refill(Vessel& walker) override;

  // ---- crew (world_crew.cpp): UMMu's actions, each refused with its reason -----------------
  /// Seats a member (every field checked); `crew_added`.
  CrewResult crew_add(Vessel& v, const CrewMember& m) override;
  /// Opens or closes the airlock; `airlock_opened` / `airlock_closed` when it changes.
  CrewResult set_airlock(Vessel& v, bool open) override;
  /// A walker climbs in through `into`'s open airlock, within kAirlockReachM of it; `boarded`.
  CrewResult crew_board(Vessel& walker, Vessel& into);
  /// A member crosses to a vessel docked to `from`, both airlocks open; `crew_transferred`.
  CrewResult crew_transfer(Vessel& from, Vessel& to, std::string_view member);
  /// A member of that name is aboard some vessel, or a vessel has the name.
  bool crew_name_taken(std::string_view name) const;
  /// Where a vessel's airlock door is, planet-fixed; nothing for a vessel without a cabin.
  std::optional<Vec3> airlock_fixed(const Vessel& v) const;
  /// Horizontal distance from a walker to a vessel's airlock door (infinite without one).
  double reach_to_airlock(const Vessel& walker, const Vessel& v) const;

  // ---- cargo (world_cargo.cpp): UCGO's actions, each refused with its reason -------------
  /// A new item of the catalogue's `catalogue_id` at `at`: into its first free slot, or beside it
  /// on the ground when no slot takes it; `cargo_added` (other: the item).
  ActionResult cargo_add(Vessel& at, std::string_view catalogue_id) override;
  /// Takes a free item (the nearest within kGrappleRangeM when `item` is empty) into the first
  /// free slot; `grappled`.
  ActionResult grapple(Vessel& carrier, std::string_view item) override;
  /// Lets go of a carried item (the last grappled when `item` is empty): on the ground beside a
  /// landed carrier, else where it is; `cargo_released`.
  ActionResult cargo_release(Vessel& carrier, std::string_view item) override;
  /// Moves what an item holds into `into`'s store of that resource (as much as fits): `into`
  /// carries the item or stands within kDrawRangeM of it; `cargo_drawn`, and `cargo_empty` once
  /// nothing is left.
  ActionResult cargo_draw(Vessel& into, std::string_view item);
  ActionResult set_down(Vessel& child, double lon_rad, double lat_rad, double heading_rad) override;
  Vessel& add_on_ground(std::unique_ptr<Vessel> v, double lon_rad, double lat_rad,
                        double heading_rad) override;
  /// An item standing free on the ground becomes what it unpacks into (the catalogue's
  /// `unpacks_to`), under its name, where it stands: `deleted`, `created`, `unpacked`.
  ActionResult cargo_unpack(Vessel& item);
  /// The vessel carrying `item` in a cargo slot, or null.
  const Vessel* carrier_of(const Vessel& item) const;
  /// A cargo item is a vessel that hangs by a kCargoPointId point.
  static bool is_cargo(const Vessel& v);

  // ---- building --------------------------------------------------------------------------
  /// Adds a vessel and gives it the next id; throws std::invalid_argument when the name is
  /// taken. `announce`: emit a `created` event (a vessel that appears while the world runs).
  Vessel& add_vessel(std::unique_ptr<Vessel> v, bool announce = false);
  /// Removes a vessel: its children are detached and its docks undocked first (announced), then
  /// `deleted`. False when there is no such vessel.
  bool delete_vessel(std::string_view name, bool announce = true);
  Vessel* find_vessel(int id);
  const Vessel* vessel_with_id(int id) const;

  // ---- relations (owned here; each vessel's children() mirrors them) ---------------------
  struct RelationResult {
    bool ok = false;
    std::string message;
  };
  /// Hangs `child` by its to-parent point `child_point` on `parent`'s child point
  /// `parent_point`. With `conserve_momentum` the joined vessels move on with their common
  /// momentum; without it (a scenario being loaded) the child is simply placed.
  RelationResult attach(Vessel& child, int child_point, Vessel& parent, int parent_point,
                        bool conserve_momentum = true);
  /// Lets a child go with `dv_N` more velocity than its point has; momentum is conserved.
  RelationResult detach(Vessel& child, const Vec3& dv_N = Vec3::Zero());
  /// Joins a's port to b's port face to face (the capture check calls it; scenarios too).
  RelationResult dock(Vessel& a, int port_a, Vessel& b, int port_b, bool conserve_momentum = true);
  /// Separates the vessel docked at `port`, pushing the two apart at kUndockSpeedMps.
  RelationResult undock(Vessel& v, int port);
  struct AttachInfo {
    const Vessel* parent = nullptr;
    int parent_point = 0;
    int child_point = 0;
  };
  std::optional<AttachInfo> attachment_of(const Vessel& v) const;
  struct DockInfo {
    int port = 0;
    const Vessel* other = nullptr;
    int their_port = 0;
  };
  std::vector<DockInfo> docks_of(const Vessel& v) const;
  /// The vessel at the top of v's tree of joints (v itself when it is free).
  const Vessel& root_of(const Vessel& v) const;
  /// Places a vessel on the ground at (lon, lat) facing `heading`, riding the planet: one with a
  /// contact shape stands at rest on its contacts in a surface site (made there if none covers
  /// the place), one without is pinned there.
  void land_vessel(Vessel& v, double lon_rad, double lat_rad, double heading_rad);
  /// Holds a vessel level at rest over the ground, its centre of mass `agl_m` above it, free to
  /// fall (a crate lowered onto a deck, a spawn in the air).
  void place_at_rest(Vessel& v, double lon_rad, double lat_rad, double heading_rad, double agl_m);
  void set_atmosphere(std::unique_ptr<mars::AtmosphereModel> atm) { atmosphere_ = std::move(atm); }
  void set_wind(std::unique_ptr<mars::WindModel> wind) { wind_ = std::move(wind); }
  const mars::WindModel& wind() const override { return *wind_; }

  // ---- running ---------------------------------------------------------------------------
  /// Presses a key on a vessel now (at the next step boundary).
  KeyResult press_key(std::string_view vessel, const KeyPress& key);
  /// Advances by whole steps covering `seconds` (rounded to the nearest step).
  void advance(double seconds);
  /// The steps the next chunk of an advance with `remaining` steps to go covers: one where
  /// something needs every step (thrust, contact, ports that may meet), up to a whole coast chunk
  /// where nothing does.
  std::int64_t next_chunk_steps(std::int64_t remaining) const;
  /// Exactly one fixed step for every vessel.
  void step();

  const WorldOptions& options() const { return options_; }
  /// A saved mission's clock: `steps` steps since the epoch (a world being loaded, before it
  /// steps), so that the mission time and every time held against it read as they did.
  void resume_clock(std::int64_t steps) { step_count_ = steps; }
  std::int64_t step_count() const { return step_count_; }
  std::span<const std::unique_ptr<Vessel>> vessels() const { return vessels_; }
  const std::vector<WorldEvent>& events() const { return events_; }
  /// The surface site a vessel is a body of (it stands there, or is about to touch down), by
  /// name; nothing for a vessel in flight or one pinned to the ground without contact shape.
  std::optional<std::string> site_of(const Vessel& v) const;
  /// Where the surface site of a vessel still in flight is anchored (longitude, latitude): it came
  /// down within a few hundred metres of the ground. Nothing for the others (a save's SITE line).
  std::optional<std::pair<double, double>> flight_site_anchor(const Vessel& v) const;
  /// A vessel in flight being loaded joins the site anchored there (made again if none is), as it
  /// belonged to it when saved, rather than one made where it is now.
  void rejoin_site(Vessel& v, double lon_rad, double lat_rad);
  /// How many surface sites there are (each a Bullet world).
  std::size_t site_count() const;
  /// No body awake in any site: the surface costs nothing to step.
  bool sites_at_rest() const;
  /// Refreshes every vessel's telemetry (after loading, before reporting).
  void update_telemetry();

 private:
  /// The world's own effectors (gravity, engines, air) go first on every vessel that joins.
  static void install_effectors(Vessel& v);
  EffectorContext effector_context(const Vessel& v, const MassProperties& mp, double h) const;
  static void prepare_effectors(Vessel& v, const EffectorContext& ctx);
  static Wrench wrench_on(const Vessel& v, const EffectorContext& ctx, const RigidState& s);
  static void finish_effectors(Vessel& v);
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
  /// Puts a site to sleep whose awake bodies have stood still long enough (contact jitter).
  void sleep_if_settled(SurfaceSite& site, double t_end_s);
  /// Bodies that have left their site's heightfield sideways (on the ground or in a hop) go on
  /// in another site: none falls off the edge of its ground.
  void hand_over_leavers();
  void hand_over(Vessel& v);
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
  /// A joint between two vessels, keyed in joints_ by the child's id.
  struct Joint {
    int parent = 0;
    bool docked = false;
    int parent_index = 0;                 // the parent's child point or port
    int child_index = 0;                  // the child's to-parent point or port
    std::optional<RelativePose> held_at;  // a flexible dock: where the child stood at capture
  };
  /// Takes a vessel's body out of its site (it is moved by hand, or deleted).
  void leave_site(const Vessel& v);
  /// Where a body in state `s` stands: its CoM's ground point and the heading of its nose.
  SurfaceFix fix_where(const RigidState& s) const;
  void rebuild_children();
  /// Updates the telemetry of every held vessel once the step or advance is done.
  void refresh_children_telemetry();
  /// Vessels spawned during a step or key press join the world (announced as `created`).
  void join_spawned();
  /// Moves every vessel below `parent` to where its joint holds it.
  void place_children(Vessel& parent);
  void place_all_children();
  /// Docks ports that have met within their capture limits this step.
  void capture_docks();
  /// Sets the root of `a`'s tree to the common velocity of it and `b`'s tree (about to join).
  void merge_momentum(Vessel& a_root, const Vessel& b_root);
  bool port_free(const Vessel& v, int port) const;
  /// A walker for `m` out of `from`'s airlock, standing beside it in `from`'s site.
  CrewResult step_out(Vessel& from, const CrewMember& m);
  /// Who leaves `from`: nothing when `member` is aboard, else the refusal (no seats, nobody
  /// aboard, no such member, the airlock closed).
  std::optional<CrewResult> leaving_refusal(const Vessel& from, std::string_view member) const;
  /// Boarding without the walker's deletion, which delete_boarded does once no key of the
  /// walker's own is running.
  CrewResult board_checked(Vessel& walker, Vessel& into);
  void delete_boarded();
  /// The first free slot of a carrier's bay, or nothing.
  static std::optional<int> free_slot(const Vessel& carrier);
  /// Where an item let go by a landed carrier is set down: the bay's release point, moved on
  /// along the bearing until no other vessel stands within `clear_m` of it.
  mars::Geo release_point(const Vessel& carrier, double clear_m) const;
  /// The vessel whose open airlock is nearest a walker, within kAirlockReachM; null if none.
  Vessel* nearest_open_airlock(const Vessel& walker);
  /// The nearest oxygen item with oxygen left whose side a walker stands within kAirlockReachM
  /// of (on the ground or carried); null if none.
  Vessel* oxygen_item_in_reach(const Vessel& walker);
  CrewResult refill_from_item(Drm1Walker& walker, Vessel& tank);
  /// The living crew of every cabin use `h` of their stores; when one runs out they die.
  void consume_aboard(double h);
  /// A cabin's life support tops up a store that has fallen under kResupplyReserveDays for the
  /// crew aboard from the nearest item of that resource in reach (cargo_draw's rules).
  void resupply(Vessel& v);
  /// The nearest item holding `r` that `into` carries or stands within draw range of; null if none.
  Vessel* supply_in_reach(const Vessel& into, CargoResource r);
  /// A walker stands in the site that covers it, without a Bullet body.
  void stand_in_site(Vessel& v);

  /// Two vessels of different trees with free ports are close enough to meet within a chunk.
  bool free_ports_near() const;

  WorldOptions options_;
  mars::MarsFrames frames_;
  std::unique_ptr<mars::AtmosphereModel> atmosphere_;
  std::unique_ptr<mars::WindModel> wind_;
  std::vector<std::unique_ptr<Vessel>> vessels_;
  std::vector<std::unique_ptr<Vessel>> spawned_;
  std::vector<WorldEvent> events_;
  std::int64_t step_count_ = 0;
  std::map<int, Joint> joints_;       // by child id
  std::vector<std::string> boarded_;  // walkers that have boarded, deleted by delete_boarded
  int next_id_ = 1;
  bool children_telemetry_stale_ = false;
  std::unique_ptr<SurfaceSites> sites_;
};

}  // namespace drm1
