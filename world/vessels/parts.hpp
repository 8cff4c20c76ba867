// What a vessel is made of: mass parts, propellant tanks, thrusters and RCS, and the sums of them.
#pragma once

#include <string>
#include <vector>

#include "world/math.hpp"
#include "world/vessels/joints.hpp"

namespace drm1 {

/// A rigid piece of the vessel. Its own inertia is m * k^2 about its centre on each body axis.
struct MassPart {
  std::string name;
  double mass_kg = 0.0;
  Vec3 position_B = Vec3::Zero();
  Vec3 gyration_radii_m = Vec3::Zero();
  bool present = true;  // jettisoned or deployed parts stay listed (saves, HUD) but weigh nothing
};

struct PropellantTank {
  std::string name;
  double capacity_kg = 0.0;
  double mass_kg = 0.0;
  Vec3 position_B = Vec3::Zero();
  bool present = true;
  double level() const { return capacity_kg > 0.0 ? mass_kg / capacity_kg : 0.0; }
};

enum class ThrusterGroup { Main, Retro, Hover };

/// A throttleable engine. Thrust acts along direction_B at position_B.
struct Thruster {
  std::string name;
  ThrusterGroup group = ThrusterGroup::Main;
  int tank = 0;
  Vec3 position_B = Vec3::Zero();
  Vec3 direction_B = Vec3::UnitX();
  double max_thrust_n = 0.0;
  double isp_s = 0.0;
  double level = 0.0;     // commanded throttle 0..1
  bool enabled = true;    // engine doors, staging
  double thrust_scale = 1.0;  // dispersion of thrust (Monte Carlo); Isp scaled separately
  double isp_scale = 1.0;
};

/// Reaction control as couples of jets: a rotation command per axis yields a pure torque, a
/// translation command a pure force; every firing jet draws propellant by its thrust and Isp.
struct RcsSystem {
  double jet_thrust_n = 0.0;
  double isp_s = 0.0;
  Vec3 moment_arm_m = Vec3::Zero();  // lever arm of the jet couple about each body axis
  int tank = 0;
  bool present = false;
};

/// Commands the flight software or the pilot set; the integrator reads them.
struct Controls {
  Vec3 rcs_rotation = Vec3::Zero();     // -1..1 per body axis (roll x, pitch y, yaw z)
  Vec3 rcs_translation = Vec3::Zero();  // -1..1 per body axis
};

struct MassProperties {
  double mass_kg = 0.0;
  Vec3 com_B = Vec3::Zero();
  Mat3 inertia_B = Mat3::Identity();  // about the centre of mass
};

MassProperties mass_properties(const std::vector<MassPart>& parts,
                               const std::vector<PropellantTank>& tanks);

/// A body's mass properties in its own frame, and where that frame sits in the sum's frame.
struct PlacedMass {
  MassProperties mp;
  RelativePose pose;
};
/// The sum of several bodies (parallel-axis theorem), in the frame of the poses.
MassProperties combine_mass_properties(const std::vector<PlacedMass>& bodies);

}  // namespace drm1
