// One handler per client message type: validate everything first, then act. A handler that
// throws ProtocolError has changed nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "protocol/wire.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/render_service.hpp"
#include "server/command_json.hpp"
#include "server/command_reply.hpp"
#include "server/log.hpp"
#include "server/render_gateway.hpp"
#include "server/runner.hpp"
#include "server/server.hpp"
#include "world/gnc/hud.hpp"
#include "world/mars/sites.hpp"
#include "world/scenario/scenario_world.hpp"
#include "world/world.hpp"

namespace drm1::server {

using protocol::ErrorCode;
using protocol::ProtocolError;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kServerVersion = "drm1-server 0.2.0";

std::string random_token() {
  std::random_device rd;
  std::uniform_int_distribution<std::uint64_t> d;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(d(rd)),
                static_cast<unsigned long long>(d(rd)));
  return buf;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

json hud_json(const HudPanel& p) {
  json rows = json::array();
  for (const auto& row : p.rows) {
    json r = json::array();
    for (const auto& f : row)
      r.push_back({{"label", f.label}, {"key", f.key}, {"value", f.value}, {"text", f.text}});
    rows.push_back(std::move(r));
  }
  return {{"page", p.page},
          {"title", p.title},
          {"header", p.header},
          {"rows", std::move(rows)},
          {"footer", p.footer}};
}

const KeyHelp* find_key(const KeyTable& table, const KeyPress& k) {
  for (const auto& h : table)
    if (h.key == k.key && h.shift == k.shift && h.ctrl == k.ctrl) return &h;
  return nullptr;
}

std::string key_label(const KeyHelp& h) {
  return std::string(h.ctrl ? "ctrl+" : "") + (h.shift ? "shift+" : "") + h.key;
}

json keys_json(const KeyTable& table) {
  json keys = json::array();
  for (const auto& h : table)
    keys.push_back(
        {{"key", h.key}, {"shift", h.shift}, {"ctrl", h.ctrl}, {"description", h.description}});
  return keys;
}

/// `vessels` and `fields` of subscribe and snapshot, checked against the mission now.
Subscription read_selection(const json& m, const MissionSnapshot& snap, bool vessels_required) {
  Subscription sub;
  auto vessels = protocol::optional_string_list(m, "vessels", 256);
  if (!vessels && vessels_required)
    throw ProtocolError(ErrorCode::MissingField, "missing field 'vessels' ([\"*\"] or names)");
  sub.all_vessels = !vessels || (vessels->size() == 1 && (*vessels)[0] == "*");
  if (!sub.all_vessels) {
    for (const auto& name : *vessels)
      if (!snap.find(name))
        throw ProtocolError(ErrorCode::UnknownVessel, "no vessel '" + name + "' in this mission");
    sub.vessels = *vessels;
  }
  if (auto fields = protocol::optional_string_list(m, "fields", 64)) {
    const auto& known = protocol::vessel_field_names();
    for (const auto& f : *fields)
      if (std::find(known.begin(), known.end(), f) == known.end()) {
        std::string names;
        for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
        throw ProtocolError(ErrorCode::BadValue,
                            "unknown field '" + f + "'; the fields are " + names);
      }
    sub.fields = *fields;
  }
  std::string key = sub.all_vessels ? "*" : "";
  for (const auto& v : sub.vessels) key += v + ",";
  key += "|";
  for (const auto& f : sub.fields) key += f + ",";
  sub.cache_key = key;
  return sub;
}

json snapshot_header(const MissionSnapshot& snap) {
  return {{"tick", snap.tick},
          {"t", snap.t_s},
          {"mjd", snap.mjd},
          {"warp", snap.warp},
          {"warp_requested", snap.warp_requested},
          {"paused", snap.paused}};
}

}  // namespace

std::vector<std::string> Server::message_types() {
  std::vector<std::string> out;
  for (const auto& [name, h] : handlers()) out.push_back(name);
  return out;
}

