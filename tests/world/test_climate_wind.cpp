// The climate wind's structure (tropical easterlies, winter jets, Hadley cells that follow the
// season, afternoon convection), its magnitudes, its smoothness, its seeded weather, the cheap
// solar clock it reads, and the scenario's `Wind` line.
#include "world/mars/climate_wind.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "world/mars/mars_time.hpp"
#include "world/scenario/scenario_wind.hpp"
#include "world/scenario/scenario_world.hpp"

using namespace drm1;
using mars::ClimateWind;

namespace {

constexpr double kEpochMjd = 54613.125;  // the tutorial's date (Ls 77)

// The first time from the epoch at which the model's Ls is `ls_deg`.
double time_at_ls(const ClimateWind& w, double ls_deg) {
  constexpr double kMeanDegPerDay = 360.0 / mars::kMarsYearDays;
  double t = std::fmod(ls_deg - w.ls_deg(0.0) + 360.0, 360.0) / kMeanDegPerDay * 86400.0;
  for (int i = 0; i < 60; ++i) {
    const double d = std::remainder(ls_deg - w.ls_deg(t), 360.0);
    if (std::abs(d) < 1e-7) break;
    t += d / kMeanDegPerDay * 86400.0 * 0.8;
  }
  return t;
}

// Zonal and diurnal mean of the wind at a latitude and height: 36 longitudes, 24 local times.
Vec3 zonal_mean(const ClimateWind& w, double lat_deg, double agl_m, double t0) {
  Vec3 sum = Vec3::Zero();
  for (int il = 0; il < 36; ++il)
    for (int it = 0; it < 24; ++it)
      sum += w.wind_H(agl_m, (10.0 * il - 180.0) * kDegToRad, lat_deg * kDegToRad,
                      t0 + it * mars::kSolSeconds / 24.0);
  return sum / (36.0 * 24.0);
}

// The longitude [deg] whose local true solar time is `lst_h` at t.
double lon_at_local_time(const ClimateWind& w, double lst_h, double t) {
  return std::remainder(15.0 * (lst_h - w.local_solar_time_h(0.0, t)), 360.0);
}

// The wind as a planet-fixed vector (to compare across the poles).
Vec3 fixed(const Vec3& neu, double lon, double lat) {
  const Vec3 up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  const Vec3 east(-std::sin(lon), std::cos(lon), 0.0);
  const Vec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  return neu.x() * north + neu.y() * east + neu.z() * up;
}

}  // namespace

TEST(ClimateWind, SolarClockKeepsToMars24ForAYear) {
  const mars::SolarClock clock(kEpochMjd);
  double worst_ls = 0.0, worst_lt = 0.0;
  for (int day = 0; day < 700; day += 3) {
    const double t = day * 86400.0 + 4321.0;
    const double mjd = kEpochMjd + t / 86400.0;
    const mars::SolarClock::Reading r = clock.at(t);
    worst_ls = std::max(worst_ls,
                        std::abs(std::remainder(r.ls_deg - mars::solar_state(mjd).ls_deg, 360.0)));
    EXPECT_NEAR(r.sin_ls, std::sin(r.ls_deg * kDegToRad), 1e-9);
    worst_lt =
        std::max(worst_lt, std::abs(std::remainder(mars::SolarClock::local_time_h(r, 85.891) -
                                                       mars::local_true_solar_time_h(mjd, 85.891),
                                                   24.0)));
  }
  EXPECT_LT(worst_ls, 0.05);
  EXPECT_LT(worst_lt, 0.005);  // 18 s
}

