// The lines a save adds to Orbiter's so that a loaded world flies on bit for bit: Orbiter's keys
// are rounded (RPOS in the ecliptic, AROT as Euler angles, PRPLEVEL as a fraction, POS in
// degrees) and its Date is the only clock. Generic to every vessel; what a class holds it
// writes itself (Vessel::save_state).
//   environment  MissionClock EPOCH_MJD STEPS DT_S   the world's epoch and its step count
//                Atmosphere SCALE SEED SIGMA CORR_M  a dispersed truth atmosphere
//   vessel       STATE_N rx ry rz vx vy vz qw qx qy qz wx wy wz   inertial state, exact
//                SURFACE_FIX LON_RAD LAT_RAD HEADING_RAD           a landed vessel's pin
//                TANK_KG m0 m1 ...                                 propellant in each tank
//                CONTROLS rx ry rz tx ty tz                        RCS commands held
//                TELEMETRY ax ay az PEAK_G PEAK_G_T_S              the accelerometer's last
//                HUD_INFO CREW CARGO MEMBER ITEM    the b and 8 pages, the selections
//                GRAPPLED NAME ...                  the items grappled, oldest first
//                SITE LON_RAD LAT_RAD     in flight near the ground: its surface site's anchor
// Each must agree with the Orbiter line it refines (Date, RPOS/RVEL/AROT/VROT, POS/HEADING): a
// file whose Orbiter lines were edited by hand is refused with the reason, never half-applied.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "world/scenario/scenario_text.hpp"
#include "world/vessels/vessel.hpp"
#include "world/world.hpp"

namespace drm1::scenario {

/// What a ship block's exact lines said, applied once its Orbiter lines are read.
struct ExactLines {
  std::optional<RigidState> state;
  const Line* state_line = nullptr;
  std::optional<SurfaceFix> fix;
  const Line* fix_line = nullptr;
  std::optional<std::vector<double>> tank_kg;
  const Line* tank_line = nullptr;
  std::optional<Controls> controls;
  struct Instruments {
    Vec3 accel_nongrav_N = Vec3::Zero();
    double peak_g = 0.0;
    double peak_g_t_s = 0.0;
  };
  std::optional<Instruments> telemetry;
  /// HUD_INFO: the crew and cargo pages shown, the member and the catalogue item selected.
  struct Pages {
    bool crew = false, cargo = false;
    std::int64_t member = 0, item = 0;
  };
  std::optional<Pages> hud_info;
  const Line* hud_line = nullptr;
  std::optional<std::vector<std::string>> grappled;  // GRAPPLED: oldest first
  std::optional<std::pair<double, double>> site;     // SITE: the anchor of its surface site
};

/// Consumes one of the vessel lines above (false for another key); throws ScenarioError for a
/// bad value.
bool read_exact_line(const Line& line, ExactLines& out, std::string_view file);

/// Appends a vessel's exact lines to its block.
void write_exact_lines(const World& world, const Vessel& v,
                       std::vector<std::pair<std::string, std::string>>& lines);

/// The state Orbiter's lines gave, replaced by STATE_N when it agrees with them (throws when it
/// does not).
RigidState exact_state(const ExactLines& x, const RigidState& from_orbiter_lines, bool had_rpos,
                       bool had_arot, std::string_view file);
/// The pin POS and HEADING gave (degrees), replaced by SURFACE_FIX when it agrees.
SurfaceFix exact_fix(const ExactLines& x, const SurfaceFix& from_pos, std::string_view file);
/// Tanks, controls and HUD pages (after PRPLEVEL and the class's finish_load).
void apply_exact_contents(Vessel& v, const ExactLines& x, std::string_view file);
/// A vessel in flight rejoins the surface site it was saved in (after its state is set).
void apply_exact_site(World& world, Vessel& v, const ExactLines& x);
/// The instruments, after the world's telemetry of a load (which reads no accelerometer).
void apply_exact_telemetry(Vessel& v, const ExactLines& x);

/// The world as the environment's MissionClock and Atmosphere lines describe it: its epoch
/// (else the document's Date) and its options with the atmosphere's dispersion.
struct WorldClock {
  double epoch_mjd = kDefaultMjd;
  std::int64_t steps = 0;
};
WorldClock clock_from_doc(const ScenarioDoc& doc, const WorldOptions& options,
                          std::string_view file);
WorldOptions options_from_doc(const ScenarioDoc& doc, WorldOptions options, std::string_view file);
/// Writes the world's clock and atmosphere into a captured document's environment.
void capture_clock_and_atmosphere(const World& world, ScenarioDoc& doc);

}  // namespace drm1::scenario