void Server::on_hello(Session& s, const json& m, const json& id) {
  if (s.welcomed)
    throw ProtocolError(ErrorCode::AlreadyWelcomed, "this connection has already said hello");
  const auto version = protocol::require_integer(m, "protocol", 0, 1000000);
  if (version != protocol::kProtocolVersion)
    throw ProtocolError(ErrorCode::BadProtocol, "this server speaks protocol " +
                                                    std::to_string(protocol::kProtocolVersion));
  const std::string name = protocol::require_string(m, "name", 64);
  const std::string mission_name =
      protocol::optional_string(m, "mission", 64)
          .value_or(hubs_.empty() ? std::string() : hubs_.front()->mission->name());
  Mission* mission = find_mission(mission_name);
  if (!mission) throw ProtocolError(ErrorCode::UnknownMission, "no mission '" + mission_name + "'");
  std::optional<Role> asked;
  if (auto r = protocol::optional_string(m, "role", 16)) {
    asked = role_from_string(*r);
    if (!asked) throw ProtocolError(ErrorCode::BadValue, "field 'role' must be observer or pilot");
  }
  const auto given_token = protocol::optional_string(m, "token", 1024);
  const bool operator_token = given_token && !options_.admin_token.empty() &&
                              constant_time_equal(*given_token, options_.admin_token);
  Role role = Role::Pilot;
  if (options_.users) {
    // A user is who its token says: it may ask for a lower role than its own, never a higher
    // one. The server's admin token stays the operator's way in.
    const User* user = given_token ? options_.users->verify(name, *given_token) : nullptr;
    if (!user && !operator_token)
      throw ProtocolError(ErrorCode::BadToken,
                          given_token ? "no user '" + name + "' with that token on this server"
                                      : "this server admits its users only: give 'token'");
    const Role granted = user ? user->role : Role::Admin;
    role = asked.value_or(granted);
    if (role > granted)
      throw ProtocolError(ErrorCode::Forbidden,
                          "user '" + name + "' may be at most " + std::string(to_string(granted)));
  } else if (given_token) {
    if (!operator_token)
      throw ProtocolError(ErrorCode::BadToken, "that is not this server's admin token");
    role = Role::Admin;
  } else if (asked == Role::Admin) {
    throw ProtocolError(ErrorCode::BadToken, "the admin role needs the admin token");
  } else if (asked) {
    role = *asked;
  }
  std::string session_token;
  if (auto resume = protocol::optional_string(m, "resume", 64)) {
    auto it = held_.find(*resume);
    if (it == held_.end() || it->second.mission != mission_name)
      throw ProtocolError(ErrorCode::UnknownSession, "no claims are held for session '" + *resume +
                                                         "' in mission '" + mission_name + "'");
    session_token = *resume;
    held_.erase(it);
  } else if (options_.users) {
    // Claims belong to the user: one who comes back takes up the claims it left held.
    const auto held = std::find_if(held_.begin(), held_.end(), [&](const auto& h) {
      return h.second.name == name && h.second.mission == mission_name;
    });
    if (held != held_.end()) {
      session_token = held->first;
      held_.erase(held);
    }
  }
  if (session_token.empty()) session_token = random_token();
  s.welcomed = true;
  s.name = name;
  s.role = role;
  s.mission = mission_name;
  s.token = session_token;
  owner_names_[session_token] = name;
  const auto snap = mission->snapshot();
  s.events_sent = snap->events->size();
  json vessels = json::array(), claims = json::array();
  for (const auto& v : snap->vessels) vessels.push_back(v.name);
  for (const auto& [vessel, token] : claims_[mission_name])
    if (token == session_token) claims.push_back(vessel);
  json w = {{"type", "welcome"},          {"protocol", protocol::kProtocolVersion},
            {"server", kServerVersion},   {"session", session_token},
            {"role", to_string(role)},    {"mission", mission_name},
            {"tick", snap->tick},         {"t", snap->t_s},
            {"mjd", snap->mjd},           {"tick_hz", mission->options().tick_hz},
            {"dt_s", snap->dt_s},         {"vessels", std::move(vessels)},
            {"claims", std::move(claims)}};
  if (!id.is_null()) w["id"] = id;
  s.send(w);
  log(LogLevel::Info, "client ", s.remote(), " is ", name, " (", to_string(role), ") in mission ",
      mission_name);
}

void Server::on_ping(Session& s, const json&, const json& id) {
  json p = {{"type", "pong"},
            {"server_time_ms", std::chrono::duration_cast<std::chrono::milliseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count()}};
  if (Mission* mission = s.welcomed ? find_mission(s.mission)
                                    : (hubs_.empty() ? nullptr : hubs_.front()->mission.get())) {
    const auto snap = mission->snapshot();
    p["tick"] = snap->tick;
    p["t"] = snap->t_s;
  }
  if (!id.is_null()) p["id"] = id;
  s.send(p);
}

