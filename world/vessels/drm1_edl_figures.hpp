// The DRM1 entry, descent and landing figures of the manual (sections 4, 5, 9 and 10.4), in one
// place for the vehicle, its flight software and their tests.
#pragma once

#include "world/math.hpp"

namespace drm1::edl {

// Section 10.4, the autopilot's event altitudes. Below 20 km they are heights above the ground
// (Orbiter's Mars was a smooth sphere, so the manual's altitudes were both).
inline constexpr double kEntryInterfaceAltM = 120e3;  // turn prograde
inline constexpr double kHoldLevelAltM = 100e3;       // prograde off, hold level on
inline constexpr double kTrimReleaseAltM = 50e3;      // release to the aerodynamic trim
inline constexpr double kDeorbitPeriapsisAltM = -20e3;  // burn until periapsis is 20 km under
inline constexpr double kRetrogradeTurnDistanceM = 200e3;  // before the burn point
inline constexpr double kNominalChuteAglM = 10000.0;
inline constexpr double kBackflipAboveChuteM = 2500.0;  // 12.5 km for the nominal chute
inline constexpr double kBackflipDurationS = 25.0;
inline constexpr double kBackplateJettisonAglM = 9000.0;
inline constexpr double kLanderReleaseAglM = 4000.0;
inline constexpr double kLegsDeployAglM = 3000.0;

// Section 4 and 5: aeroshell at about 40 degrees trim once released, four 50 m chutes.
inline constexpr double kNominalEntryAoaRad = 40.0 * kDegToRad;
inline constexpr double kChuteDiameterM = 50.0;
inline constexpr int kChuteCount = 4;
inline constexpr double kChuteDragCoefficient = 0.45;
inline constexpr double kChuteInflationS = 4.0;
/// CD*A of all four canopies fully open.
inline constexpr double kChuteDragAreaM2 =
    kChuteCount * kChuteDragCoefficient * kPi * 0.25 * kChuteDiameterM * kChuteDiameterM;
/// The bare lander after release: a bluff body about 8 m across.
inline constexpr double kLanderDragAreaM2 = 50.0;

// Hover engines (section 4): four of 150 kN at 380 s.
inline constexpr double kHoverEngineThrustN = 150e3;
inline constexpr int kHoverEngineCount = 4;
inline constexpr double kHoverIspS = 380.0;

/// Canopy drag area during inflation: the area grows with the square of the fraction of the
/// inflation time, which puts the peak load (about 20 g, the manual's figure) near full open.
double chute_drag_area_m2(double seconds_since_deploy);

/// How far the back-flip has gone, 0 at its start to 1 after kBackflipDurationS: the share of
/// the blunt, flipped shell's forces in the blend with the trimmed shell's.
double backflip_progress(double seconds_since_start);
/// The angle the trim has walked to at that progress: from the trimmed angle of attack round
/// through broadside to 180 deg (backplate forward), as the centre-of-mass shift moves it.
double backflip_trim_rad(double trim_aoa_rad, double progress);

}  // namespace drm1::edl
