// The mission server on the io thread: accepting, routing lines to handlers, fanning snapshots
// out to subscribers, holding claims for clients that may come back.
#include "server/server.hpp"

#include <algorithm>
#include <random>

#include "protocol/wire.hpp"
#include "server/http_gateway.hpp"
#include "server/log.hpp"
#include "server/render_gateway.hpp"
#include "server/runner.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

namespace drm1::server {

using protocol::ErrorCode;
using protocol::ProtocolError;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

}  // namespace

Server::Server(asio::io_context& io, ServerOptions options)
    : io_(io),
      options_(std::move(options)),
      acceptor_(io),
      housekeeping_timer_(io),
      render_(std::make_unique<RenderGateway>(options_.render_queue)) {}

Server::~Server() {
  for (auto& h : hubs_) h->mission->stop();
  render_.reset();  // joins the render thread; its replies post to an io context that is done
  for (auto& h : hubs_) h->history.reset();  // writes what the last ticks offered
}

unsigned short Server::http_port() const {
  return http_ ? http_->port() : 0;
}

History* Server::history_of(std::string_view mission) {
  for (auto& h : hubs_)
    if (h->mission->name() == mission) return h->history.get();
  return nullptr;
}

std::unique_ptr<Mission> Server::make_mission(const std::string& name,
                                              const std::filesystem::path& scenario_path,
                                              bool resume) {
  MissionOptions mo = options_.mission;
  if (!options_.state_dir.empty()) mo.save_dir = options_.state_dir / name;
  std::filesystem::path source = scenario_path;
  std::optional<std::filesystem::path> newest;
  if (resume && !mo.save_dir.empty()) newest = newest_save(mo.save_dir);
  // A journal to continue: from the newest save when it says where in this journal it stands,
  // else from the scenario the journal began with.
  const auto journal_file = mo.save_dir / kJournalFile;
  std::optional<JournalScan> journal;
  std::optional<JournalPosition> from;
  if (resume && mo.journal && !mo.save_dir.empty() && std::filesystem::exists(journal_file)) {
    journal = read_journal(journal_file);
    if (journal->records.empty())
      throw JournalError("journal " + journal_file.string() + " holds no whole record");
    const JournalHeader header = read_header(journal->records.front(), journal_file.string());
    if (newest) {
      const auto at = journal_section(
          scenario::parse_scenario(read_text_file(newest->string()), newest->string()));
      if (at && at->journal_id == header.start.journal_id) {
        source = *newest;
        from = *at;
      } else {
        log(LogLevel::Warn, "mission ", name, ": the newest save ", newest->filename().string(),
            " is not of this journal; resuming from the start of the journal");
      }
    }
    if (!from) {
      if (header.source != "scenario")
        throw JournalError("journal " + journal_file.string() + " starts from the save '" +
                           header.source + "', and no save of it is left to resume from");
      from = header.start;
    }
  } else if (newest) {
    source = *newest;
  }
  const std::string text = read_text_file(source.string());
  scenario::ScenarioDoc doc = scenario::parse_scenario(text, source.string());
  if (journal && source == scenario_path &&
      read_header(journal->records.front(), journal_file.string()).fingerprint !=
          scenario_fingerprint(doc))
    throw JournalError("journal " + journal_file.string() +
                       " was recorded from another scenario than " + source.string());
  if (source != scenario_path) mo.journal_source = source.filename().string();
  auto world = scenario::build_world(doc, source.string());
  log(LogLevel::Info, "mission ", name, ": ", source.string(), ", ", world->vessels().size(),
      " vessels, MJD ", world->mjd());
  auto mission = std::make_unique<Mission>(name, std::move(world), std::move(doc), mo);
  if (journal) mission->resume_journal(*journal, *from, source.filename().string());
  return mission;
}

void Server::add_mission(std::unique_ptr<Mission> mission) {
  auto hub = std::make_unique<Hub>();
  Hub* h = hub.get();
  hub->mission = std::move(mission);
  const auto& dir = hub->mission->options().save_dir;
  hub->history =
      std::make_unique<History>(dir.empty() ? dir : dir / "history.sqlite", options_.history);
  // Called on the tick thread: hand the snapshot over, and post at most one fan-out at a time
  // so a busy io thread sees the newest snapshot instead of a backlog.
  h->mission->set_on_published([this, h](std::shared_ptr<const MissionSnapshot> snap) {
    h->history->offer(snap);
    std::lock_guard lock(h->mutex);
    h->pending = std::move(snap);
    if (h->posted) return;
    h->posted = true;
    asio::post(io_, [this, h] {
      std::shared_ptr<const MissionSnapshot> s;
      {
        std::lock_guard l(h->mutex);
        s = std::move(h->pending);
        h->posted = false;
      }
      if (s) fan_out(*h, std::move(s));
    });
  });
  claims_[h->mission->name()];
  h->mission->start();
  hubs_.push_back(std::move(hub));
}

