// The mission tick loop: fixed physics steps paid for by wall time times warp, commands at tick
// boundaries, one immutable snapshot per tick, saves written off the tick thread.
#include "server/mission.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

#include "server/log.hpp"
#include "server/report.hpp"
#include "server/runner.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/thread_clock.hpp"
#include "world/world.hpp"

namespace drm1::server {

namespace {

constexpr std::size_t kStatsWindow = 3000;  // one minute of ticks at 50 Hz
// Before the first measurement in the air, assume 5 us a 0.02 s step (bench: 2.6 us).
constexpr double kInitialCostPerSimS = 2.5e-4;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Owed {
  std::int64_t steps = 0;
  double owed_s = 0.0;
  double dropped_s = 0.0;
};

// What a tick owes the physics after `wall_dt_s` at `warp`, capped as catch-up allows, and the
// whole steps that pays for. The live tick and the nominal one share it, so that a tick on
// schedule and under no budget gives the very bits the journal leaves out.
Owed owe(double owed_s, double wall_dt_s, double warp, double dt, double period_s,
         int max_catchup_ticks) {
  Owed o;
  o.owed_s = owed_s + std::max(0.0, wall_dt_s) * warp;
  const double max_owed = std::max(dt, warp * period_s * max_catchup_ticks);
  if (o.owed_s > max_owed) {
    o.dropped_s = o.owed_s - max_owed;
    o.owed_s = max_owed;
  }
  o.steps = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(o.owed_s / dt + 1e-9)));
  return o;
}

}  // namespace

const protocol::VesselReport* MissionSnapshot::find(std::string_view name) const {
  for (const auto& v : vessels)
    if (v.name == name) return &v;
  return nullptr;
}

// ---- Mission -----------------------------------------------------------------------------

Mission::Mission(std::string name, std::unique_ptr<World> world, scenario::ScenarioDoc original,
                 MissionOptions options)
    : name_(std::move(name)),
      options_(std::move(options)),
      world_(std::move(world)),
      original_(std::move(original)),
      cost_per_sim_s_(kInitialCostPerSimS),
      events_(std::make_shared<std::vector<MissionEvent>>()),
      keys_by_class_(std::make_shared<std::map<std::string, KeyTable>>()) {
  world_->update_telemetry();
  world_events_seen_ = world_->events().size();
  durations_ms_.reserve(kStatsWindow);
  cpu_ms_.reserve(kStatsWindow);
  if (!options_.save_dir.empty()) std::filesystem::create_directories(options_.save_dir);
  publish(0);
  saver_ = std::thread([this] { saver_loop(); });
}

Mission::~Mission() {
  stop();
  stop_saver();
}

void Mission::stop_saver() {
  {
    std::lock_guard lock(save_mutex_);
    saver_stop_ = true;
  }
  save_cv_.notify_all();
  if (saver_.joinable()) saver_.join();
}

void Mission::start() {
  if (running_.exchange(true)) return;
  if (options_.journal && !options_.save_dir.empty() && !journal_) open_fresh_journal();
  last_autosave_ = Clock::now();
  thread_ = std::thread([this] { run_loop(); });
}

void Mission::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  // The saver finishes what it holds first: two writers of one file would race on its temp.
  stop_saver();
  if (!options_.save_dir.empty()) {
    try {
      write_save("autosave");
    } catch (const std::exception& e) {
      log(LogLevel::Error, "mission ", name_, ": final save failed: ", e.what());
    }
  }
  if (journal_) {
    // Where the mission stopped, so that a replay steps the last ticks too.
    journal_append({{"tick", pending_tick_ - 1}, {"kind", "tick"}});
    journal_->close();
  }
}

std::int64_t Mission::submit(QueuedCommand c) {
  return submit(std::move(c), {});
}

std::int64_t Mission::submit(QueuedCommand c, std::function<void(std::int64_t)> acknowledge) {
  std::lock_guard lock(queue_mutex_);
  queue_.push_back({std::move(c), std::move(acknowledge)});
  return next_tick_;
}