void Server::on_bye(Session& s, const json&, const json& id) {
  s.said_bye = true;
  if (s.welcomed) release_claims(s.token, s.mission, "released");
  s.send(protocol::ok_reply(id));
  s.disconnect("bye", "goodbye");
}

void Server::on_list(Session& s, const json&, const json& id) {
  const auto snap = snapshot_of(s);
  json vessels = json::array();
  for (const auto& v : snap->vessels) {
    // The relations as the state record has them (one encoding of them, in protocol).
    const json full = v;
    vessels.push_back({{"name", v.name},
                       {"id", v.id},
                       {"class", v.class_name},
                       {"status", v.status},
                       {"owner", owner_json(s.mission, v.name)},
                       {"attached_to", full["attached_to"]},
                       {"docked", full["docked"]},
                       {"site", full["site"]}});
  }
  json bases = json::array();
  for (const auto& site : mars::known_sites()) {
    json members = json::array();
    for (const auto& v : snap->vessels)
      if (v.status == "landed" && mars::base_at(v.lon_deg, v.lat_deg) == &site)
        members.push_back(v.name);
    bases.push_back({{"name", site.name},
                     {"lon_deg", site.lon_deg},
                     {"lat_deg", site.lat_deg},
                     {"elevation_m", site.elevation_m},
                     {"radius_m", mars::kBaseRadiusM},
                     {"vessels", std::move(members)}});
  }
  json missions = json::array();
  for (const auto& h : hubs_) missions.push_back(h->mission->name());
  json r = protocol::ok_reply(id);
  r.update(snapshot_header(*snap));
  r["vessels"] = std::move(vessels);
  r["bases"] = std::move(bases);
  r["missions"] = std::move(missions);
  s.send(r);
}

void Server::on_claim(Session& s, const json& m, const json& id) {
  const std::string vessel = protocol::require_string(m, "vessel", 128);
  if (s.role == Role::Observer)
    throw ProtocolError(ErrorCode::Forbidden, "observers cannot claim vessels");
  const auto snap = snapshot_of(s);
  vessel_in(*snap, vessel);
  auto& claims = claims_[s.mission];
  if (auto it = claims.find(vessel); it != claims.end() && it->second != s.token)
    throw ProtocolError(ErrorCode::Claimed,
                        "vessel '" + vessel + "' is claimed by " + owner_of(s.mission, vessel));
  const bool fresh = !claims.count(vessel);
  claims[vessel] = s.token;
  json r = protocol::ok_reply(id);
  r["vessel"] = vessel;
  r["owner"] = s.name;
  s.send(r);
  if (fresh)
    broadcast(s.mission, {{"type", "event"},
                          {"vessel", vessel},
                          {"event", "claimed"},
                          {"owner", s.name},
                          {"t", snap->t_s},
                          {"tick", snap->tick}});
}

void Server::on_release(Session& s, const json& m, const json& id) {
  const std::string vessel = protocol::require_string(m, "vessel", 128);
  const auto snap = snapshot_of(s);
  vessel_in(*snap, vessel);
  auto& claims = claims_[s.mission];
  auto it = claims.find(vessel);
  if (it == claims.end())
    throw ProtocolError(ErrorCode::NotOwner, "vessel '" + vessel + "' is not claimed");
  if (it->second != s.token && s.role != Role::Admin)
    throw ProtocolError(ErrorCode::NotOwner,
                        "vessel '" + vessel + "' is owned by " + owner_of(s.mission, vessel));
  const std::string owner = owner_of(s.mission, vessel);
  claims.erase(it);
  json r = protocol::ok_reply(id);
  r["vessel"] = vessel;
  s.send(r);
  broadcast(s.mission, {{"type", "event"},
                        {"vessel", vessel},
                        {"event", "released"},
                        {"owner", owner},
                        {"t", snap->t_s},
                        {"tick", snap->tick}});
}

