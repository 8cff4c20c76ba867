// Entities and joints: stable ids, the cargo lander's MAV and rover as attached vessels, attach
// and detach conserving mass and momentum, docking inside and outside the capture limits,
// ATTACHED / DOCKINFO round trips.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "world/mars/constants.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_mass_budget.hpp"
#include "world/vessels/registry.hpp"

using namespace drm1;

namespace {

std::unique_ptr<World> world_of(const std::string& ships) {
  return scenario::load_world(
      "BEGIN_ENVIRONMENT\n  Date MJD 54613.125\nEND_ENVIRONMENT\nBEGIN_SHIPS\n" + ships +
          "END_SHIPS\n",
      "relations.scn");
}

const std::string kOrbitingCargo =
    "c:DRM1_cargo\n  STATUS Orbiting Mars\n  ELEMENTS 3600000 0.001 18 0 0 0 54613.125\n  PRPLEVEL "
    "0:1 1:1\n"
    "  CARGO 1 1 1 1\nEND\n";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Vec3 momentum(const World& w) {
  Vec3 p = Vec3::Zero();
  for (const auto& v : w.vessels())
    if (!w.attachment_of(*v) && w.docks_of(*v).empty()) p += v->mass_kg() * v->state().v_N;
  // Joined vessels move with their root, whose mass includes them.
  for (const auto& v : w.vessels())
    if (&w.root_of(*v) == v.get() && !w.docks_of(*v).empty()) p += v->mass_kg() * v->state().v_N;
  return p;
}

double free_mass(const World& w) {
  double m = 0.0;
  for (const auto& v : w.vessels())
    if (&w.root_of(*v) == v.get()) m += v->mass_kg();
  return m;
}

/// Two 1 t boxes with one docking port each on their +x face.
class PortBox final : public Vessel {
 public:
  using Vessel::Vessel;
  std::string_view class_name() const override { return "port_box"; }
  void set_class_caps() override {
    parts().push_back({"box", 1000.0, Vec3::Zero(), Vec3(0.5, 0.5, 0.5)});
    docking_ports().push_back({Vec3(1.0, 0, 0), Vec3::UnitX(), Vec3::UnitZ()});
  }
};

struct DockPair {
  std::unique_ptr<World> world = std::make_unique<World>(54613.125);
  Vessel* a = nullptr;
  Vessel* b = nullptr;
};

/// b faces a, its port `gap_m` in front of a's, closing at `closing_mps`, `offset_m` off axis.
DockPair dock_pair(double gap_m, double closing_mps, double offset_m) {
  DockPair p;
  for (const char* n : {"a", "b"}) {
    auto v = std::make_unique<PortBox>(n);
    v->set_class_caps();
    (n[0] == 'a' ? p.a : p.b) = &p.world->add_vessel(std::move(v));
  }
  const double r = mars::kReferenceRadiusM + 400e3;
  const double v_circ = std::sqrt(mars::kGM / r);
  RigidState sa;
  sa.r_N = Vec3(0, 0, r);
  sa.v_N = Vec3(0, v_circ, 0);
  p.a->set_state(sa);
  RigidState sb = sa;
  sb.r_N += Vec3(2.0 + gap_m, offset_m, 0);
  sb.v_N += Vec3(-closing_mps, 0, 0);
  sb.q_NB = Quat(Eigen::AngleAxisd(kPi, Vec3::UnitZ()));
  p.b->set_state(sb);
  p.world->update_telemetry();
  return p;
}

}  // namespace

TEST(Relations, EveryVesselHasAStableIdAndNewOnesAreAnnounced) {
  auto w = world_of(kOrbitingCargo);
  std::set<int> ids;
  for (const auto& v : w->vessels()) ids.insert(v->id());
  EXPECT_EQ(ids.size(), w->vessels().size());
  EXPECT_FALSE(ids.contains(0));
  const int lander_id = w->find_vessel("c")->id();
  auto crate = create_vessel("DRM1_crate", "box1");
  Vessel& added = w->add_vessel(std::move(crate), true);
  EXPECT_GT(added.id(), lander_id);
  EXPECT_EQ(w->find_vessel(added.id()), &added);
  EXPECT_EQ(w->events().back().event, "created");
  EXPECT_TRUE(w->delete_vessel("box1"));
  EXPECT_EQ(w->events().back().event, "deleted");
  EXPECT_EQ(w->find_vessel("box1"), nullptr);
  EXPECT_EQ(w->find_vessel("c")->id(), lander_id);
}