std::shared_ptr<const MissionSnapshot> Mission::snapshot() const {
  std::lock_guard lock(snapshot_mutex_);
  return snapshot_;
}

TickStats Mission::tick_stats(std::size_t window) const {
  std::lock_guard lock(stats_mutex_);
  TickStats s = stats_;
  // The ring's newest entries: just before durations_next_ once it has wrapped.
  std::vector<float> d, cpu;
  const std::size_t n = std::min(window, durations_ms_.size());
  d.reserve(n);
  cpu.reserve(n);
  // One past the newest entry, counted so that stepping back never goes below zero.
  const std::size_t end =
      durations_ms_.size() < kStatsWindow ? durations_ms_.size() : durations_next_ + kStatsWindow;
  for (std::size_t i = 0; i < n; ++i) {
    d.push_back(durations_ms_[(end - 1 - i) % kStatsWindow]);
    cpu.push_back(cpu_ms_[(end - 1 - i) % kStatsWindow]);
  }
  s.window = static_cast<std::int64_t>(d.size());
  if (!d.empty()) {
    auto pct = [](std::vector<float>& v, double p) {
      const auto k = static_cast<std::size_t>(std::min<double>(
          static_cast<double>(v.size() - 1), std::floor(p * static_cast<double>(v.size()))));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return static_cast<double>(v[k]);
    };
    s.max_ms = static_cast<double>(*std::max_element(d.begin(), d.end()));
    s.p50_ms = pct(d, 0.50);
    s.p99_ms = pct(d, 0.99);
    s.cpu_p50_ms = pct(cpu, 0.50);
    s.cpu_p99_ms = pct(cpu, 0.99);
  }
  return s;
}

void Mission::run_loop() {
  const double period_s = 1.0 / options_.tick_hz;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  auto next = Clock::now();
  while (running_) {
    // Each tick pays for one period of the schedule, not the wall time since the last: a late
    // tick is caught up by the ticks that follow it at once, and the advance stays the nominal
    // one that the journal need not record (README: "Replay and determinism").
    tick_once(period_s);
    next += period;
    const auto end = Clock::now();
    // Far behind (a stall, a debugger, a suspended machine): restart the schedule from now
    // rather than running a burst of ticks; what it skipped is dropped.
    if (end - next > period * options_.max_catchup_ticks) {
      std::lock_guard lock(stats_mutex_);
      stats_.dropped_sim_s += std::chrono::duration<double>(end - next).count() * warp_effective_;
      next = end;
    }
    std::this_thread::sleep_until(next);
  }
}

void Mission::tick_once(double wall_dt_s) {
  const auto start = Clock::now();
  const double cpu0 = thread_cpu_ms();
  std::int64_t tick = 0;
  drain_and_apply(tick);
  const Advance nominal = nominal_advance();
  journal_tick(tick, nominal, step_physics(wall_dt_s, 1.0 / options_.tick_hz));
  publish(tick);
  autosave_if_due();
  record_tick_duration(seconds_since(start) * 1e3, thread_cpu_ms() - cpu0, 1e3 / options_.tick_hz);
}

void Mission::drain_and_apply(std::int64_t& tick_out) {
  std::vector<Queued> batch;
  {
    std::lock_guard lock(queue_mutex_);
    batch.swap(queue_);
    tick_out = next_tick_++;
  }
  pending_tick_ = tick_out;
  for (auto& q : batch) {
    QueuedCommand& c = q.command;
    // Written down before it applies: a load hands its world over.
    const auto record = journal_ ? journal_command(c.command) : std::nullopt;
    try {
      AppliedCommand applied{tick_out, 0.0, apply(c.command, tick_out)};
      applied.t_s = world_->mission_time_s();
      if (record) {
        journal_applied(q, *record, std::move(applied));
        continue;
      }
      if (q.acknowledge) q.acknowledge(tick_out);
      if (c.reply) c.reply(std::move(applied));
    } catch (const std::exception& e) {
      // A command is validated before it is queued; one that still throws is a bug, and it
      // must not take the mission down with it. Journalled all the same: a replay throws alike.
      log(LogLevel::Error, "mission ", name_, ": command from ", c.sender, " failed at tick ",
          tick_out, ": ", e.what());
      if (record)
        journal_append(
            {{"tick", tick_out}, {"kind", "command"}, {"by", c.sender}, {"command", *record}});
    }
  }
}