void Server::on_key(Session& s, const json& m, const json& id) {
  const KeyCommand command = key_command_from_json(m);
  const std::string& vessel = command.vessel;
  const KeyPress& key = command.key;
  const auto snap = snapshot_of(s);
  const auto& report = vessel_in(*snap, vessel);
  if (!is_valid_key_name(key.key))
    throw ProtocolError(ErrorCode::UnknownKey, not_a_key_name(key.key));
  const auto table = snap->keys_by_class->find(report.class_name);
  if (table == snap->keys_by_class->end() || !find_key(table->second, key)) {
    std::string names;
    if (table != snap->keys_by_class->end())
      for (const auto& h : table->second) names += (names.empty() ? "" : " ") + key_label(h);
    throw ProtocolError(ErrorCode::UnknownKey, "a " + report.class_name + " has no key '" +
                                                   key_label({key.key, key.shift, key.ctrl, {}}) +
                                                   "'; its keys: " + names);
  }
  require_commander(s, vessel);
  auto reply = replier(s);
  const std::string label = key_label({key.key, key.shift, key.ctrl, {}});
  submit_with_ok(s, mission_of(s),
                 {command, s.name,
                  [vessel, label, reply, ref = id](AppliedCommand a) {
                    const auto& r = std::get<CommandOutcome>(a.result);
                    reply({{"type", "key_applied"},
                           {"ref", ref},
                           {"vessel", vessel},
                           {"key", label},
                           {"tick", a.tick},
                           {"t", a.t_s},
                           {"accepted", r.accepted},
                           {"message", r.message}});
                  }},
                 protocol::ok_reply(id));
}

std::int64_t Server::submit_with_ok(Session& s, Mission& mission, QueuedCommand command, json ok) {
  if (!mission.acknowledges_on_disk()) {
    const std::int64_t tick = mission.submit(std::move(command));
    ok["tick"] = tick;
    s.send(ok);
    return tick;
  }
  return mission.submit(std::move(command),
                        [reply = replier(s), ok = std::move(ok)](std::int64_t tick) mutable {
                          ok["tick"] = tick;
                          reply(std::move(ok));
                        });
}

void Server::on_control(Session& s, const json& m, const json& id) {
  ControlCommand command = control_command_from_json(m);
  vessel_in(*snapshot_of(s), command.vessel);
  require_commander(s, command.vessel);
  if (command.wind_profile) {
    // A profile may be refused where the world holds it (a rocket's samples, the class): the
    // reply waits for the tick that applies it.
    std::string name = command.vessel;
    mission_of(s).submit(
        {std::move(command), s.name, vessel_reply(replier(s), id, std::move(name), nullptr)});
    return;
  }
  submit_with_ok(s, mission_of(s), {std::move(command), s.name, {}}, protocol::ok_reply(id));
}

void Server::on_spawn(Session& s, const json& m, const json& id) {
  require_admin(s, "spawn");
  SpawnCommand command = spawn_command_from_json(m);
  std::string name = command.name;
  // `id` answers a request's own id as every reply does; the vessel's id is `vessel_id`, and
  // `id` too when the request had none.
  const auto with_id = [](json& ok, const CommandOutcome& r, const json& request_id) {
    ok["vessel_id"] = r.vessel_id;
    if (request_id.is_null()) ok["id"] = r.vessel_id;
  };
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(name), with_id)});
}

void Server::on_delete(Session& s, const json& m, const json& id) {
  require_admin(s, "delete");
  DeleteCommand command = delete_command_from_json(m);
  vessel_in(*snapshot_of(s), command.vessel);
  // Claims on it end with it: a later vessel of the same name starts unclaimed.
  claims_[s.mission].erase(command.vessel);
  std::string name = command.vessel;
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(name), nullptr)});
}

void Server::on_subscribe(Session& s, const json& m, const json& id) {
  const auto snap = snapshot_of(s);
  Subscription sub = read_selection(m, *snap, true);
  const double asked = protocol::require_number(m, "rate", 0.1, 1000.0);
  sub.rate_hz = std::min(asked, mission_of(s).options().tick_hz);
  // Spread subscribers over the period (a golden-ratio sequence by session): clients that
  // subscribe together must not all fall due on one tick, which would write to every socket
  // at once and hold back the commands that arrive meanwhile.
  const double phase = std::fmod(static_cast<double>(s.serial()) * 0.6180339887498949, 1.0);
  sub.next_due = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(phase / sub.rate_hz));
  s.subscription = std::move(sub);
  json r = protocol::ok_reply(id);
  r["rate"] = s.subscription->rate_hz;
  s.send(r);
}