Mission* Server::find_mission(std::string_view name) {
  for (auto& h : hubs_)
    if (h->mission->name() == name) return h->mission.get();
  return nullptr;
}

void Server::listen() {
  const tcp::endpoint ep(asio::ip::make_address(options_.host), options_.port);
  if (!options_.tls_cert.empty() || !options_.tls_key.empty())
    tls_ = make_tls_server_context(options_.tls_cert, options_.tls_key);
  acceptor_.open(ep.protocol());
  acceptor_.set_option(tcp::acceptor::reuse_address(true));
  acceptor_.bind(ep);
  acceptor_.listen();
  bound_port_ = acceptor_.local_endpoint().port();
  if (options_.http)
    http_ = std::make_unique<HttpGateway>(io_, *this, options_.host, options_.http_port, tls_);
  asio::co_spawn(io_, accept_loop(), asio::detached);
  housekeeping();
  log(LogLevel::Info, "listening on ", options_.host, ":", bound_port_, tls_ ? " (TLS)" : "");
}

json Server::refusal_if_full() const {
  if (static_cast<int>(sessions_.size()) < options_.max_clients) return nullptr;
  return protocol::error_reply(
      nullptr, ErrorCode::ServerFull,
      "the server has " + std::to_string(options_.max_clients) + " clients, its limit");
}

void Server::adopt(std::unique_ptr<Transport> transport) {
  auto s = std::make_shared<Session>(std::move(transport), *this, next_serial_++, options_.limits);
  sessions_[s->serial()] = s;
  log(LogLevel::Debug, "client ", s->remote(), " connected (", s->transport(), ")");
  s->start();
}

asio::awaitable<void> Server::accept_loop() {
  for (;;) {
    boost::system::error_code ec;
    tcp::socket socket =
        co_await acceptor_.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec == asio::error::operation_aborted || !acceptor_.is_open()) co_return;
    if (ec) {
      log(LogLevel::Warn, "accept failed: ", ec.message());
      continue;
    }
    if (tls_) {
      asio::co_spawn(io_, adopt_after_handshake(std::move(socket)), asio::detached);
      continue;
    }
    if (const json refusal = refusal_if_full(); !refusal.is_null()) {
      const std::string line = protocol::to_line(refusal);
      socket.non_blocking(true, ec);
      socket.write_some(asio::buffer(line), ec);
      socket.close(ec);
      continue;
    }
    adopt(make_line_transport(std::move(socket), options_.limits.send_buffer_bytes));
  }
}

asio::awaitable<void> Server::adopt_after_handshake(tcp::socket socket) {
  const std::string remote = [&] {
    boost::system::error_code ec;
    const auto ep = socket.remote_endpoint(ec);
    return ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  }();
  auto transport = co_await accept_tls(std::move(socket), tls_, std::chrono::seconds(10));
  if (!transport) {
    log(LogLevel::Info, "client ", remote, ": no TLS handshake; closed");
    co_return;
  }
  if (shutting_down_) co_return;
  const json refusal = refusal_if_full();
  adopt(std::move(transport));
  if (!refusal.is_null()) {
    // Over TLS the refusal can only be said inside the session: the newest one.
    Session& s = *std::prev(sessions_.end())->second;
    s.send(refusal);
    s.disconnect("server_full", refusal["message"].get<std::string>());
  }
}

void Server::housekeeping() {
  const auto now = Clock::now();
  for (auto it = held_.begin(); it != held_.end();) {
    if (it->second.expires <= now) {
      const std::string token = it->first, mission = it->second.mission;
      log(LogLevel::Info, "claims of ", it->second.name, " expired");
      it = held_.erase(it);
      release_claims(token, mission, "claim_expired");
      owner_names_.erase(token);
    } else {
      ++it;
    }
  }
  // Stalled readers are also caught at each fan-out; this catches those of idle missions.
  for (auto& [serial, s] : sessions_)
    if (s->stalled(now)) s->drop("stalled: it stopped reading");
  housekeeping_timer_.expires_after(std::chrono::seconds(1));
  housekeeping_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !shutting_down_) housekeeping();
  });
}

