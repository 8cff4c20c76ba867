// Entry guidance of the DRM1 lander: a numerical predictor-corrector on the bank angle (after
// Lu's FNPEG) with bank reversals for cross-range, an in-flight density and L/D filter, a range
// trigger for the parachutes, and the manual's simple programmes (CoM, bank, RCS).
#pragma once

#include <memory>

#include "world/gnc/entry_predictor.hpp"
#include "world/gnc/nav_state.hpp"
#include "world/mars/frames.hpp"
#include "world/math.hpp"

namespace drm1 {

namespace scenario {
class StateIo;
}

struct EntryGuidanceConfig {
  /// Trim angle of attack the predictor-corrector flies (the manual's nominal 40 deg).
  double alpha_rad = 40.0 * kDegToRad;
  /// Below the nominal trim the corrector may lower the angle of attack (raising L/D) when even
  /// lift-up flight falls short; the aeroshell's CoM travel trims down to about 31 deg.
  double alpha_min_rad = 32.0 * kDegToRad;
  /// Bank magnitude at the back-flip end of the energy-linear profile; the corrector solves the
  /// magnitude now. Kept well off zero so that reversals still steer sideways late in flight.
  double bank_end_rad = 45.0 * kDegToRad;
  double bank_max_rad = 120.0 * kDegToRad;
  /// Least bank magnitude: short of the target the corrector lowers the trim instead of banking
  /// less, so that the bank keeps some side-force for the cross-range.
  double bank_min_rad = 20.0 * kDegToRad;
  /// Corrector cycle; the range trigger and the filter run on every call.
  double guidance_period_s = 1.0;
  int max_predictions_per_cycle = 4;
  /// Reversal corridor on the predicted cross-range, narrowing linearly with air speed from
  /// corridor_high_m at corridor_high_speed_mps to corridor_low_m at corridor_low_speed_mps.
  double corridor_high_m = 10000.0;
  double corridor_high_speed_mps = 3500.0;
  double corridor_low_m = 300.0;
  double corridor_low_speed_mps = 1400.0;
  /// The vehicle's roll rate, to tell whether a reversal can end before the back-flip.
  double bank_rate_rad_s = 10.0 * kDegToRad;
  double reversal_margin_s = 5.0;
  /// This close to the back-flip the corrector freezes its profile (the range trigger owns the
  /// downrange from here) and the bank, within this band of magnitude about the profile's and of
  /// either sign, nulls the cross-range.
  double terminal_window_s = 40.0;
  double terminal_bank_band_rad = 20.0 * kDegToRad;
  /// Density / L/D filter: time constant, and the drag (m/s^2) below which it waits.
  double filter_time_constant_s = 8.0;
  double filter_min_drag_mps2 = 0.05;
  /// Share of the measured drag error put on the density, the rest on the drag coefficient:
  /// var(density) / (var(density) + var(CD)) for the expected +-20 % and +-10 %.
  double density_share = 0.8;

  /// Predictor-corrector on bank (false: the manual's programmes below, or lift-up flight). It
  /// owns bank and trim, so the CoM and bank programmes act only when it is off; the RCS
  /// programme works with either.
  bool predictor_corrector = true;
  /// The manual's programmes: CoM nulls downrange by the angle of attack (30-50 deg), bank nulls
  /// cross-range by a constant bank, RCS nulls cross-range with sideways translation.
  bool programme_com = false;
  bool programme_bank = false;
  bool programme_rcs = false;
  double com_alpha_min_rad = 30.0 * kDegToRad;
  double com_alpha_max_rad = 50.0 * kDegToRad;
  double programme_bank_max_rad = 60.0 * kDegToRad;
  /// The manual's bank programme levels the lander once the cross-range is under 500 m.
  double programme_bank_deadband_m = 500.0;
  double rcs_max_accel_mps2 = 0.5;