TEST(Relations, AStowedMavAndRoverAreAttachedVesselsAndTheLanderWeighsWhatItDid) {
  auto w = world_of(kOrbitingCargo);
  const Vessel& lander = *w->find_vessel("c");
  const Vessel* mav = w->find_vessel("c_MAV");
  const Vessel* rover = w->find_vessel("c_rover");
  ASSERT_NE(mav, nullptr);
  ASSERT_NE(rover, nullptr);
  EXPECT_EQ(mav->class_name(), "DRM1_MAV");
  EXPECT_EQ(rover->class_name(), "DRM1_rover");
  EXPECT_DOUBLE_EQ(mav->mass_kg(), budget::kMavKg);
  EXPECT_DOUBLE_EQ(rover->mass_kg(), budget::kPressurisedRoverKg);
  ASSERT_TRUE(w->attachment_of(*mav));
  EXPECT_EQ(w->attachment_of(*mav)->parent, &lander);
  // Section 4: lander 72890 kg (dry, rover, MAV and full propellant) plus entry systems, the
  // connector excluded (flag 1), plus the aeroshell's retro propellant.
  EXPECT_NEAR(
      lander.mass_kg(),
      budget::kCargoLanderTotalKg + budget::kEntrySystemsKg + budget::kAeroshellPropellantKg, 1e-6);
  EXPECT_NEAR(lander.mass_kg() - lander.own_mass_properties().mass_kg,
              budget::kMavKg + budget::kPressurisedRoverKg, 1e-6);
  // Children move with their parent.
  w->advance(100.0);
  EXPECT_LT((mav->state().r_N - lander.state().r_N).norm(), 3.0);
  EXPECT_LT((mav->state().v_N - lander.state().v_N).norm(), 0.01);
}

TEST(Relations, TheManualsConfigurationsMeanRealVessels) {
  auto w = scenario::load_world(
      read_file(std::string(DRM1_SOURCE_DIR) + "/scenarios/lander-configurations.scn"),
      "lander-configurations.scn");
  // CARGO 1 0 1 0: the rover is deployed, parked beside; the MAV stowed. 1 1 1 0: both aboard.
  for (const char* n : {"cargo_lander1", "cargo_lander2"}) {
    const Vessel* rover = w->find_vessel(std::string(n) + "_rover");
    ASSERT_NE(rover, nullptr) << n;
    EXPECT_FALSE(w->attachment_of(*rover)) << n;
    EXPECT_EQ(rover->status(), FlightStatus::Landed);
    ASSERT_TRUE(w->attachment_of(*w->find_vessel(std::string(n) + "_MAV")));
  }
  EXPECT_TRUE(w->attachment_of(*w->find_vessel("cargo_lander3_rover")));
  EXPECT_EQ(w->find_vessel("cargo_lander3_MAV")->status(), FlightStatus::Landed);
}