void Server::shutdown(std::string_view why) {
  if (shutting_down_) return;
  shutting_down_ = true;
  log(LogLevel::Info, "shutting down: ", why);
  boost::system::error_code ec;
  acceptor_.close(ec);
  if (http_) http_->stop();
  housekeeping_timer_.cancel();
  for (auto& [serial, s] : sessions_) s->disconnect("shutdown", "the server is shutting down");
  for (auto& h : hubs_) h->mission->stop();
  // Give the goodbyes a moment to be written, then stop.
  auto timer = std::make_shared<asio::steady_timer>(io_, std::chrono::milliseconds(200));
  timer->async_wait([this, timer](const boost::system::error_code&) { io_.stop(); });
}

std::function<void(json)> Server::replier(Session& s) {
  std::weak_ptr<Session> weak = s.shared_from_this();
  auto* io = &io_;
  return [weak, io](json message) {
    asio::post(*io, [weak, message = std::move(message)] {
      if (auto session = weak.lock()) session->send(message);
    });
  };
}

void Server::broadcast(const std::string& mission, const json& message) {
  const std::string line = protocol::to_line(message);
  for (auto& [serial, s] : sessions_)
    if (s->welcomed && s->mission == mission) s->send_line(line);
}

void Server::notify(const Mission& mission, const std::string& message, const json& extra) {
  const auto snap = mission.snapshot();
  json n = {{"type", "notice"}, {"message", message}, {"tick", snap->tick}, {"t", snap->t_s}};
  n.update(extra);
  broadcast(mission.name(), n);
}

// ---- fan-out ----------------------------------------------------------------------------

json Server::owner_json(const std::string& mission, const std::string& vessel) const {
  const std::string o = owner_of(mission, vessel);
  return o.empty() ? json(nullptr) : json(o);
}

json Server::state_message(const std::string& mission, const MissionSnapshot& snap,
                           const Subscription& sub) const {
  json vessels = json::array();
  for (const auto& v : snap.vessels) {
    if (!sub.all_vessels &&
        std::find(sub.vessels.begin(), sub.vessels.end(), v.name) == sub.vessels.end())
      continue;
    json record = v;
    // Owners live here, on the io thread, not in the world's snapshot.
    record["owner"] = owner_json(mission, v.name);
    if (!sub.fields.empty()) {
      json filtered = {{"name", v.name}};
      for (const auto& f : sub.fields)
        if (auto it = record.find(f); it != record.end()) filtered[f] = *it;
      record = std::move(filtered);
    }
    vessels.push_back(std::move(record));
  }
  return {{"type", "state"},       {"tick", snap.tick},
          {"t", snap.t_s},         {"mjd", snap.mjd},
          {"warp", snap.warp},     {"warp_requested", snap.warp_requested},
          {"paused", snap.paused}, {"vessels", std::move(vessels)}};
}

/// One snapshot on its way to a mission's sessions, in slices by session serial.
struct Server::FanOut {
  std::shared_ptr<const MissionSnapshot> snap;
  std::map<std::string, std::shared_ptr<const std::string>> encoded;  // by subscription
  std::vector<std::shared_ptr<const std::string>> event_lines;  // events from oldest_unsent on
  std::size_t oldest_unsent = 0;
  std::uint64_t next_serial = 0;  // the first session not yet served
};

void Server::fan_out(Hub& hub, std::shared_ptr<const MissionSnapshot> snap) {
  auto f = std::make_shared<FanOut>();
  const std::string& mission = hub.mission->name();
  const auto& events = *snap->events;
  f->oldest_unsent = events.size();
  for (auto& [serial, s] : sessions_)
    if (s->welcomed && s->mission == mission)
      f->oldest_unsent = std::min(f->oldest_unsent, s->events_sent);
  for (std::size_t i = f->oldest_unsent; i < events.size(); ++i)
    f->event_lines.push_back(
        std::make_shared<const std::string>(protocol::to_line(event_message(events[i]))));
  f->snap = std::move(snap);
  hub.fanning = f;  // an older fan-out still under way stops: this one reaches everyone
  fan_out_slice(hub, f);
}

