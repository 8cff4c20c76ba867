// The manual's section 13 on scenarios/telerover-base.scn: the tele-rover's rail keys and their
// refusals, the 20 s countdown however the world is advanced, the sounding rocket's trajectory
// against its impulse, its air profile against the world's own wind and atmosphere along its
// track, the rover's mass, and saves mid-flight and mid-countdown.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "tests/world/shipped_scenario.hpp"
#include "world/gnc/hud.hpp"
#include "world/mars/atmosphere.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/mars/wind.hpp"
#include "world/vessels/drm1_sounding_rocket.hpp"
#include "world/vessels/drm1_telerover.hpp"

using namespace drm1;

namespace {

constexpr const char* kRover = "telerover1";
constexpr const char* kRocket = "telerover1_rocket1";

Drm1Telerover& rover(World& w) {
  return dynamic_cast<Drm1Telerover&>(*w.find_vessel(kRover));
}

Drm1SoundingRocket* rocket(World& w, const std::string& name = kRocket) {
  return dynamic_cast<Drm1SoundingRocket*>(w.find_vessel(name));
}

KeyResult key(World& w, const std::string& k) {
  return w.press_key(kRover, {k, false, false});
}

/// Mission times at which `vessel` had `event`.
std::vector<double> event_times(const World& w, const std::string& vessel,
                                const std::string& event) {
  std::vector<double> out;
  for (const auto& e : w.events())
    if (e.vessel == vessel && e.event == event) out.push_back(e.t_s);
  return out;
}

/// The rover driven forward until it rolls, then the controls left as they are.
void start_driving(World& w) {
  ASSERT_TRUE(rover(w).drive(1.0, 0.0, 0.0).accepted);
  for (int i = 0; i < 500 && rover(w).telemetry().v_horizontal_mps < 0.3; ++i) w.step();
  ASSERT_GT(rover(w).telemetry().v_horizontal_mps, 0.3);
}

/// Flies the rocket until it is down (or `limit_s` passes), one step at a time.
void fly_down(World& w, Drm1SoundingRocket& r, double limit_s = 1000.0) {
  const auto steps = static_cast<int>(limit_s / w.options().dt_s);
  for (int i = 0; i < steps && !r.landed() && !r.crashed(); ++i) w.step();
}

/// The highest point of a drag-free Kepler orbit through (r, v), above the reference sphere.
double kepler_apoapsis_alt_m(const Vec3& r_N, const Vec3& v_N) {
  const double mu = mars::kGM;
  const double energy = 0.5 * v_N.squaredNorm() - mu / r_N.norm();
  const double h = r_N.cross(v_N).norm();
  const double a = -mu / (2.0 * energy);
  const double e = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h * h / (mu * mu)));
  return a * (1.0 + e) - mars::kReferenceRadiusM;
}

/// The rocket's place when each step began: what its samples must lie on.
struct TrackPoint {
  double t_s;
  mars::Geo geo;
};

}  // namespace

TEST(SoundingRocket, TheScenarioStandsTheTeleroverAtTheBaseWithFourRockets) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  Drm1Telerover& r = rover(*w);
  EXPECT_TRUE(r.landed());
  EXPECT_NEAR(r.telemetry().geo.lon_rad / kDegToRad, 85.891, 1e-4);
  EXPECT_NEAR(r.telemetry().geo.lat_rad / kDegToRad, 2.590, 1e-4);
  EXPECT_EQ(r.launch_angle_deg(), 75.0);
  EXPECT_TRUE(r.rocket_loaded());
  EXPECT_EQ(r.rockets_stowed(), 3);
  EXPECT_NEAR(r.mass_kg(), Drm1Telerover::kMassKg + 4 * Drm1SoundingRocket::kMassKg, 1e-9);
  EXPECT_NE(dynamic_cast<const mars::WindModel*>(&w->wind()), nullptr);
  EXPECT_EQ(r.class_keys().size(), 5u);
}