  /// Range trigger: the back-flip and parachutes start when the release point predicted for
  /// "flip now" reaches the target, inside this band of chute height above the target ground,
  /// this Mach band and below this dynamic pressure at deployment. Otherwise the nominal height.
  bool range_trigger = true;
  double nominal_chute_agl_m = 10000.0;
  double trigger_min_chute_agl_m = 6000.0;
  double trigger_max_chute_agl_m = 14000.0;
  double trigger_max_mach = 7.0;
  double trigger_min_mach = 1.5;
  double trigger_max_dynamic_pressure_pa = 8000.0;
  /// Deploy trigger: during the flip the canopies open when the release point predicted for
  /// "open now" reaches the target, between this far above and below the range trigger's
  /// chute height (at the floor whatever the prediction says); EntryCommand::deploy_chutes
  /// says when. chute_agl_m stays the planned height, which the flip started from.
  bool deploy_trigger = true;
  double deploy_window_above_m = 300.0;
  double deploy_window_below_m = 700.0;
  /// The flight software's speed of sound (its atmosphere has no temperature).
  double onboard_speed_of_sound_mps = 225.0;
  /// A measured or forecast wind profile (control `wind_profile`, the lander's WIND_PROFILE
  /// lines): every prediction that flies the canopies drifts them in it, so the range, cross-range
  /// and deploy triggers aim the release, not the deployment, at the target. Null: still air.
  std::shared_ptr<const WindProfile> wind_profile;
};

struct EntryCommand {
  double bank_rad = 0.0;   // about the air-relative velocity, + = lift to the right
  double alpha_rad = 0.0;  // trim angle of attack to set through the centre of mass
  bool deploy_chutes = false;
  /// Parachute height above the target ground; the back-flip starts 2500 m above it. It is the
  /// range trigger's result once that fires; until then the band's floor, so that a sequencer
  /// flipping at chute_agl_m + 2500 m waits for the trigger; with the trigger off, the nominal.
  double chute_agl_m = 10000.0;
  /// RCS programme: sideways acceleration request, + = to the right of the flight path, and the
  /// same in N components.
  double lateral_accel_mps2 = 0.0;
  Vec3 lateral_accel_N = Vec3::Zero();
  EntryPrediction prediction;  // with the commands above, for the HUD
  // What the filter and the corrector hold now, for the HUD and for tests: measured drag over
  // the on-board model's (density times drag coefficient), and measured L/D over the model's.
  double density_scale = 1.0;
  double lift_scale = 1.0;
  bool range_triggered = false;
  bool frozen = false;
  bool terminal = false;
  /// Downrange of the release point predicted for a flip now (the range trigger's test).
  double trigger_downrange_m = 0.0;
};

class EntryGuidance {
 public:
  explicit EntryGuidance(EntryGuidanceConfig cfg = {});

  /// One call per flight-software step (dt_s since the last call). Runs the filter every call,
  /// the corrector every guidance period and the range trigger every call inside its band.
  EntryCommand update(const NavState& nav, const mars::MarsFrames& frames,
                      const GroundTarget& target, double dt_s);

  /// Forget the flight (a new entry).
  void reset();

  const EntryGuidanceConfig& config() const { return cfg_; }
  EntryGuidanceConfig& config() { return cfg_; }
  const EntryCommand& last_command() const { return cmd_; }
  /// Writes or reads the filter, corrector and triggers (saves: flight_software_state.cpp).
  void exchange_state(scenario::StateIo& io);

 private:
  struct Lever {
    double bank_mag;
    double alpha;
  };
  Lever lever(double p) const;
  EntryPredictorConfig predictor_config(const NavState& nav, double bank_start, double bank_end,
                                        double alpha) const;
  void filter(const NavState& nav, double dt_s);
  void correct(const NavState& nav, const mars::MarsFrames& frames, const GroundTarget& target);
  void terminal(const NavState& nav, const mars::MarsFrames& frames, const GroundTarget& target,
                double energy);
  void run_programmes(const NavState& nav, const mars::MarsFrames& frames,
                      const GroundTarget& target);
  void range_trigger(const NavState& nav, const mars::MarsFrames& frames,
                     const GroundTarget& target, double dt_s);
  void deploy_trigger(const NavState& nav, const mars::MarsFrames& frames,
                      const GroundTarget& target, double dt_s);
  /// The canopies wait for the deploy trigger (else they open at chute_agl_m).
  bool deploy_trigger_on() const { return cfg_.range_trigger && cfg_.deploy_trigger && triggered_; }
  double corridor_m(double speed_mps) const;
  static double measured_bank_rad(const NavState& nav);

  EntryGuidanceConfig cfg_;
  EntryCommand cmd_;
  bool started_ = false;
  double next_cycle_s_ = 0.0;
  double lever_ = 0.0;  // the corrector's unknown (see kAlphaPerLever in the .cpp)
  double bank_sign_ = 1.0;
  double density_scale_ = 1.0;
  double ld_scale_ = 1.0;
  bool filter_started_ = false;
  double model_drag_ = 0.0;
  bool sign_chosen_ = false;
  bool triggered_ = false;
  double trigger_prev_t_ = -1.0;
  double trigger_prev_dr_ = 0.0;
  double flip_start_s_ = -1.0;
  double chute_start_s_ = -1.0;
  bool deploy_fired_ = false;
  double deploy_prev_t_ = -1.0;
  double deploy_prev_dr_ = 0.0;
  double flip_bank_ = 0.0;
  bool terminal_started_ = false;
  double terminal_bank_ = 0.0;    // bank magnitude at the freeze
  double terminal_energy_ = 0.0;  // specific energy at the freeze
  double terminal_signed_ = 0.0;  // the terminal phase's signed bank
  double com_alpha_ = 40.0 * kDegToRad;
  double programme_bank_ = 0.0;
};

}  // namespace drm1