void Mission::replace_world(std::unique_ptr<World> world, scenario::ScenarioDoc original) {
  world_ = std::move(world);
  original_ = std::move(original);
  world_->update_telemetry();
  world_events_seen_ = world_->events().size();
  sim_owed_s_ = 0.0;
  cost_per_sim_s_ = kInitialCostPerSimS;
  capture_.reset();  // a picture of the old world must not stand in for the new one
}

bool Mission::world_busy() const {
  for (const auto& v : world_->vessels()) {
    if (v->moving_on_surface()) return true;
    if (v->landed() || v->crashed()) continue;
    if (v->under_thrust() || v->nav_mode() != NavMode::None) return true;
    if (v->telemetry().geo.alt_m < kDragCeilingM) return true;
  }
  return false;
}

std::int64_t Mission::step_physics(double wall_dt_s, double tick_period_s) {
  if (paused_) {
    warp_effective_ = 0.0;
    return 0;
  }
  const double dt = world_->options().dt_s;
  const bool busy = world_busy();
  const double cap =
      busy ? options_.busy_budget / std::max(cost_per_sim_s_, 1e-9) : options_.max_warp;
  warp_effective_ = std::min(warp_requested_, cap);
  const Owed o =
      owe(sim_owed_s_, wall_dt_s, warp_effective_, dt, tick_period_s, options_.max_catchup_ticks);
  sim_owed_s_ = o.owed_s;
  if (o.dropped_s > 0) {
    std::lock_guard lock(stats_mutex_);
    stats_.dropped_sim_s += o.dropped_s;
  }
  if (o.steps <= 0) return 0;
  const auto t0 = Clock::now();
  const std::int64_t done = run_steps(o.steps, options_.busy_budget * tick_period_s);
  sim_owed_s_ -= static_cast<double>(done) * dt;
  if (busy || world_busy()) {
    // Follow a rise at once (entering the air at high warp), forget it slowly.
    const double sample = seconds_since(t0) / (static_cast<double>(done) * dt);
    cost_per_sim_s_ = std::max(sample, 0.9 * cost_per_sim_s_ + 0.1 * sample);
  }
  return done;
}

std::int64_t Mission::run_steps(std::int64_t steps, double budget_s) {
  const auto t0 = Clock::now();
  const double dt = world_->options().dt_s;
  // In slices: a flight that turns busy inside a long vacuum tick (a burn starting, the air
  // reached at high warp) must not run the rest of the tick at vacuum warp. Once busy and over
  // budget, the rest stays owed, and the next tick's busy cap decides what of it is run. A
  // replay runs the same slices, so that it calls the world with the same durations.
  const auto slice = static_cast<std::int64_t>(kMaxCoastChunkS / dt);
  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t n = std::min(slice, steps - done);
    world_->advance(static_cast<double>(n) * dt);
    done += n;
    if (done < steps && std::isfinite(budget_s) && seconds_since(t0) > budget_s && world_busy())
      break;
  }
  return done;
}

Mission::Advance Mission::nominal_advance() const {
  if (paused_) return {0, sim_owed_s_};
  const double dt = world_->options().dt_s;
  const double period_s = 1.0 / options_.tick_hz;
  const Owed o =
      owe(sim_owed_s_, period_s, warp_requested_, dt, period_s, options_.max_catchup_ticks);
  return {o.steps, o.owed_s - static_cast<double>(o.steps) * dt};
}

