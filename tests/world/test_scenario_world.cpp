// Scenario files to worlds and back: shipped scenarios load, saves reload to the same world,
// bad files are refused whole with file, line and what was expected.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "world/scenario/scenario_world.hpp"
#include "world/physics/orbit.hpp"
#include "world/vessels/drm1_lander.hpp"

using namespace drm1;

namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::string(DRM1_SOURCE_DIR) + "/" + rel);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_same_world(const World& a, const World& b) {
  ASSERT_EQ(a.vessels().size(), b.vessels().size());
  EXPECT_NEAR(a.mjd(), b.mjd(), 1e-9);
  for (std::size_t i = 0; i < a.vessels().size(); ++i) {
    const Vessel& x = *a.vessels()[i];
    const Vessel& y = *b.vessels()[i];
    EXPECT_EQ(x.name(), y.name());
    EXPECT_EQ(x.class_name(), y.class_name());
    EXPECT_EQ(x.status(), y.status());
    EXPECT_NEAR(x.mass_kg(), y.mass_kg(), 1e-6);
    EXPECT_NEAR(x.propellant_kg(), y.propellant_kg(), 1e-6);
    // N is fixed at each scenario's epoch (the axis precesses), so compare in the ecliptic.
    const Mat3& Ea = a.frames().R_EN();
    const Mat3& Eb = b.frames().R_EN();
    EXPECT_LT((Ea * x.state().r_N - Eb * y.state().r_N).norm(), 1e-4) << x.name();
    EXPECT_LT((Ea * x.state().v_N - Eb * y.state().v_N).norm(), 1e-7) << x.name();
    EXPECT_LT(Quat(Ea * x.state().q_NB.toRotationMatrix())
                  .angularDistance(Quat(Eb * y.state().q_NB.toRotationMatrix())),
              1e-9)
        << x.name();
    EXPECT_LT((x.state().w_B - y.state().w_B).norm(), 1e-12) << x.name();
    EXPECT_EQ(x.preserved_lines(), y.preserved_lines());
    EXPECT_EQ(x.nav_mode(), y.nav_mode());
  }
}

}  // namespace

TEST(ScenarioWorld, ShippedScenariosLoad) {
  for (const char* f : {"scenarios/deorbit-autopilot.scn", "scenarios/lander-configurations.scn",
                        "scenarios/habitat-crewed-orbit.scn"}) {
    SCOPED_TRACE(f);
    auto w = scenario::load_world(read(f), f);
    EXPECT_FALSE(w->vessels().empty());
  }
}

TEST(ScenarioWorld, TutorialStartsInOrbitAndPassesOverTheBaseJustOverAnOrbitLater) {
  auto w = scenario::load_world(read("scenarios/deorbit-autopilot.scn"), "tutorial");
  Vessel& v = *w->find_vessel("cargo_lander1");
  EXPECT_EQ(v.status(), FlightStatus::Orbiting);
  EXPECT_GT(v.telemetry().geo.alt_m, 120e3);
  // Closest approach to the base between 1 and 1.3 orbits (an orbit is ~6530 s).
  double best = 1e30, best_t = 0;
  w->advance(6500);
  while (w->mission_time_s() < 8500) {
    w->advance(2.0);
    const auto& g = v.telemetry().geo;
    const double d = mars::surface_distance_m(g.lon_rad, g.lat_rad, 85.891 * kDegToRad, 2.59 * kDegToRad);
    if (d < best) {
      best = d;
      best_t = w->mission_time_s();
    }
  }
  EXPECT_LT(best, 5000.0);
  EXPECT_GT(best_t, 6530.0);
  EXPECT_LT(best_t, 1.3 * 6530.0);
  EXPECT_EQ(static_cast<Drm1Lander&>(v).target()->name, "Isidis Highlands DRM1 base");
}

TEST(ScenarioWorld, SaveReloadsToTheSameWorld) {
  auto w = scenario::load_world(read("scenarios/deorbit-autopilot.scn"), "tutorial");
  ASSERT_TRUE(w->press_key("cargo_lander1", {"["}).accepted);  // a nav mode survives the save
  w->advance(300.0);
  const scenario::ScenarioDoc doc = scenario::capture_world(*w);
  const std::string text = scenario::write_scenario(doc);
  auto back = scenario::load_world(text, "saved.scn");
  expect_same_world(*w, *back);
  // Saving the reloaded world again and loading that gives the same world once more.
  auto again = scenario::load_world(scenario::write_scenario(scenario::capture_world(*back)), "again.scn");
  expect_same_world(*w, *again);
}

