// The effectors every vessel has: gravity (with J2), its engines and RCS (fed from its tanks),
// and the air (its own aerodynamic model in the world's atmosphere and wind).
#pragma once

#include <vector>

#include "world/mars/frames.hpp"
#include "world/physics/effector.hpp"

namespace drm1 {

class GravityEffector final : public Effector {
 public:
  std::string_view name() const override { return "gravity"; }
  bool allows_coast() const override { return true; }  // the coast is exact Kepler
  void accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& w) const override;
};

/// Engines and RCS at their commanded levels, each scaled down alike when its tank cannot feed
/// the whole step; the propellant burns when the step is done.
class EngineEffector final : public Effector {
 public:
  std::string_view name() const override { return "engines"; }
  bool allows_coast() const override { return true; }  // can_coast checks under_thrust
  void prepare(const EffectorContext& ctx) override;
  void accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& w) const override;
  void finish(Vessel& v) override;

 private:
  Vec3 force_B_ = Vec3::Zero();
  Vec3 torque_B_ = Vec3::Zero();
  std::vector<double> burn_kg_;  // per tank, this step
  // Per tank, this step: what the consumers ask and the share they get (kept to spare the
  // allocations of a step).
  std::vector<double> demand_, scale_;
};

/// The vessel's aerodynamics (parachutes included) in the air it flies through; the wind is
/// sampled once a step where the step starts: it varies over kilometres, not metres.
class AeroEffector final : public Effector {
 public:
  std::string_view name() const override { return "aerodynamics"; }
  bool allows_coast() const override { return true; }  // can_coast checks kDragCeilingM
  void prepare(const EffectorContext& ctx) override;
  void accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& w) const override;

 private:
  mars::Geo geo0_;
  Vec3 wind_N_ = Vec3::Zero();
};

}  // namespace drm1