TEST(SoundingRocket, TheLaunchAngleMovesInFiveDegreeStepsWithinItsLimits) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  Drm1Telerover& r = rover(*w);
  EXPECT_TRUE(key(*w, "2").accepted);
  EXPECT_TRUE(key(*w, "2").accepted);
  EXPECT_EQ(r.launch_angle_deg(), 85.0);
  const KeyResult high = key(*w, "2");
  EXPECT_FALSE(high.accepted);
  EXPECT_NE(high.message.find("highest, 85 deg"), std::string::npos) << high.message;
  EXPECT_EQ(r.launch_angle_deg(), 85.0);
  for (int i = 0; i < 11; ++i) EXPECT_TRUE(key(*w, "1").accepted) << i;
  EXPECT_EQ(r.launch_angle_deg(), 30.0);
  const KeyResult low = key(*w, "1");
  EXPECT_FALSE(low.accepted);
  EXPECT_NE(low.message.find("lowest, 30 deg"), std::string::npos) << low.message;
  EXPECT_EQ(r.launch_angle_deg(), 30.0);
}

TEST(SoundingRocket, NoLaunchWhileTheRoverMovesOrWithAnEmptyRailAndKeyFiveLoads) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  Drm1Telerover& r = rover(*w);
  start_driving(*w);
  const KeyResult moving = key(*w, "3");
  EXPECT_FALSE(moving.accepted);
  EXPECT_NE(moving.message.find("is moving"), std::string::npos) << moving.message;
  EXPECT_FALSE(key(*w, "4").accepted);  // a countdown is refused as a launch would be
  EXPECT_EQ(rocket(*w), nullptr);
  ASSERT_TRUE(r.drive(0.0, 0.0, 1.0).accepted);
  w->advance(20.0);
  ASSERT_LT(r.telemetry().v_horizontal_mps, Drm1Telerover::kStillMps);

  // Four rockets, then an empty magazine.
  for (int fired = 1; fired <= Drm1Telerover::kRocketsCarried; ++fired) {
    const KeyResult go = key(*w, "3");
    ASSERT_TRUE(go.accepted) << go.message;
    EXPECT_EQ(r.rockets_fired(), fired);
    EXPECT_EQ(r.last_rocket(), "telerover1_rocket" + std::to_string(fired));
    ASSERT_NE(rocket(*w, r.last_rocket()), nullptr);
    EXPECT_FALSE(r.rocket_loaded());
    const KeyResult empty = key(*w, "3");
    EXPECT_FALSE(empty.accepted);
    EXPECT_NE(empty.message.find("no rocket on the rail"), std::string::npos) << empty.message;
    EXPECT_FALSE(key(*w, "4").accepted);
    if (fired == Drm1Telerover::kRocketsCarried) break;
    const auto loads_before = event_times(*w, kRover, "rocket_loaded").size();
    const KeyResult load = key(*w, "5");
    EXPECT_TRUE(load.accepted) << load.message;
    EXPECT_EQ(event_times(*w, kRover, "rocket_loaded").size(), loads_before + 1);
    EXPECT_TRUE(r.rocket_loaded());
    EXPECT_EQ(r.rockets_stowed(), Drm1Telerover::kRocketsCarried - 1 - fired);
    const KeyResult twice = key(*w, "5");
    EXPECT_FALSE(twice.accepted);
    EXPECT_NE(twice.message.find("already"), std::string::npos) << twice.message;
    w->advance(1.0);
  }
  const KeyResult none = key(*w, "5");
  EXPECT_FALSE(none.accepted);
  EXPECT_NE(none.message.find("no rockets left"), std::string::npos) << none.message;
  EXPECT_EQ(event_times(*w, kRover, "rocket_launched").size(), 4u);
  EXPECT_NEAR(r.mass_kg(), Drm1Telerover::kMassKg, 1e-9);
}

