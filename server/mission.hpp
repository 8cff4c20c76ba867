// One mission: an authoritative world, the real-time tick loop that steps it on its own thread,
// the command queue it drains at tick boundaries, the snapshots it publishes, and its saves.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "protocol/telemetry.hpp"
#include "server/journal.hpp"
#include "server/mission_commands.hpp"
#include "server/mission_journal.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1 {
class World;
}

namespace drm1::server {

struct MissionOptions {
  double tick_hz = 50.0;
  /// Wall seconds between autosaves (0: none). Saves also happen on stop.
  double autosave_period_s = 5.0;
  /// At most this many ticks' worth of physics run in one tick to catch up after an overrun;
  /// what is left beyond is dropped (counted) rather than letting the loop spiral.
  int max_catchup_ticks = 4;
  /// While any vessel is in the air or under thrust, physics may take this fraction of a tick.
  double busy_budget = 0.6;
  double max_warp = 100000.0;
  /// Folder for this mission's saves; empty: never saved.
  std::filesystem::path save_dir;
  /// A command journal beside the saves (when there are saves), synced as `journal_sync` says.
  bool journal = true;
  JournalSync journal_sync = JournalSync::EverySec;
  /// What a fresh journal says it starts from: "scenario" or the save's name.
  std::string journal_source = "scenario";
};

/// A world event with the tick it happened in.
struct MissionEvent {
  std::int64_t tick = 0;
  std::string vessel;
  protocol::EventReport event;
};

struct KeyHelp {
  std::string key;
  bool shift = false;
  bool ctrl = false;
  std::string description;
};
using KeyTable = std::vector<KeyHelp>;

/// Recent tick durations, for `stats` and the load benchmark.
struct TickStats {
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;                        // ticks that took longer than their period
  double dropped_sim_s = 0.0;                       // physics skipped because catch-up was capped
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  // wall time, over the last window
  // CPU time the tick thread spent: what the tick cost, whatever else the machine was running.
  double cpu_p50_ms = 0.0, cpu_p99_ms = 0.0;
  std::int64_t window = 0;
};

/// What the mission looked like after one tick. Immutable once published; shared by every
/// session that reads it.
struct MissionSnapshot {
  std::int64_t tick = 0;
  double t_s = 0.0;
  double mjd = 0.0;
  double dt_s = 0.02;  // the world's physics step
  double warp = 1.0;   // effective
  double warp_requested = 1.0;
  bool paused = false;
  std::vector<protocol::VesselReport> vessels;
  /// Every event so far, oldest first (shared between snapshots until a new one arrives).
  std::shared_ptr<const std::vector<MissionEvent>> events;
  /// Keys of each vessel class present, by class name.
  std::shared_ptr<const std::map<std::string, KeyTable>> keys_by_class;

  const protocol::VesselReport* find(std::string_view name) const;
};

class Mission {
 public:
  Mission(std::string name, std::unique_ptr<World> world, scenario::ScenarioDoc original,
          MissionOptions options);
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  const std::string& name() const { return name_; }
  const MissionOptions& options() const { return options_; }

  /// Called on the tick thread after each tick's snapshot is published. Set before start().
  void set_on_published(std::function<void(std::shared_ptr<const MissionSnapshot>)> f) {
    on_published_ = std::move(f);
  }
  void start();
  /// Stops the loop, joins it and writes a final save.
  void stop();

  /// Queues a command; returns the tick at which it applies. Any thread.
  std::int64_t submit(QueuedCommand c);
  /// Queues a command whose acknowledgement (`ok`) must wait until its journal record is on
  /// disk: `acknowledge` runs with the tick once it is, before the reply sink. Call it only
  /// where acknowledges_on_disk(); elsewhere acknowledge at once. Any thread.
  std::int64_t submit(QueuedCommand c, std::function<void(std::int64_t tick)> acknowledge);
  /// Whether an `ok` must wait for the journal (`--journal-sync always`).
  bool acknowledges_on_disk() const {
    return options_.journal && !options_.save_dir.empty() &&
           options_.journal_sync == JournalSync::Always;
  }

  /// Before start(): continues the journal `scan` (of this mission's folder) from `from`, the
  /// position of the world this mission was built from: replays the records after it, cuts off a
  /// torn tail, and appends from there. Throws JournalError for a record that does not replay.
  void resume_journal(const JournalScan& scan, const JournalPosition& from,
                      const std::string& from_name);

  struct ReplaySummary {
    std::size_t commands = 0;
    std::int64_t first_tick = 0, last_tick = 0;  // the ticks stepped
    int resumes = 0;  // records of a mission resumed mid-journal (replay exact up to it)
    bool reached_until = false;
  };
  /// Not running: applies `records` (a journal's, header first) after `from` as the live mission
  /// did, tick by tick, stopping at mission time `until_s` if given. Throws JournalError.
  ReplaySummary replay(const std::vector<nlohmann::json>& records, const JournalPosition& from,
                       std::optional<double> until_s, const std::string& file);
  /// Not running: the world now as a scenario (what a save would hold, without JOURNAL).
  std::string capture_text() const;
  /// Not running: the world.
  const World& world() const { return *world_; }
  /// The newest snapshot. Any thread.
  std::shared_ptr<const MissionSnapshot> snapshot() const;
  /// Tick durations over the last `window` ticks (at most the kept window, one minute at 50 Hz).
  TickStats tick_stats(std::size_t window = SIZE_MAX) const;

