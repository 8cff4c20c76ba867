// The lander's powered-descent and landing flight software: the manual's stages A..F and its
// programmes P1..P4, flown by polynomial (Apollo E-guidance) steering to an aim point above the
// target and a terminal vertical descent.
#pragma once

#include "world/math.hpp"

namespace drm1 {

namespace scenario {
class StateIo;
}

/// What the descent software reads each cycle. H is the target's local frame: north, east, up,
/// origin on the ground at the target.
struct PoweredDescentInput {
  Vec3 r_H = Vec3::Zero();    // lander relative to the target; up = height above the target ground
  Vec3 v_H = Vec3::Zero();    // velocity over the ground
  double mass_kg = 0.0;       // the flight computer's estimate
  double max_thrust_n = 0.0;  // all hover engines at full throttle, nominal
  double isp_s = 0.0;
  double g_mps2 = 3.71;
  Vec3 accel_meas_H = Vec3::Zero();    // accelerometer: thrust and drag, no gravity
  double heading_rad = 0.0;            // nose direction, clockwise from north
  Vec3 thrust_axis_H = Vec3::UnitZ();  // unit: the way the engines push now (attitude)
  double t_s = 0.0;
};

struct PoweredDescentCommand {
  bool engines_on = false;
  double throttle = 0.0;              // 0..1 of max_thrust_n; >= the minimum when lit
  Vec3 thrust_dir_H = Vec3::UnitZ();  // unit; the lander's -z body axis should point this way
  double heading_rad = 0.0;           // desired nose heading
  char stage = 'A';                   // the manual's stages 'A'..'F'
  bool p1 = false, p2 = false, p3 = false, p4 = false;  // programmes acting this cycle
  double ignition_alt_m = 0.0;                          // HUD "eng ign@"
  /// Where the engines light: "eng ign@" raised by the fall while they turn to the burn.
  double light_at_m = 0.0;
  double set_descent_rate_mps = 0.0;  // HUD "set@", positive down
  bool touchdown_imminent = false;    // the last half metre: the contact model should cut
};

/// Tuning of the descent software. The defaults fly the DRM1 landers.
struct PoweredDescentConfig {
  double aim_height_m = 20.0;              // high aim point above the target
  double aim_descent_rate_mps = 2.5;       // descent rate at the aim point
  double aim_decel_mps2 = 1.5;             // most net deceleration still left on arrival there
  double touchdown_rate_mps = 0.7;         // terminal descent rate at the ground
  double terminal_rate_gain_per_m = 0.1;   // terminal rate schedule: slower as the ground nears
  double ignition_thrust_fraction = 0.93;  // thrust margin the ignition point is planned with
  double run_thrust_fraction = 0.90;       // thrust the running plan may use
  double min_throttle = 0.10;
  double max_tilt_rad = 30.0 * kDegToRad;  // high up
  double low_tilt_rad = 12.0 * kDegToRad;  // at the aim point and in the terminal descent
  double tilt_taper_height_m = 300.0;      // above the aim point, over which the limit narrows
  double thrust_filter_time_s = 1.5;
  /// Further than this between the engines' axis and the wanted thrust, they run at the minimum
  /// throttle while the lander turns: a lander let go tumbling must not push the wrong way.
  /// Upright within the tilt limit, commands and attitude are never this far apart (twice the
  /// 30 deg limit, with a margin), so the gate never cuts a lander flying its profile.
  double max_thrust_axis_error_rad = 70.0 * kDegToRad;
};

/// Stateful powered-descent software. Call update() every guidance cycle after the lander is
/// released (one instance per descent).
///
/// Autopilot on: A level, engines cold, until the predicted ignition height ("eng ign@") meets
/// the lander (in its last 400 m the engines turn to the burn's first direction); B..E one
/// polynomial burn to the aim point, labelled by the manual's stages (B
/// engines up, C the velocity not carrying the lander toward the target gone, D nose turned to
/// the target, E closing on it); F the terminal descent to touchdown.
///
/// Autopilot off: only the pilot's programmes act. P1 holds the set descent rate (fed by P4's
/// glide path when P4 is on); P2 nulls the horizontal velocity; P3 turns the nose to the target;
/// P4 flies to the target. Without P1 the engines carry just the weight; with none of P1, P2, P4
/// on the engines are left to the pilot (engines_on false). The stage letter stays where the
/// autopilot left it. Switching the autopilot off in flight keeps its programmes running.
class PoweredDescentGuidance {
 public:
  explicit PoweredDescentGuidance(PoweredDescentConfig cfg = {});

