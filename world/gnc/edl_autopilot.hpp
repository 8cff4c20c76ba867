// The DRM1 deorbit burn, entry, descent and landing autopilot (key u) and the flight computers
// it drives: the deorbit program (q), the entry programmes (1-3) and powered descent (P1-P4).
// It sequences the events of the manual's section 10.4 and acts only through the lander's
// controls: attitude modes, bank, centre of mass, throttles and pyros.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "world/gnc/deorbit_program.hpp"
#include "world/gnc/entry_guidance.hpp"
#include "world/gnc/nav_state.hpp"
#include "world/gnc/powered_descent.hpp"
#include "world/vessels/keys.hpp"

namespace drm1 {

class Drm1Lander;
struct StepContext;
class PoweredDescentGuidance;

class EdlAutopilot {
 public:
  enum class Phase {
    Off,
    AwaitBurn,       // deorbit program counting down; retrograde 200 km before the burn point
    DeorbitBurn,     // main engines until the planned delta-v has been sensed
    Coast,           // to the entry interface
    EntryPrograde,   // 120 km: prograde
    HoldLevel,       // 100 km: level, heat shield down
    GuidedEntry,     // 50 km: released to trim; bank and CoM guidance
    Backflip,        // the range trigger fired; the deploy trigger opens the canopies
    Parachutes,      // the release trigger lets the lander go (4.8-3.5 km)
    Released,        // stage A: level the lander
    PoweredDescent,  // stages B-F
    Landed,
  };
  static std::string_view phase_name(Phase p);

  explicit EdlAutopilot(Drm1Lander& lander);
  ~EdlAutopilot();

  // keys
  KeyResult toggle(StepContext& ctx);                    // u
  KeyResult activate_deorbit_program(StepContext& ctx);  // q
  KeyResult show_entry_hud(StepContext& ctx);            // e
  KeyResult toggle_programme(int n, StepContext& ctx);   // 1-4
  KeyResult adjust_chute_altitude(double delta_m);
  KeyResult adjust_descent_rate(double delta_mps);

  /// Runs every step while the lander flies: flight computers always, the sequencer when on.
  void update(StepContext& ctx);
  void on_touchdown();
  /// First contact of a foot: the descent is over, the engines stay off.
  void on_contact();
  /// Until its next decision from `now_s`: a re-plan, the turn to retrograde, the burn.
  double max_coast_step_s(double now_s) const;

  bool engaged() const { return engaged_; }
  Phase phase() const { return phase_; }
  double chute_agl_m() const;
  double chute_offset_m() const { return chute_offset_m_; }
  const NavState& nav() const { return nav_; }
  const DeorbitProgram& deorbit_program() const { return deorbit_; }
  const std::optional<EntryCommand>& entry_command() const { return entry_command_; }
  const EntryGuidance& entry_guidance() const { return entry_; }
  /// The wind profile the entry program drifts its canopies in (null: still air).
  void set_wind_profile(std::shared_ptr<const WindProfile> p) {
    entry_.config().wind_profile = std::move(p);
  }
  const PoweredDescentGuidance& descent_guidance() const { return *descent_; }
  const std::optional<PoweredDescentCommand>& descent_command() const { return last_command_; }
  bool deorbit_program_active() const { return deorbit_.active(); }
  double burn_time_s() const { return deorbit_.burn_time_s(); }

  /// The flight software's scenario lines (AUTOPILOT, DEORBIT_PROGRAM, ENTRY_GUIDANCE,
  /// POWERED_DESCENT): everything it holds, so that a loaded lander flies on as if never saved.
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const;
  /// Reads one of them back; false for another key, `error` set for a bad value.
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<std::string>& error);

 private:
  NavState navigate(StepContext& ctx) const;
  void sequence(StepContext& ctx);
  void event(StepContext& ctx, std::string_view name);
  void enter(Phase p) { phase_ = p; }
  /// After the burn: prograde, following the orbit frame (nav_settled, on the navigation state)?
  bool entry_attitude_settled() const;
  void fly_entry(StepContext& ctx);
  void fly_powered_descent(StepContext& ctx);
  /// The navigated position relative to a ground target: north, east, feet above its ground.
  Vec3 relative_to(const GroundTarget& t) const;
  /// Under the canopies: let the lander go now (the release trigger)?
  bool release_now(double agl) const;
  /// The sequencer's own fields, the AUTOPILOT record.
  void exchange_own_state(scenario::StateIo& io);

  Drm1Lander& lander_;
  bool engaged_ = false;
  Phase phase_ = Phase::Off;
  NavState nav_;
  std::optional<GroundTarget> target_;
  std::optional<GroundTarget> descent_target_;  // where the powered descent aims
  double chute_offset_m_ = 0.0;
  bool engines_lit_ = false;
  std::unique_ptr<PoweredDescentGuidance> descent_;
  DeorbitProgram deorbit_;
  EntryGuidance entry_;
  std::optional<EntryCommand> entry_command_;
  double burn_end_time_s_ = -1.0;  // the deorbit burn's backstop
  double burn_dv_goal_mps_ = 0.0;
  double burn_dv_sensed_mps_ = 0.0;
  double burn_level_ = 1.0;
  /// The burn may run this much past its planned duration (a weak engine) before it is cut.
  static constexpr double kBurnBackstopFactor = 1.2;
  bool last_programmes_[4] = {false, false, false, false};
  std::optional<PoweredDescentCommand> last_command_;
};

}  // namespace drm1
