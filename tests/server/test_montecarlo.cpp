// Monte Carlo over the binary: a small batch of dispersed landings, its report and its plot.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/montecarlo.hpp"
#include "server/runner.hpp"

TEST(MonteCarlo, DispersedLandingsReportAndPlot) {
  const auto dir = std::filesystem::temp_directory_path() / ("drm1_mc_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string report = (dir / "mc.json").string(), plot = (dir / "mc.png").string();
  const std::string cmd = std::string(DRM1_SERVER_BINARY) + " montecarlo --scenario " + DRM1_SOURCE_DIR +
                          "/scenarios/deorbit-autopilot.scn --vessel cargo_lander1 --runs 12 --seed 7 --threads 2"
                          " --report " + report + " --plot " + plot + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["runs"], 12);
  EXPECT_EQ(j["crashed"], 0);
  EXPECT_EQ(j["landed"], 12);
  EXPECT_LE(j["touchdown_miss_m"]["max"].get<double>(), 50.0);
  EXPECT_LE(j["release_miss_m"]["max"].get<double>(), 2000.0);
  EXPECT_LE(j["touchdown_v_vertical_mps"]["max"].get<double>(), 1.0);
  EXPECT_LE(j["touchdown_v_horizontal_mps"]["max"].get<double>(), 0.3);
  EXPECT_GE(j["propellant_left_kg"]["min"].get<double>(), 2000.0);
  for (const char* k : {"p50", "p99", "max"}) EXPECT_TRUE(j["touchdown_miss_m"].contains(k));
  EXPECT_TRUE(j["peak_g"].contains("p50"));
  EXPECT_TRUE(j["propellant_left_kg"].contains("p1"));
  EXPECT_GT(j["wall_time_s"].get<double>(), 0.0);
  // Dispersions differ between runs, and a PNG was written.
  EXPECT_NE(j["samples"][0]["dispersions"]["density_scale"], j["samples"][1]["dispersions"]["density_scale"]);
  std::ifstream png(plot, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::filesystem::remove_all(dir);
}

TEST(MonteCarlo, SameSeedSameRun) {
  drm1::server::MonteCarloOptions o;
  o.scenario_path = std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn";
  o.vessel = "cargo_lander1";
  o.seed = 3;
  const std::string text = drm1::server::read_text_file(o.scenario_path);
  const auto a = drm1::server::fly_dispersed(o, text, 5);
  const auto b = drm1::server::fly_dispersed(o, text, 5);
  EXPECT_EQ(a.touchdown_miss_m, b.touchdown_miss_m);
  EXPECT_EQ(a.density_scale, b.density_scale);
  const auto c = drm1::server::fly_dispersed(o, text, 6);
  EXPECT_NE(a.density_scale, c.density_scale);
}
