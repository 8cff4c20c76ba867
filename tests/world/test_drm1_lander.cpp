// The DRM1 landers: section 4 mass budgets, section 6 CARGO/CONFIG and fuel rules, their keys.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_lander.hpp"
#include "world/vessels/drm1_mass_budget.hpp"
#include "world/vessels/registry.hpp"

using namespace drm1;

namespace {

double part_mass(const Vessel& v, std::string_view name) {
  for (const auto& p : v.parts())
    if (p.name == name && p.present) return p.mass_kg;
  return 0.0;
}

std::unique_ptr<World> world_with(const std::string& ship_block) {
  const std::string text = "BEGIN_ENVIRONMENT\n  System Sol\n  Date MJD 54613.125\nEND_ENVIRONMENT\n"
                           "BEGIN_SHIPS\n" + ship_block + "END_SHIPS\n";
  return scenario::load_world(text, "test.scn");
}

}  // namespace

TEST(Drm1Budget, EntrySystemsAndLanderTotalsAreTheManuals) {
  EXPECT_DOUBLE_EQ(budget::kEntrySystemsKg, 16000 + 1000 + 700);
  // Lander 1: 4670 + 15500 + 8050 + cargo + propellant = 72890, whatever the cargo.
  for (double cargo : {0.0, 10000.0, 32700.0}) {
    const double fuel = budget::cargo_lander_fuel_kg(cargo, true, true);
    EXPECT_DOUBLE_EQ(4670 + 15500 + 8050 + cargo + fuel, 72890.0) << cargo;
  }
  EXPECT_DOUBLE_EQ(budget::cargo_lander_fuel_kg(0, true, true), 44670.0);
  EXPECT_DOUBLE_EQ(budget::cargo_lander_fuel_kg(32700, true, true), 11970.0);
  // With the rover or MAV gone the tank still holds at most 44670 kg.
  EXPECT_DOUBLE_EQ(budget::cargo_lander_fuel_kg(0, false, false), 44670.0);
  EXPECT_DOUBLE_EQ(budget::kConnectorKg, 300.0);
}

TEST(Drm1Lander, CargoLanderInAeroshellWeighsTheBudget) {
  World w(54613.125);
  Vessel* v = &w.add_vessel(create_vessel("DRM1_cargo", "c1"));
  v->populate(w);
  EXPECT_DOUBLE_EQ(part_mass(*v, "aeroshell"), 16000);
  EXPECT_DOUBLE_EQ(part_mass(*v, "backplate"), 1000);
  EXPECT_DOUBLE_EQ(part_mass(*v, "parachutes"), 700);
  EXPECT_DOUBLE_EQ(part_mass(*v, "lander"), 4670);
  // The rover and the MAV are vessels of their own, attached, and weigh in the lander's mass.
  EXPECT_DOUBLE_EQ(w.find_vessel("c1_rover")->mass_kg(), 15500);
  EXPECT_DOUBLE_EQ(w.find_vessel("c1_MAV")->mass_kg(), 8050);
  EXPECT_DOUBLE_EQ(v->tanks()[Drm1Lander::kLanderTank].mass_kg, 44670);
  // Lander + entry systems + the aeroshell's retro propellant.
  EXPECT_DOUBLE_EQ(v->mass_kg(), 72890 + 17700 + budget::kAeroshellPropellantKg);
  auto& l = static_cast<Drm1Lander&>(*v);
  l.set_aeroshell(AeroshellState::WithConnector);
  l.tanks()[Drm1Lander::kAeroshellTank].mass_kg = 0;
  EXPECT_DOUBLE_EQ(v->mass_kg(), budget::kCargoLanderAtEntryKg);  // the manual's 90890 kg
}