TEST(SoundingRocket, TheCountdownLaunchesAtTwentySecondsInFineStepsAndUnderWarp) {
  // The same countdown in one world stepped 0.02 s at a time and in one advanced in long calls
  // (the server's warp): the rocket leaves at the same instant, the step the countdown ends on.
  auto fine = fixtures::shipped_scenario("telerover-base.scn");
  auto warped = fixtures::shipped_scenario("telerover-base.scn");
  for (World* w : {fine.get(), warped.get()}) {
    w->advance(3.0);
    const KeyResult go = key(*w, "4");
    ASSERT_TRUE(go.accepted) << go.message;
    EXPECT_EQ(event_times(*w, kRover, "countdown_started").size(), 1u);
    // The rail is locked and key 3 waits for the count.
    EXPECT_FALSE(key(*w, "1").accepted);
    const KeyResult now = key(*w, "3");
    EXPECT_FALSE(now.accepted);
    EXPECT_NE(now.message.find("countdown is running"), std::string::npos) << now.message;
  }
  const double start_s = fine->mission_time_s();
  for (int i = 0; i < 999; ++i) fine->step();
  EXPECT_EQ(rocket(*fine), nullptr) << "one step early";
  EXPECT_NEAR(*rover(*fine).countdown_left_s(fine->mission_time_s()), 0.02, 1e-9);
  fine->step();
  ASSERT_NE(rocket(*fine), nullptr);
  warped->advance(20.0);
  ASSERT_NE(rocket(*warped), nullptr);
  // The rover under a long chunk rests where Bullet left it to within a fraction of a millimetre.
  EXPECT_LT((rocket(*fine)->state().r_N - rocket(*warped)->state().r_N).norm(), 1e-3);
  warped->advance(580.0);
  for (World* w : {fine.get(), warped.get()}) {
    const auto t = event_times(*w, kRover, "rocket_launched");
    ASSERT_EQ(t.size(), 1u);
    EXPECT_NEAR(t[0] - start_s, Drm1Telerover::kCountdownS, 1e-9);
    EXPECT_FALSE(rover(*w).countdown_left_s(w->mission_time_s()).has_value());
  }
  // And the two fly the same flight (a rocket in the air takes every step, warp or not).
  fine->advance(warped->mission_time_s() - fine->mission_time_s());
  ASSERT_NEAR(fine->mission_time_s(), warped->mission_time_s(), 1e-9);
  EXPECT_LT((rocket(*fine)->state().r_N - rocket(*warped)->state().r_N).norm(), 1e-2);
  EXPECT_NEAR(rocket(*fine)->apogee_alt_m(), rocket(*warped)->apogee_alt_m(), 1e-2);
  EXPECT_EQ(rocket(*fine)->air_samples().size(), rocket(*warped)->air_samples().size());
}

TEST(SoundingRocket, KeyFourAgainCancelsTheCountdownAndAMovingRoverAbortsIt) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  Drm1Telerover& r = rover(*w);
  ASSERT_TRUE(key(*w, "4").accepted);
  w->advance(12.0);
  const KeyResult cancel = key(*w, "4");
  EXPECT_TRUE(cancel.accepted);
  EXPECT_NE(cancel.message.find("cancelled with 8.0 s to go"), std::string::npos) << cancel.message;
  EXPECT_EQ(event_times(*w, kRover, "countdown_cancelled").size(), 1u);
  w->advance(60.0);
  EXPECT_EQ(rocket(*w), nullptr);
  EXPECT_TRUE(r.rocket_loaded());
  EXPECT_TRUE(key(*w, "2").accepted);  // the rail is free again

  // Started at rest, the rover driven off before zero: no launch, and the event says so.
  ASSERT_TRUE(key(*w, "4").accepted);
  start_driving(*w);
  w->advance(25.0);
  EXPECT_EQ(event_times(*w, kRover, "launch_aborted").size(), 1u);
  EXPECT_TRUE(event_times(*w, kRover, "rocket_launched").empty());
  EXPECT_EQ(rocket(*w), nullptr);
  EXPECT_TRUE(r.rocket_loaded());
  EXPECT_FALSE(r.countdown_left_s(w->mission_time_s()).has_value());
}

TEST(SoundingRocket, ALaunchTakesTheRocketsMassOffTheRover) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  Drm1Telerover& r = rover(*w);
  const double before = r.mass_kg();
  ASSERT_TRUE(key(*w, "3").accepted);
  EXPECT_NEAR(before - r.mass_kg(), Drm1SoundingRocket::kMassKg, 1e-9);
  EXPECT_NEAR(rocket(*w)->mass_kg(), Drm1SoundingRocket::kMassKg, 1e-9);
  // Loading moves a rocket from the magazine to the rail: the rover weighs the same.
  const double fired = r.mass_kg();
  ASSERT_TRUE(key(*w, "5").accepted);
  EXPECT_NEAR(r.mass_kg(), fired, 1e-9);
  w->advance(5.0);
  EXPECT_NEAR(rocket(*w)->mass_kg(), Drm1SoundingRocket::kDryKg, 1e-9);  // burnt out
  EXPECT_NEAR(r.mass_kg(), fired, 1e-9);
}

