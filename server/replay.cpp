// Replay: the scenario built as the server builds a mission's, a mission that never starts its
// tick loop, and the journal's records applied to it.
#include "server/replay.hpp"

#include <chrono>

#include "server/report.hpp"
#include "server/runner.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

namespace drm1::server {

ReplayResult replay_journal(const ReplayOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const JournalScan scan = read_journal(options.journal_path);
  if (scan.records.empty())
    throw JournalError("journal " + options.journal_path + " holds no whole record");
  const JournalHeader header = read_header(scan.records.front(), options.journal_path);
  scenario::ScenarioDoc doc =
      scenario::parse_scenario(read_text_file(options.scenario_path), options.scenario_path);
  if (header.fingerprint != scenario_fingerprint(doc))
    throw JournalError(
        "journal " + options.journal_path + " was recorded from " +
        (header.source == "scenario" ? "another scenario" : "the save '" + header.source + "'") +
        ", not " + options.scenario_path);
  auto world = scenario::build_world(doc, options.scenario_path);
  if (world->options().dt_s != header.dt_s)
    throw JournalError("journal " + options.journal_path + ": recorded with a physics step of " +
                       std::to_string(header.dt_s) + " s, not " +
                       std::to_string(world->options().dt_s) + " s");
  MissionOptions mo;
  mo.tick_hz = header.tick_hz;
  mo.max_warp = header.max_warp;
  mo.max_catchup_ticks = header.max_catchup_ticks;
  mo.autosave_period_s = 0;
  Mission mission(header.mission, std::move(world), std::move(doc), mo);
  ReplayResult result;
  result.torn_bytes = scan.torn_bytes;
  result.summary =
      mission.replay(scan.records, header.start, options.until_s, options.journal_path);
  result.world_text = mission.capture_text();
  const World& w = mission.world();
  protocol::RunReport& rep = result.report;
  rep.scenario = options.scenario_path;
  rep.seed = w.options().seed;
  rep.mission_time_s = w.mission_time_s();
  rep.mjd = w.mjd();
  rep.vessels = vessel_reports(w);
  rep.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace drm1::server
