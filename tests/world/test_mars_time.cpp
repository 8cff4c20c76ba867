// Tests of mission time, the sun and local solar time on Mars against Mars24's worked examples.
#include "world/mars/mars_time.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace drm1::mars;
using drm1::kDegToRad;

double angle_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return d;
}

double hours_diff(double a, double b) {
  double d = std::fmod(a - b, 24.0);
  if (d > 12.0) d -= 24.0;
  if (d < -12.0) d += 24.0;
  return d;
}

// Isidis Planitia base of the DRM1 tutorial and its date.
constexpr double kIsidisLonE = 85.891;
constexpr double kIsidisLat = 2.590;

TEST(MarsTime, CalendarKnownEpochs) {
  EXPECT_DOUBLE_EQ(mjd_from_calendar(1858, 11, 17, 0, 0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(mjd_from_calendar(2000, 1, 1, 12, 0, 0.0), 51544.5);  // J2000, JD 2451545.0
  EXPECT_DOUBLE_EQ(mjd_from_calendar(2000, 1, 6, 0, 0, 0.0), 51549.0);   // JD 2451549.5
  EXPECT_DOUBLE_EQ(mjd_from_calendar(1970, 1, 1, 0, 0, 0.0), 40587.0);   // Unix epoch
  EXPECT_DOUBLE_EQ(mjd_from_calendar(1955, 4, 11, 0, 0, 0.0), kMarsYearOneMjd);
  // Gregorian century rule: 1900 and 2100 are common years, 2000 is a leap year.
  EXPECT_DOUBLE_EQ(mjd_from_calendar(1900, 3, 1, 0, 0, 0) - mjd_from_calendar(1900, 2, 28, 0, 0, 0),
                   1.0);
  EXPECT_DOUBLE_EQ(mjd_from_calendar(2000, 3, 1, 0, 0, 0) - mjd_from_calendar(2000, 2, 28, 0, 0, 0),
                   2.0);
  EXPECT_DOUBLE_EQ(mjd_from_calendar(2100, 3, 1, 0, 0, 0) - mjd_from_calendar(2100, 2, 28, 0, 0, 0),
                   1.0);
  EXPECT_DOUBLE_EQ(mjd_from_calendar(2024, 3, 1, 0, 0, 0) - mjd_from_calendar(2024, 2, 28, 0, 0, 0),
                   2.0);
  EXPECT_NEAR(mjd_from_calendar(2008, 5, 27, 3, 0, 0.0), 54613.125, 1e-9);
}

TEST(MarsTime, CalendarRoundTripsOverTwoCenturies) {
  const double first = mjd_from_calendar(1900, 1, 1, 0, 0, 0.0);
  const double last = mjd_from_calendar(2100, 12, 31, 23, 59, 59.0);
  int checked = 0;
  // A step that is no whole number of days or seconds visits every month, hour and minute.
  for (double mjd = first; mjd < last; mjd += 17.3711931) {
    const CalendarDate c = calendar_from_mjd(mjd);
    ASSERT_GE(c.month, 1);
    ASSERT_LE(c.month, 12);
    ASSERT_GE(c.day, 1);
    ASSERT_LE(c.day, 31);
    ASSERT_GE(c.hour, 0);
    ASSERT_LT(c.hour, 24);
    ASSERT_GE(c.minute, 0);
    ASSERT_LT(c.minute, 60);
    ASSERT_GE(c.second, 0.0);
    ASSERT_LT(c.second, 60.0);
    // The calendar rounds to whole microseconds; MJD doubles near 7e4 resolve about 1 us.
    ASSERT_NEAR(mjd_from_calendar(c.year, c.month, c.day, c.hour, c.minute, c.second), mjd, 3e-11)
        << c.year << "-" << c.month << "-" << c.day;
    ++checked;
  }
  EXPECT_GT(checked, 4000);

  const CalendarDate leap_day = calendar_from_mjd(mjd_from_calendar(2000, 2, 29, 23, 59, 59.5));
  EXPECT_EQ(leap_day.year, 2000);
  EXPECT_EQ(leap_day.month, 2);
  EXPECT_EQ(leap_day.day, 29);
  EXPECT_EQ(leap_day.hour, 23);
  EXPECT_EQ(leap_day.minute, 59);
  EXPECT_NEAR(leap_day.second, 59.5, 1e-5);
}

TEST(MarsTime, CalendarNeverPrintsTwentyFourOClock) {
  const CalendarDate c = calendar_from_mjd(51544.0 - 1e-13);
  EXPECT_EQ(c.year, 2000);
  EXPECT_EQ(c.month, 1);
  EXPECT_EQ(c.day, 1);
  EXPECT_EQ(c.hour, 0);
  EXPECT_EQ(c.minute, 0);
  EXPECT_LT(c.second, 1e-5);
}

TEST(MarsTime, TtMinusUtcFollowsLeapSeconds) {
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(1972, 1, 1, 0, 0, 0.0)), 42.184);
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(2000, 1, 6, 0, 0, 0.0)), 64.184);
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(2008, 5, 27, 3, 0, 0.0)), 65.184);
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(2016, 12, 31, 23, 59, 59.0)), 68.184);
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(2017, 1, 1, 0, 0, 0.0)), 69.184);
  EXPECT_DOUBLE_EQ(tt_minus_utc_s(mjd_from_calendar(2090, 6, 1, 0, 0, 0.0)), 69.184);
  // The pre-1972 fit must meet the table, and TT - UT1 was about -3 s in 1900 and 31 s in 1955.
  EXPECT_NEAR(tt_minus_utc_s(mjd_from_calendar(1971, 12, 31, 23, 0, 0.0)), 42.184, 0.5);
  EXPECT_NEAR(tt_minus_utc_s(mjd_from_calendar(1900, 1, 1, 0, 0, 0.0)), -2.8, 1.0);
  EXPECT_NEAR(tt_minus_utc_s(mjd_from_calendar(1955, 4, 11, 0, 0, 0.0)), 31.1, 1.0);
  // The instants of the steps themselves: the new offset starts at 00:00 UTC of the named day.
  struct Step {
    int year, month;
    double after_s;
  };
  for (const Step& step :
       {Step{1972, 7, 43.184}, Step{1981, 7, 52.184}, Step{1999, 1, 64.184}, Step{2006, 1, 65.184},
        Step{2009, 1, 66.184}, Step{2012, 7, 67.184}, Step{2015, 7, 68.184}}) {
    const double midnight = mjd_from_calendar(step.year, step.month, 1, 0, 0, 0.0);
    EXPECT_DOUBLE_EQ(tt_minus_utc_s(midnight), step.after_s) << step.year;
    EXPECT_DOUBLE_EQ(tt_minus_utc_s(midnight - 1.0 / 86400.0), step.after_s - 1.0) << step.year;
  }
  // TAI - UTC only ever grew, one second at a time.
  double previous = tt_minus_utc_s(mjd_from_calendar(1972, 1, 1, 0, 0, 0.0));
  for (double mjd = 41317.0; mjd < 60000.0; mjd += 1.0) {
    const double now = tt_minus_utc_s(mjd);
    ASSERT_TRUE(now == previous || now == previous + 1.0) << mjd;
    previous = now;
  }
  EXPECT_NEAR(mjd_tt_from_utc(51549.0), 51549.0 + 64.184 / 86400.0, 1e-12);
}