void Server::fan_out_slice(Hub& hub, const std::shared_ptr<FanOut>& f) {
  // Sixteen sessions take some 0.2 ms to write; a command waits at most about that long.
  constexpr int kSessionsPerSlice = 16;
  const auto now = Clock::now();
  const std::string& mission = hub.mission->name();
  const auto& events = *f->snap->events;
  int served = 0;
  auto it = sessions_.lower_bound(f->next_serial);
  for (; it != sessions_.end() && served < kSessionsPerSlice; ++it) {
    const auto& s = it->second;
    if (!s->welcomed || s->mission != mission || !s->open()) continue;
    ++served;
    for (std::size_t i = std::max(s->events_sent, f->oldest_unsent); i < events.size(); ++i)
      s->send_line(f->event_lines[i - f->oldest_unsent]);
    s->events_sent = std::max(s->events_sent, events.size());
    if (s->subscription) {
      Subscription& sub = *s->subscription;
      if (now >= sub.next_due) {
        auto& line = f->encoded[sub.cache_key];
        if (!line)
          line = std::make_shared<const std::string>(
              protocol::to_line(state_message(mission, *f->snap, sub)));
        s->send_state(line);
        const auto period = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / sub.rate_hz));
        sub.next_due += period;
        if (sub.next_due < now - period) sub.next_due = now + period;  // fell far behind: no burst
      }
    }
    if (s->stalled(now)) s->drop("stalled: it stopped reading");
  }
  if (it == sessions_.end()) {
    if (hub.fanning == f) hub.fanning.reset();
    return;
  }
  f->next_serial = it->first;
  asio::post(io_, [this, &hub, f] {
    if (hub.fanning == f) fan_out_slice(hub, f);
  });
}

// ---- dispatch ---------------------------------------------------------------------------

const std::map<std::string, Server::Handler, std::less<>>& Server::handlers() {
  static const std::map<std::string, Handler, std::less<>> kHandlers = {
      {"hello", &Server::on_hello},
      {"ping", &Server::on_ping},
      {"bye", &Server::on_bye},
      {"list", &Server::on_list},
      {"claim", &Server::on_claim},
      {"release", &Server::on_release},
      {"key", &Server::on_key},
      {"control", &Server::on_control},
      {"subscribe", &Server::on_subscribe},
      {"unsubscribe", &Server::on_unsubscribe},
      {"snapshot", &Server::on_snapshot},
      {"hud", &Server::on_hud},
      {"help", &Server::on_help},
      {"warp", &Server::on_warp},
      {"pause", &Server::on_pause},
      {"resume", &Server::on_resume},
      {"save", &Server::on_save},
      {"load", &Server::on_load},
      {"open", &Server::on_open},
      {"stats", &Server::on_stats},
      {"render", &Server::on_render},
      {"history", &Server::on_history},
      {"spawn", &Server::on_spawn},
      {"delete", &Server::on_delete},
      {"weather", &Server::on_weather},
      {"profile", &Server::on_profile},
      {"crew", &Server::on_crew},
      {"crew_add", &Server::on_crew_add},
      {"eva", &Server::on_eva},
      {"board", &Server::on_board},
      {"transfer", &Server::on_transfer},
      {"catalogue", &Server::on_catalogue},
      {"cargo", &Server::on_cargo},
      {"cargo_add", &Server::on_cargo_add},
      {"grapple", &Server::on_grapple},
      {"cargo_release", &Server::on_cargo_release},
      {"cargo_draw", &Server::on_cargo_draw},
      {"cargo_unpack", &Server::on_cargo_unpack},
  };
  return kHandlers;
}

void Server::on_line(Session& s, std::string_view line) {
  json id = nullptr;
  try {
    const json m = protocol::parse_line(line);
    id = protocol::message_id(m);
    protocol::require_string(m, "type", 32);
    dispatch(s, m, id);
  } catch (const ProtocolError& e) {
    s.send(protocol::error_reply(id, e.code, e.what()));
  } catch (const std::exception& e) {
    log(LogLevel::Error, "client ", s.remote(), ": handler failed: ", e.what());
    s.send(protocol::error_reply(id, ErrorCode::Internal,
                                 std::string("the server failed: ") + e.what()));
  }
}

void Server::dispatch(Session& s, const json& m, const json& id) {
  const auto& type = m.at("type").get_ref<const std::string&>();
  const auto& table = handlers();
  auto it = table.find(type);
  if (it == table.end()) {
    std::string names;
    for (const auto& [n, h] : table) names += (names.empty() ? "" : ", ") + n;
    throw ProtocolError(ErrorCode::UnknownType,
                        "unknown message type '" + type + "'; the types are " + names);
  }
  if (!s.welcomed && type != "hello" && type != "ping" && type != "bye")
    throw ProtocolError(ErrorCode::HelloRequired, "send hello first");
  (this->*(it->second))(s, m, id);
}

