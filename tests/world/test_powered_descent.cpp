// Powered descent flown closed loop: a point-mass lander over flat ground with dispersed engines,
// wind drag and a lagging attitude loop, steered by the descent software.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "world/gnc/powered_descent.hpp"
#include "world/vessels/drm1_edl_figures.hpp"

using namespace drm1;

namespace {

constexpr double kG = 3.71;
constexpr double kRho = 0.02;
constexpr double kDt = 0.02;
constexpr double kMaxThrustN = edl::kHoverEngineCount * edl::kHoverEngineThrustN;
constexpr double kCargoMassKg = 72890.0;
constexpr double kCargoPropKg = 44670.0;
constexpr double kHabitatMassKg = 72680.0;
constexpr double kHabitatPropKg = 11970.0;

// What the descent software reads for a lander at r, v (target frame) of the flight computer's
// mass, with the nominal engines, on Mars.
PoweredDescentInput lander_input(const Vec3& r, const Vec3& v, double mass_kg = kCargoMassKg) {
  PoweredDescentInput in;
  in.r_H = r;
  in.v_H = v;
  in.mass_kg = mass_kg;
  in.max_thrust_n = kMaxThrustN;
  in.isp_s = edl::kHoverIspS;
  in.g_mps2 = kG;
  return in;
}

struct Case {
  double mass_kg = kCargoMassKg;
  double prop_kg = kCargoPropKg;
  Vec3 r0_H = Vec3(600.0, 0.0, 4000.0);  // lander relative to the target
  Vec3 v0_H = Vec3(0.0, 20.0, -110.0);
  double thrust_error = 0.0;  // true thrust = commanded * (1 + error)
  double isp_error = 0.0;
  Vec3 wind_H = Vec3::Zero();  // air velocity over the ground
  double heading0_rad = 0.0;
  double tilt0_rad = 8.0 * kDegToRad;  // swinging a little at release
  double max_time_s = 400.0;
};

struct Result {
  bool touched_down = false;
  double miss_m = 0.0;
  double vz_mps = 0.0;  // at touchdown, positive down
  double vh_mps = 0.0;
  double prop_left_kg = 0.0;
  double ignition_alt_m = 0.0;
  double thrust_scale = 1.0;
  double max_tilt_low_deg = 0.0;  // largest true tilt below 100 m
  std::string stages;
  std::vector<double> hud_ignition_alts;  // "eng ign@" through stage A
  std::vector<double> hud_heights;
  std::vector<double> light_ats;  // "eng ign@" raised by the turn still to make
};

// Rotates `from` toward `to` by at most `angle` (both unit).
Vec3 turn_toward(const Vec3& from, const Vec3& to, double angle) {
  const double full = std::acos(std::clamp(from.dot(to), -1.0, 1.0));
  if (full <= angle || full < 1e-12) return to;
  Vec3 axis = from.cross(to);
  if (axis.norm() < 1e-12) axis = from.unitOrthogonal();
  return Eigen::AngleAxisd(angle, axis.normalized()) * from;
}

double tilt_of(const Vec3& dir) {
  return std::acos(std::clamp(dir.z(), -1.0, 1.0));
}

// The truth model: point mass, flat ground, drag on the air-relative velocity, the thrust axis
// following the command through a 1 s first-order lag with a 15 deg/s rate limit, the nose
// through a 10 deg/s rate limit. The flight computer's mass estimate integrates nominal flow.
// Called after each guidance cycle; the pilot's hand on the switches.
using Hook =
    std::function<void(PoweredDescentGuidance&, const Vec3& r_H, const PoweredDescentCommand&)>;

Result fly(const Case& c, PoweredDescentGuidance& gd, const Hook& hook = {}) {
  Result res;
  Vec3 r = c.r0_H;
  Vec3 v = c.v0_H;
  double m = c.mass_kg;
  double m_est = c.mass_kg;
  double prop = c.prop_kg;
  double heading = c.heading0_rad;
  Vec3 axis(std::sin(c.tilt0_rad), 0.0, std::cos(c.tilt0_rad));
  Vec3 accel_meas =
      -0.5 * kRho * edl::kLanderDragAreaM2 * (v - c.wind_H).norm() * (v - c.wind_H) / m;
  const double isp_true = edl::kHoverIspS * (1.0 + c.isp_error);
  char last_stage = 0;
  for (double t = 0.0; t < c.max_time_s; t += kDt) {
    PoweredDescentInput in = lander_input(r, v, m_est);
    in.accel_meas_H = accel_meas;
    in.heading_rad = heading;
    in.thrust_axis_H = axis;
    in.t_s = t;
    const PoweredDescentCommand cmd = gd.update(in, kDt);
    if (hook) hook(gd, r, cmd);
    if (cmd.stage != last_stage) {
      res.stages.push_back(cmd.stage);
      last_stage = cmd.stage;
    }
    if (gd.ignited() && res.ignition_alt_m == 0.0) res.ignition_alt_m = cmd.ignition_alt_m;
    if (!gd.ignited()) {
      res.hud_ignition_alts.push_back(cmd.ignition_alt_m);
      res.hud_heights.push_back(r.z());
      res.light_ats.push_back(cmd.light_at_m);
    }

    const double lag_step = std::acos(std::clamp(axis.dot(cmd.thrust_dir_H), -1.0, 1.0)) * kDt;
    axis =
        turn_toward(axis, cmd.thrust_dir_H.normalized(), std::min(lag_step, 15.0 * kDegToRad * kDt))
            .normalized();
    const double dh = wrap_pi(cmd.heading_rad - heading);
    heading =
        wrap_two_pi(heading + std::clamp(dh, -10.0 * kDegToRad * kDt, 10.0 * kDegToRad * kDt));

    const double throttle = cmd.engines_on ? cmd.throttle : 0.0;
    double thrust = throttle * kMaxThrustN * (1.0 + c.thrust_error);
    if (prop <= 0.0) thrust = 0.0;
    const Vec3 v_air = v - c.wind_H;
    const Vec3 drag = -0.5 * kRho * edl::kLanderDragAreaM2 * v_air.norm() * v_air;
    const Vec3 f_ng = thrust * axis + drag;
    accel_meas = f_ng / m;
    const Vec3 a = accel_meas - kG * Vec3::UnitZ();
    const double mdot = thrust / (isp_true * kG0);
    m -= mdot * kDt;
    prop -= mdot * kDt;
    m_est -= throttle * kMaxThrustN / (edl::kHoverIspS * kG0) * kDt;
    v += a * kDt;
    r += v * kDt;
    if (r.z() < 100.0 && thrust > 0.0) {
      res.max_tilt_low_deg = std::max(res.max_tilt_low_deg, tilt_of(axis) * kRadToDeg);
    }
    if (r.z() <= 0.0) {
      res.touched_down = true;
      gd.notify_touchdown();
      break;
    }
  }
  res.miss_m = std::hypot(r.x(), r.y());
  res.vz_mps = -v.z();
  res.vh_mps = std::hypot(v.x(), v.y());
  res.prop_left_kg = prop;
  res.thrust_scale = gd.thrust_scale();
  return res;
}

Result fly(const Case& c) {
  PoweredDescentGuidance gd;
  return fly(c, gd);
}

Vec3 horizontal(double magnitude, double bearing_deg) {
  return {magnitude * std::cos(bearing_deg * kDegToRad),
          magnitude * std::sin(bearing_deg * kDegToRad), 0.0};
}

}  // namespace

