// The mission's journal: its records as JSON, the position a save holds, and the replay that
// both `--resume` and `drm1-server replay` run, tick by tick as the live mission stepped.
#include "server/mission_journal.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "server/command_json.hpp"
#include "server/log.hpp"
#include "server/mission.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

namespace drm1::server {

using json = nlohmann::json;

namespace {

constexpr const char* kSectionName = "JOURNAL";
constexpr const char* kJournalKind = "drm1-mission-journal";
constexpr int kJournalVersion = 1;

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string random_id() {
  std::random_device rd;
  return hex64((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
}

json position_json(const JournalPosition& p) {
  return {{"seq", p.seq},
          {"tick", p.tick},
          {"warp", p.warp_requested},
          {"paused", p.paused},
          {"owed_s", p.owed_s}};
}

}  // namespace

// ---- the save's JOURNAL section ------------------------------------------------------------

void set_journal_section(scenario::ScenarioDoc& doc, const JournalPosition* position) {
  std::erase_if(doc.sections, [](const scenario::RawSection& s) {
    return scenario::key_equals(s.name, kSectionName);
  });
  std::erase_if(doc.section_order,
                [](const std::string& s) { return scenario::key_equals(s, kSectionName); });
  if (!position) return;
  scenario::RawSection s;
  s.name = kSectionName;
  s.lines = {"  ID " + position->journal_id,
             "  SEQ " + std::to_string(position->seq),
             "  TICK " + std::to_string(position->tick),
             "  WARP " + scenario::number_text(position->warp_requested),
             std::string("  PAUSED ") + (position->paused ? "1" : "0"),
             "  OWED " + scenario::number_text(position->owed_s)};
  doc.sections.push_back(std::move(s));
  if (!doc.section_order.empty()) doc.section_order.emplace_back(kSectionName);
}

std::optional<JournalPosition> journal_section(const scenario::ScenarioDoc& doc) {
  for (const auto& s : doc.sections) {
    if (!scenario::key_equals(s.name, kSectionName)) continue;
    JournalPosition p;
    int found = 0;
    for (const auto& line : s.lines) {
      const auto w = scenario::words(line);
      if (w.size() != 2) continue;
      const std::string key(w[0]), value(w[1]);
      try {
        if (key == "ID") p.journal_id = value, ++found;
        if (key == "SEQ") p.seq = std::stoull(value), ++found;
        if (key == "TICK") p.tick = std::stoll(value), ++found;
        if (key == "WARP") p.warp_requested = std::stod(value), ++found;
        if (key == "PAUSED") p.paused = value == "1", ++found;
        if (key == "OWED") p.owed_s = std::stod(value), ++found;
      } catch (const std::exception&) {
        return std::nullopt;
      }
    }
    if (found == 6) return p;
    return std::nullopt;
  }
  return std::nullopt;
}

std::string scenario_fingerprint(const scenario::ScenarioDoc& doc) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : scenario::write_scenario(doc)) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return hex64(h);
}

// ---- the header ----------------------------------------------------------------------------

json header_record(const JournalHeader& h) {
  return {{"kind", "header"},
          {"journal", kJournalKind},
          {"version", kJournalVersion},
          {"id", h.start.journal_id},
          {"mission", h.mission},
          {"tick_hz", h.tick_hz},
          {"max_warp", h.max_warp},
          {"max_catchup_ticks", h.max_catchup_ticks},
          {"dt_s", h.dt_s},
          {"source", h.source},
          {"fingerprint", h.fingerprint},
          {"start", position_json(h.start)}};
}

JournalHeader read_header(const json& r, const std::string& file) {
  if (!r.is_object() || r.value("journal", "") != kJournalKind)
    throw JournalError("journal " + file + ": not a DRM1 mission journal (its first record is " +
                       "not a journal header)");
  if (r.value("version", 0) != kJournalVersion)
    throw JournalError("journal " + file + ": version " + r.value("version", json()).dump() +
                       "; this build reads version " + std::to_string(kJournalVersion));
  try {
    JournalHeader h;
    h.mission = r.at("mission").get<std::string>();
    h.tick_hz = r.at("tick_hz").get<double>();
    h.max_warp = r.at("max_warp").get<double>();
    h.max_catchup_ticks = r.at("max_catchup_ticks").get<int>();
    h.dt_s = r.at("dt_s").get<double>();
    h.source = r.at("source").get<std::string>();
    h.fingerprint = r.at("fingerprint").get<std::string>();
    const json& s = r.at("start");
    h.start = {r.at("id").get<std::string>(),    s.at("seq").get<std::uint64_t>(),
               s.at("tick").get<std::int64_t>(), s.at("warp").get<double>(),
               s.at("paused").get<bool>(),       s.at("owed_s").get<double>()};
    if (!(h.tick_hz >= 1 && h.tick_hz <= 1000) || !(h.dt_s > 0) || h.max_catchup_ticks < 1)
      throw JournalError("journal " + file +
                         ": its header's tick_hz, dt_s or catch-up is out of range");
    return h;
  } catch (const json::exception& e) {
    throw JournalError("journal " + file + ": its header is incomplete: " + e.what());
  }
}

// ---- commands as records -------------------------------------------------------------------

std::optional<json> journal_command(const MissionCommand& command) {
  if (const auto* c = std::get_if<WorldCommand>(&command)) return to_json(*c);
  if (const auto* c = std::get_if<SetWarp>(&command))
    return json{{"type", "warp"}, {"factor", c->factor}};
  if (const auto* c = std::get_if<SetPaused>(&command))
    return json{{"type", "pause"}, {"paused", c->paused}};
  if (const auto* c = std::get_if<LoadWorld>(&command))
    return json{
        {"type", "load"}, {"name", c->name}, {"scenario", scenario::write_scenario(c->original)}};
  return std::nullopt;
}

MissionCommand mission_command_from_journal(const json& m) {
  const std::string type = m.is_object() ? m.value("type", "") : "";
  if (type == "warp") return SetWarp{m.at("factor").get<double>()};
  if (type == "pause") return SetPaused{m.at("paused").get<bool>()};
  if (type == "load") {
    LoadWorld load;
    load.name = m.at("name").get<std::string>();
    load.original = scenario::parse_scenario(m.at("scenario").get<std::string>(), load.name);
    load.world = scenario::build_world(load.original, load.name);
    return load;
  }
  return world_command_from_json(m);
}

// ---- the mission's side --------------------------------------------------------------------

JournalPosition Mission::position() const {
  return {journal_id_, next_seq_, pending_tick_, warp_requested_, paused_, sim_owed_s_};
}

void Mission::restore_position(const JournalPosition& p) {
  journal_id_ = p.journal_id;
  next_seq_ = p.seq;
  pending_tick_ = p.tick;
  next_tick_ = p.tick;
  warp_requested_ = p.warp_requested;
  paused_ = p.paused;
  sim_owed_s_ = p.owed_s;
}

std::string Mission::save_text() {
  scenario::ScenarioDoc doc = scenario::capture_world(*world_, &original_);
  const JournalPosition p = position();
  set_journal_section(doc, journal_ ? &p : nullptr);
  return scenario::write_scenario(doc);
}

std::string Mission::capture_text() const {
  scenario::ScenarioDoc doc = scenario::capture_world(*world_, &original_);
  set_journal_section(doc, nullptr);
  return scenario::write_scenario(doc);
}

void Mission::open_fresh_journal() {
  const auto file = options_.save_dir / kJournalFile;
  // The journal of an earlier mission in this folder is kept once, for its bug report.
  std::error_code ec;
  if (std::filesystem::exists(file, ec))
    std::filesystem::rename(file, options_.save_dir / "journal.prev.drm1j", ec);
  journal_id_ = random_id();
  next_seq_ = 0;
  JournalHeader h;
  h.mission = name_;
  h.tick_hz = options_.tick_hz;
  h.max_warp = options_.max_warp;
  h.max_catchup_ticks = options_.max_catchup_ticks;
  h.dt_s = world_->options().dt_s;
  h.source = options_.journal_source;
  h.fingerprint = scenario_fingerprint(original_);
  h.start = position();
  journal_ = std::make_unique<JournalWriter>(file, options_.journal_sync, 0);
  journal_->append(header_record(h).dump());
}

void Mission::journal_append(json record, std::function<void()> on_durable) {
  record["seq"] = next_seq_++;
  journal_->append(record.dump(), std::move(on_durable));
}

void Mission::journal_applied(Queued& q, const json& command, AppliedCommand applied) {
  json record = {
      {"tick", applied.tick}, {"kind", "command"}, {"by", q.command.sender}, {"command", command}};
  if (journal_->sync() == JournalSync::Always && (q.acknowledge || q.command.reply)) {
    // Both the `ok` and the reply wait for the record to be on disk, in that order.
    journal_append(std::move(record),
                   [ack = std::move(q.acknowledge), reply = std::move(q.command.reply),
                    applied = std::move(applied)]() mutable {
                     if (ack) ack(applied.tick);
                     if (reply) reply(std::move(applied));
                   });
    return;
  }
  journal_append(std::move(record));
  if (q.acknowledge) q.acknowledge(applied.tick);
  if (q.command.reply) q.command.reply(std::move(applied));
}

void Mission::journal_tick(std::int64_t tick, const Advance& nominal, std::int64_t steps) {
  pending_tick_ = tick + 1;
  if (!journal_) return;
  if (steps != nominal.steps || sim_owed_s_ != nominal.owed_s) {
    journal_append(
        {{"tick", tick}, {"kind", "advance"}, {"steps", steps}, {"owed_s", sim_owed_s_}});
    return;
  }
  // About once a second, so that a resume steps as far as the mission had gone.
  const auto every = std::max<std::int64_t>(1, std::llround(options_.tick_hz));
  if (tick % every == 0) journal_append({{"tick", tick}, {"kind", "tick"}});
}

void Mission::resume_journal(const JournalScan& scan, const JournalPosition& from,
                             const std::string& from_name) {
  const auto file = options_.save_dir / kJournalFile;
  if (scan.records.empty())
    throw JournalError("journal " + file.string() + " holds no whole record");
  const JournalHeader h = read_header(scan.records.front(), file.string());
  if (h.tick_hz != options_.tick_hz) {
    log(LogLevel::Warn, "mission ", name_, ": the journal was recorded at ", h.tick_hz,
        " ticks a second; the mission goes on at that rate, not ", options_.tick_hz);
    options_.tick_hz = h.tick_hz;
  }
  options_.max_warp = h.max_warp;
  options_.max_catchup_ticks = h.max_catchup_ticks;
  if (h.dt_s != world_->options().dt_s)
    throw JournalError("journal " + file.string() + ": recorded with a physics step of " +
                       std::to_string(h.dt_s) + " s, not this world's " +
                       std::to_string(world_->options().dt_s) + " s");
  const ReplaySummary r = replay(scan.records, from, std::nullopt, file.string());
  if (next_seq_ < from.seq)
    log(LogLevel::Warn, "mission ", name_, ": the save holds journal records up to ", from.seq,
        " but the journal ends at ", next_seq_, ": records were lost before they reached the disk");
  next_seq_ = std::max(next_seq_, from.seq);
  if (scan.torn_bytes > 0)
    log(LogLevel::Warn, "mission ", name_, ": journal ", file.string(),
        ": dropped a torn last record (", scan.torn_bytes, " bytes after byte ", scan.valid_bytes,
        "); it was never acknowledged as durable");
  journal_ = std::make_unique<JournalWriter>(file, options_.journal_sync, scan.valid_bytes);
  journal_append({{"tick", pending_tick_}, {"kind", "resume"}, {"from", from_name}});
  log(LogLevel::Info, "mission ", name_, ": resumed from ", from_name,
      " and its journal: ", r.commands, " commands replayed, ticks ", r.first_tick, " to ",
      r.last_tick);
  world_->update_telemetry();
  publish(pending_tick_ - 1);
}

Mission::ReplaySummary Mission::replay(const std::vector<json>& records,
                                       const JournalPosition& from, std::optional<double> until_s,
                                       const std::string& file) {
  restore_position(from);
  ReplaySummary summary;
  summary.first_tick = pending_tick_;
  constexpr double kUnbudgeted = std::numeric_limits<double>::infinity();
  const auto reached = [&] { return until_s && world_->mission_time_s() >= *until_s; };
  // The ticks through `last` that the journal leaves out ran the nominal advance.
  const auto step_through = [&](std::int64_t last) {
    while (pending_tick_ <= last) {
      if (reached()) return false;
      const Advance a = nominal_advance();
      run_steps(a.steps, kUnbudgeted);
      sim_owed_s_ = a.owed_s;
      ++pending_tick_;
    }
    return true;
  };
  for (std::size_t i = 1; i < records.size(); ++i) {
    const json& r = records[i];
    const std::string where = "journal " + file + ": record " + std::to_string(i);
    std::uint64_t seq = 0;
    std::int64_t tick = 0;
    std::string kind;
    try {
      seq = r.at("seq").get<std::uint64_t>();
      tick = r.at("tick").get<std::int64_t>();
      kind = r.at("kind").get<std::string>();
    } catch (const json::exception&) {
      throw JournalError(where + ": not a record (it needs seq, tick and kind)");
    }
    next_seq_ = std::max(next_seq_, seq + 1);
    if (seq < from.seq) continue;
    if (kind != "tick" && tick < pending_tick_)
      throw JournalError(where + " is for tick " + std::to_string(tick) + ", but tick " +
                         std::to_string(pending_tick_ - 1) + " had been stepped already");
    if (!step_through(kind == "tick" ? tick : tick - 1)) {
      summary.reached_until = true;
      break;
    }
    if (kind == "command") {
      MissionCommand c;
      try {
        c = mission_command_from_journal(r.at("command"));
      } catch (const std::exception& e) {
        throw JournalError(where + ": its command does not decode: " + e.what());
      }
      try {
        apply(c, tick);
      } catch (const std::exception& e) {
        log(LogLevel::Error, "mission ", name_, ": replayed command failed at tick ", tick, ": ",
            e.what());
      }
      ++summary.commands;
    } else if (kind == "advance") {
      std::int64_t steps = 0;
      double owed = 0.0;
      try {
        steps = r.at("steps").get<std::int64_t>();
        owed = r.at("owed_s").get<double>();
      } catch (const json::exception&) {
        throw JournalError(where + ": an advance needs steps and owed_s");
      }
      if (steps < 0)
        throw JournalError(where + ": an advance of " + std::to_string(steps) + " steps");
      if (reached()) {
        summary.reached_until = true;
        break;
      }
      run_steps(steps, kUnbudgeted);
      sim_owed_s_ = owed;
      ++pending_tick_;
    } else if (kind == "resume") {
      ++summary.resumes;
    } else if (kind != "tick") {
      throw JournalError(where + ": unknown kind '" + kind + "'");
    }
  }
  // Past the journal's end, on to --until: the mission as it would have gone with no more
  // commands (a paused one goes nowhere).
  if (until_s && !summary.reached_until && !paused_ && warp_requested_ > 0)
    summary.reached_until = !step_through(std::numeric_limits<std::int64_t>::max());
  summary.last_tick = pending_tick_ - 1;
  next_tick_ = pending_tick_;
  return summary;
}

}  // namespace drm1::server