  PoweredDescentCommand update(const PoweredDescentInput& in, double dt_s);

  /// Pilot's programme switches (keys 1-4); they act when the autopilot is off.
  void set_programmes(bool p1, bool p2, bool p3, bool p4);
  /// Pilot's descent rate for P1 (positive down, m/s).
  void set_descent_rate(double rate_mps);
  /// Arrow keys: steps of 0.5 m/s, up (positive) slows the descent.
  void step_descent_rate(int steps);
  void set_autopilot(bool on);
  /// The contact model saw the legs on the ground: engines off from now on.
  void notify_touchdown();

  bool autopilot() const { return autopilot_; }
  double descent_rate() const { return set_rate_mps_; }
  char stage() const { return stage_; }
  bool ignited() const { return ignited_; }
  bool landed() const { return landed_; }
  /// Estimated ratio of the engines' real acceleration to the nominal figure.
  double thrust_scale() const { return thrust_scale_; }
  /// The polynomial guidance's time to go to the aim point (0 before it first plans).
  double time_to_go_s() const { return t_go_s_; }
  /// Writes or reads the descent's stage, plan and filters (saves: flight_software_state.cpp).
  void exchange_state(scenario::StateIo& io);

 private:
  struct Accel {
    Vec3 a_H = Vec3::Zero();  // thrust acceleration wanted
    double set_rate_mps = 0.0;
  };

  void estimate_thrust(const PoweredDescentInput& in, double dt_s);
  double predict_ignition_alt(const PoweredDescentInput& in);
  Accel polynomial_guidance(const PoweredDescentInput& in, double dt_s);
  Accel terminal_guidance(const PoweredDescentInput& in) const;
  Accel manual_programmes(const PoweredDescentInput& in) const;
  void advance_stage(const PoweredDescentInput& in);
  void turn_heading_toward(double bearing_rad, double dt_s);
  double tilt_limit(double height_m) const;
  PoweredDescentCommand to_command(const PoweredDescentInput& in, const Accel& a,
                                   double tilt_max_rad) const;

  PoweredDescentConfig cfg_;
  bool autopilot_ = true;
  bool pilot_p1_ = false, pilot_p2_ = false, pilot_p3_ = false, pilot_p4_ = false;
  bool active_p1_ = false, active_p2_ = false, active_p3_ = false, active_p4_ = false;
  double set_rate_mps_ = 2.0;
  char stage_ = 'A';
  bool ignited_ = false;
  bool terminal_ = false;
  bool landed_ = false;
  double ignition_t_s_ = 0.0;
  double ignition_alt_m_ = 0.0;  // predicted, then where the engines lit
  double light_at_m_ = 0.0;      // the prediction raised by the fall while the engines turn
  double pred_alt_m_ = 0.0;      // last prediction and its time to go: next cycle's warm start
  double pred_tgo_s_ = 0.0;
  Vec3 ignition_dir_H_ = Vec3::UnitZ();  // the predicted burn's first thrust direction
  double stage_t_s_ = 0.0;               // when the current stage began
  double t_go_s_ = 0.0;
  double tgo_low_s_ = 0.0;  // the lowest time to go so far, and when it was planned
  double tgo_low_t_s_ = 0.0;
  double plan_shape_ = 0.0;  // the last plan's vertical shape, kept once it is frozen
  double thrust_scale_ = 1.0;
  double last_throttle_ = 0.0;
  double lit_time_s_ = 0.0;
  double hold_heading_rad_ = 0.0;
  bool heading_held_ = false;
};

}  // namespace drm1
