// `drm1-server replay`: a recorded mission flown again headless from its scenario and its
// journal, tick by tick as the server stepped it, to the same bits on the same build.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "protocol/telemetry.hpp"
#include "server/mission.hpp"

namespace drm1::server {

struct ReplayOptions {
  std::string scenario_path;  // what the journal began with (its header's fingerprint says)
  std::string journal_path;
  std::optional<double> until_s;  // stop at this mission time (past the journal's end: fly on)
};

struct ReplayResult {
  protocol::RunReport report;
  Mission::ReplaySummary summary;
  std::string world_text;        // the world at the end, as a scenario (a save without JOURNAL)
  std::uint64_t torn_bytes = 0;  // a torn last record, dropped
};

/// Throws JournalError for a journal that cannot be replayed (not a journal, a record corrupt
/// before the end, another scenario's), ScenarioError or std::runtime_error for the scenario.
ReplayResult replay_journal(const ReplayOptions& options);

}  // namespace drm1::server