TEST(PoweredDescent, NominalLandsOnTarget) {
  const Result r = fly(Case{});
  std::printf(
      "nominal: ignition %.0f m, miss %.2f m, vz %.2f m/s, vh %.3f m/s, prop left %.0f kg\n",
      r.ignition_alt_m, r.miss_m, r.vz_mps, r.vh_mps, r.prop_left_kg);
  ASSERT_TRUE(r.touched_down);
  EXPECT_LT(r.miss_m, 2.0);
  EXPECT_LE(r.vz_mps, 1.0);
  EXPECT_GE(r.vz_mps, 0.0);
  EXPECT_LE(r.vh_mps, 0.3);
  EXPECT_LT(r.max_tilt_low_deg, 15.0);
}

TEST(PoweredDescent, StagesRunAThroughFInOrder) {
  const Result r = fly(Case{});
  EXPECT_EQ(r.stages, "ABCDEF");
}

TEST(PoweredDescent, IgnitionAltitudeGrowsToMeetTheLander) {
  const Result r = fly(Case{});
  ASSERT_GT(r.hud_ignition_alts.size(), 10u);
  EXPECT_GT(r.ignition_alt_m, 1500.0);
  EXPECT_LT(r.ignition_alt_m, 3500.0);
  // "eng ign@" rises as the lander falls faster, and the engines light where the two meet.
  EXPECT_GT(r.hud_ignition_alts.back(), r.hud_ignition_alts.front() + 100.0);
  for (size_t i = 1; i < r.hud_ignition_alts.size(); ++i) {
    EXPECT_GE(r.hud_ignition_alts[i], r.hud_ignition_alts[i - 1] - 1.0) << i;
  }
  // They light where the lander meets that height raised by its fall while the engines turn
  // to the burn (never below the prediction), on the cycle nearest to it: the last cycle
  // before is at most one and a half cycles' closing (the fall plus the rise) above.
  const size_t n = r.hud_heights.size();
  const double closing = (r.hud_heights[n - 2] - r.hud_heights[n - 1]) +
                         std::max(0.0, r.light_ats[n - 1] - r.light_ats[n - 2]);
  EXPECT_GE(r.light_ats.back(), r.hud_ignition_alts.back());
  EXPECT_GT(r.hud_heights.back(), r.light_ats.back());
  EXPECT_LT(r.hud_heights.back() - r.light_ats.back(), 1.5 * closing + 0.1);
  EXPECT_NEAR(r.ignition_alt_m, r.light_ats.back(), 1.5 * closing + 0.1);
}