// Mars24 worked example A, 2000-01-06 00:00:00 UTC (JD_UT 2451549.5, dt_J2000 = 4.500743 d TT).
// The published figures are rounded to 1e-5 deg and 1e-5 h, so 3e-5 allows their rounding and no
// more; a wrong coefficient anywhere in steps B-1..C-5 moves them by far more.
TEST(MarsTime, Mars24WorkedExampleA) {
  const double mjd = mjd_from_calendar(2000, 1, 6, 0, 0, 0.0);
  EXPECT_NEAR((mjd_tt_from_utc(mjd) - 51544.5), 4.500743, 1e-6);
  const SolarState s = solar_state(mjd);
  EXPECT_NEAR(s.mean_anomaly_deg, 21.74558, 3e-5);
  EXPECT_NEAR(s.equation_of_center_deg, 4.44193, 3e-5);
  EXPECT_NEAR(s.ls_deg, 277.18758, 3e-5);
  EXPECT_NEAR(s.eot_deg, -5.18774, 3e-5);
  EXPECT_NEAR(s.eot_deg / 15.0, -0.34585, 3e-5);
  EXPECT_NEAR(s.mst_hours, 23.99425, 3e-5);
  EXPECT_NEAR(local_mean_solar_time_h(mjd, 0.0), 23.99425, 3e-5);
  EXPECT_NEAR(local_true_solar_time_h(mjd, 0.0), 23.64840, 3e-5);
  EXPECT_NEAR(s.subsolar_lon_deg, -174.72600, 3e-4);  // published as 174.726 W
  EXPECT_NEAR(s.heliocentric_distance_au, 1.39358, 3e-5);
  // Southern summer, three weeks after perihelion.
  EXPECT_LT(s.subsolar_lat_deg, -25.0);
  EXPECT_GT(s.subsolar_lat_deg, -25.44);
  EXPECT_NEAR(s.mars_year, 24.0 + s.ls_deg / 360.0, 1e-12);
}