void Server::on_closed(Session& s) {
  auto it = sessions_.find(s.serial());
  if (it == sessions_.end()) return;
  auto keep = it->second;  // the session outlives its entry until this returns
  sessions_.erase(it);
  if (!s.welcomed) return;
  bool has_claims = false;
  for (const auto& [vessel, token] : claims_[s.mission])
    has_claims = has_claims || token == s.token;
  if (has_claims && !s.said_bye && !shutting_down_) {
    held_[s.token] = {s.name, s.mission, s.role,
                      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(options_.claim_grace_s))};
    log(LogLevel::Info, "client ", s.name, " left; its claims are held ", options_.claim_grace_s,
        " s for resume");
  } else {
    release_claims(s.token, s.mission, "released");
    owner_names_.erase(s.token);
  }
  if (s.warp_vote) count_warp_votes(s.mission);
}

// ---- checks -----------------------------------------------------------------------------

Mission& Server::mission_of(const Session& s) {
  Mission* m = find_mission(s.mission);
  if (!m) throw ProtocolError(ErrorCode::UnknownMission, "mission '" + s.mission + "' is gone");
  return *m;
}

std::shared_ptr<const MissionSnapshot> Server::snapshot_of(const Session& s) {
  return mission_of(s).snapshot();
}

const protocol::VesselReport& Server::vessel_in(const MissionSnapshot& snap,
                                                const std::string& name) {
  if (const auto* v = snap.find(name)) return *v;
  std::vector<std::string> names;
  for (const auto& v : snap.vessels) names.push_back(v.name);
  throw ProtocolError(ErrorCode::UnknownVessel,
                      "no vessel '" + name + "' in this mission; there are: " + joined(names));
}

void Server::require_admin(const Session& s, std::string_view what) {
  if (s.role != Role::Admin)
    throw ProtocolError(ErrorCode::Forbidden,
                        std::string(what) + " is for the admin (hello with the admin token)");
}

std::string Server::owner_of(const std::string& mission, const std::string& vessel) const {
  auto m = claims_.find(mission);
  if (m == claims_.end()) return {};
  auto v = m->second.find(vessel);
  if (v == m->second.end()) return {};
  auto n = owner_names_.find(v->second);
  return n == owner_names_.end() ? std::string("?") : n->second;
}

void Server::require_commander(const Session& s, const std::string& vessel) {
  if (s.role == Role::Admin) return;
  if (s.role == Role::Observer)
    throw ProtocolError(ErrorCode::Forbidden, "observers cannot command vessels");
  const auto& claims = claims_[s.mission];
  auto it = claims.find(vessel);
  if (it == claims.end())
    throw ProtocolError(ErrorCode::NotOwner,
                        "vessel '" + vessel + "' is not yours: claim it first");
  if (it->second != s.token)
    throw ProtocolError(ErrorCode::NotOwner,
                        "vessel '" + vessel + "' is owned by " + owner_of(s.mission, vessel));
}

void Server::release_claims(const std::string& token, const std::string& mission,
                            std::string_view event) {
  auto& claims = claims_[mission];
  const Mission* m = find_mission(mission);
  const auto snap = m ? m->snapshot() : nullptr;
  const std::string owner = owner_names_.count(token) ? owner_names_[token] : std::string("?");
  for (auto it = claims.begin(); it != claims.end();) {
    if (it->second != token) {
      ++it;
      continue;
    }
    json e = {{"type", "event"}, {"vessel", it->first}, {"event", event}, {"owner", owner}};
    if (snap) {
      e["t"] = snap->t_s;
      e["tick"] = snap->tick;
    }
    it = claims.erase(it);
    broadcast(mission, e);
  }
}

void Server::count_warp_votes(const std::string& mission) {
  if (!options_.warp_vote) return;
  int pilots = 0, votes = 0;
  double factor = options_.mission.max_warp;
  for (const auto& [serial, s] : sessions_) {
    if (!s->welcomed || s->mission != mission || s->role != Role::Pilot) continue;
    ++pilots;
    if (s->warp_vote) {
      ++votes;
      factor = std::min(factor, *s->warp_vote);
    }
  }
  if (pilots == 0 || votes < pilots) return;
  Mission* m = find_mission(mission);
  if (!m) return;
  m->submit({SetWarp{factor}, "every pilot", {}});
  for (auto& [serial, s] : sessions_)
    if (s->mission == mission) s->warp_vote.reset();
  notify(*m, "every pilot voted: warp " + json(factor).dump(), {{"warp", factor}});
}

}  // namespace drm1::server
