// What a mission writes in its journal and what a save says about it: the records (a header,
// commands as data, physics advances that differ from the nominal one, tick marks, resumes) and
// the journal position a save includes, in the save's JOURNAL section.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "server/mission_commands.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1::server {

/// The journal's file in a mission's folder.
inline constexpr const char* kJournalFile = "journal.drm1j";

/// Where a mission's state stands relative to its journal: the records before `seq` are in it,
/// and `tick` is the first tick whose physics has not run. The mission state a world capture
/// does not hold travels with it.
struct JournalPosition {
  std::string journal_id;
  std::uint64_t seq = 0;
  std::int64_t tick = 1;
  double warp_requested = 1.0;
  bool paused = false;
  double owed_s = 0.0;  // simulated time owed and not yet stepped
  friend bool operator==(const JournalPosition&, const JournalPosition&) = default;
};

/// Puts `position` in the document as its JOURNAL section (replacing any), or removes it.
void set_journal_section(scenario::ScenarioDoc& doc, const JournalPosition* position);
/// The JOURNAL section's position; nullopt when the document has none or it does not read.
std::optional<JournalPosition> journal_section(const scenario::ScenarioDoc& doc);

/// The fingerprint (FNV-1a 64, hex) a journal's header keeps of the document it starts from.
std::string scenario_fingerprint(const scenario::ScenarioDoc& doc);

/// The mission's settings a replay needs, and where the journal starts.
struct JournalHeader {
  std::string mission;
  double tick_hz = 50.0;
  double max_warp = 1e5;
  int max_catchup_ticks = 4;
  double dt_s = 0.02;
  std::string source;       // "scenario" or the save it started from
  std::string fingerprint;  // of that document
  JournalPosition start;
};
nlohmann::json header_record(const JournalHeader& h);
/// Throws JournalError (naming `file`) when the first record is not a journal header.
JournalHeader read_header(const nlohmann::json& record, const std::string& file);

/// The record of a command the mission applies; nullopt for one that only reads the mission
/// (HUD, pictures, weather, profiles) or writes a save, which a replay has no need of.
std::optional<nlohmann::json> journal_command(const MissionCommand& command);
/// The command a record's "command" holds. Throws protocol::ProtocolError or ScenarioError
/// for one that does not decode.
MissionCommand mission_command_from_journal(const nlohmann::json& command);

}  // namespace drm1::server
