// A save holds the whole mission: the tutorial landing saved and loaded at one tick in each phase
// of its flight (the count-down to the burn, the coast, the entry, the parachutes, the powered
// descent) flies on as the world that never stopped, to the same touchdown and, bit for bit, to
// the same final save; a dispersed lander saved in its entry does the same; and a save of every
// shipped scenario reads back to the same save.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tests/world/shipped_scenario.hpp"
#include "world/gnc/edl_autopilot.hpp"
#include "world/gnc/wind_profile.hpp"
#include "world/mars/climate_wind.hpp"
#include "world/mars/frames.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/vessels/drm1_lander.hpp"
#include "world/world.hpp"

namespace drm1 {
namespace {

using Phase = EdlAutopilot::Phase;
constexpr const char* kTutorial = "deorbit-autopilot.scn";
constexpr const char* kLander = "cargo_lander1";
// The powered descent is saved above the height at which the lander joins a surface site (300 m):
// what a save holds of a Bullet world in mid-contact is README's "Vessels and scenario files".
constexpr double kSiteHeightM = 300.0;

std::string save_text(const World& w, const scenario::ScenarioDoc& original) {
  return scenario::write_scenario(scenario::capture_world(w, &original));
}

Drm1Lander& lander_of(World& w) {
  return dynamic_cast<Drm1Lander&>(*w.find_vessel(kLander));
}

struct Flight {
  std::unique_ptr<World> world;
  scenario::ScenarioDoc doc;
};

Flight tutorial(const WorldOptions& options = {}) {
  Flight f;
  f.doc = scenario::parse_scenario(fixtures::shipped_scenario_text(kTutorial), kTutorial);
  f.world = scenario::build_world(f.doc, kTutorial, options);
  for (const char* k : {"q", "u"}) EXPECT_TRUE(f.world->press_key(kLander, {k}).accepted) << k;
  return f;
}

bool down(const Vessel& v) {
  return v.landed() || v.crashed();
}

// The runner's way: one-second slices from the start; a save is taken between two of them.
void fly_to_touchdown(World& w) {
  const Vessel& v = *w.find_vessel(kLander);
  while (!down(v) && w.mission_time_s() < 20000.0) w.advance(1.0);
}

struct Touchdown {
  bool landed = false;
  double lon_rad = 0.0, lat_rad = 0.0;
  double miss_m = 0.0;
};

Touchdown touchdown_of(World& w) {
  Drm1Lander& l = lander_of(w);
  Touchdown t;
  t.landed = l.landed() && !l.crashed();
  t.lon_rad = l.telemetry().geo.lon_rad;
  t.lat_rad = l.telemetry().geo.lat_rad;
  t.miss_m = l.touchdown_record() ? l.touchdown_record()->miss_m : 1e9;
  return t;
}

double apart_m(const Touchdown& a, const Touchdown& b) {
  return mars::surface_distance_m(a.lon_rad, a.lat_rad, b.lon_rad, b.lat_rad);
}

/// A save at one tick, named by the phase it was taken in.
struct SavePoint {
  std::string phase;
  std::string text;
  double t_s = 0.0;
  Phase autopilot_phase = Phase::Off;
  char hud_page = 0;
};

// Loads a save and flies it to touchdown; the final save of that world.
std::string fly_loaded(const SavePoint& p, const scenario::ScenarioDoc& original,
                       Touchdown& touchdown) {
  auto loaded = scenario::load_world(p.text, "saved-" + p.phase + ".scn");
  EXPECT_EQ(loaded->mission_time_s(), p.t_s) << p.phase;
  // The flight software comes back as it was: engaged, in its phase, on its HUD page.
  const Drm1Lander& l = lander_of(*loaded);
  EXPECT_TRUE(l.autopilot().engaged()) << p.phase;
  EXPECT_EQ(l.autopilot().phase(), p.autopilot_phase) << p.phase;
  EXPECT_EQ(l.hud_page(), p.hud_page) << p.phase;
  // Loading and saving again at once gives the same save: nothing was dropped or rounded.
  EXPECT_EQ(save_text(*loaded, original), p.text) << p.phase;
  fly_to_touchdown(*loaded);
  touchdown = touchdown_of(*loaded);
  return save_text(*loaded, original);
}

TEST(WholeStateSave, TheTutorialSavedInEachPhaseLandsAsIfNeverStopped) {
  Flight f = tutorial();
  World& w = *f.world;
  Drm1Lander& l = lander_of(w);
  // The first slice of each phase (a little into it, so that its filters and plans are running).
  const std::map<Phase, std::pair<std::string, double>> wanted = {
      {Phase::AwaitBurn, {"waiting for the burn", 300.0}},
      {Phase::Coast, {"coast after the burn", 60.0}},
      {Phase::GuidedEntry, {"guided entry", 20.0}},
      {Phase::Parachutes, {"under the parachutes", 10.0}},
      {Phase::PoweredDescent, {"powered descent", 2.0}},
  };
  std::map<Phase, double> entered;
  std::vector<SavePoint> saves;
  while (!down(l) && w.mission_time_s() < 20000.0) {
    w.advance(1.0);
    const Phase p = l.autopilot().phase();
    if (!entered.contains(p)) entered[p] = w.mission_time_s();
    const auto it = wanted.find(p);
    if (it == wanted.end() || w.mission_time_s() < entered[p] + it->second.second) continue;
    if (std::any_of(saves.begin(), saves.end(),
                    [&](const SavePoint& s) { return s.phase == it->second.first; }))
      continue;
    if (p == Phase::PoweredDescent) {
      ASSERT_GT(l.telemetry().agl_m, kSiteHeightM);
    }
    saves.push_back({it->second.first, save_text(w, f.doc), w.mission_time_s(), p, l.hud_page()});
  }
  ASSERT_EQ(saves.size(), wanted.size()) << "the tutorial did not fly every phase";
  const Touchdown never_stopped = touchdown_of(w);
  ASSERT_TRUE(never_stopped.landed);
  const std::string final_save = save_text(w, f.doc);

  for (const SavePoint& p : saves) {
    SCOPED_TRACE(p.phase);
    Touchdown t;
    const std::string final_loaded = fly_loaded(p, f.doc, t);
    EXPECT_TRUE(t.landed);
    EXPECT_LT(apart_m(t, never_stopped), 1e-3);
    EXPECT_LT(t.miss_m, 100.0) << "on target";
    RecordProperty(p.phase + " apart_m", std::to_string(apart_m(t, never_stopped)));
    RecordProperty(p.phase + " miss_m", std::to_string(t.miss_m));
    EXPECT_EQ(final_loaded, final_save) << "the whole state at the end, bit for bit";
  }
}

// Saved in its last hundred metres, a member of the surface site it is coming down in (SITE: the
// site is made again at its anchor, not where the loaded lander is), it lands as if never
// stopped; saved in its last dozen, its body in the site's Bullet world (made again from its
// exact state, README "What a save holds"), within a millimetre of the same point.
TEST(WholeStateSave, TheTutorialSavedInItsSurfaceSiteLandsAsIfNeverStopped) {
  Flight f = tutorial();
  World& w = *f.world;
  Drm1Lander& l = lander_of(w);
  std::optional<SavePoint> above_body, with_body;
  while (!down(l) && w.mission_time_s() < 20000.0) {
    w.advance(1.0);
    if (l.autopilot().phase() != Phase::PoweredDescent) continue;
    const double agl = l.telemetry().agl_m;
    if (!above_body && agl < 100.0)
      above_body = SavePoint{"in the surface site", save_text(w, f.doc), w.mission_time_s(),
                             l.autopilot().phase(), l.hud_page()};
    if (!with_body && agl < 12.0)
      with_body = SavePoint{"with its Bullet body", save_text(w, f.doc), w.mission_time_s(),
                            l.autopilot().phase(), l.hud_page()};
  }
  ASSERT_TRUE(above_body && with_body);
  const Touchdown never_stopped = touchdown_of(w);
  ASSERT_TRUE(never_stopped.landed);
  EXPECT_NE(above_body->text.find("SITE "), std::string::npos);
  Touchdown t;
  const std::string final_loaded = fly_loaded(*above_body, f.doc, t);
  EXPECT_TRUE(t.landed);
  EXPECT_LT(apart_m(t, never_stopped), 1e-3);
  EXPECT_EQ(final_loaded, save_text(w, f.doc)) << "the whole state at the end, bit for bit";
  fly_loaded(*with_body, f.doc, t);
  EXPECT_TRUE(t.landed);
  EXPECT_LT(apart_m(t, never_stopped), 1e-3);
  RecordProperty("with its Bullet body apart_m", std::to_string(apart_m(t, never_stopped)));
}

TEST(WholeStateSave, ADispersedLanderSavedInItsEntryFliesOnIdentically) {
  WorldOptions o;
  o.seed = 4242;
  o.atmosphere.density_scale = 1.12;
  o.atmosphere.seed = 4242;
  o.atmosphere.noise_sigma = 0.03;
  Flight f = tutorial(o);
  World& w = *f.world;
  w.set_wind(std::make_unique<mars::ScaledWind>(
      std::make_unique<mars::ClimateWind>(w.frames().epoch_mjd(), 77), 0.7));
  Drm1Lander& l = lander_of(w);
  VehicleDispersion d;
  d.lift_scale = 0.93;
  d.drag_scale = 1.06;
  d.chute_drag_scale = 0.95;
  d.mass_scale = 1.015;
  d.thrust_scale = 0.98;
  d.isp_scale = 1.005;
  l.dispersible()->apply_dispersion(d);

  std::optional<SavePoint> save;
  double entry_began = -1.0;
  bool sounded = false;
  while (!down(l) && w.mission_time_s() < 20000.0) {
    w.advance(1.0);
    if (!sounded && l.autopilot().phase() == Phase::DeorbitBurn) {
      // The ground's sounding at the target, as the Monte Carlo gives it: a held profile.
      sounded = true;
      const auto g = l.ground_target(w);
      ASSERT_TRUE(g);
      const auto p =
          sounded_profile(w.wind(), g->lon_rad, g->lat_rad, g->elevation_m, w.mission_time_s());
      ASSERT_TRUE(p);
      ASSERT_TRUE(l.set_wind_profile(&*p).accepted);
    }
    if (l.autopilot().phase() == Phase::GuidedEntry && entry_began < 0.0)
      entry_began = w.mission_time_s();
    if (!save && entry_began >= 0.0 && w.mission_time_s() >= entry_began + 40.0)
      save = SavePoint{"dispersed entry", save_text(w, f.doc), w.mission_time_s(),
                       l.autopilot().phase(), l.hud_page()};
  }
  ASSERT_TRUE(save);
  const Touchdown never_stopped = touchdown_of(w);
  ASSERT_TRUE(never_stopped.landed);
  for (const char* line : {"DISPERSION ", "Atmosphere ", "Wind scaled 0.7 climate 77",
                           "WIND_PROFILE ", "ENTRY_GUIDANCE "})
    EXPECT_NE(save->text.find(line), std::string::npos) << line;
  Touchdown t;
  const std::string final_loaded = fly_loaded(*save, f.doc, t);
  EXPECT_LT(apart_m(t, never_stopped), 1e-3);
  EXPECT_EQ(final_loaded, save_text(w, f.doc));
}

// A save without what a load works out again for a vessel on the ground, and those figures:
// ALT (from its body, stood on its contacts again at the time of the load, to the last bits), and
// for a vessel held by a landed one (its rover, its MAV, its cargo) POS and HEADING too, from its
// holder's body through the planet's rotation (a MAV standing nose up has its heading from two
// nearly-zero components).
struct GroundFigures {
  double lon_deg = 0, lat_deg = 0, alt_m = 0;
};
std::string without_ground_figures(const std::string& text,
                                   std::map<std::string, GroundFigures>& figures) {
  scenario::ScenarioDoc doc = scenario::parse_scenario(text, "save");
  for (auto& ship : doc.ships) {
    const bool held = scenario::find_line(ship, "ATTACHED") != nullptr;
    GroundFigures& f = figures[ship.name];
    std::erase_if(ship.lines, [&](const scenario::Line& l) {
      if (scenario::key_equals(l.key, "ALT")) {
        EXPECT_EQ(std::sscanf(l.value.c_str(), "%lf", &f.alt_m), 1);
        return true;
      }
      if (held && scenario::key_equals(l.key, "POS")) {
        EXPECT_EQ(std::sscanf(l.value.c_str(), "%lf %lf", &f.lon_deg, &f.lat_deg), 2);
      }
      return held && (scenario::key_equals(l.key, "POS") || scenario::key_equals(l.key, "HEADING"));
    });
  }
  return scenario::write_scenario(doc);
}

void expect_same_save(const std::string& got, const std::string& want) {
  std::map<std::string, GroundFigures> a, b;
  EXPECT_EQ(without_ground_figures(got, b), without_ground_figures(want, a));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [ship, f] : a) {
    EXPECT_NEAR(f.lon_deg, b[ship].lon_deg, 1e-9) << ship;  // degrees: 0.1 mm
    EXPECT_NEAR(f.lat_deg, b[ship].lat_deg, 1e-9) << ship;
    EXPECT_NEAR(f.alt_m, b[ship].alt_m, 1e-6) << ship;
  }
}

TEST(WholeStateSave, EveryShippedScenarioSavesAndReadsBackToTheSameSave) {
  const std::filesystem::path dir = std::filesystem::path(DRM1_SOURCE_DIR) / "scenarios";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".scn") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++files;
    const auto doc = scenario::parse_scenario(fixtures::shipped_scenario_text(name), name);
    auto world = scenario::build_world(doc, name);
    world->advance(3.0);  // clocks, settling bodies and flight software under way
    const std::string first = save_text(*world, doc);
    auto again = scenario::load_world(first, "saved-" + name);
    expect_same_save(save_text(*again, doc), first);
    // And both go on alike: balloons in the air, walkers' suits, crews' stores, clocks.
    world->advance(30.0);
    again->advance(30.0);
    expect_same_save(save_text(*again, doc), save_text(*world, doc));
  }
  EXPECT_GE(files, 10);
}