TEST(ScenarioWorld, LandedAndUnknownKeysRoundTrip) {
  const std::string src = read("scenarios/habitat-crewed-orbit.scn");
  auto w = scenario::load_world(src, "habitat");
  const Vessel& h = *w->find_vessel("habitat1");
  ASSERT_EQ(h.preserved_lines().size(), 4u);  // the UMMu crew lines, kept for the crew work
  EXPECT_EQ(h.preserved_lines()[0].first, "UMMUCREW");
  const scenario::ScenarioDoc orig = scenario::parse_scenario(src, "habitat");
  auto back = scenario::load_world(scenario::write_scenario(scenario::capture_world(*w, &orig)), "saved");
  expect_same_world(*w, *back);

  auto landed = scenario::load_world(read("scenarios/lander-configurations.scn"), "configs");
  auto landed_back = scenario::load_world(scenario::write_scenario(scenario::capture_world(*landed)), "saved");
  expect_same_world(*landed, *landed_back);
}

TEST(ScenarioWorld, ElementsAndRposDescribeTheSameOrbit) {
  // Write the tutorial's state as RPOS/RVEL, convert to elements by hand, reload from both.
  auto w = scenario::load_world(read("scenarios/deorbit-autopilot.scn"), "tutorial");
  const Vessel& v = *w->find_vessel("cargo_lander1");
  const Vec3 r_E = w->frames().R_EN() * v.state().r_N;
  const Vec3 v_E = w->frames().R_EN() * v.state().v_N;
  const OrbitalElements el = elements_from_state(r_E, v_E);
  const double lpe = (el.node_rad + el.argp_rad) * kRadToDeg;
  const double mnl = lpe + mean_from_true(el.true_anomaly_rad, el.e) * kRadToDeg;
  std::ostringstream s;
  s.precision(17);
  s << "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\nx:DRM1_cargo\n"
    << "  STATUS Orbiting Mars\n  ELEMENTS " << el.a_m << ' ' << el.e << ' ' << el.i_rad * kRadToDeg
    << ' ' << el.node_rad * kRadToDeg << ' ' << lpe << ' ' << mnl << " 54613.125\nEND\nEND_SHIPS\n";
  auto e = scenario::load_world(s.str(), "elements");
  EXPECT_LT((e->find_vessel("x")->state().r_N - v.state().r_N).norm(), 1e-3);
  EXPECT_LT((e->find_vessel("x")->state().v_N - v.state().v_N).norm(), 1e-6);
}

TEST(ScenarioWorld, MalformedFilesAreRefusedWholeWithLineAndExpectation) {
  struct Case {
    const char* ships;
    int line;
    const char* says;
  };
  const Case cases[] = {
      {"a:DRM1_cargo\n  POS 1 2\nEND\n", 6, "expected a STATUS line"},
      {"a:DRM1_cargo\n  STATUS Landed Venus\n  POS 1 2\nEND\n", 7, "this world is Mars"},
      {"a:DRM1_cargo\n  STATUS Flying Mars\nEND\n", 7, "expected 'Landed Mars' or 'Orbiting Mars'"},
      {"a:DRM1_cargo\n  STATUS Landed Mars\nEND\n", 7, "expected POS"},
      {"a:DRM1_cargo\n  STATUS Landed Mars\n  POS 1 95\nEND\n", 8, "latitude"},
      {"a:DRM1_cargo\n  STATUS Orbiting Mars\n  RPOS 1 2\nEND\n", 8, "RPOS"},
      {"a:DRM1_cargo\n  STATUS Orbiting Mars\nEND\n", 7, "expected RPOS and RVEL, or ELEMENTS"},
      {"a:DRM1_unicorn\n  STATUS Landed Mars\n  POS 1 2\nEND\n", 6, "unknown vessel class"},
      {"a:DRM1_cargo\n  STATUS Landed Mars\n  POS 1 2\n  PRPLEVEL 7:0.5\nEND\n", 9, "PRPLEVEL"},
      {"ok:DRM1_cargo\n  STATUS Landed Mars\n  POS 1 2\nEND\nb:DRM1_cargo\n  STATUS Landed Mars\n  "
       "POS x 2\nEND\n",
       12, "POS"},
      // Resolved once every vessel is in (the class's hook), reported at the TARGET line.
      {"a:DRM1_cargo\n  STATUS Landed Mars\n  POS 1 2\n  TARGET nowhere\nEND\n", 9,
       "'nowhere' is neither a known base nor a vessel"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string("BEGIN_ENVIRONMENT\n  System Sol\n  Date MJD 54613.125\nEND_ENVIRONMENT\n") +
                             "BEGIN_SHIPS\n" + c.ships + "END_SHIPS\n";
    SCOPED_TRACE(c.ships);
    try {
      scenario::load_world(text, "bad.scn");
      ADD_FAILURE() << "loaded a malformed scenario";
    } catch (const scenario::ScenarioError& e) {
      EXPECT_EQ(e.file(), "bad.scn");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}