TEST(PoweredDescent, ThrustEstimateFindsAWeakEngine) {
  Case c;
  c.thrust_error = -0.03;
  const Result r = fly(c);
  ASSERT_TRUE(r.touched_down);
  // The estimate also carries the mass estimate's error, a fraction of a percent here.
  EXPECT_NEAR(r.thrust_scale, 0.97, 0.01);
  EXPECT_LT(r.miss_m, 2.0);
}

TEST(PoweredDescent, DispersionSweepLandsSafely) {
  struct Geometry {
    double offset_m, offset_bearing_deg, speed_mps, speed_bearing_deg, descent_mps;
    double wind_mps, wind_from_deg;
  };
  // Offsets to 1.5 km, drift to 40 m/s in every direction relative to the target, winds to
  // 30 m/s from all quarters.
  const std::vector<Geometry> geometries = {
      {0.0, 0.0, 0.0, 0.0, 110.0, 0.0, 0.0},
      {600.0, 0.0, 20.0, 90.0, 110.0, 15.0, 45.0},
      {1000.0, 135.0, 40.0, 135.0, 120.0, 30.0, 270.0},  // drifting away
      {1500.0, 250.0, 20.0, 70.0, 100.0, 30.0, 180.0},   // drifting toward
      {1500.0, 40.0, 40.0, 130.0, 115.0, 15.0, 90.0},    // drifting across
      {800.0, 300.0, 30.0, 300.0, 105.0, 30.0, 0.0},
      {300.0, 200.0, 40.0, 20.0, 120.0, 30.0, 135.0},
      {1200.0, 90.0, 10.0, 270.0, 110.0, 0.0, 0.0},
  };
  double worst_miss = 0.0, worst_vz = 0.0, worst_vh = 0.0;
  double min_prop_hab = 1e9, min_prop_cargo = 1e9;
  int runs = 0;
  for (const bool habitat : {false, true}) {
    for (const double te : {-0.03, 0.03}) {
      for (const double ie : {-0.01, 0.01}) {
        for (const Geometry& g : geometries) {
          Case c;
          c.mass_kg = habitat ? kHabitatMassKg : kCargoMassKg;
          c.prop_kg = habitat ? kHabitatPropKg : kCargoPropKg;
          c.thrust_error = te;
          c.isp_error = ie;
          // The offset is where the lander is from the target: a bearing from the target.
          c.r0_H = horizontal(g.offset_m, g.offset_bearing_deg) + Vec3(0, 0, 4000.0);
          c.v0_H = horizontal(g.speed_mps, g.speed_bearing_deg) + Vec3(0, 0, -g.descent_mps);
          c.wind_H = -horizontal(g.wind_mps, g.wind_from_deg);
          c.heading0_rad = g.speed_bearing_deg * kDegToRad;
          const Result r = fly(c);
          ++runs;
          if (std::getenv("PD_VERBOSE")) {  // one line per run, for tuning
            std::printf(
                "hab %d thrust %+.2f isp %+.2f off %4.0f@%3.0f v %2.0f@%3.0f wind %2.0f: "
                "ign %5.0f miss %6.2f vz %4.2f vh %5.3f prop %6.0f\n",
                habitat, te, ie, g.offset_m, g.offset_bearing_deg, g.speed_mps, g.speed_bearing_deg,
                g.wind_mps, r.ignition_alt_m, r.miss_m, r.vz_mps, r.vh_mps, r.prop_left_kg);
          }
          SCOPED_TRACE(testing::Message()
                       << "habitat " << habitat << " thrust " << te << " isp " << ie << " offset "
                       << g.offset_m << " speed " << g.speed_mps << " wind " << g.wind_mps);
          ASSERT_TRUE(r.touched_down);
          EXPECT_LT(r.miss_m, 10.0);
          EXPECT_LE(r.vz_mps, 1.0);
          EXPECT_LE(r.vh_mps, 0.3);
          EXPECT_GT(r.prop_left_kg, 0.0);
          if (habitat) {
            EXPECT_GE(r.prop_left_kg, 2000.0);
          }
          worst_miss = std::max(worst_miss, r.miss_m);
          worst_vz = std::max(worst_vz, r.vz_mps);
          worst_vh = std::max(worst_vh, r.vh_mps);
          (habitat ? min_prop_hab : min_prop_cargo) =
              std::min(habitat ? min_prop_hab : min_prop_cargo, r.prop_left_kg);
        }
      }
    }
  }
  std::printf(
      "sweep of %d: worst miss %.2f m, worst vz %.2f m/s, worst vh %.3f m/s, "
      "min propellant left: habitat %.0f kg, cargo %.0f kg\n",
      runs, worst_miss, worst_vz, worst_vh, min_prop_hab, min_prop_cargo);
}