// Saved in mid-flight and mid-countdown, the other classes fly on as the world that never stopped:
// the hydrogen balloon launched, the solar one warming on the ground (its heat balance), and the
// sounding rocket fired from the tele-rover (its samples of the air, its place and times).
TEST(WholeStateSave, BalloonsAndASoundingRocketSavedInFlightFlyOnAlike) {
  struct Case {
    const char* scenario;
    std::vector<std::pair<std::string, std::string>> keys;  // vessel, key
    double before_s, after_s;
  };
  const std::vector<Case> cases = {
      {"balloons.scn", {{"gas_balloon", "2"}}, 120.0, 300.0},
      {"telerover-base.scn", {{"telerover1", "3"}}, 30.0, 200.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scenario);
    const auto doc =
        scenario::parse_scenario(fixtures::shipped_scenario_text(c.scenario), c.scenario);
    auto world = scenario::build_world(doc, c.scenario);
    for (const auto& [vessel, k] : c.keys)
      ASSERT_TRUE(world->press_key(vessel, {k}).accepted) << vessel << " " << k;
    world->advance(c.before_s);
    auto again = scenario::load_world(save_text(*world, doc), "saved.scn");
    world->advance(c.after_s);
    again->advance(c.after_s);
    for (const auto& v : world->vessels()) {
      const Vessel* w = again->find_vessel(v->name());
      ASSERT_NE(w, nullptr) << v->name();
      if (v->landed()) continue;  // (stood in a site: ground figures, above)
      EXPECT_EQ(v->state().r_N, w->state().r_N) << v->name();
      EXPECT_EQ(v->state().v_N, w->state().v_N) << v->name();
    }
    expect_same_save(save_text(*again, doc), save_text(*world, doc));
  }
}