TEST(Drm1Lander, HabitatLanderWeighsTheBudget) {
  auto v = create_vessel("DRM1_habitat", "h1");
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(part_mass(*v, "habitat lander"), 60710);
  EXPECT_DOUBLE_EQ(v->tanks()[Drm1Lander::kLanderTank].capacity_kg, 11970);
  static_cast<Drm1Lander&>(*v).set_aeroshell(AeroshellState::Released);
  EXPECT_DOUBLE_EQ(v->mass_kg(), 60710 + 11970);
}

TEST(Drm1Lander, InertiaIsPositiveDefiniteAndShrinksAfterRelease) {
  auto v = create_vessel("DRM1_cargo", "c1");
  const MassProperties full = v->mass_properties();
  Eigen::SelfAdjointEigenSolver<Mat3> es(full.inertia_B);
  EXPECT_GT(es.eigenvalues().minCoeff(), 1e5);
  static_cast<Drm1Lander&>(*v).set_aeroshell(AeroshellState::Released);
  const MassProperties bare = v->mass_properties();
  EXPECT_LT(bare.inertia_B.trace(), full.inertia_B.trace());
}

TEST(Drm1Lander, SectionSixExampleLoadsVerbatim) {
  // The manual's section 6 block, byte for byte (two-space indents as printed).
  auto w = world_with(
      "cargo_lander1:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1892067 17.6125798\n"
      "  HEADING 46.31\n  AFCMODE 7\n  PRPLEVEL 0:0.949199\n  NAVFREQ 0 0\n  CARGO 1 0 1 0\nEND\n"
      "cargo_lander2:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1882067 17.6125798\n"
      "  HEADING 46.31\n  AFCMODE 7\n  PRPLEVEL 0:0.949199\n  NAVFREQ 0 0\n  CARGO 1 0 1 0\nEND\n"
      "cargo_lander3:DRM1_cargo\n  STATUS Landed Mars\n  POS -128.1872067 17.6125798\n"
      "  HEADING 46.31\n  AFCMODE 7\n  PRPLEVEL 0:0.949199\n  NAVFREQ 0 0\n  CARGO 1 1 1 0\nEND\n");
  // The three landers, each MAV aboard, the rovers: two parked beside, one aboard.
  ASSERT_EQ(w->vessels().size(), 9u);
  auto& c1 = static_cast<Drm1CargoLander&>(*w->find_vessel("cargo_lander1"));
  auto& c3 = static_cast<Drm1CargoLander&>(*w->find_vessel("cargo_lander3"));
  EXPECT_TRUE(c1.landed());
  EXPECT_EQ(c1.aeroshell(), AeroshellState::Released);
  EXPECT_FALSE(c1.rover_stowed());
  EXPECT_TRUE(c1.mav_stowed());
  EXPECT_TRUE(c3.rover_stowed());
  EXPECT_NEAR(c1.tanks()[0].mass_kg, 0.949199 * 44670, 1e-6);
  // Rover deployed: 15500 kg lighter than lander 3.
  EXPECT_NEAR(c3.mass_kg() - c1.mass_kg(), 15500, 1e-6);
  EXPECT_NEAR(c1.telemetry().geo.lon_rad * kRadToDeg, -128.1892067, 1e-9);
  EXPECT_NEAR(c1.telemetry().geo.lat_rad * kRadToDeg, 17.6125798, 1e-9);
  EXPECT_EQ(c1.status(), FlightStatus::Landed);
}

TEST(Drm1Lander, FuelFlagZeroMeansNoFuel) {
  auto w = world_with(
      "c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  PRPLEVEL 0:1\n  CONFIG 0 1 1 0\nEND\n");
  EXPECT_DOUBLE_EQ(w->find_vessel("c")->tanks()[0].mass_kg, 0.0);
  // s refills, whatever the flag says
  ASSERT_TRUE(w->press_key("c", {"s"}).accepted);
  EXPECT_DOUBLE_EQ(w->find_vessel("c")->tanks()[0].mass_kg, 44670.0);
}