void Mission::publish(std::int64_t tick) {
  auto snap = std::make_shared<MissionSnapshot>();
  snap->tick = tick;
  snap->t_s = world_->mission_time_s();
  snap->mjd = world_->mjd();
  snap->dt_s = world_->options().dt_s;
  snap->warp = warp_effective_;
  snap->warp_requested = warp_requested_;
  snap->paused = paused_;
  snap->vessels = vessel_reports(*world_);

  const auto& world_events = world_->events();
  if (world_events.size() > world_events_seen_) {
    auto next = std::make_shared<std::vector<MissionEvent>>(*events_);
    for (std::size_t i = world_events_seen_; i < world_events.size(); ++i) {
      const WorldEvent& e = world_events[i];
      next->push_back({tick,
                       e.vessel,
                       {e.t_s, e.event, e.alt_m, e.agl_m, e.speed_mps, e.other, e.crew, e.reason}});
    }
    world_events_seen_ = world_events.size();
    events_ = std::move(next);
  }
  snap->events = events_;

  bool new_class = false;
  for (const auto& v : world_->vessels())
    new_class = new_class || !keys_by_class_->count(std::string(v->class_name()));
  if (new_class) {
    auto next = std::make_shared<std::map<std::string, KeyTable>>(*keys_by_class_);
    for (const auto& v : world_->vessels()) {
      auto& table = (*next)[std::string(v->class_name())];
      if (!table.empty()) continue;
      for (const auto layer : v->key_layers())
        for (const auto& b : layer)
          table.push_back({std::string(b.key), b.shift, b.ctrl, std::string(b.description)});
    }
    keys_by_class_ = std::move(next);
  }
  snap->keys_by_class = keys_by_class_;

  std::shared_ptr<const MissionSnapshot> published = std::move(snap);
  {
    std::lock_guard lock(snapshot_mutex_);
    snapshot_ = published;
  }
  if (on_published_) on_published_(published);
}

void Mission::record_tick_duration(double ms, double cpu_ms, double period_ms) {
  std::lock_guard lock(stats_mutex_);
  ++stats_.ticks;
  if (ms > period_ms) ++stats_.overruns;
  if (durations_ms_.size() < kStatsWindow) {
    durations_ms_.push_back(static_cast<float>(ms));
    cpu_ms_.push_back(static_cast<float>(cpu_ms));
  } else {
    durations_ms_[durations_next_] = static_cast<float>(ms);
    cpu_ms_[durations_next_] = static_cast<float>(cpu_ms);
    durations_next_ = (durations_next_ + 1) % kStatsWindow;
  }
}

void Mission::autosave_if_due() {
  if (options_.save_dir.empty() || options_.autosave_period_s <= 0) return;
  if (seconds_since(last_autosave_) < options_.autosave_period_s) return;
  last_autosave_ = Clock::now();
  // Capturing the world must happen here, on the tick thread; writing it need not.
  std::string text = save_text();
  {
    std::lock_guard lock(save_mutex_);
    pending_save_.emplace(options_.save_dir / "autosave.scn", std::move(text));
  }
  save_cv_.notify_one();
}

std::filesystem::path Mission::write_save(const std::string& name) {
  if (options_.save_dir.empty()) throw std::runtime_error("this server has no state directory");
  const auto path = options_.save_dir / (name + ".scn");
  write_text_file_atomic(path.string(), save_text());
  return path;
}

void Mission::saver_loop() {
  std::unique_lock lock(save_mutex_);
  for (;;) {
    save_cv_.wait(lock, [this] { return saver_stop_ || pending_save_.has_value(); });
    if (pending_save_) {
      auto job = std::move(*pending_save_);
      pending_save_.reset();
      lock.unlock();
      try {
        write_text_file_atomic(job.first.string(), job.second);
      } catch (const std::exception& e) {
        log(LogLevel::Error, "mission ", name_, ": autosave failed: ", e.what());
      }
      lock.lock();
    } else if (saver_stop_) {
      return;
    }
  }
}

std::optional<std::filesystem::path> newest_save(const std::filesystem::path& dir) {
  std::error_code ec;
  std::optional<std::filesystem::path> best;
  std::filesystem::file_time_type best_time{};
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".scn") continue;
    const auto t = entry.last_write_time(ec);
    if (ec) continue;
    if (!best || t > best_time) {
      best = entry.path();
      best_time = t;
    }
  }
  return best;
}

}  // namespace drm1::server
