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
  double level = 0.0;         // commanded throttle 0..1
  bool enabled = true;        // engine doors, staging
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

/// Mass, first moment and inertia about the frame's origin: the form in which bodies add. The
/// parts of a vessel change seldom and its tanks every step under thrust, so the parts' sum is
/// kept and only the tanks are added to it again.
struct MassSum {
  double mass_kg = 0.0;
  Vec3 moment = Vec3::Zero();
  Mat3 inertia_origin = Mat3::Zero();

  void add_point(double m, const Vec3& p);
  /// A part: a point mass with its own inertia m k^2 about its centre on each axis.
  void add_part(double m, const Vec3& p, const Vec3& gyration_radii_m);
  /// A whole body (its mass properties in its own frame), whose frame sits at `pose` in this one.
  void add_body(const MassProperties& body, const RelativePose& pose);
  /// The present tanks, as point masses.
  void add_tanks(const std::vector<PropellantTank>& tanks);
  void add(const MassSum& other);
  /// About the centre of mass, the inertia kept invertible; a massless sum weighs 1 kg.
  MassProperties about_centre() const;
};

/// The present parts, each weighing what it says, or part i weighing part_mass_kg[i].
MassSum sum_parts(const std::vector<MassPart>& parts);
MassSum sum_parts(const std::vector<MassPart>& parts, const std::vector<double>& part_mass_kg);

}  // namespace drm1
