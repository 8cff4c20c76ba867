// What pushes on a vessel: the effector interface (Basilisk's dynamic effectors, Orbiter's
// AddForce). A vessel is a rigid body plus a list of effectors; the world sums them each step,
// so a new force is a new effector, never a special case in the integrator.
#pragma once

#include <string_view>

#include "world/math.hpp"

namespace drm1 {

namespace mars {
class AtmosphereModel;
class MarsFrames;
class WindModel;
}  // namespace mars
class Vessel;
struct MassProperties;
struct RigidState;

/// Sum of what the effectors contribute at one state: field accelerations (gravity) in N, and
/// forces and torques (about the centre of mass) in body axes.
struct Wrench {
  Vec3 accel_N = Vec3::Zero();
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();
};

/// The world as an effector sees it over one step.
struct EffectorContext {
  const Vessel& vessel;
  const MassProperties& mass;
  const mars::MarsFrames& frames;
  const mars::AtmosphereModel& atmosphere;
  const mars::WindModel& wind;
  double mission_time_s = 0.0;
  double mjd = 0.0;
  double dt_s = 0.0;
};

class Effector {
 public:
  virtual ~Effector() = default;
  virtual std::string_view name() const = 0;
  /// Once a step, before integration: sample what is held over the step (throttles, wind).
  virtual void prepare(const EffectorContext&) {}
  /// Adds the effector's share at a state within the step (called at each integrator stage).
  virtual void accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& w) const = 0;
  /// After the step: use up what the step consumed (propellant).
  virtual void finish(Vessel&) {}
  /// True when the world's exact Kepler coast may stand in for this effector (it pushes nothing
  /// there). The world checks thrust and the air's ceiling itself; any other push needs steps.
  virtual bool allows_coast() const { return false; }
};

}  // namespace drm1