TEST(SoundingRocket, ItRisesToAnApogeeItsImpulseAllowsComesDownAndStopsCostingSteps) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  ASSERT_TRUE(key(*w, "3").accepted);
  Drm1SoundingRocket& r = *rocket(*w);
  const double t0 = w->mission_time_s();
  const RigidState on_rail = r.state();
  // The ideal impulse, all at once on the rail along it, in vacuum: nothing flies higher.
  const double dv = Drm1SoundingRocket::kIspS * kG0 *
                    std::log(Drm1SoundingRocket::kMassKg / Drm1SoundingRocket::kDryKg);
  const Vec3 along_N = on_rail.q_NB * Vec3::UnitX();
  const double ideal_m = kepler_apoapsis_alt_m(on_rail.r_N, on_rail.v_N + dv * along_N);
  EXPECT_EQ(w->next_chunk_steps(1000), 1);  // a rocket in the air takes every step
  std::optional<RigidState> burnt_out;
  while (!r.landed() && !r.crashed() && w->mission_time_s() - t0 < 1000.0) {
    w->step();
    if (!burnt_out && !event_times(*w, kRocket, "burnout").empty()) burnt_out = r.state();
  }
  ASSERT_TRUE(burnt_out);
  EXPECT_NEAR(event_times(*w, kRocket, "burnout")[0] - t0, Drm1SoundingRocket::kBurnS, 0.03);
  // From burnout the air can only take energy away: below the vacuum orbit through that state.
  const double coast_m = kepler_apoapsis_alt_m(burnt_out->r_N, burnt_out->v_N);
  const double gained = (burnt_out->v_N - on_rail.v_N).norm();
  EXPECT_LT(gained, dv);
  EXPECT_GT(gained, dv - 3.73 * Drm1SoundingRocket::kBurnS - 30.0);  // gravity and drag losses
  const double apogee = r.apogee_alt_m();
  EXPECT_LT(apogee, coast_m);
  EXPECT_LT(coast_m, ideal_m);
  EXPECT_GT(apogee, 0.85 * (ideal_m - on_rail.r_N.norm() + mars::kReferenceRadiusM) +
                        (on_rail.r_N.norm() - mars::kReferenceRadiusM));
  std::printf("apogee %.0f m (%.0f above the rail), drag-free from burnout %.0f, ideal %.0f\n",
              apogee, apogee - (on_rail.r_N.norm() - mars::kReferenceRadiusM), coast_m, ideal_m);
  // Down: an apogee event on the way, a crash at the end (no parachute), and far downrange.
  ASSERT_TRUE(r.crashed());
  const auto top = event_times(*w, kRocket, "apogee");
  const auto down = event_times(*w, kRocket, "crash");
  ASSERT_EQ(top.size(), 1u);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_GT(top[0] - t0, 100.0);
  EXPECT_LT(top[0], down[0]);
  std::printf("flight %.1f s, apogee at %.1f s, range %.1f km\n", down[0] - t0, top[0] - t0,
              r.range_m() / 1000.0);
  EXPECT_GT(r.range_m(), 1000.0);
  // Lying on the ground: it no longer holds the world to single steps, nor samples.
  const std::size_t samples = r.air_samples().size();
  const mars::Geo where = r.telemetry().geo;
  EXPECT_GT(w->next_chunk_steps(100000), 100);
  w->advance(3600.0);
  EXPECT_EQ(r.air_samples().size(), samples);
  EXPECT_NEAR(r.telemetry().geo.lon_rad, where.lon_rad, 1e-12);
  EXPECT_NEAR(r.telemetry().geo.lat_rad, where.lat_rad, 1e-12);
}

