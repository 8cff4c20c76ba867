// Monte Carlo's handle on a vessel's truth model: the dispersions it can take and the figures a
// run reports that the generic Vessel interface does not carry. server/montecarlo.cpp uses
// only this, never a concrete class.
#pragma once

namespace drm1 {

/// Truth-model dispersions for Monte Carlo runs: the flight software is not told them.
struct VehicleDispersion {
  double lift_scale = 1.0;
  double drag_scale = 1.0;
  double chute_drag_scale = 1.0;
  double mass_scale = 1.0;    // dry parts
  double thrust_scale = 1.0;  // every engine
  double isp_scale = 1.0;
  friend bool operator==(const VehicleDispersion&, const VehicleDispersion&) = default;
};

class Dispersible {
 public:
  /// Applies the dispersions to the truth vehicle (call once, after loading).
  virtual void apply_dispersion(const VehicleDispersion& d) = 0;
  virtual const VehicleDispersion& dispersion() const = 0;
  /// True while the guided entry flies: the release miss is split from where it began.
  virtual bool in_guided_entry() const = 0;
  /// Height above the ground at which the parachutes opened (or are planned to).
  virtual double chute_agl_m() const = 0;
  /// Propellant left for landing (the lander's own tank, not the aeroshell's).
  virtual double landing_propellant_kg() const = 0;

 protected:
  ~Dispersible() = default;
};

}  // namespace drm1