// The HUD's selections come back: the crew page shown and the member selected on the habitat, the
// cargo page and the catalogue item chosen on both.
TEST(WholeStateSave, HudPagesAndSelectionsComeBack) {
  const char* file = "base-cargo.scn";
  const auto doc = scenario::parse_scenario(fixtures::shipped_scenario_text(file), file);
  auto w = scenario::build_world(doc, file);
  for (const KeyPress& k : {KeyPress{"b"}, KeyPress{"9"}, KeyPress{"9", false, true},
                            KeyPress{"9", false, true}, KeyPress{"8", false, true}})
    ASSERT_TRUE(w->press_key("habitat1", k).accepted) << k.key;
  ASSERT_TRUE(w->press_key("cargo1", {"9"}).accepted);
  auto again = scenario::load_world(save_text(*w, doc), "saved.scn");
  for (const char* name : {"habitat1", "cargo1"}) {
    SCOPED_TRACE(name);
    const Vessel& a = *w->find_vessel(name);
    const Vessel& b = *again->find_vessel(name);
    EXPECT_EQ(a.cargo_bay()->selected, b.cargo_bay()->selected);
    EXPECT_EQ(a.cargo_bay()->show_info, b.cargo_bay()->show_info);
    if (a.cabin()) {
      EXPECT_EQ(a.cabin()->selected, b.cabin()->selected);
      EXPECT_EQ(a.cabin()->show_info, b.cabin()->show_info);
    }
  }
  const Vessel& h = *again->find_vessel("habitat1");
  EXPECT_TRUE(h.cabin()->show_info);
  EXPECT_TRUE(h.cargo_bay()->show_info);
  EXPECT_EQ(h.cargo_bay()->selected, 2u);
  EXPECT_EQ(again->find_vessel("cargo1")->cargo_bay()->selected, 1u);
}