TEST(SoundingRocket, ItsProfileIsTheWorldsWindAndAirAlongItsTrackEvery250Metres) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  ASSERT_TRUE(key(*w, "3").accepted);
  Drm1SoundingRocket& r = *rocket(*w);
  const AirProfile& profile = r;  // what the server reads
  std::vector<TrackPoint> track;
  while (!r.landed() && !r.crashed() && track.size() < 100000) {
    track.push_back({w->mission_time_s(), r.telemetry().geo});
    w->step();
  }
  ASSERT_TRUE(r.crashed());
  const auto samples = profile.air_samples();
  ASSERT_GT(samples.size(), 100u);
  const double step_m = Drm1SoundingRocket::kSampleStepM;
  double wind_err = 0.0, density_err = 0.0, place_err_m = 0.0;
  std::size_t up = 0, apex = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const AirSample& s = samples[i];
    // The world's own models at the sample's place and time (the `weather` message's reading).
    const double ground = mars::terrain_elevation_m(s.lon_rad, s.lat_rad);
    const Vec3 wind =
        w->wind().wind_H(std::max(0.0, s.alt_m - ground), s.lon_rad, s.lat_rad, s.t_s);
    const mars::AtmosphereSample air = w->atmosphere().sample(s.alt_m, s.lon_rad, s.lat_rad);
    wind_err = std::max({wind_err, std::abs(s.wind_north_mps - wind.x()),
                         std::abs(s.wind_east_mps - wind.y()), std::abs(s.wind_up_mps - wind.z())});
    density_err = std::max(density_err, std::abs(s.density_kgm3 / air.density_kgm3 - 1.0));
    EXPECT_NEAR(s.temperature_k, air.temperature_k, 1e-9);
    EXPECT_NEAR(s.pressure_pa, air.pressure_pa, 1e-9 * air.pressure_pa);
    EXPECT_NEAR(s.agl_m, s.alt_m - ground, 1e-6);
    // On the track: where the rocket was at the sample's time (between two step starts).
    std::size_t k = 1;
    while (k + 1 < track.size() && track[k].t_s < s.t_s) ++k;
    const TrackPoint& a = track[k - 1];
    const TrackPoint& b = track[k];
    ASSERT_GE(s.t_s, a.t_s - 1e-9) << i;
    ASSERT_LE(s.t_s, b.t_s + 1e-9) << i;
    const double f = (s.t_s - a.t_s) / (b.t_s - a.t_s);
    const double lat = a.geo.lat_rad + f * (b.geo.lat_rad - a.geo.lat_rad);
    const double lon = a.geo.lon_rad + f * (b.geo.lon_rad - a.geo.lon_rad);
    const double alt = a.geo.alt_m + f * (b.geo.alt_m - a.geo.alt_m);
    place_err_m = std::max({place_err_m, std::abs(s.alt_m - alt),
                            std::abs(s.lat_rad - lat) * mars::kReferenceRadiusM,
                            std::abs(s.lon_rad - lon) * mars::kReferenceRadiusM});
    // The first is the air it leaves; then every multiple of 250 m, up and then down.
    if (i == 0) {
      EXPECT_TRUE(s.ascending);
      EXPECT_NEAR(s.alt_m, track[0].geo.alt_m, 1e-6);
      continue;
    }
    EXPECT_NEAR(std::remainder(s.alt_m, step_m), 0.0, 1e-6) << i;
    const AirSample& prev = samples[i - 1];
    if (s.ascending) {
      ++up;
      ASSERT_TRUE(prev.ascending) << i;
      if (i > 1) {
        EXPECT_NEAR(s.alt_m - prev.alt_m, step_m, 1e-6) << i;
      }
    } else if (prev.ascending) {
      apex = i;
      EXPECT_NEAR(s.alt_m, prev.alt_m, 1e-6) << "the highest multiple, up and down";
    } else {
      EXPECT_NEAR(prev.alt_m - s.alt_m, step_m, 1e-6) << i;
    }
    EXPECT_GT(s.t_s, prev.t_s);
  }
  // Every multiple between the rail and the apogee, each way.
  const double rail_alt = track[0].geo.alt_m;
  const auto multiples_up = static_cast<std::size_t>(std::floor(r.apogee_alt_m() / step_m) -
                                                     std::floor(rail_alt / step_m));
  EXPECT_EQ(up, multiples_up);
  ASSERT_GT(apex, 0u);
  EXPECT_LE(samples.back().alt_m - track.back().geo.alt_m, step_m);
  EXPECT_LT(wind_err, 1e-9);
  EXPECT_LT(density_err, 1e-12);
  EXPECT_LT(place_err_m, 5.0);
  std::printf("%zu samples (%zu up), wind error %.2e m/s, density error %.2e, place %.3f m\n",
              samples.size(), up, wind_err, density_err, place_err_m);
}

