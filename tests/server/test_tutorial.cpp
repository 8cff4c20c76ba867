// The manual's landing tutorial run as a user runs it: the binary, q then u, until landed.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

using nlohmann::json;

namespace {

json run_report(const std::string& args, int& exit_code, std::string& output) {
  const std::string report = (std::filesystem::temp_directory_path() /
                              ("drm1_tutorial_" + std::to_string(getpid()) + ".json"))
                                 .string();
  const std::string cmd =
      std::string(DRM1_SERVER_BINARY) + " run " + args + " --report " + report + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  size_t n;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int status = p ? pclose(p) : -1;
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(report);
  json j = in ? json::parse(in) : json();
  std::filesystem::remove(report);
  return j;
}

const json* vessel(const json& report, const std::string& name) {
  for (const auto& v : report["vessels"])
    if (v["name"] == name) return &v;
  return nullptr;
}

// Section 10.4's events in order, with the manual's heights (alt_m above 20 km, agl_m below),
// met within 10 %.
struct Expected {
  const char* event;
  double height_m;
  bool above_ground;
};
constexpr Expected kSequence[] = {
    {"deorbit_burn_start", -1, false},  {"deorbit_burn_end", -1, false},
    {"entry_interface", 120000, false}, {"hold_level", 100000, false},
    {"trim_release", 50000, false},     {"backflip_start", 12500, true},
    {"parachutes_deploy", 10000, true}, {"backplate_jettison", 9000, true},
    {"lander_release", 4000, true},     {"legs_deploy", 3000, true},
    {"engines_ignite", 2500, true},     {"touchdown", -1, true},
};

void expect_tutorial_landing(const json& report, const std::string& name) {
  const json* v = vessel(report, name);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ((*v)["status"], "landed");
  ASSERT_TRUE(v->contains("touchdown")) << v->dump(2);
  const json& td = (*v)["touchdown"];
  EXPECT_LE(td["miss_m"].get<double>(), 10.0);
  EXPECT_LE(td["v_vertical_mps"].get<double>(), 1.0);
  EXPECT_LE(td["v_horizontal_mps"].get<double>(), 0.3);
  EXPECT_LT((*v)["release_miss_m"].get<double>(), 1000.0);
  EXPECT_EQ((*v)["target"]["name"], "Isidis Highlands DRM1 base");
  // The class's own configuration, as the lander describes it.
  const json& extras = (*v)["extras"];
  EXPECT_EQ(extras["aeroshell"], "released");
  EXPECT_EQ(extras["legs_deployed"], true);
  const char* stowed = (*v)["class"] == "DRM1_habitat" ? "wheels_stowed" : "mav_stowed";
  EXPECT_EQ(extras[stowed], true) << extras.dump();
  EXPECT_TRUE(extras["com_offset_m"].is_number());
  const json& events = (*v)["events"];
  ASSERT_EQ(events.size(), std::size(kSequence)) << events.dump(1);
  double last_t = -1;
  for (std::size_t i = 0; i < std::size(kSequence); ++i) {
    const Expected& x = kSequence[i];
    SCOPED_TRACE(x.event);
    EXPECT_EQ(events[i]["event"], x.event);
    EXPECT_GE(events[i]["t_s"].get<double>(), last_t);
    last_t = events[i]["t_s"].get<double>();
    if (x.height_m > 0) {
      const double h = events[i][x.above_ground ? "agl_m" : "alt_m"].get<double>();
      // The habitat's engines light up to 20 % higher, never above the legs' 3 km: where the
      // predicted ignition height meets it, raised by its fall while the engines turn from
      // engines-up to the burn, and the heavier lander turns slower. The tutorial (the cargo
      // lander) keeps the manual's 10 %.
      const bool habitat_engines =
          (*v)["class"] == "DRM1_habitat" && std::string(x.event) == "engines_ignite";
      EXPECT_GE(h, 0.9 * x.height_m);
      EXPECT_LE(h, (habitat_engines ? 1.2 : 1.1) * x.height_m);
    }
  }
}

std::string scenario(const char* f) {
  return std::string(DRM1_SOURCE_DIR) + "/scenarios/" + f;
}

// Flies a shipped scenario with the given keys until the lander is down, and checks it.
json fly(const char* file, const std::string& keys, const std::string& lander) {
  int rc = -1;
  std::string out;
  const json r =
      run_report("--scenario " + scenario(file) + " " + keys + " --until landed", rc, out);
  EXPECT_EQ(rc, 0) << out;
  expect_tutorial_landing(r, lander);
  return r;
}

}  // namespace

TEST(Tutorial, CargoLanderPressQThenULandsOnTheBase) {
  const json r =
      fly("deorbit-autopilot.scn", "--key cargo_lander1:q --key cargo_lander1:u", "cargo_lander1");
  // The jettisoned parts became vessels named after the lander.
  for (const char* part : {"cargo_lander1_backplate", "cargo_lander1_aeroshell"})
    EXPECT_NE(vessel(r, part), nullptr) << part;
}

TEST(Tutorial, QTheManualsWayAtTheTargetLatitudeOneOrbitBefore) {
  // The lander crosses 2.59 N northbound about 750 s in, one orbit before the pass.
  fly("deorbit-autopilot.scn", "--key cargo_lander1:q@750 --key cargo_lander1:u@760",
      "cargo_lander1");
}

TEST(Tutorial, HabitatLanderLandsOnTheBaseToo) {
  const json r = fly("habitat-crewed-orbit.scn", "--key habitat1:q --key habitat1:u", "habitat1");
  EXPECT_GT(vessel(r, "habitat1")->at("propellant_kg").get<double>(), 2000.0);
}