TEST(ClimateWind, TropicalSurfaceWindsAreEasterlyInEverySeason) {
  const ClimateWind w(kEpochMjd, 1);
  for (double ls : {0.0, 90.0, 180.0, 270.0}) {
    SCOPED_TRACE(ls);
    const double t0 = time_at_ls(w, ls);
    ASSERT_NEAR(std::remainder(w.ls_deg(t0) - ls, 360.0), 0.0, 1e-3);
    double mean = 0.0;
    for (double lat = -15.0; lat <= 15.0; lat += 5.0)
      mean += zonal_mean(w, lat, 10.0, t0).y() / 7.0;
    EXPECT_LT(mean, -1.5);
    EXPECT_GT(mean, -8.0);
    // And aloft in the mid-latitudes of a winter (or of both, at the equinoxes) the westerlies.
    for (double lat : {-55.0, 55.0}) {
      const bool winter = (ls == 90.0 && lat < 0.0) || (ls == 270.0 && lat > 0.0);
      const bool summer = (ls == 90.0 && lat > 0.0) || (ls == 270.0 && lat < 0.0);
      const double u35 = zonal_mean(w, lat, 35000.0, t0).y();
      if (winter) {
        EXPECT_GT(u35, 90.0) << lat;
      }
      if (summer) {
        EXPECT_LT(u35, 15.0) << lat;
      }
      if (!winter && !summer) {
        EXPECT_GT(u35, 30.0) << lat;
        EXPECT_LT(u35, 90.0) << lat;
      }
    }
  }
}

TEST(ClimateWind, WinterJetIsAbout40MpsAt5kmAnd110At35km) {
  const ClimateWind w(kEpochMjd, 2);
  for (const auto& [ls, lat] : {std::pair{90.0, -55.0}, std::pair{270.0, 55.0}}) {
    SCOPED_TRACE(ls);
    const double t0 = time_at_ls(w, ls);
    const double u5 = zonal_mean(w, lat, 5000.0, t0).y();
    const double u35 = zonal_mean(w, lat, 35000.0, t0).y();
    EXPECT_GT(u5, 32.0);
    EXPECT_LT(u5, 48.0);
    EXPECT_GT(u35, 95.0);
    EXPECT_LT(u35, 125.0);
    // The core: stronger than 15 deg either side of it.
    EXPECT_GT(u35, zonal_mean(w, lat + 15.0, 35000.0, t0).y());
    EXPECT_GT(u35, zonal_mean(w, lat - 15.0, 35000.0, t0).y());
  }
}

TEST(ClimateWind, NearSurfaceWindsAreMostly2To10MpsWithGustsToTwenties) {
  const ClimateWind w(kEpochMjd, 3);
  std::vector<double> speed;
  double gust = 0.0;
  for (int season = 0; season < 8; ++season) {
    const double t0 = time_at_ls(w, 45.0 * season);
    for (int il = 0; il < 36; ++il)
      for (int ilat = -6; ilat <= 6; ++ilat)
        for (int it = 0; it < 12; ++it) {
          const double lon = (10.0 * il - 180.0) * kDegToRad;
          const double lat = 10.0 * ilat * kDegToRad;
          const double t = t0 + it * mars::kSolSeconds / 12.0 + 37.0 * il;
          speed.push_back(w.wind_H(10.0, lon, lat, t).head<2>().norm());
          // Gusts: a few more heights and moments close by.
          for (int k = 0; k < 4; ++k)
            gust = std::max(gust, w.wind_H(5.0 + 40.0 * k, lon, lat, t + 3.0 * k).head<2>().norm());
        }
  }
  std::sort(speed.begin(), speed.end());
  const auto share =
      static_cast<double>(std::count_if(speed.begin(), speed.end(),
                                        [](double s) { return s >= 2.0 && s <= 10.0; })) /
      static_cast<double>(speed.size());
  EXPECT_GT(share, 0.7);
  const double median = speed[speed.size() / 2];
  EXPECT_GT(median, 2.5);
  EXPECT_LT(median, 6.0);
  EXPECT_LT(speed[speed.size() * 99 / 100], 15.0);
  EXPECT_GT(gust, 15.0);
  EXPECT_LT(gust, 35.0);
}