// Mars24 worked example B, 2004-01-03 13:46:31 UTC: midnight LTST at Spirit's site (184.702 W),
// the start of the rover's sol counting.
TEST(MarsTime, Mars24WorkedExampleB) {
  const double mjd = mjd_from_calendar(2004, 1, 3, 13, 46, 31.0);
  const SolarState s = solar_state(mjd);
  EXPECT_NEAR(s.ls_deg, 327.32416, 3e-5);
  // 1e-3 h is 3.6 s: the instant was published to the whole second.
  EXPECT_NEAR(hours_diff(local_true_solar_time_h(mjd, -184.702), 0.0), 0.0, 1e-3);
  EXPECT_EQ(static_cast<int>(std::floor(s.mars_year)), 26);
}

// An independent, shortened evaluation: two terms of the equation of centre and no planetary
// perturbations. The dropped terms sum to at most 0.05 + 0.0055 + 0.0253 deg.
TEST(MarsTime, LsAgreesWithReducedPrecisionFormula) {
  for (double mjd = mjd_from_calendar(1960, 1, 1, 0, 0, 0); mjd < 74000.0; mjd += 97.3) {
    const double d = mjd + 69.0 / 86400.0 - 51544.5;
    const double m = (19.387 + 0.524021 * d) * kDegToRad;
    const double ls_approx =
        270.387 + 0.5240385 * d + 10.691 * std::sin(m) + 0.623 * std::sin(2.0 * m);
    ASSERT_NEAR(angle_diff_deg(solar_state(mjd).ls_deg, ls_approx), 0.0, 0.1) << mjd;
  }
}

TEST(MarsTime, LsAdvancesOneTurnPerMarsYear) {
  const double start = mjd_from_calendar(2008, 5, 27, 3, 0, 0.0);
  const int steps = 2000;
  const double step = kMarsYearDays / steps;
  double travelled = 0.0;
  double fastest = 0.0;
  double slowest = 1e9;
  double fastest_ls = 0.0;
  double slowest_ls = 0.0;
  double previous = solar_state(start).ls_deg;
  for (int i = 1; i <= steps; ++i) {
    const double ls = solar_state(start + step * i).ls_deg;
    const double rate = angle_diff_deg(ls, previous) / step;
    travelled += angle_diff_deg(ls, previous);
    if (rate > fastest) {
      fastest = rate;
      fastest_ls = ls;
    }
    if (rate < slowest) {
      slowest = rate;
      slowest_ls = ls;
    }
    previous = ls;
  }
  // Perturbation terms can differ by twice their amplitude sum between the two ends.
  EXPECT_NEAR(travelled, 360.0, 0.06);
  EXPECT_NEAR(360.0 / kMarsYearDays, 0.524, 0.001);
  // Kepler's second law: fastest near perihelion (Ls ~ 251), slowest near aphelion (Ls ~ 71).
  EXPECT_NEAR(angle_diff_deg(fastest_ls, 251.0), 0.0, 5.0);
  EXPECT_NEAR(angle_diff_deg(slowest_ls, 71.0), 0.0, 5.0);
  EXPECT_GT(fastest, 0.6);
  EXPECT_LT(slowest, 0.45);
}

// Clancy et al.'s numbering as tabulated by Piqueux et al. (2015): each year starts at Ls 0.
TEST(MarsTime, MarsYearsStartAtNorthernSpringEquinox) {
  struct Start {
    int year, month, day, mars_year;
  };
  for (const Start& start : {Start{1955, 4, 11, 1}, Start{2007, 12, 9, 29}, Start{2009, 10, 26, 30},
                             Start{2021, 2, 7, 36}}) {
    const double midnight = mjd_from_calendar(start.year, start.month, start.day, 0, 0, 0.0);
    const SolarState before = solar_state(midnight);
    const SolarState after = solar_state(midnight + 1.0);
    EXPECT_EQ(static_cast<int>(std::floor(before.mars_year)), start.mars_year - 1) << start.year;
    EXPECT_EQ(static_cast<int>(std::floor(after.mars_year)), start.mars_year) << start.year;
    EXPECT_GT(before.ls_deg, 359.0);
    EXPECT_LT(after.ls_deg, 1.0);
  }
}