void Server::on_unsubscribe(Session& s, const json&, const json& id) {
  s.subscription.reset();
  s.send(protocol::ok_reply(id));
}

void Server::on_snapshot(Session& s, const json& m, const json& id) {
  const auto snap = snapshot_of(s);
  const Subscription sel = read_selection(m, *snap, false);
  json body = state_message(s.mission, *snap, sel);
  body["type"] = "ok";
  if (!id.is_null()) body["id"] = id;
  s.send(body);
}

void Server::on_hud(Session& s, const json& m, const json& id) {
  const std::string vessel = protocol::require_string(m, "vessel", 128);
  vessel_in(*snapshot_of(s), vessel);
  auto reply = replier(s);
  mission_of(s).submit({HudRequest{vessel}, s.name, [vessel, reply, id](AppliedCommand a) {
                          const auto& hud = std::get<HudResult>(a.result);
                          if (!hud.has_hud) {
                            reply(protocol::error_reply(
                                id,
                                hud.vessel_found ? ErrorCode::BadValue : ErrorCode::UnknownVessel,
                                hud.vessel_found ? "a " + hud.class_name + " has no HUD"
                                                 : "vessel '" + vessel + "' is gone"));
                            return;
                          }
                          json panels = json::array();
                          std::string text;
                          for (const auto& p : hud.panels) {
                            panels.push_back(hud_json(p));
                            text += format_hud(p);
                          }
                          json r = protocol::ok_reply(id);
                          r["vessel"] = vessel;
                          r["tick"] = a.tick;
                          r["t"] = a.t_s;
                          r["panels"] = std::move(panels);
                          r["text"] = std::move(text);
                          reply(std::move(r));
                        }});
}

void Server::on_help(Session& s, const json& m, const json& id) {
  json r = protocol::ok_reply(id);
  if (auto vessel = protocol::optional_string(m, "vessel", 128)) {
    const auto snap = snapshot_of(s);
    const auto& report = vessel_in(*snap, *vessel);
    r["vessel"] = *vessel;
    r["class"] = report.class_name;
    auto it = snap->keys_by_class->find(report.class_name);
    r["keys"] = it == snap->keys_by_class->end() ? json::array() : keys_json(it->second);
  } else {
    r["messages"] = message_types();
  }
  s.send(r);
}

void Server::on_warp(Session& s, const json& m, const json& id) {
  const double factor = protocol::require_number(m, "factor", 0.1, options_.mission.max_warp);
  Mission& mission = mission_of(s);
  json r = protocol::ok_reply(id);
  r["requested"] = factor;
  if (s.role == Role::Admin) {
    r["effective"] = mission.snapshot()->warp;
    submit_with_ok(s, mission, {SetWarp{factor}, s.name, {}}, r);
    notify(mission, s.name + " set warp " + json(factor).dump(), {{"warp", factor}});
    return;
  }
  if (!options_.warp_vote || s.role != Role::Pilot)
    throw ProtocolError(ErrorCode::Forbidden,
                        options_.warp_vote
                            ? "observers do not vote on warp"
                            : "warp is for the admin (this server has no --warp-vote)");
  s.warp_vote = factor;
  int pilots = 0, votes = 0;
  for (const auto& [serial, other] : sessions_)
    if (other->welcomed && other->mission == s.mission && other->role == Role::Pilot) {
      ++pilots;
      votes += other->warp_vote ? 1 : 0;
    }
  r["votes"] = votes;
  r["voters"] = pilots;
  r["effective"] = mission.snapshot()->warp;
  s.send(r);
  count_warp_votes(s.mission);
}

void Server::set_paused(Session& s, const json& id, bool paused) {
  require_admin(s, paused ? "pause" : "resume");
  Mission& mission = mission_of(s);
  json r = protocol::ok_reply(id);
  r["paused"] = paused;
  submit_with_ok(s, mission, {SetPaused{paused}, s.name, {}}, r);
  notify(mission, s.name + (paused ? " paused the mission" : " resumed the mission"),
         {{"paused", paused}});
}

void Server::on_pause(Session& s, const json&, const json& id) {
  set_paused(s, id, true);
}

void Server::on_resume(Session& s, const json&, const json& id) {
  set_paused(s, id, false);
}