TEST(Relations, DetachAndAttachConserveMassAndMomentum) {
  auto w = world_of(kOrbitingCargo);
  Vessel& mav = *w->find_vessel("c_MAV");
  const double m0 = free_mass(*w);
  const Vec3 p0 = momentum(*w);
  ASSERT_TRUE(w->detach(mav, Vec3(0.5, -0.3, 0.2)).ok);
  EXPECT_EQ(w->events().back().event, "detached");
  EXPECT_EQ(w->events().back().other, "c");
  EXPECT_NEAR(free_mass(*w) / m0, 1.0, 1e-12);
  EXPECT_LT((momentum(*w) - p0).norm() / p0.norm(), 1e-9);
  EXPECT_GT((mav.state().v_N - w->find_vessel("c")->state().v_N).norm(), 0.5);
  EXPECT_FALSE(w->detach(mav).ok);
  ASSERT_TRUE(w->attach(mav, 0, *w->find_vessel("c"), 1).ok);
  EXPECT_NEAR(free_mass(*w) / m0, 1.0, 1e-12);
  EXPECT_LT((momentum(*w) - p0).norm() / p0.norm(), 1e-9);
  // The rover's point takes only a rover; a taken point takes nothing more.
  Vessel& rover = *w->find_vessel("c_rover");
  ASSERT_TRUE(w->detach(rover).ok);
  EXPECT_FALSE(w->attach(rover, 0, *w->find_vessel("c"), 1).ok);
  EXPECT_TRUE(w->attach(rover, 0, *w->find_vessel("c"), 0).ok);
}

TEST(Relations, PortsClosingSlowlyOnAxisDock) {
  DockPair p = dock_pair(0.5, 0.1, 0.0);
  for (int i = 0; i < 1000 && p.world->docks_of(*p.a).empty(); ++i) p.world->step();
  ASSERT_EQ(p.world->docks_of(*p.a).size(), 1u);
  EXPECT_EQ(p.world->docks_of(*p.a)[0].other, p.b);
  EXPECT_EQ(p.world->docks_of(*p.b)[0].other, p.a);
  EXPECT_EQ(p.world->events().back().event, "docked");
  EXPECT_NEAR(p.a->mass_kg(), 2000.0, 1e-9);
  // Joined: they move as one.
  p.world->advance(30.0);
  EXPECT_NEAR((p.b->state().r_N - p.a->state().r_N).norm(), 2.0, 1e-6);
  // Undocking (Orbiter's ctrl+D) pushes them apart.
  const KeyResult undock = p.world->press_key("b", {"d", false, true});
  EXPECT_TRUE(undock.accepted) << undock.message;
  EXPECT_FALSE(p.world->press_key("b", {"d", false, true}).accepted);
  EXPECT_EQ(p.world->events().back().event, "undocked");
  p.world->advance(20.0);
  EXPECT_GT((p.b->state().r_N - p.a->state().r_N).norm(), 3.5);
  EXPECT_TRUE(p.world->docks_of(*p.a).empty());
}

TEST(Relations, PortsTooFastOrOffAxisDoNotDock) {
  for (auto [closing, offset] : {std::pair{0.5, 0.0}, std::pair{0.1, 1.0}}) {
    DockPair p = dock_pair(0.5, closing, offset);
    for (int i = 0; i < 2000; ++i) p.world->step();
    EXPECT_TRUE(p.world->docks_of(*p.a).empty()) << closing << " m/s, " << offset << " m off axis";
  }
}

TEST(Relations, AttachedAndDockinfoLinesRoundTrip) {
  DockPair p = dock_pair(0.0, 0.0, 0.0);
  ASSERT_TRUE(p.world->dock(*p.a, 0, *p.b, 0).ok);
  const scenario::ScenarioDoc doc = scenario::capture_world(*p.world);
  for (const auto& ship : doc.ships) {
    const scenario::Line* d = scenario::find_line(ship, "DOCKINFO");
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->value, ship.name == "a" ? "0:0,b" : "0:0,a");
  }
  auto w = world_of(kOrbitingCargo);
  const scenario::ScenarioDoc saved = scenario::capture_world(*w);
  const std::string text = scenario::write_scenario(saved);
  EXPECT_NE(text.find("ATTACHED 0:1,c"), std::string::npos) << text;
  EXPECT_NE(text.find("ATTACHED 0:0,c"), std::string::npos) << text;
  auto again = scenario::load_world(text, "again.scn");
  ASSERT_EQ(again->vessels().size(), w->vessels().size());
  for (const auto& v : w->vessels()) {
    const Vessel* u = again->find_vessel(v->name());
    ASSERT_NE(u, nullptr) << v->name();
    EXPECT_EQ(u->class_name(), v->class_name());
    EXPECT_LT((u->state().r_N - v->state().r_N).norm(), 1e-6) << v->name();
    EXPECT_LT((u->state().v_N - v->state().v_N).norm(), 1e-9) << v->name();
    EXPECT_NEAR(u->mass_kg(), v->mass_kg(), 1e-9);
    const auto a = w->attachment_of(*v), b = again->attachment_of(*u);
    ASSERT_EQ(a.has_value(), b.has_value()) << v->name();
    if (a) {
      EXPECT_EQ(a->parent->name(), b->parent->name());
      EXPECT_EQ(a->parent_point, b->parent_point);
    }
  }
}