TEST(Drm1Lander, HabitatConfigWheelsAndPassageway) {
  auto w = world_with(
      "h:DRM1_habitat\n  STATUS Landed Mars\n  POS 85.891 2.59\n  CARGO 0 1 0\nEND\n"
      "g:DRM1_habitat\n  STATUS Landed Mars\n  POS 85.892 2.59\n  CARGO 1 0 0\nEND\n");
  auto& h = static_cast<Drm1Habitat&>(*w->find_vessel("h"));
  auto& g = static_cast<Drm1Habitat&>(*w->find_vessel("g"));
  EXPECT_FALSE(h.wheels_stowed());
  EXPECT_TRUE(h.passage_stowed());
  EXPECT_TRUE(g.wheels_stowed());
  EXPECT_FALSE(g.passage_stowed());
}

TEST(Drm1Lander, BadCargoLinesAreRefusedWithTheLine) {
  try {
    world_with("c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  CARGO 1 1 1\nEND\n");
    FAIL() << "three values for a cargo lander must be refused";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(e.message().find("expected 4 integers"), std::string::npos) << e.message();
  }
  EXPECT_THROW(world_with("c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  CARGO 1 1 1 3\nEND\n"),
               scenario::ScenarioError);
}

TEST(Drm1Lander, TargetByBaseNameOrCoordinates) {
  auto w = world_with(
      "a:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  TARGET Isidis Highlands DRM1 base\nEND\n"
      "b:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.9 2.59\n  TARGET 85.5 -3.25\nEND\n"
      "c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.95 2.59\n  TARGET a\nEND\n");
  const auto& ta = *static_cast<Drm1Lander&>(*w->find_vessel("a")).target();
  EXPECT_TRUE(ta.resolved);
  EXPECT_NEAR(ta.lon_rad * kRadToDeg, 85.891, 1e-12);
  EXPECT_NEAR(ta.lat_rad * kRadToDeg, 2.590, 1e-12);
  EXPECT_NEAR(static_cast<Drm1Lander&>(*w->find_vessel("b")).target()->lat_rad * kRadToDeg, -3.25, 1e-12);
  EXPECT_EQ(static_cast<Drm1Lander&>(*w->find_vessel("c")).target()->name, "a");
  EXPECT_THROW(world_with("a:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\n  TARGET Atlantis\nEND\n"),
               scenario::ScenarioError);
}

TEST(Drm1Lander, EngineDoorsGateTheRetroRockets) {
  auto w = scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n"
      "c:DRM1_cargo\n  STATUS Orbiting Mars\n  ELEMENTS 3590000 0.001 18.5 0 0 0 54613.125\n  CARGO 1 1 1 1\nEND\n"
      "END_SHIPS\n",
      "t.scn");
  Vessel& c = *w->find_vessel("c");
  const double prop0 = c.tanks()[Drm1Lander::kAeroshellTank].mass_kg;
  ASSERT_TRUE(w->press_key("c", {"num+"}).accepted);
  w->advance(10.0);
  EXPECT_DOUBLE_EQ(c.tanks()[Drm1Lander::kAeroshellTank].mass_kg, prop0) << "doors closed: no burn";
  ASSERT_TRUE(w->press_key("c", {"n"}).accepted);
  w->advance(10.0);
  // 10% of four 15 kN retros at 320 s for 10 s.
  const double expected = 0.1 * 4 * 15000.0 / (320 * kG0) * 10.0;
  EXPECT_NEAR(prop0 - c.tanks()[Drm1Lander::kAeroshellTank].mass_kg, expected, 1e-6);
}

TEST(Drm1Lander, UnknownKeysAreRefusedWithAReason) {
  auto w = world_with("c:DRM1_cargo\n  STATUS Landed Mars\n  POS 85.891 2.59\nEND\n");
  const KeyResult r = w->press_key("c", {"z"});
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("does nothing"), std::string::npos);
  EXPECT_FALSE(w->press_key("c", {"bogus"}).accepted);
  EXPECT_FALSE(w->press_key("nobody", {"s"}).accepted);
}