TEST(ClimateWind, OneCellStraddlesTheEquatorAtTheSolsticesAndTwoMeetThereAtTheEquinoxes) {
  const ClimateWind w(kEpochMjd, 4);
  // Zonal-mean meridional wind 500 m up: positive northward.
  auto v = [&](double ls, double lat) { return zonal_mean(w, lat, 500.0, time_at_ls(w, ls)).x(); };
  for (double ls : {0.0, 180.0}) {
    SCOPED_TRACE(ls);
    // Two cells rising at the equator: the low-level flow converges on it from both sides.
    for (double lat : {-25.0, -15.0, -5.0}) EXPECT_GT(v(ls, lat), 0.3) << lat;
    for (double lat : {5.0, 15.0, 25.0}) EXPECT_LT(v(ls, lat), -0.3) << lat;
    EXPECT_LT(std::abs(v(ls, 37.0)), 0.3);  // beyond the cells' edge at 34 deg
  }
  // One cell rising at 28 N and sinking at 40 S (Ls 90), mirrored at Ls 270: one sign throughout.
  for (double lat : {-35.0, -25.0, -15.0, -5.0, 5.0, 15.0, 22.0}) {
    EXPECT_GT(v(90.0, lat), 0.3) << lat;
    EXPECT_LT(v(270.0, -lat), -0.3) << lat;
  }
  // The summer hemisphere's cell has gone, and the winter edge has moved out to 40 deg.
  EXPECT_LT(std::abs(v(90.0, 34.0)), 0.3);
  EXPECT_LT(std::abs(v(270.0, -34.0)), 0.3);
  EXPECT_GT(v(90.0, -37.0), 0.2);
  EXPECT_LT(v(270.0, 37.0), -0.2);
}

TEST(ClimateWind, AfternoonConvectionLiftsAndTheNightIsStill) {
  const ClimateWind w(kEpochMjd, 5);
  const double t0 = time_at_ls(w, 0.0);
  auto extremes = [&](double lst_h) {
    const double lon0 = lon_at_local_time(w, lst_h, t0);
    double up = 0.0, down = 0.0;
    // A 40 km square: about 45 plume cells.
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 60; ++j)
        for (double z : {200.0, 600.0, 1000.0, 1500.0, 2000.0}) {
          const double lon = (lon0 + 0.011 * i) * kDegToRad, lat = 0.011 * (j - 30) * kDegToRad;
          const double wz = w.wind_H(z, lon, lat, t0).z();
          up = std::max(up, wz);
          down = std::min(down, wz);
        }
    return std::pair{up, down};
  };
  EXPECT_GT(w.convective_intensity(lon_at_local_time(w, 13.0, t0) * kDegToRad, 0.0, t0), 0.95);
  EXPECT_EQ(w.convective_intensity(lon_at_local_time(w, 1.0, t0) * kDegToRad, 0.0, t0), 0.0);
  const auto [day_up, day_down] = extremes(13.5);
  const auto [night_up, night_down] = extremes(1.0);
  EXPECT_GT(day_up, 6.0);
  EXPECT_LT(day_up, 14.0);
  EXPECT_LT(night_up, 3.5);
  EXPECT_GT(night_down, -3.5);
  EXPECT_GT(day_up, 2.5 * night_up);
  // Updrafts are the narrow strong part: the strongest rises outrun the strongest sinks.
  EXPECT_GT(day_up, -day_down);
}