void Server::on_save(Session& s, const json& m, const json& id) {
  require_admin(s, "save");
  const std::string name = protocol::require_string(m, "name", 64);
  if (!protocol::is_safe_name(name))
    throw ProtocolError(ErrorCode::BadName, "save names are 1-64 of A-Z a-z 0-9 _ -");
  if (options_.state_dir.empty())
    throw ProtocolError(ErrorCode::Forbidden, "this server runs without --state-dir");
  auto reply = replier(s);
  mission_of(s).submit(
      {SaveMission{name}, s.name, [name, reply, id](AppliedCommand a) {
         const auto& saved = std::get<SaveResult>(a.result);
         if (!saved.error.empty()) {
           reply(protocol::error_reply(id, ErrorCode::Internal, "save failed: " + saved.error));
           return;
         }
         json r = protocol::ok_reply(id);
         r["name"] = name;
         r["file"] = saved.file.filename().string();
         r["tick"] = a.tick;
         reply(std::move(r));
       }});
}

void Server::on_load(Session& s, const json& m, const json& id) {
  require_admin(s, "load");
  const std::string name = protocol::require_string(m, "name", 64);
  if (!protocol::is_safe_name(name))
    throw ProtocolError(ErrorCode::BadName, "save names are 1-64 of A-Z a-z 0-9 _ -");
  Mission& mission = mission_of(s);
  const auto path = mission.options().save_dir / (name + ".scn");
  if (mission.options().save_dir.empty() || !std::filesystem::is_regular_file(path))
    throw ProtocolError(ErrorCode::NotFound,
                        "mission '" + s.mission + "' has no save named '" + name + "'");
  // Parse and build here, off the tick thread; a bad file is refused before the mission sees it.
  std::unique_ptr<World> world;
  scenario::ScenarioDoc doc;
  try {
    doc = scenario::parse_scenario(read_text_file(path.string()), path.filename().string());
    world = scenario::build_world(doc, path.filename().string());
  } catch (const scenario::ScenarioError& e) {
    throw ProtocolError(ErrorCode::ScenarioError, e.what());
  }
  json r = protocol::ok_reply(id);
  r["name"] = name;
  const std::int64_t tick = submit_with_ok(
      s, mission, {LoadWorld{name, std::move(world), std::move(doc)}, s.name, {}}, r);
  notify(mission, s.name + " loaded save " + name, {{"tick", tick}});
}

void Server::on_open(Session& s, const json& m, const json& id) {
  require_admin(s, "open");
  const std::string name = protocol::require_string(m, "mission", 64);
  std::string scenario_name = protocol::require_string(m, "scenario", 68);
  if (scenario_name.size() > 4 && scenario_name.ends_with(".scn"))
    scenario_name.resize(scenario_name.size() - 4);
  if (!protocol::is_safe_name(name) || !protocol::is_safe_name(scenario_name))
    throw ProtocolError(ErrorCode::BadName,
                        "mission and scenario names are 1-64 of A-Z a-z 0-9 _ -");
  if (find_mission(name))
    throw ProtocolError(ErrorCode::BadValue, "mission '" + name + "' exists already");
  if (options_.state_dir.empty())
    throw ProtocolError(ErrorCode::Forbidden, "this server runs without --state-dir");
  const auto path = options_.state_dir / "scenarios" / (scenario_name + ".scn");
  if (!std::filesystem::is_regular_file(path))
    throw ProtocolError(ErrorCode::NotFound, "no scenario '" + scenario_name +
                                                 ".scn' in the state directory's scenarios/");
  std::unique_ptr<Mission> mission;
  try {
    mission = make_mission(name, path, false);
  } catch (const scenario::ScenarioError& e) {
    throw ProtocolError(ErrorCode::ScenarioError, e.what());
  }
  add_mission(std::move(mission));
  json r = protocol::ok_reply(id);
  r["mission"] = name;
  s.send(r);
}