  /// Runs one tick now without the real-time loop (tests and benchmarks drive it this way).
  void tick_once(double wall_dt_s);

 private:
  struct Queued {
    QueuedCommand command;
    std::function<void(std::int64_t)> acknowledge;
  };
  /// A tick's physics: whole steps of the world, and what stays owed.
  struct Advance {
    std::int64_t steps = 0;
    double owed_s = 0.0;
  };
  void run_loop();
  void drain_and_apply(std::int64_t& tick_out);
  // The journal (server/mission_journal.cpp).
  void open_fresh_journal();
  void journal_append(nlohmann::json record, std::function<void()> on_durable = {});
  void journal_applied(Queued& q, const nlohmann::json& command, AppliedCommand applied);
  /// After a tick's physics: its advance where it was not the nominal one, a mark now and then.
  void journal_tick(std::int64_t tick, const Advance& nominal, std::int64_t steps);
  JournalPosition position() const;
  void restore_position(const JournalPosition& p);
  std::string save_text();
  /// What a tick on schedule and under no budget does: a pure function of the journalled state.
  Advance nominal_advance() const;
  // One per command kind, on the tick thread (server/mission_apply.cpp).
  CommandResult apply(MissionCommand& c, std::int64_t tick);
  CommandResult apply(const WorldCommand& c, std::int64_t tick);
  CommandResult apply(const SetWarp& c, std::int64_t tick);
  CommandResult apply(const SetPaused& c, std::int64_t tick);
  CommandResult apply(const SaveMission& c, std::int64_t tick);
  CommandResult apply(LoadWorld& c, std::int64_t tick);
  CommandResult apply(const HudRequest& c, std::int64_t tick);
  CommandResult apply(const WeatherRequest& c, std::int64_t tick);  // server_weather.cpp
  CommandResult apply(const ProfileRequest& c, std::int64_t tick);  // server_weather.cpp
  CommandResult apply(const RenderRequest& c, std::int64_t tick);
  /// A load: the new world and its document replace the old; the event log carries on.
  void replace_world(std::unique_ptr<World> world, scenario::ScenarioDoc original);
  /// Returns the steps run.
  std::int64_t step_physics(double wall_dt_s, double tick_period_s);
  /// Runs `steps` in slices; stops early once past `budget_s` of wall time with the world busy.
  std::int64_t run_steps(std::int64_t steps, double budget_s);
  void publish(std::int64_t tick);
  void record_tick_duration(double ms, double cpu_ms, double period_ms);
  bool world_busy() const;
  void autosave_if_due();
  std::filesystem::path write_save(const std::string& name);
  void saver_loop();
  void stop_saver();

  std::string name_;
  MissionOptions options_;
  std::unique_ptr<World> world_;
  scenario::ScenarioDoc original_;
  std::function<void(std::shared_ptr<const MissionSnapshot>)> on_published_;

  // Commands: stamped and drained under one mutex so that a stamp is the tick that drains it.
  std::mutex queue_mutex_;
  std::vector<Queued> queue_;
  std::int64_t next_tick_ = 1;

  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const MissionSnapshot> snapshot_;

  // Tick-thread state.
  std::int64_t pending_tick_ = 1;  // the first tick whose physics has not run
  std::unique_ptr<JournalWriter> journal_;
  std::string journal_id_;
  std::uint64_t next_seq_ = 0;
  double warp_requested_ = 1.0;
  double warp_effective_ = 1.0;
  bool paused_ = false;
  double sim_owed_s_ = 0.0;
  double cost_per_sim_s_ = 0.0;  // wall seconds of physics per simulated second, while busy
  std::shared_ptr<std::vector<MissionEvent>> events_;
  std::size_t world_events_seen_ = 0;
  std::shared_ptr<std::map<std::string, KeyTable>> keys_by_class_;
  std::chrono::steady_clock::time_point last_autosave_{};
  // The last scene captured for pictures: the other requests of its tick share it.
  std::shared_ptr<const render::SceneSnapshot> capture_;
  std::int64_t capture_tick_ = -1;
  std::string capture_hud_for_;

  mutable std::mutex stats_mutex_;
  std::vector<float> durations_ms_;  // ring of the last kWindow ticks
  std::vector<float> cpu_ms_;        // the same ticks' thread CPU time
  std::size_t durations_next_ = 0;
  TickStats stats_;

  std::atomic<bool> running_{false};
  std::thread thread_;

  // Saves are written off the tick thread: the tick hands over the text, the saver writes it.
  std::mutex save_mutex_;
  std::condition_variable save_cv_;
  std::optional<std::pair<std::filesystem::path, std::string>> pending_save_;
  bool saver_stop_ = false;
  std::thread saver_;
};

/// The newest `.scn` in a folder (by modification time), if any.
std::optional<std::filesystem::path> newest_save(const std::filesystem::path& dir);

}  // namespace drm1::server
