// The tele-rover's sounding rocket (DRM1_sounding_rocket, the manual's section 13): a small
// fin-stabilised solid rocket fired off the rover's rail. It flies a real trajectory (its motor
// through the world's engine effector, its drag and fin forces through the aerodynamics
// effector, in the world's wind) and samples the wind and the air it passes through every
// kSampleStepM of altitude, up and down, from the world's own models at its place and time.
// Key 1 shows or hides its weather data on the HUD. README "Tele-rover and sounding rockets"
// gives the figures and their sources.
#pragma once

#include <optional>
#include <vector>

#include "world/vessels/air_profile.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

namespace scenario {
class StateIo;
}

struct EffectorContext;

class Drm1SoundingRocket final : public Vessel, public AirProfile {
 public:
  using Vessel::Vessel;

  // ---- figures (README: a meteorological rocket of the Super Loki / Viper class, scaled) ----
  static constexpr double kDiameterM = 0.076;
  static constexpr double kLengthM = 1.8;
  static constexpr double kPropellantKg = 3.0;
  static constexpr double kDryKg = 9.0;  // case, fins, nose, instruments, radio
  static constexpr double kMassKg = kDryKg + kPropellantKg;
  static constexpr double kIspS = 230.0;  // a composite solid grain
  static constexpr double kBurnS = 2.5;
  /// Thrust of the grain burning kPropellantKg in kBurnS at kIspS [N].
  static constexpr double kThrustN = kPropellantKg / kBurnS * kIspS * kG0;
  /// Normal force slope on the body's cross-section [1/rad] and how far the centre of pressure
  /// lies behind the centre of mass [m] (about two calibres: a stable rocket).
  static constexpr double kNormalForceSlope = 12.0;
  static constexpr double kStaticMarginM = 0.15;
  /// A sample every this much of altitude (above the reference sphere, at its multiples).
  static constexpr double kSampleStepM = 250.0;
  /// The rocket's centre of mass above the ground when it lies there [m].
  static constexpr double kRestHeightM = 0.05;

  std::string_view class_name() const override { return "DRM1_sounding_rocket"; }
  void set_class_caps() override;
  std::span<const KeyBinding> class_keys() const override;
  AeroForces aerodynamics(const AeroInput& in) const override;
  double contact_height_m() const override { return kRestHeightM; }
  void post_step(StepContext& ctx) override;
  std::vector<HudPanel> hud_panels(const WorldServices& world) const override;
  std::vector<ReportExtra> report_extras() const override;
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  std::optional<ReferenceError> resolve_references(WorldServices& world) override;

  std::span<const AirSample> air_samples() const override { return samples_; }

  /// Stands the rocket on a rail at `r_N` (its centre), pointing `elevation` above the horizon
  /// toward `heading` (from north, east positive), moving with `v_N`, its motor lit.
  void fire_from_rail(const mars::MarsFrames& frames, double mjd, const Vec3& r_N, const Vec3& v_N,
                      double elevation_rad, double heading_rad);
  /// The sampler's look at the vessel where a step begins (air_sampler in the .cpp).
  void observe(const EffectorContext& ctx);

  /// The drag coefficient on the body's cross-section at a Mach number.
  static double drag_coefficient(double mach);
  static double reference_area_m2();

  void toggle_weather() { weather_on_ = !weather_on_; }
  bool weather_on() const { return weather_on_; }
  bool ascending() const { return ascending_; }
  /// Highest altitude reached (above the reference sphere) [m].
  double apogee_alt_m() const { return top_alt_m_; }
  /// Ground distance from the rail [m].
  double range_m() const;
  double elevation_deg() const { return elevation_rad_ / kDegToRad; }
  double heading_deg() const { return heading_rad_ / kDegToRad; }

 private:
  /// Where the rocket was when the last step began.
  struct Fix {
    double t_s = 0.0;
    double lon_rad = 0.0, lat_rad = 0.0, alt_m = 0.0;
  };
  /// The sample at altitude `alt_m` between the last fix and `now`, from the world's models.
  AirSample sample_between(const EffectorContext& ctx, const Fix& now, double alt_m) const;
  std::string phase() const;

  std::vector<AirSample> samples_;
  std::optional<Fix> fix_;
  bool ascending_ = true;
  double next_alt_m_ = 0.0;  // the next multiple of kSampleStepM to sample at
  double top_alt_m_ = -1e9;
  bool weather_on_ = true;
  bool burnout_told_ = false, apogee_told_ = false;
  double elevation_rad_ = 0.0, heading_rad_ = 0.0;
  std::optional<mars::Geo> launch_geo_;
  double epoch_mjd_ = 0.0;  // the world's, for the dates of a save
  // Times read from a scenario (MJD) until the world's clock is known (resolve_references).
  std::vector<double> pending_sample_mjd_;
  std::optional<double> pending_fix_mjd_;
  /// ROCKET_STATE: what LAUNCH, FIX and SAMPLE give in degrees and dates, exactly (the rail's
  /// place and angles, the fix's and the samples' times and places), and the apogee told.
  struct ExactRecord {
    std::optional<mars::Geo> launch;
    double elevation_rad = 0.0, heading_rad = 0.0;
    bool apogee_told = false;
    std::optional<Fix> fix;
    std::vector<Fix> samples;  // time and place of each SAMPLE (alt_m unused)
  };
  static void exchange(scenario::StateIo& io, ExactRecord& r);
  std::optional<ExactRecord> pending_exact_;
};

}  // namespace drm1