TEST(Relations, BadJointLinesAreRefusedWithTheirLine) {
  const std::string base =
      "m:DRM1_MAV\n  STATUS Orbiting Mars\n  ELEMENTS 3600000 0.001 18 0 0 0 54613.125\n";
  EXPECT_THROW(world_of(base + "  ATTACHED 0:1,nobody\nEND\n"), scenario::ScenarioError);
  EXPECT_THROW(world_of(base + "  ATTACHED zero\nEND\n"), scenario::ScenarioError);
  EXPECT_THROW(world_of(kOrbitingCargo + base + "  ATTACHED 0:0,c\nEND\n"),
               scenario::ScenarioError);
}

TEST(Relations, ShippedBaseScenariosSaveAndLoadToTheSameWorld) {
  for (const char* file : {"lander-configurations.scn", "olympus-base.scn"}) {
    auto w =
        scenario::load_world(read_file(std::string(DRM1_SOURCE_DIR) + "/scenarios/" + file), file);
    const std::string text = scenario::write_scenario(scenario::capture_world(*w));
    auto again = scenario::load_world(text, "again.scn");
    ASSERT_EQ(again->vessels().size(), w->vessels().size()) << file;
    for (const auto& v : w->vessels()) {
      const Vessel* u = again->find_vessel(v->name());
      ASSERT_NE(u, nullptr) << file << ": " << v->name();
      EXPECT_EQ(u->class_name(), v->class_name());
      EXPECT_EQ(u->status(), v->status()) << v->name();
      EXPECT_LT((u->state().r_N - v->state().r_N).norm(), 1e-3) << file << ": " << v->name();
      EXPECT_LT(u->state().q_NB.angularDistance(v->state().q_NB), 1e-6) << v->name();
      EXPECT_NEAR(u->mass_kg(), v->mass_kg(), 1e-6) << v->name();
      const auto a = w->attachment_of(*v), b = again->attachment_of(*u);
      ASSERT_EQ(a.has_value(), b.has_value()) << v->name();
      if (a) {
        EXPECT_EQ(a->parent->name(), b->parent->name());
        EXPECT_EQ(a->parent_point, b->parent_point);
        EXPECT_EQ(a->child_point, b->child_point);
      }
      EXPECT_EQ(w->site_of(*v).has_value(), again->site_of(*u).has_value()) << v->name();
    }
    // A second save writes what the first did for everything on the ground (orbits convert
    // through Orbiter's ecliptic axes and may differ in the 17th digit).
    const std::string twice = scenario::write_scenario(scenario::capture_world(*again));
    const auto landed_part = [](const std::string& t) { return t.substr(0, t.find("habitat1:")); };
    EXPECT_EQ(landed_part(twice), landed_part(text)) << file;
  }
}

// The mass sum is kept between the changes of what it is made of; each such change must show
// at once, and the kept sum must be the sum worked out afresh.
namespace {

MassProperties fresh_mass(const Vessel& v) {
  MassSum sum = sum_parts(v.parts());
  sum.add_tanks(v.tanks());
  for (const Vessel::Child& c : v.children()) sum.add_body(fresh_mass(*c.vessel), v.pose_of(c));
  return sum.about_centre();
}

void expect_fresh(const Vessel& v, const char* after) {
  const MassProperties kept = v.mass_properties();
  const MassProperties fresh = fresh_mass(v);
  EXPECT_NEAR(kept.mass_kg, fresh.mass_kg, 1e-9 * fresh.mass_kg) << after;
  EXPECT_LT((kept.com_B - fresh.com_B).norm(), 1e-9) << after;
  EXPECT_LT((kept.inertia_B - fresh.inertia_B).norm(), 1e-9 * fresh.inertia_B.norm()) << after;
}

}  // namespace