TEST(ClimateWind, SmallStepsGiveSmallChangesEverywhere) {
  const ClimateWind w(kEpochMjd, 6);
  const double t0 = time_at_ls(w, 300.0);
  // The whole field, at scattered points 20 m up and more: 1 m, 3.4 m (1e-6 rad) and 0.1 s
  // steps.
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double lon = -kPi + kTwoPi * std::fmod(i * 0.618034, 1.0);
    const double lat = std::asin(2.0 * std::fmod(i * 0.414214, 1.0) - 1.0);
    const double z = 20.0 + 40000.0 * std::pow(std::fmod(i * 0.732051, 1.0), 3.0);
    const double t = t0 + 300.0 * i;
    const Vec3 here = w.wind_H(z, lon, lat, t);
    for (const Vec3& there : {w.wind_H(z + 1.0, lon, lat, t), w.wind_H(z, lon + 1e-6, lat, t),
                              w.wind_H(z, lon, lat + 1e-6, t), w.wind_H(z, lon, lat, t + 0.1)})
      worst = std::max(worst, (there - here).norm());
  }
  EXPECT_LT(worst, 0.3);
  // Across the date line, and across the poles (as planet-fixed vectors).
  for (double z : {10.0, 800.0, 30000.0}) {
    EXPECT_LT((w.wind_H(z, kPi - 5e-7, 0.3, t0) - w.wind_H(z, -kPi + 5e-7, 0.3, t0)).norm(), 0.05);
    for (double pole : {1.0, -1.0}) {
      const double lat = pole * (kPi / 2 - 5e-7);
      EXPECT_LT((fixed(w.wind_H(z, 0.2, lat, t0), 0.2, lat) -
                 fixed(w.wind_H(z, 0.2 + kPi, lat, t0), 0.2 + kPi, lat))
                    .norm(),
                0.05)
          << z << " " << pole;
    }
  }
  // The climate swept along latitude (cell edges, jets), height and a year of time.
  double lat_worst = 0.0, z_worst = 0.0, t_worst = 0.0;
  for (double ls : {0.0, 45.0, 90.0, 200.0, 270.0}) {
    const double t = time_at_ls(w, ls);
    for (double z : {10.0, 1000.0, 35000.0}) {
      Vec3 prev = w.climate_H(z, 1.2, -kPi / 2, t);
      for (int i = 1; i <= 18000; ++i) {
        const Vec3 next = w.climate_H(z, 1.2, (-90.0 + 0.01 * i) * kDegToRad, t);
        lat_worst = std::max(lat_worst, (next - prev).norm());
        prev = next;
      }
    }
    // Steps of 1 % near the ground (the surface layer's logarithm is steep there), 10 m above.
    double z = 0.01;
    Vec3 prev = w.climate_H(z, 1.2, 0.9, t);
    while (z < 150000.0) {
      z += std::min(10.0, 0.01 * z);
      const Vec3 next = w.climate_H(z, 1.2, 0.9, t);
      z_worst = std::max(z_worst, (next - prev).norm());
      prev = next;
    }
  }
  Vec3 prev = w.climate_H(50.0, 1.2, -0.9, 0.0);
  for (int i = 1; i <= 700 * 1440; ++i) {  // minutes of two Earth years
    const Vec3 next = w.climate_H(50.0, 1.2, -0.9, 60.0 * i);
    t_worst = std::max(t_worst, (next - prev).norm());
    prev = next;
  }
  EXPECT_LT(lat_worst, 0.1);
  EXPECT_LT(z_worst, 0.1);
  EXPECT_LT(t_worst, 0.1);
  // On the ground the air is still, and it starts moving smoothly above it.
  EXPECT_EQ(w.wind_H(0.0, 1.2, 0.3, t0).norm(), 0.0);
  EXPECT_LT(w.wind_H(0.001, 1.2, 0.3, t0).norm(), 1.0);
}

TEST(ClimateWind, TheSameSeedGivesTheSameWeatherBitForBitAndAnotherSeedAnother) {
  const ClimateWind a(kEpochMjd, 77), b(kEpochMjd, 77), c(kEpochMjd, 78);
  const double t0 = time_at_ls(a, 120.0);
  double differs = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double lon = -3.0 + 0.012 * i, lat = -1.2 + 0.0048 * i, z = 2.0 + 7.0 * i;
    const double t = t0 + 97.0 * i;
    const Vec3 wa = a.wind_H(z, lon, lat, t), wb = b.wind_H(z, lon, lat, t);
    EXPECT_EQ(wa.x(), wb.x());
    EXPECT_EQ(wa.y(), wb.y());
    EXPECT_EQ(wa.z(), wb.z());
    differs = std::max(differs, (wa - c.wind_H(z, lon, lat, t)).norm());
    // The climate itself is not seeded.
    EXPECT_EQ(a.climate_H(z, lon, lat, t), c.climate_H(z, lon, lat, t));
  }
  EXPECT_GT(differs, 2.0);
  // Without gusts the weather is only the baroclinic waves: much calmer near the ground.
  const ClimateWind calm_gusts(kEpochMjd, 77, 0.0);
  const double lon = lon_at_local_time(a, 13.5, t0) * kDegToRad;
  double w_with = 0.0, w_without = 0.0;
  for (int i = 0; i < 200; ++i) {
    w_with = std::max(w_with, std::abs(a.wind_H(800.0, lon + 1e-4 * i, 0.05, t0).z()));
    w_without =
        std::max(w_without, std::abs(calm_gusts.wind_H(800.0, lon + 1e-4 * i, 0.05, t0).z()));
  }
  EXPECT_GT(w_with, 1.0);
  EXPECT_EQ(w_without, 0.0);
}