TEST(MarsTime, MarsYearNumberOnlyGrows) {
  const double first = mjd_from_calendar(1900, 1, 1, 0, 0, 0.0);
  const double last = mjd_from_calendar(2100, 12, 31, 0, 0, 0.0);
  double previous = solar_state(first).mars_year;
  int new_years = 0;
  for (double mjd = first + 0.25; mjd < last; mjd += 0.25) {
    const double now = solar_state(mjd).mars_year;
    ASSERT_GT(now, previous) << mjd;
    ASSERT_LT(now - previous, 0.01) << mjd;
    if (std::floor(now) != std::floor(previous)) ++new_years;
    previous = now;
  }
  EXPECT_EQ(new_years, static_cast<int>(std::round((last - first) / kMarsYearDays)));
}

TEST(MarsTime, LsOfLandings) {
  // Phoenix, 2008-05-25 23:38 UTC: late northern spring of MY 29, Ls 76.6.
  const SolarState phoenix = solar_state(mjd_from_calendar(2008, 5, 25, 23, 38, 0.0));
  EXPECT_NEAR(phoenix.ls_deg, 76.6, 0.5);
  EXPECT_EQ(static_cast<int>(std::floor(phoenix.mars_year)), 29);
  // Curiosity, 2012-08-06 05:18 UTC: Ls 150.7 of MY 31.
  const SolarState msl = solar_state(mjd_from_calendar(2012, 8, 6, 5, 18, 0.0));
  EXPECT_NEAR(msl.ls_deg, 150.7, 0.5);
  EXPECT_EQ(static_cast<int>(std::floor(msl.mars_year)), 31);
}

// The DRM1 tutorial date falls a month before the northern summer solstice of MY 29.
TEST(MarsTime, DrmTutorialDateIsLateNorthernSpring) {
  const double tutorial = mjd_from_calendar(2008, 5, 27, 3, 0, 0.0);
  const SolarState s = solar_state(tutorial);
  EXPECT_NEAR(s.ls_deg, 77.2, 0.5);
  EXPECT_NEAR(solar_state(mjd_from_calendar(2008, 6, 25, 12, 0, 0.0)).ls_deg, 90.0, 1.0);
  // Isidis mid-morning: about 9.3 h LTST with the sun some 45 deg up in the north-east.
  EXPECT_NEAR(local_true_solar_time_h(tutorial, kIsidisLonE), 9.30, 0.02);
  EXPECT_NEAR(sun_elevation_deg(tutorial, kIsidisLonE, kIsidisLat), 45.1, 0.2);
}

TEST(MarsTime, LocalMeanSolarTimeAdvancesOneDayPerSol) {
  EXPECT_NEAR(kSolSeconds, 88775.244, 1e-3);
  const double t0 = mjd_from_calendar(2008, 5, 27, 3, 0, 0.0);
  for (double lon : {-179.0, -60.0, 0.0, kIsidisLonE, 179.9}) {
    const double lmst = local_mean_solar_time_h(t0, lon);
    EXPECT_GE(lmst, 0.0);
    EXPECT_LT(lmst, 24.0);
    EXPECT_NEAR(hours_diff(local_mean_solar_time_h(t0 + kSolDays, lon), lmst), 0.0, 1e-6);
    EXPECT_NEAR(std::fabs(hours_diff(local_mean_solar_time_h(t0 + 0.5 * kSolDays, lon), lmst)),
                12.0, 1e-6);
    EXPECT_NEAR(hours_diff(local_mean_solar_time_h(t0 + kSolDays / 24.0, lon), lmst), 1.0, 1e-6);
    // East of a site the sun has passed earlier: 15 degrees east is one hour later.
    EXPECT_NEAR(hours_diff(local_mean_solar_time_h(t0, lon + 15.0), lmst), 1.0, 1e-9);
  }
}