TEST(PoweredDescent, P1AloneHoldsTheSetDescentRate) {
  PoweredDescentGuidance gd;
  gd.set_autopilot(false);
  gd.set_programmes(true, false, false, false);
  gd.set_descent_rate(3.0);
  gd.step_descent_rate(-4);  // four presses of the down arrow: 2 m/s faster
  EXPECT_DOUBLE_EQ(gd.descent_rate(), 5.0);
  // A weak engine the software must find for itself, starting 15 m/s off the set rate.
  Vec3 r(0.0, 0.0, 1500.0), v(0.0, 0.0, -20.0);
  double m = kCargoMassKg;
  Vec3 acc = Vec3::Zero();
  double worst = 0.0;
  for (double t = 0.0; t < 60.0; t += kDt) {
    PoweredDescentInput in = lander_input(r, v, m);
    in.accel_meas_H = acc;
    in.t_s = t;
    const PoweredDescentCommand cmd = gd.update(in, kDt);
    EXPECT_TRUE(cmd.p1 && !cmd.p2 && !cmd.p3 && !cmd.p4);
    EXPECT_NEAR(cmd.thrust_dir_H.z(), 1.0, 1e-9);  // P1 alone thrusts straight up
    const double thrust = (cmd.engines_on ? cmd.throttle : 0.0) * kMaxThrustN * 0.97;
    const Vec3 drag = -0.5 * kRho * edl::kLanderDragAreaM2 * v.norm() * v;
    acc = (thrust * cmd.thrust_dir_H + drag) / m;
    m -= thrust / (edl::kHoverIspS * kG0) * kDt;
    v += (acc - kG * Vec3::UnitZ()) * kDt;
    r += v * kDt;
    if (t > 30.0) worst = std::max(worst, std::abs(-v.z() - 5.0));
  }
  EXPECT_GT(r.z(), 0.0);
  EXPECT_LT(worst, 0.2);
}

TEST(PoweredDescent, P2AloneNullsHorizontalVelocity) {
  PoweredDescentGuidance gd;
  gd.set_autopilot(false);
  gd.set_programmes(false, true, false, false);
  Vec3 r(200.0, -300.0, 2000.0), v(12.0, -9.0, -5.0);
  Vec3 axis = Vec3::UnitZ();
  double m = kCargoMassKg;
  Vec3 acc = Vec3::Zero();
  for (double t = 0.0; t < 40.0; t += kDt) {
    PoweredDescentInput in = lander_input(r, v, m);
    in.accel_meas_H = acc;
    in.t_s = t;
    const PoweredDescentCommand cmd = gd.update(in, kDt);
    EXPECT_TRUE(!cmd.p1 && cmd.p2 && !cmd.p3 && !cmd.p4);
    const double lag_step = std::acos(std::clamp(axis.dot(cmd.thrust_dir_H), -1.0, 1.0)) * kDt;
    axis = turn_toward(axis, cmd.thrust_dir_H, std::min(lag_step, 15.0 * kDegToRad * kDt));
    const double thrust = (cmd.engines_on ? cmd.throttle : 0.0) * kMaxThrustN;
    acc = thrust * axis / m;
    m -= thrust / (edl::kHoverIspS * kG0) * kDt;
    v += (acc - kG * Vec3::UnitZ()) * kDt;
    r += v * kDt;
  }
  EXPECT_LT(std::hypot(v.x(), v.y()), 0.3);
  // Without P1 the engines carry the weight: the descent rate stays about where it was.
  EXPECT_NEAR(v.z(), -5.0, 1.5);
}

