// The headless runner as a user runs it: the drm1-server binary, its flags and its JSON report.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "server/runner.hpp"
#include "server_process.hpp"
#include "world/mars/terrain.hpp"
#include "world/math.hpp"

using nlohmann::json;

namespace {

using drm1::test::ProcessRun;

ProcessRun run_server(const std::string& args) {
  return drm1::test::run_to_end(std::string(DRM1_SERVER_BINARY) + " " + args);
}

std::string scenario(const char* name) {
  return std::string(DRM1_SOURCE_DIR) + "/scenarios/" + name;
}

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("drm1_test_") + std::to_string(getpid()) + name))
      .string();
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

}  // namespace

TEST(Runner, ReportCarriesTheContractFields) {
  const std::string report = temp_path("report.json");
  const ProcessRun r = run_server("run --scenario " + scenario("deorbit-autopilot.scn") +
                                  " --until 600 --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = read_json(report);
  EXPECT_DOUBLE_EQ(j.at("mission_time_s").get<double>(), 600.0);
  EXPECT_GE(j.at("wall_time_s").get<double>(), 0.0);
  // The lander, and the MAV and rover it carries.
  ASSERT_EQ(j.at("vessels").size(), 3u);
  const json& v = j["vessels"][0];
  for (const char* f :
       {"name", "class", "status", "lon_deg", "lat_deg", "alt_m", "agl_m", "v_vertical_mps",
        "v_horizontal_mps", "mass_kg", "propellant_kg", "elements", "events"})
    EXPECT_TRUE(v.contains(f)) << f;
  EXPECT_EQ(v["name"], "cargo_lander1");
  EXPECT_EQ(v["class"], "DRM1_cargo");
  EXPECT_EQ(v["status"], "orbiting");
  for (const char* f : {"a_m", "e", "i_deg", "node_deg", "argp_deg"})
    EXPECT_TRUE(v["elements"].contains(f)) << f;
  EXPECT_NEAR(v["elements"]["i_deg"].get<double>(), 18.5, 0.2);
  const double ground = drm1::mars::terrain_elevation_m(
      v["lon_deg"].get<double>() * drm1::kDegToRad, v["lat_deg"].get<double>() * drm1::kDegToRad);
  EXPECT_NEAR(v["alt_m"].get<double>() - v["agl_m"].get<double>(), ground, 1.0);
  std::filesystem::remove(report);
}

TEST(Runner, KeysPressedAtTheirTimesChangeTheFlight) {
  // Open the engine doors and burn retrograde-ish (main +10% for 30 s from t=100).
  const std::string a = temp_path("a.json"), b = temp_path("b.json");
  ASSERT_EQ(run_server("run --scenario " + scenario("deorbit-autopilot.scn") +
                       " --until 300 --report " + a)
                .exit_code,
            0);
  const ProcessRun r = run_server("run --scenario " + scenario("deorbit-autopilot.scn") +
                                  " --until 300 --key cargo_lander1:n --key cargo_lander1:num+@100 "
                                  "--key cargo_lander1:num*@130 --report " +
                                  b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double prop_a = read_json(a)["vessels"][0]["propellant_kg"].get<double>();
  const double prop_b = read_json(b)["vessels"][0]["propellant_kg"].get<double>();
  EXPECT_NEAR(prop_a - prop_b, 0.1 * 4 * 15000.0 / (320 * 9.80665) * 30.0, 0.5);
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(Runner, BadInputGetsAClearErrorAndNonZeroExit) {
  ProcessRun r = run_server("run --scenario /nonexistent.scn --until 10");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot read"), std::string::npos) << r.output;
  r = run_server("run --scenario " + scenario("deorbit-autopilot.scn") + " --until soon");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--until"), std::string::npos) << r.output;
  r = run_server("run --scenario " + scenario("deorbit-autopilot.scn") + " --key nocolon");
  EXPECT_EQ(r.exit_code, 2);
  r = run_server("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  // A malformed scenario names file and line.
  const std::string bad = temp_path("bad.scn");
  std::ofstream(bad)
      << "BEGIN_SHIPS\nx:DRM1_cargo\n  STATUS Landed Mars\n  POS 1\nEND\nEND_SHIPS\n";
  r = run_server("run --scenario " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(bad + ":4:"), std::string::npos) << r.output;
  std::filesystem::remove(bad);
  // A key the vessel refuses is reported, the run goes on.
  r = run_server("run --scenario " + scenario("deorbit-autopilot.scn") +
                 " --until 1 --key cargo_lander1:z");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("key refused"), std::string::npos) << r.output;
}

TEST(Runner, UntilLandedStopsWhenTheKeyedVesselsAreDown) {
  const ProcessRun r = run_server("run --scenario " + scenario("lander-configurations.scn") +
                                  " --until landed --key cargo_lander1:s");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output);
  EXPECT_DOUBLE_EQ(j["mission_time_s"].get<double>(), 0.0);
  EXPECT_EQ(j["vessels"][0]["status"], "landed");
}

TEST(KeySpec, ParsesVesselKeyModifiersAndTime) {
  std::string err;
  auto k = drm1::server::parse_key_spec("cargo_lander1:q@3600.5", err);
  ASSERT_TRUE(k) << err;
  EXPECT_EQ(k->vessel, "cargo_lander1");
  EXPECT_EQ(k->key.key, "q");
  EXPECT_DOUBLE_EQ(k->at_s, 3600.5);
  k = drm1::server::parse_key_spec("v:shift+c", err);
  ASSERT_TRUE(k);
  EXPECT_TRUE(k->key.shift);
  EXPECT_EQ(k->key.key, "c");
  k = drm1::server::parse_key_spec("v:@", err);  // the '@' key itself
  ASSERT_TRUE(k);
  EXPECT_EQ(k->key.key, "@");
  EXPECT_FALSE(drm1::server::parse_key_spec("v:q@-1", err));
  EXPECT_FALSE(drm1::server::parse_key_spec(":q", err));
  EXPECT_FALSE(drm1::server::parse_key_spec("v:bogus", err));
  EXPECT_NE(err.find("unknown key"), std::string::npos);
}