TEST(SoundingRocket, ASaveMidFlightAndOneMidCountdownFlyOnTheSame) {
  // Mid-flight: 60 s up, saved, loaded, and both flown on to the ground.
  {
    auto w = fixtures::shipped_scenario("telerover-base.scn");
    ASSERT_TRUE(key(*w, "3").accepted);
    w->advance(60.0);
    const std::string saved = scenario::write_scenario(scenario::capture_world(*w));
    EXPECT_NE(saved.find("SOUNDING 1 "), std::string::npos) << saved;
    EXPECT_NE(saved.find("ROCKETS 3 0 1"), std::string::npos) << saved;
    auto again = scenario::load_world(saved, "mid-flight.scn");
    Drm1SoundingRocket& a = *rocket(*w);
    Drm1SoundingRocket& b = *rocket(*again);
    ASSERT_EQ(a.air_samples().size(), b.air_samples().size());
    for (std::size_t i = 0; i < a.air_samples().size(); ++i) {
      EXPECT_NEAR(a.air_samples()[i].alt_m, b.air_samples()[i].alt_m, 1e-9);
      EXPECT_NEAR(a.air_samples()[i].wind_east_mps, b.air_samples()[i].wind_east_mps, 1e-12);
    }
    EXPECT_NEAR(rover(*again).mass_kg(), rover(*w).mass_kg(), 1e-9);
    fly_down(*w, a);
    fly_down(*again, b);
    ASSERT_TRUE(a.crashed());
    ASSERT_TRUE(b.crashed());
    EXPECT_NEAR(a.apogee_alt_m(), b.apogee_alt_m(), 0.01);
    EXPECT_LT(mars::surface_distance_m(a.telemetry().geo.lon_rad, a.telemetry().geo.lat_rad,
                                       b.telemetry().geo.lon_rad, b.telemetry().geo.lat_rad),
              0.1);
    ASSERT_EQ(a.air_samples().size(), b.air_samples().size());
    double wind_diff = 0.0;
    for (std::size_t i = 0; i < a.air_samples().size(); ++i) {
      const AirSample& x = a.air_samples()[i];
      const AirSample& y = b.air_samples()[i];
      EXPECT_EQ(x.ascending, y.ascending) << i;
      EXPECT_NEAR(x.alt_m, y.alt_m, 1e-6) << i;
      EXPECT_NEAR((x.t_s - a.air_samples()[0].t_s) - (y.t_s - b.air_samples()[0].t_s), 0.0, 1e-4)
          << i;
      wind_diff = std::max(wind_diff, std::abs(x.wind_east_mps - y.wind_east_mps));
    }
    EXPECT_LT(wind_diff, 1e-4);  // the reloaded wind's clock, from the saved date
  }
  // Mid-countdown: 7.3 s left when saved; the loaded world, whose mission clock goes on from
  // the save, launches 7.3 s later, and the rocket flies as the one that never stopped.
  {
    auto w = fixtures::shipped_scenario("telerover-base.scn");
    ASSERT_TRUE(key(*w, "4").accepted);
    w->advance(12.7);
    const std::string saved = scenario::write_scenario(scenario::capture_world(*w));
    EXPECT_NE(saved.find("COUNTDOWN 7.29999"), std::string::npos) << saved;
    auto again = scenario::load_world(saved, "mid-countdown.scn");
    EXPECT_NEAR(*rover(*again).countdown_left_s(again->mission_time_s()), 7.3, 1e-9);
    w->advance(7.3 + 100.0);
    again->advance(7.3 + 100.0);
    const auto t_a = event_times(*w, kRover, "rocket_launched");
    const auto t_b = event_times(*again, kRover, "rocket_launched");
    ASSERT_EQ(t_a.size(), 1u);
    ASSERT_EQ(t_b.size(), 1u);
    EXPECT_NEAR(t_a[0], 20.0, 1e-9);
    EXPECT_NEAR(t_b[0], 20.0, 1e-9);
    EXPECT_LT(std::abs(rocket(*w)->telemetry().geo.alt_m - rocket(*again)->telemetry().geo.alt_m),
              1.0);
    EXPECT_EQ(rocket(*w)->air_samples().size(), rocket(*again)->air_samples().size());
  }
}

TEST(SoundingRocket, KeyOneTogglesTheWeatherDataOnItsHud) {
  auto w = fixtures::shipped_scenario("telerover-base.scn");
  ASSERT_TRUE(key(*w, "3").accepted);
  w->advance(30.0);
  Drm1SoundingRocket& r = *rocket(*w);
  const auto rows = [&] { return r.hud_panels(*w).at(0).rows.size(); };
  EXPECT_TRUE(r.weather_on());
  const std::size_t with = rows();
  const KeyResult off = w->press_key(kRocket, {"1", false, false});
  EXPECT_TRUE(off.accepted);
  EXPECT_EQ(off.message, "weather data off");
  EXPECT_LT(rows(), with);
  EXPECT_TRUE(w->press_key(kRocket, {"1", false, false}).accepted);
  EXPECT_EQ(rows(), with);
}