TEST(PoweredDescent, P4AloneWithP1FliesToTheTargetAndLands) {
  PoweredDescentGuidance gd;
  gd.set_autopilot(false);
  gd.set_programmes(true, false, true, true);
  Case c;
  c.r0_H = Vec3(-400.0, 250.0, 800.0);
  c.v0_H = Vec3(5.0, 0.0, -10.0);
  c.tilt0_rad = 0.0;
  c.heading0_rad = 0.0;
  const Result r = fly(c, gd);
  ASSERT_TRUE(r.touched_down);
  EXPECT_LT(r.miss_m, 10.0);
  EXPECT_LE(r.vz_mps, 1.0);
  EXPECT_LE(r.vh_mps, 0.5);
}

TEST(PoweredDescent, EnginesStayOffAfterTouchdown) {
  PoweredDescentGuidance gd;
  gd.notify_touchdown();
  const PoweredDescentInput in = lander_input(Vec3::Zero(), Vec3::Zero());
  const PoweredDescentCommand cmd = gd.update(in, kDt);
  EXPECT_FALSE(cmd.engines_on);
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.0);
}

TEST(PoweredDescent, PilotTakesOverWithTheActiveProgrammes) {
  PoweredDescentGuidance gd;
  bool handed_over = false;
  bool flags_kept = false;
  const Result r =
      fly(Case{}, gd,
          [&](PoweredDescentGuidance& g, const Vec3& r_H, const PoweredDescentCommand& cmd) {
            if (!handed_over && cmd.stage == 'E' && r_H.z() < 300.0) {
              g.set_autopilot(false);
              handed_over = true;
            } else if (handed_over && !flags_kept) {
              // The autopilot's stage E programmes carry on under the pilot.
              flags_kept = cmd.p1 && !cmd.p2 && cmd.p3 && cmd.p4 && cmd.engines_on;
            }
          });
  EXPECT_TRUE(handed_over);
  EXPECT_TRUE(flags_kept);
  ASSERT_TRUE(r.touched_down);
  EXPECT_LT(r.miss_m, 10.0);
  EXPECT_LE(r.vz_mps, 1.0);
  EXPECT_LE(r.vh_mps, 0.5);
}

TEST(PoweredDescent, ThrustEstimateIgnoresADeadAccelerometer) {
  PoweredDescentGuidance gd;
  gd.set_autopilot(false);
  gd.set_programmes(true, false, false, false);
  PoweredDescentInput in = lander_input(Vec3(0.0, 0.0, 1000.0), Vec3(0.0, 0.0, -5.0));
  in.accel_meas_H = Vec3::Zero();
  for (int i = 0; i < 500; ++i) {
    in.t_s = i * kDt;
    gd.update(in, kDt);
  }
  EXPECT_DOUBLE_EQ(gd.thrust_scale(), 1.0);
}

TEST(PoweredDescent, ATumblingLanderTurnsBeforeItPushes) {
  // Low and fast, so the engines must light at once; the lander still rolled over from release.
  PoweredDescentInput in = lander_input(Vec3(0.0, 0.0, 1500.0), Vec3(0.0, 0.0, -110.0));
  in.thrust_axis_H = Vec3(std::sin(120.0 * kDegToRad), 0.0, std::cos(120.0 * kDegToRad));
  PoweredDescentGuidance tumbling;
  const PoweredDescentCommand c_tumbling = tumbling.update(in, kDt);
  ASSERT_TRUE(c_tumbling.engines_on);
  EXPECT_DOUBLE_EQ(c_tumbling.throttle, PoweredDescentConfig{}.min_throttle);
  // Upright, or tilted as far as the profile ever asks, the same state gets the full push.
  for (const double tilt_deg : {0.0, 30.0}) {
    in.thrust_axis_H = Vec3(std::sin(tilt_deg * kDegToRad), 0.0, std::cos(tilt_deg * kDegToRad));
    PoweredDescentGuidance upright;
    const PoweredDescentCommand c = upright.update(in, kDt);
    ASSERT_TRUE(c.engines_on);
    EXPECT_GT(c.throttle, 0.9) << tilt_deg;
  }
}