TEST(ClimateWind, ScenarioWindLineLoadsAndSavesBack) {
  const std::string head = "BEGIN_ENVIRONMENT\n  System Sol\n  Date MJD 54613.125\n";
  const std::string tail = "END_ENVIRONMENT\nBEGIN_SHIPS\nEND_SHIPS\n";
  // No line: calm, and none is written.
  {
    auto w = scenario::load_world(head + tail, "calm.scn");
    EXPECT_NE(dynamic_cast<const mars::CalmWind*>(&w->wind()), nullptr);
    const std::string saved = scenario::write_scenario(scenario::capture_world(*w));
    EXPECT_EQ(saved.find("Wind"), std::string::npos) << saved;
  }
  // A seed and a gust scale, written back as they were; the weather continues after a reload.
  {
    auto w = scenario::load_world(head + "  WIND climate 7 0.5\n" + tail, "climate.scn");
    const auto* c = dynamic_cast<const ClimateWind*>(&w->wind());
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->seed(), 7u);
    EXPECT_EQ(c->gust_scale(), 0.5);
    w->advance(100.0);
    scenario::ScenarioDoc original =
        scenario::parse_scenario(head + "  WIND climate 7 0.5\n" + tail, "climate.scn");
    const std::string saved = scenario::write_scenario(scenario::capture_world(*w, &original));
    EXPECT_NE(saved.find("WIND climate 7 0.5"), std::string::npos) << saved;
    auto again = scenario::load_world(saved, "saved.scn");
    const auto* d = dynamic_cast<const ClimateWind*>(&again->wind());
    ASSERT_NE(d, nullptr);
    // The same instant: the saved mission clock (MissionClock) goes on at 100 s.
    EXPECT_EQ(again->mission_time_s(), w->mission_time_s());
    const Vec3 before = c->wind_H(500.0, 1.5, 0.05, 100.0);
    const Vec3 after = d->wind_H(500.0, 1.5, 0.05, again->mission_time_s());
    EXPECT_EQ(before, after);
  }
  // Without a seed: the world's, saved explicitly; a new document gets the line added.
  {
    WorldOptions o;
    o.seed = 99;
    auto w = scenario::load_world(head + "  Wind climate\n" + tail, "seedless.scn", o);
    const auto* c = dynamic_cast<const ClimateWind*>(&w->wind());
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->seed(), 99u);
    const std::string saved = scenario::write_scenario(scenario::capture_world(*w));
    EXPECT_NE(saved.find("Wind climate 99\n"), std::string::npos) << saved;
  }
  // Calm said out loud stays said; the dispersion wind has no line.
  {
    auto w = scenario::load_world(head + "  Wind calm\n" + tail, "calm.scn");
    scenario::ScenarioDoc original =
        scenario::parse_scenario(head + "  Wind calm\n" + tail, "calm.scn");
    EXPECT_NE(scenario::write_scenario(scenario::capture_world(*w, &original)).find("Wind calm"),
              std::string::npos);
    w->set_wind(std::make_unique<mars::DispersedLowWind>(3));
    EXPECT_EQ(scenario::write_scenario(scenario::capture_world(*w, &original)).find("Wind"),
              std::string::npos);
  }
  // What cannot be read is refused with its line.
  for (const char* bad :
       {"  Wind breeze\n", "  Wind climate -3\n", "  Wind climate 7 99\n", "  Wind climate x\n",
        "  Wind calm 3\n", "  Wind\n", "  Wind climate 1 1 1\n", "  Wind calm\n  Wind climate\n"}) {
    SCOPED_TRACE(bad);
    try {
      scenario::load_world(head + bad + tail, "bad.scn");
      ADD_FAILURE() << "accepted";
    } catch (const scenario::ScenarioError& e) {
      EXPECT_GE(e.line(), 4);
      EXPECT_NE(e.message().find("Wind"), std::string::npos) << e.what();
    }
  }
}

TEST(ClimateWind, AWorldFliesInIt) {
  // A world stepping with the climate wind: the wind's time is the world's mission time.
  auto w = scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\n  Wind climate 5\nEND_ENVIRONMENT\n"
      "BEGIN_SHIPS\nEND_SHIPS\n",
      "world.scn");
  const auto& c = dynamic_cast<const ClimateWind&>(w->wind());
  EXPECT_EQ(c.epoch_mjd_utc(), w->frames().epoch_mjd());
  EXPECT_NEAR(c.ls_deg(0.0), mars::solar_state(w->mjd()).ls_deg, 0.05);
}
