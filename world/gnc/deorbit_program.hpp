// The deorbit program (key q): the manual's section 11.1 burn-point estimate and HUD, and a
// finer solution that times the retro burn by predicting burn, coast and entry to the release.
#pragma once

#include "world/gnc/entry_predictor.hpp"
#include "world/gnc/nav_state.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"

namespace drm1 {

namespace scenario {
class StateIo;
}

/// The retro engines as the deorbit program models them (the aeroshell's four 15 kN retros).
struct DeorbitEngine {
  double thrust_n = 60000.0;
  double isp_s = 320.0;
};

struct DeorbitConfig {
  /// The glide the burn is planned for: trim angle of attack (the HUD's adjustable AoA) and bank.
  /// Bank 0 is the manual's; an autopilot that wants guidance margin both ways can plan banked.
  double aoa_rad = 40.0 * kDegToRad;
  double planning_bank_rad = 0.0;
  double chute_agl_m = 10000.0;
  double entry_interface_alt_m = 120e3;
  double periapsis_alt_m = -20e3;
  /// Cross-track a pass may miss the target by and still count as reachable (bank can fix it).
  double reach_m = 30e3;
  /// Earliest burn after activation: time to turn retrograde.
  double min_lead_s = 120.0;
  /// How far ahead passes are searched, and the search's time step.
  double search_horizon_s = 2.0 * 88775.0;
  double search_step_s = 60.0;
  /// The fine solution is refreshed this often while counting down, until min_lead_s before the
  /// burn, when the plan is committed.
  double replan_period_s = 60.0;
  double burn_step_s = 1.0;
  int max_iterations = 8;
  double tolerance_m = 50.0;
};

/// What the deorbit program shows and what the autopilot needs.
struct DeorbitStatus {
  bool active = false;
  // The HUD, as in the manual (distances in km along the orbit, on the reference sphere).
  double burn_at_km = 0.0;  // from activation to the burn point
  double so_far_km = 0.0;   // travelled since activation
  double to_go_km = 0.0;    // still to travel before the burn
  double aoa_deg = 0.0;
  double lift_to_drag = 0.0;
  double glide_km = 0.0;
  double entry_velocity_mps = 0.0;
  double entry_angle_deg = 0.0;
  // The manual's section 11.1 figures behind them.
  double periapsis_speed_mps = 0.0;     // I
  double eccentricity = 0.0;            // II
  double entry_true_anomaly_deg = 0.0;  // III
  double free_km = 0.0;                 // IV, d_free
  double manual_burn_at_km = 0.0;       // VIII, d_start
  double manual_to_go_km = 0.0;
  // The predicted solution (better than the manual: finite burn, J2, rotation, real glide).
  bool solved = false;     // a burn time whose predicted release has no downrange error
  bool reachable = false;  // the chosen pass comes within reach_m of the target
  double burn_time_s = -1.0;
  double distance_to_go_m = 0.0;
  double burn_duration_s = 0.0;
  double burn_dv_mps = 0.0;
  double release_time_s = 0.0;
  EntryPrediction prediction;  // from the entry interface, after the planned burn
  int orbits_ahead = 0;        // whole revolutions between activation and the burn
};

class DeorbitProgram {
 public:
  explicit DeorbitProgram(DeorbitConfig cfg = {});

  /// Key q: sets the target, runs the manual's estimate and solves for the burn time on the
  /// first pass whose track comes within reach of the target.
  void activate(const NavState& nav, const GroundTarget& target, const mars::MarsFrames& frames,
                const DeorbitEngine& engine = {});
  void deactivate() { status_.active = false; }
  /// Advances the HUD's distances and refreshes the solution now and then.
  DeorbitStatus update(const NavState& nav, const mars::MarsFrames& frames);

  bool active() const { return status_.active; }
  /// True once the burn time is reached (the autopilot lights the retros and stops the count).
  bool burn_now(double t_s) const {
    return status_.active && status_.solved && t_s >= status_.burn_time_s;
  }
  double burn_time_s() const { return status_.burn_time_s; }
  /// The mission time at which update() next refreshes the plan; +infinity once the plan is
  /// committed (min_lead_s before the burn) or the program is off. The world coasts no further.
  double next_replan_s() const;
  double distance_to_go_m() const { return status_.distance_to_go_m; }
  const DeorbitStatus& status() const { return status_; }
  const GroundTarget& target() const { return target_; }
  const DeorbitConfig& config() const { return cfg_; }
  /// Changing the glide's angle of attack (the HUD's arrows) re-plans at the next update.
  void set_aoa(double aoa_rad);
  /// The bank the entry is planned on (each lander's own; see Drm1Lander).
  void set_planning_bank(double bank_rad) { cfg_.planning_bank_rad = bank_rad; }

  /// Outcome of a planned burn starting at t_burn_s from the state (r, v) at nav time.
  struct BurnPlan {
    bool ok = false;
    double duration_s = 0.0;
    double dv_mps = 0.0;
    NavState entry;  // at the entry interface
    EntryPrediction prediction;
  };
  /// Coasts from `nav` to t_burn_s, burns retrograde until the periapsis is down, coasts to the
  /// entry interface and predicts the glide to the release.
  BurnPlan plan_burn(const NavState& nav, const mars::MarsFrames& frames, double t_burn_s) const;

  /// Writes or reads what the program holds (saves: world/gnc/flight_software_state.cpp).
  void exchange_state(scenario::StateIo& io);

 private:
  void manual_estimate(const NavState& nav, const mars::MarsFrames& frames);
  void solve(const NavState& nav, const mars::MarsFrames& frames, bool search);

  DeorbitConfig cfg_;
  DeorbitEngine engine_;
  GroundTarget target_;
  DeorbitStatus status_;
  Vec3 last_r_N_ = Vec3::Zero();
  double swept_rad_ = 0.0;
  double next_replan_s_ = 0.0;
  bool replan_manual_ = false;
};

}  // namespace drm1