TEST(WholeStateSave, AnEditedDateOrADamagedRecordIsRefusedWithTheReason) {
  Flight f = tutorial();
  f.world->advance(10.0);
  std::string text = save_text(*f.world, f.doc);
  // The Date moved by hand no longer agrees with the mission clock: refused, with what to do.
  std::string edited = text;
  const auto at = edited.find("Date MJD ");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 9, "Date MJD 1");
  try {
    scenario::load_world(edited, "edited.scn");
    ADD_FAILURE() << "an edited Date was taken";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("MissionClock disagrees with Date"), std::string::npos)
        << e.what();
  }
  // An RPOS moved by hand wins over nothing: the exact state that no longer agrees is refused.
  edited = text;
  const auto rpos = edited.find("RPOS ");
  ASSERT_NE(rpos, std::string::npos);
  edited.replace(rpos, 5, "RPOS 1");
  try {
    scenario::load_world(edited, "moved.scn");
    ADD_FAILURE() << "an edited RPOS was taken";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("STATE_N disagrees with RPOS/RVEL"), std::string::npos)
        << e.what();
  }
  // A record cut short says which and how.
  edited = text;
  const auto ap = edited.find("AUTOPILOT ");
  ASSERT_NE(ap, std::string::npos);
  edited.replace(ap, edited.find('\n', ap) - ap, "AUTOPILOT 1 3 x");
  try {
    scenario::load_world(edited, "cut.scn");
    ADD_FAILURE() << "a damaged AUTOPILOT record was taken";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("AUTOPILOT: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drm1