TEST(Sun, TrueSolarNoonAtSubsolarLongitude) {
  for (double mjd = 51549.0; mjd < 62000.0; mjd += 123.456) {
    const SolarState s = solar_state(mjd);
    EXPECT_GE(s.subsolar_lon_deg, -180.0);
    EXPECT_LT(s.subsolar_lon_deg, 180.0);
    EXPECT_NEAR(local_true_solar_time_h(mjd, s.subsolar_lon_deg), 12.0, 1e-9);
    EXPECT_NEAR(hours_diff(local_true_solar_time_h(mjd, s.subsolar_lon_deg + 180.0), 0.0), 0.0,
                1e-9);
    EXPECT_NEAR(hours_diff(local_true_solar_time_h(mjd, 0.0),
                           local_mean_solar_time_h(mjd, 0.0) + s.eot_deg / 15.0),
                0.0, 1e-9);
  }
}

TEST(Sun, ElevationAtSubsolarPointAndAntipode) {
  for (double mjd = 51549.0; mjd < 62000.0; mjd += 211.7) {
    const SolarState s = solar_state(mjd);
    EXPECT_NEAR(sun_elevation_deg(mjd, s.subsolar_lon_deg, s.subsolar_lat_deg), 90.0, 1e-5);
    EXPECT_NEAR(sun_elevation_deg(mjd, s.subsolar_lon_deg + 180.0, -s.subsolar_lat_deg), -90.0,
                1e-5);
    // A quarter turn away along the equator the sun stands on the horizon.
    EXPECT_NEAR(sun_elevation_deg(mjd, s.subsolar_lon_deg + 90.0, 0.0), 0.0, 1e-9);
  }
}

TEST(Sun, DirectionIsAUnitVectorTowardTheSubsolarPoint) {
  for (double mjd = 51549.0; mjd < 62000.0; mjd += 77.7) {
    const drm1::Vec3 sun = sun_direction_fixed(mjd);
    EXPECT_NEAR(sun.norm(), 1.0, 1e-12);
    const SolarState s = solar_state(mjd);
    EXPECT_NEAR(std::asin(sun.z()) / kDegToRad, s.subsolar_lat_deg, 1e-9);
    EXPECT_NEAR(angle_diff_deg(std::atan2(sun.y(), sun.x()) / kDegToRad, s.subsolar_lon_deg), 0.0,
                1e-9);
    // The elevation at a site is the sun's angle above the plane normal to the site's up vector.
    const double lat = kIsidisLat * kDegToRad;
    const double lon = kIsidisLonE * kDegToRad;
    const drm1::Vec3 up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                        std::sin(lat));
    EXPECT_NEAR(std::asin(up.dot(sun)) / kDegToRad, sun_elevation_deg(mjd, kIsidisLonE, kIsidisLat),
                1e-7);
  }
}

TEST(Sun, SubsolarLatitudeAndDistanceStayInTheirRanges) {
  double r_min = 10.0;
  double r_max = 0.0;
  double lat_min = 90.0;
  double lat_max = -90.0;
  for (double mjd = 51549.0; mjd < 51549.0 + kMarsYearDays; mjd += 0.5) {
    const SolarState s = solar_state(mjd);
    r_min = std::fmin(r_min, s.heliocentric_distance_au);
    r_max = std::fmax(r_max, s.heliocentric_distance_au);
    lat_min = std::fmin(lat_min, s.subsolar_lat_deg);
    lat_max = std::fmax(lat_max, s.subsolar_lat_deg);
    const double lat_formula = std::asin(0.42565 * std::sin(s.ls_deg * kDegToRad)) / kDegToRad +
                               0.25 * std::sin(s.ls_deg * kDegToRad);
    ASSERT_NEAR(s.subsolar_lat_deg, lat_formula, 1e-9);
    ASSERT_NEAR(solar_flux_wm2(mjd),
                1361.0 / (s.heliocentric_distance_au * s.heliocentric_distance_au), 1e-9);
  }
  // Perihelion 1.381 AU, aphelion 1.666 AU; the tropic latitude is 25.19 + 0.25 deg.
  EXPECT_NEAR(r_min, 1.381, 0.002);
  EXPECT_NEAR(r_max, 1.666, 0.002);
  EXPECT_NEAR(lat_max, 25.44, 0.01);
  EXPECT_NEAR(lat_min, -25.44, 0.01);
  EXPECT_NEAR(1361.0 / (r_min * r_min), 714.0, 3.0);
  EXPECT_NEAR(1361.0 / (r_max * r_max), 490.0, 3.0);
}

}  // namespace