TEST(Relations, TheMassFollowsEveryChangeOfPartsTanksAndHeldVessels) {
  auto w = world_of(kOrbitingCargo);
  Vessel& lander = *w->find_vessel("c");
  Vessel& mav = *w->find_vessel("c_MAV");
  expect_fresh(lander, "loading");
  const double m0 = lander.mass_kg();

  lander.set_propellant_level(0, 0.5);
  expect_fresh(lander, "a tank half emptied");
  EXPECT_LT(lander.mass_kg(), m0);

  const double m1 = lander.mass_kg();
  MassPart& first = lander.parts().front();
  const double part_kg = first.mass_kg;
  first.present = false;
  expect_fresh(lander, "a part jettisoned");
  EXPECT_NEAR(lander.mass_kg(), m1 - part_kg, 1e-6);

  const double m2 = lander.mass_kg();
  mav.parts().front().mass_kg += 250.0;
  expect_fresh(lander, "a held vessel heavier");
  EXPECT_NEAR(lander.mass_kg(), m2 + 250.0, 1e-6);

  const Mat3 inertia_before = lander.mass_properties().inertia_B;
  for (AttachmentPoint& a : lander.attachment_points())
    if (!a.to_parent) a.position_B += Vec3(0.0, 0.0, 2.0);
  expect_fresh(lander, "the child points moved");
  EXPECT_GT((lander.mass_properties().inertia_B - inertia_before).norm(), 1.0);

  const double m3 = lander.mass_kg();
  const double mav_kg = mav.mass_kg();
  ASSERT_TRUE(w->detach(mav).ok);
  expect_fresh(lander, "the MAV detached");
  EXPECT_NEAR(lander.mass_kg(), m3 - mav_kg, 1e-6);
}

TEST(Relations, AMassSumIsTheParallelAxisTheorem) {
  // Two 100 kg parts 2 m either side of x = 1, each with 0.5 m radii of gyration, and a 50 kg
  // tank at the origin: the centre of mass and the inertia about it, by hand.
  std::vector<MassPart> parts = {{"a", 100.0, Vec3(3.0, 0, 0), Vec3(0.5, 0.5, 0.5)},
                                 {"b", 100.0, Vec3(-1.0, 0, 0), Vec3(0.5, 0.5, 0.5)}};
  std::vector<PropellantTank> tanks = {{"t", 80.0, 50.0, Vec3::Zero()}};
  MassSum sum = sum_parts(parts);
  sum.add_tanks(tanks);
  const MassProperties mp = sum.about_centre();
  EXPECT_DOUBLE_EQ(mp.mass_kg, 250.0);
  const double xc = (100.0 * 3.0 - 100.0 * 1.0) / 250.0;
  EXPECT_NEAR(mp.com_B.x(), xc, 1e-12);
  const double own = 2 * 100.0 * 0.25;
  const double about_y =
      own + 100.0 * (3.0 - xc) * (3.0 - xc) + 100.0 * (1.0 + xc) * (1.0 + xc) + 50.0 * xc * xc;
  EXPECT_NEAR(mp.inertia_B(0, 0), own, 1e-9);
  EXPECT_NEAR(mp.inertia_B(1, 1), about_y, 1e-9);
  EXPECT_NEAR(mp.inertia_B(2, 2), about_y, 1e-9);
  // A part's own mass table (the flight computer's) replaces what the parts say.
  EXPECT_DOUBLE_EQ(sum_parts(parts, {10.0, 20.0}).mass_kg, 30.0);
}