void Server::on_stats(Session& s, const json& m, const json& id) {
  Mission& mission = mission_of(s);
  std::size_t window = SIZE_MAX;
  if (m.contains("window"))
    window = static_cast<std::size_t>(protocol::require_integer(m, "window", 1, 1000000));
  const TickStats st = mission.tick_stats(window);
  std::uint64_t bytes = 0;
  for (const auto& [serial, other] : sessions_) bytes += other->bytes_sent();
  json r = protocol::ok_reply(id);
  r.update(snapshot_header(*mission.snapshot()));
  r["tick_hz"] = mission.options().tick_hz;
  r["ticks"] = st.ticks;
  r["overruns"] = st.overruns;
  r["dropped_sim_s"] = st.dropped_sim_s;
  r["tick_ms"] = {
      {"p50", st.p50_ms}, {"p99", st.p99_ms}, {"max", st.max_ms}, {"window", st.window}};
  r["tick_cpu_ms"] = {{"p50", st.cpu_p50_ms}, {"p99", st.cpu_p99_ms}};
  r["clients"] = sessions_.size();
  r["bytes_sent"] = bytes;
  s.send(r);
}

void Server::on_render(Session& s, const json& m, const json& id) {
  answer_render(mission_of(s), s.name, m, id, replier(s));
}

void Server::answer_render(Mission& mission, const std::string& sender, const json& m,
                           const json& id, std::function<void(json)> reply) {
  const auto snap = mission.snapshot();
  render::RenderJob job;
  job.width =
      m.contains("width")
          ? static_cast<int>(protocol::require_integer(m, "width", 16, render::kMaxImageWidth))
          : 640;
  job.height =
      m.contains("height")
          ? static_cast<int>(protocol::require_integer(m, "height", 16, render::kMaxImageHeight))
          : 480;
  job.hud = protocol::optional_bool(m, "hud", false);
  render::CameraRequest& cam = job.camera;
  if (auto it = m.find("camera"); it != m.end()) {
    if (!it->is_object())
      throw ProtocolError(ErrorCode::BadType,
                          "field 'camera' must be an object {mode, vessel?, ...}");
    const std::string mode = protocol::require_string(*it, "mode", 16);
    const auto parsed = render::parse_camera_mode(mode);
    if (!parsed)
      throw ProtocolError(ErrorCode::BadValue,
                          "camera mode must be chase, target, ground, orbit or free");
    cam.mode = *parsed;
    cam.vessel = protocol::optional_string(*it, "vessel", 128)
                     .value_or(protocol::optional_string(m, "vessel", 128).value_or(""));
    cam.base = protocol::optional_string(*it, "base", 128).value_or("");
    cam.fov_deg = protocol::optional_number(*it, "fov_deg", 0.0, 170.0).value_or(0.0);
    cam.distance_m = protocol::optional_number(*it, "distance_m", 0.0, 1e7).value_or(0.0);
    if (cam.mode == render::CameraRequest::Mode::Free) {
      const auto pos = protocol::optional_vector(*it, "position_N", 3, -1e9, 1e9);
      const auto look = protocol::optional_vector(*it, "look_at_N", 3, -1e9, 1e9);
      if (!pos || !look)
        throw ProtocolError(ErrorCode::MissingField,
                            "a free camera needs position_N and look_at_N [x,y,z] in metres");
      cam.position_N = Vec3((*pos)[0], (*pos)[1], (*pos)[2]);
      cam.look_at_N = Vec3((*look)[0], (*look)[1], (*look)[2]);
    }
  } else {
    cam.mode = render::CameraRequest::Mode::Chase;
    cam.vessel = protocol::require_string(m, "vessel", 128);
  }
  if (!cam.vessel.empty())
    vessel_in(*snap, cam.vessel);
  else if (cam.mode != render::CameraRequest::Mode::Free)
    throw ProtocolError(ErrorCode::MissingField, "this camera follows a vessel: give 'vessel'");
  if (render_->full())
    throw ProtocolError(ErrorCode::Busy, "the renderer has " +
                                             std::to_string(options_.render_queue) +
                                             " pictures to draw: ask again shortly");
  RenderGateway* gateway = render_.get();
  std::string hud_for = job.hud ? cam.vessel : std::string();
  auto shared_job = std::make_shared<const render::RenderJob>(std::move(job));
  // The tick thread captures the scene; the sink only hands it to the render thread.
  mission.submit({RenderRequest{std::move(shared_job), std::move(hud_for)}, sender,
                  [gateway, id, reply](AppliedCommand a) {
                    auto& capture = std::get<RenderCapture>(a.result);
                    gateway->draw(std::move(capture.scene), *capture.job, id, reply);
                  }});
}

}  // namespace drm1::server
