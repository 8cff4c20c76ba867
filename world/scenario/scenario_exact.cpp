// Reading and writing the exact lines of a save (the list is in the header).
#include "world/scenario/scenario_exact.hpp"

#include <algorithm>
#include <cmath>

#include "world/scenario/state_record.hpp"

namespace drm1::scenario {
namespace {

constexpr std::string_view kClockKey = "MissionClock";
constexpr std::string_view kAtmosphereKey = "Atmosphere";

// How far an exact line may sit from the rounded Orbiter line it refines: far above the
// rounding (17 digits in RPOS, 15 in AROT and POS), far below any edit by hand.
constexpr double kPositionSlackM = 1e-3;
constexpr double kVelocitySlackMps = 1e-6;
constexpr double kAngleSlackRad = 1e-6;
constexpr double kDateSlackDays = 1e-9;

[[noreturn]] void fail(std::string_view file, const Line& line, const std::string& message) {
  throw ScenarioError(std::string(file), line.line_no, message);
}

template <class F>
void read_or_fail(const Line& line, std::string_view file, F&& exchange) {
  if (auto e = read_record(line.key, line.value, exchange)) fail(file, line, *e);
}

void exchange_state(StateIo& io, RigidState& s) {
  io.values(s.r_N, s.v_N, s.q_NB, s.w_B);
}

const Line* find_env(const ScenarioDoc& doc, std::string_view key) {
  const Line* found = nullptr;
  for (const Line& l : doc.environment_extra)
    if (key_equals(l.key, key)) found = &l;
  return found;
}

void set_env(ScenarioDoc& doc, std::string_view key, std::optional<std::string> value) {
  auto& env = doc.environment_extra;
  const auto it =
      std::find_if(env.begin(), env.end(), [&](const Line& l) { return key_equals(l.key, key); });
  if (!value) {
    if (it != env.end()) env.erase(it);
  } else if (it != env.end()) {
    it->value = *value;
  } else {
    env.push_back({std::string(key), *value, 0});
  }
}

}  // namespace

bool read_exact_line(const Line& line, ExactLines& out, std::string_view file) {
  const std::string& k = line.key;
  if (key_equals(k, "STATE_N")) {
    RigidState s;
    read_or_fail(line, file, [&](StateIo& io) { exchange_state(io, s); });
    if (!(std::abs(s.q_NB.norm() - 1.0) < 1e-9))
      fail(file, line, "STATE_N: the attitude quaternion (values 7-10) must be of unit length");
    out.state = s;
    out.state_line = &line;
  } else if (key_equals(k, "SURFACE_FIX")) {
    SurfaceFix f;
    read_or_fail(line, file, [&](StateIo& io) { io.values(f.lon_rad, f.lat_rad, f.heading_rad); });
    out.fix = f;
    out.fix_line = &line;
  } else if (key_equals(k, "TANK_KG")) {
    const auto n = parse_numbers(line, 1, kNoLimit, file);
    out.tank_kg = n;
    out.tank_line = &line;
  } else if (key_equals(k, "CONTROLS")) {
    Controls c;
    read_or_fail(line, file, [&](StateIo& io) { io.values(c.rcs_rotation, c.rcs_translation); });
    if (c.rcs_rotation.cwiseAbs().maxCoeff() > 1.0 || c.rcs_translation.cwiseAbs().maxCoeff() > 1.0)
      fail(file, line, "CONTROLS: RCS commands are -1..1");
    out.controls = c;
  } else if (key_equals(k, "TELEMETRY")) {
    ExactLines::Instruments t;
    read_or_fail(line, file,
                 [&](StateIo& io) { io.values(t.accel_nongrav_N, t.peak_g, t.peak_g_t_s); });
    out.telemetry = t;
  } else if (key_equals(k, "SITE")) {
    std::pair<double, double> a;
    read_or_fail(line, file, [&](StateIo& io) { io.values(a.first, a.second); });
    if (!(std::abs(a.second) <= kPi / 2) || !std::isfinite(a.first))
      fail(file, line, "SITE: expected the site's anchor longitude and latitude in radians");
    out.site = a;
  } else if (key_equals(k, "HUD_INFO")) {
    ExactLines::Pages h;
    read_or_fail(line, file, [&](StateIo& io) { io.values(h.crew, h.cargo, h.member, h.item); });
    out.hud_info = h;
    out.hud_line = &line;
  } else if (key_equals(k, "GRAPPLED")) {
    std::vector<std::string> names;
    for (std::string_view w : words(line.value)) {
      if (!is_valid_vessel_name(w)) fail(file, line, "GRAPPLED: expected vessel names");
      names.emplace_back(w);
    }
    out.grappled = std::move(names);
  } else {
    return false;
  }
  return true;
}

void write_exact_lines(const World& world, const Vessel& v,
                       std::vector<std::pair<std::string, std::string>>& lines) {
  const bool held = world.attachment_of(v).has_value();
  // A held vessel stands where its holder puts it: its pin is worked out again on loading.
  if (v.landed() && v.surface_fix() && !held) {
    SurfaceFix f = *v.surface_fix();
    lines.emplace_back("SURFACE_FIX", record_text([&](StateIo& io) {
                         io.values(f.lon_rad, f.lat_rad, f.heading_rad);
                       }));
  } else if (!v.landed() && !v.crashed() && !held) {
    RigidState s = v.state();
    lines.emplace_back("STATE_N", record_text([&](StateIo& io) { exchange_state(io, s); }));
  }
  if (!v.tanks().empty()) {
    lines.emplace_back("TANK_KG", record_text([&](StateIo& io) {
                         for (const PropellantTank& t : v.tanks()) {
                           double kg = t.mass_kg;
                           io.value(kg);
                         }
                       }));
  }
  Controls c = v.controls();
  if (!c.rcs_rotation.isZero(0.0) || !c.rcs_translation.isZero(0.0))
    lines.emplace_back("CONTROLS", record_text([&](StateIo& io) {
                         io.values(c.rcs_rotation, c.rcs_translation);
                       }));
  const Telemetry& t = v.telemetry();
  if (!t.accel_nongrav_N.isZero(0.0) || t.peak_g != 0.0) {
    ExactLines::Instruments i{t.accel_nongrav_N, t.peak_g, t.peak_g_t_s};
    lines.emplace_back("TELEMETRY", record_text([&](StateIo& io) {
                         io.values(i.accel_nongrav_N, i.peak_g, i.peak_g_t_s);
                       }));
  }
  if (auto a = world.flight_site_anchor(v))
    lines.emplace_back("SITE", record_text([&](StateIo& io) { io.values(a->first, a->second); }));
  ExactLines::Pages h;
  if (const CrewCabin* cabin = v.cabin()) {
    h.crew = cabin->show_info;
    h.member = cabin->selected;
  }
  if (const CargoBay* b = v.cargo_bay()) {
    h.cargo = b->show_info;
    h.item = static_cast<std::int64_t>(b->selected);
    if (!b->grapple_order.empty()) {
      std::string names;
      for (const std::string& n : b->grapple_order) names += (names.empty() ? "" : " ") + n;
      lines.emplace_back("GRAPPLED", names);
    }
  }
  if (h.crew || h.cargo || h.member != 0 || h.item != 0)
    lines.emplace_back("HUD_INFO", record_text([&](StateIo& io) {
                         io.values(h.crew, h.cargo, h.member, h.item);
                       }));
}

RigidState exact_state(const ExactLines& x, const RigidState& o, bool had_rpos, bool had_arot,
                       std::string_view file) {
  if (!x.state) return o;
  const RigidState& s = *x.state;
  if (had_rpos &&
      ((s.r_N - o.r_N).norm() > kPositionSlackM || (s.v_N - o.v_N).norm() > kVelocitySlackMps))
    fail(file, *x.state_line,
         "STATE_N disagrees with RPOS/RVEL (were they edited?): remove STATE_N to fly from "
         "RPOS/RVEL");
  if (had_arot &&
      (s.q_NB.angularDistance(o.q_NB) > kAngleSlackRad || (s.w_B - o.w_B).norm() > kAngleSlackRad))
    fail(file, *x.state_line,
         "STATE_N disagrees with AROT/VROT (were they edited?): remove STATE_N to fly from "
         "AROT/VROT");
  return s;
}

SurfaceFix exact_fix(const ExactLines& x, const SurfaceFix& p, std::string_view file) {
  if (!x.fix) return p;
  const SurfaceFix& f = *x.fix;
  if (std::abs(wrap_pi(f.lon_rad - p.lon_rad)) > kAngleSlackRad ||
      std::abs(f.lat_rad - p.lat_rad) > kAngleSlackRad ||
      std::abs(wrap_pi(f.heading_rad - p.heading_rad)) > kAngleSlackRad)
    fail(file, *x.fix_line,
         "SURFACE_FIX disagrees with POS/HEADING (were they edited?): remove SURFACE_FIX to stand "
         "at POS");
  return f;
}

void apply_exact_contents(Vessel& v, const ExactLines& x, std::string_view file) {
  if (x.tank_kg) {
    if (x.tank_kg->size() != v.tanks().size())
      fail(file, *x.tank_line,
           "TANK_KG: a " + std::string(v.class_name()) + " has " +
               std::to_string(v.tanks().size()) + " tanks");
    for (std::size_t i = 0; i < x.tank_kg->size(); ++i) {
      const double kg = (*x.tank_kg)[i];
      const PropellantTank& t = std::as_const(v).tanks()[i];
      // PRPLEVEL's level times the capacity, to the rounding of the level; else an edit.
      if (!(kg >= 0.0) || kg > t.capacity_kg ||
          std::abs(kg - t.mass_kg) > 1e-9 * t.capacity_kg + 1e-9)
        fail(file, *x.tank_line,
             "TANK_KG: tank " + std::to_string(i) +
                 " disagrees with PRPLEVEL (or its capacity): "
                 "remove TANK_KG to fill from PRPLEVEL");
    }
    for (std::size_t i = 0; i < x.tank_kg->size(); ++i) v.tanks()[i].mass_kg = (*x.tank_kg)[i];
  }
  if (x.controls) v.controls() = *x.controls;
  if (x.hud_info) {
    const ExactLines::Pages& h = *x.hud_info;
    const CrewCabin* c = std::as_const(v).cabin();
    const CargoBay* b = std::as_const(v).cargo_bay();
    const auto members = c ? static_cast<std::int64_t>(c->members.size()) : 0;
    const auto items = static_cast<std::int64_t>(cargo_catalogue().size());
    if (h.member < 0 || (h.member > 0 && h.member >= members) || h.item < 0 ||
        (h.item > 0 && (!b || h.item >= items)))
      fail(file, *x.hud_line,
           "HUD_INFO: expected the pages shown (0|1 0|1), a member aboard and a catalogue item");
    if (CrewCabin* cabin = v.cabin()) {
      cabin->show_info = h.crew;
      cabin->selected = static_cast<int>(h.member);
    }
    if (CargoBay* bay = v.cargo_bay()) {
      bay->show_info = h.cargo;
      bay->selected = static_cast<std::size_t>(h.item);
    }
  }
  if (x.grappled)
    if (CargoBay* bay = v.cargo_bay()) bay->grapple_order = *x.grappled;
}

void apply_exact_site(World& world, Vessel& v, const ExactLines& x) {
  if (x.site && !v.landed() && !v.crashed()) world.rejoin_site(v, x.site->first, x.site->second);
}

void apply_exact_telemetry(Vessel& v, const ExactLines& x) {
  if (!x.telemetry) return;
  Telemetry& t = v.telemetry();
  t.accel_nongrav_N = x.telemetry->accel_nongrav_N;
  t.acceleration_g = t.accel_nongrav_N.norm() / kG0;
  t.peak_g = x.telemetry->peak_g;
  t.peak_g_t_s = x.telemetry->peak_g_t_s;
}

WorldClock clock_from_doc(const ScenarioDoc& doc, const WorldOptions& options,
                          std::string_view file) {
  WorldClock c{doc.mjd, 0};
  const Line* line = find_env(doc, kClockKey);
  if (!line) return c;
  double epoch = 0.0, dt = 0.0;
  std::int64_t steps = 0;
  read_or_fail(*line, file, [&](StateIo& io) { io.values(epoch, steps, dt); });
  if (!std::isfinite(epoch) || steps < 0 || !(dt > 0.0))
    fail(file, *line,
         "MissionClock: expected EPOCH_MJD, a step count >= 0 and a positive step in seconds");
  // The same sum World::mjd() makes, so that an unedited Date agrees to the last bit.
  if (std::abs(epoch + static_cast<double>(steps) * dt / 86400.0 - doc.mjd) > kDateSlackDays)
    fail(file, *line,
         "MissionClock disagrees with Date (was it edited?): remove MissionClock to start the "
         "mission's clock at Date");
  c.epoch_mjd = epoch;
  // A world stepping another step length keeps the mission time, to its nearest step.
  c.steps =
      dt == options.dt_s
          ? steps
          : static_cast<std::int64_t>(std::llround(static_cast<double>(steps) * dt / options.dt_s));
  return c;
}

WorldOptions options_from_doc(const ScenarioDoc& doc, WorldOptions options, std::string_view file) {
  const Line* line = find_env(doc, kAtmosphereKey);
  if (!line) return options;
  mars::AtmosphereDispersion d;
  read_or_fail(*line, file, [&](StateIo& io) {
    io.values(d.density_scale, d.seed, d.noise_sigma, d.noise_correlation_m);
  });
  if (!(d.density_scale > 0.0) || !(d.noise_sigma >= 0.0) || !(d.noise_correlation_m > 0.0))
    fail(file, *line,
         "Atmosphere: expected DENSITY_SCALE (> 0), SEED (>= 0), NOISE_SIGMA (>= 0) and "
         "CORRELATION_M (> 0)");
  options.atmosphere = d;
  return options;
}

void capture_clock_and_atmosphere(const World& world, ScenarioDoc& doc) {
  double epoch = world.frames().epoch_mjd();
  double dt = world.options().dt_s;
  std::int64_t steps = world.step_count();
  set_env(doc, kClockKey, record_text([&](StateIo& io) { io.values(epoch, steps, dt); }));
  const auto* atm = dynamic_cast<const mars::OrbiterMarsAtmosphere*>(&world.atmosphere());
  std::optional<std::string> value;
  if (atm && (atm->dispersion().density_scale != 1.0 || atm->dispersion().noise_sigma != 0.0)) {
    mars::AtmosphereDispersion d = atm->dispersion();
    value = record_text([&](StateIo& io) {
      io.values(d.density_scale, d.seed, d.noise_sigma, d.noise_correlation_m);
    });
  }
  set_env(doc, kAtmosphereKey, value);
}

}  // namespace drm1::scenario