TEST(PoweredDescent, EnginesStillTurningOverLightHigher) {
  // At 3 km, falling at 100 m/s: an upright lander waits for the predicted height, one hanging
  // engines-up lights now, for it falls on while it turns and pushes only once turned.
  PoweredDescentInput in = lander_input(Vec3(0.0, 0.0, 3000.0), Vec3(0.0, 0.0, -100.0));
  PoweredDescentGuidance upright;
  const PoweredDescentCommand c_up = upright.update(in, kDt);
  EXPECT_FALSE(c_up.engines_on);
  EXPECT_LT(c_up.ignition_alt_m, 3000.0);
  EXPECT_NEAR(c_up.light_at_m, c_up.ignition_alt_m, 1e-6);
  in.thrust_axis_H = -Vec3::UnitZ();
  PoweredDescentGuidance hanging;
  const PoweredDescentCommand c_hang = hanging.update(in, kDt);
  // 180 deg at the allowed 10 deg/s is 18 s of fall, well over the kilometre to the prediction.
  EXPECT_TRUE(c_hang.engines_on);
  EXPECT_DOUBLE_EQ(c_hang.ignition_alt_m, 3000.0);                         // lit where it is
  EXPECT_DOUBLE_EQ(c_hang.throttle, PoweredDescentConfig{}.min_throttle);  // until turned
}

TEST(PoweredDescent, TheNoseTurnsToTheTargetNoFasterThanTheSlew) {
  // Programme 3 alone, the target due east: the nose starts north and swings at 5 deg/s.
  PoweredDescentGuidance gd;
  gd.set_autopilot(false);
  gd.set_programmes(false, false, true, false);
  PoweredDescentInput in = lander_input(Vec3(0.0, -500.0, 1000.0), Vec3::Zero());
  in.heading_rad = 0.0;
  double heading = 0.0;
  for (int i = 1; i <= 50; ++i) {  // one second
    in.t_s = i * kDt;
    heading = gd.update(in, kDt).heading_rad;
  }
  EXPECT_NEAR(heading * kRadToDeg, 5.0, 0.2);
  for (int i = 51; i <= 1000; ++i) {
    in.t_s = i * kDt;
    heading = gd.update(in, kDt).heading_rad;
  }
  EXPECT_NEAR(heading * kRadToDeg, 90.0, 1e-6);
}

TEST(PoweredDescent, APlanThatStopsShorteningNearTheAimHandsOverToTheTerminalDescent) {
  // The same state cycle after cycle: the time to go never falls, as for a lander circling the
  // aim point. Near the aim's height the terminal descent takes over after 5 s; high up never.
  const auto first_terminal_s = [](double height_m, double sink_mps) {
    PoweredDescentGuidance gd;
    PoweredDescentInput in = lander_input(Vec3(60.0, 0.0, height_m), Vec3(0.0, 8.0, -sink_mps));
    for (int i = 0; i < 500; ++i) {
      in.t_s = i * kDt;
      const PoweredDescentCommand c = gd.update(in, kDt);
      EXPECT_TRUE(c.engines_on);
      if (c.stage == 'F') return in.t_s;
    }
    return -1.0;
  };
  const double low = first_terminal_s(30.0, 15.0);
  EXPECT_GE(low, 5.0);
  EXPECT_LT(low, 6.0);
  EXPECT_LT(first_terminal_s(400.0, 80.0), 0.0);
}

TEST(PoweredDescent, StageATurnsTheEnginesToTheBurnsFirstDirectionBeforeIgnition) {
  // The nominal case crosses the approach at 20 m/s: the burn starts tilted. The last command
  // before ignition already points where the first one after it does.
  PoweredDescentGuidance gd;
  Vec3 last_a = Vec3::Zero(), first_burn = Vec3::Zero();
  bool lit = false;
  const Result r =
      fly(Case{}, gd,
          [&](const PoweredDescentGuidance& g, const Vec3&, const PoweredDescentCommand& cmd) {
            if (!g.ignited()) {
              last_a = cmd.thrust_dir_H;
            } else if (!lit) {
              lit = true;
              first_burn = cmd.thrust_dir_H;
            }
          });
  ASSERT_TRUE(r.touched_down);
  ASSERT_TRUE(lit);
  EXPECT_GT(std::acos(std::clamp(last_a.z(), -1.0, 1.0)), 5.0 * kDegToRad);
  EXPECT_LT(std::acos(std::clamp(last_a.dot(first_burn), -1.0, 1.0)), 5.0 * kDegToRad);
}
