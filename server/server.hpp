// The mission server: the listener, the missions it hosts, who is connected, who owns which
// vessel, and the handlers that turn protocol messages into mission commands. Everything here
// runs on the io thread; missions tick on their own threads and talk back through posts.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/asio.hpp"
#include "server/history.hpp"
#include "server/mission.hpp"
#include "server/session.hpp"
#include "server/tls.hpp"
#include "server/users.hpp"

namespace drm1::server {

class RenderGateway;
class HttpGateway;

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 7777;  // 0: any free port (tests)
  std::string admin_token;     // empty: nobody can be admin
  /// Set: every `hello` must carry its user's token, and claims belong to users (--users-file).
  std::shared_ptr<const UserTable> users;
  /// Both set: the TCP port speaks TLS (PEM files; --tls-cert, --tls-key).
  std::filesystem::path tls_cert, tls_key;
  std::filesystem::path state_dir;
  int max_clients = 256;
  bool warp_vote = false;
  double claim_grace_s = 60.0;
  SessionLimits limits;
  std::size_t render_queue = 4;  // pictures waiting or being drawn before `busy`
  /// The HTTP port (/ws, /history, /render) on `host`; 0 with `http` set: any free port (tests).
  bool http = false;
  unsigned short http_port = 0;
  /// Served at `/` on the HTTP port when it holds an index.html (the browser application);
  /// empty, or without one: `/` answers the JSON index of the routes.
  std::filesystem::path web_root;
  HistoryOptions history;  // each mission's telemetry history (in its state folder, if any)
  MissionOptions mission;  // template for every mission (save_dir is set per mission)
};

/// A disconnected client's claims, kept for `resume` until `expires`.
struct HeldSession {
  std::string name;
  std::string mission;
  Role role = Role::Observer;
  std::chrono::steady_clock::time_point expires;
};

class Server {
 public:
  Server(asio::io_context& io, ServerOptions options);
  ~Server();

  /// Adds a mission (the first is the default) and starts its tick loop.
  void add_mission(std::unique_ptr<Mission> mission);
  /// Builds a mission from a scenario file, with its save folder under the state directory.
  std::unique_ptr<Mission> make_mission(const std::string& name,
                                        const std::filesystem::path& scenario, bool resume);
  /// Binds and starts accepting. Throws boost::system::system_error when it cannot bind.
  void listen();
  unsigned short port() const { return bound_port_; }
  const ServerOptions& options() const { return options_; }
  /// The bound HTTP port; 0 when there is none.
  unsigned short http_port() const;
  /// Says goodbye to every client, stops and saves the missions, then stops the io context.
  void shutdown(std::string_view why);

  Mission* find_mission(std::string_view name);
  /// The client message types, as `help` lists them.
  static std::vector<std::string> message_types();
  std::size_t client_count() const { return sessions_.size(); }
  History* history_of(std::string_view mission);

  // ---- called by sessions -----------------------------------------------------------------
  void on_line(Session& s, std::string_view line);
  void on_closed(Session& s);

  // ---- called by the HTTP gateway (io thread) ---------------------------------------------
  /// The `server_full` refusal when the client limit is reached, else null.
  nlohmann::json refusal_if_full() const;
  /// A client whose connection is ready (a WebSocket after its handshake) joins as over TCP.
  void adopt(std::unique_ptr<Transport> transport);
  /// Answers `m` (a `history` or `render` message, `mission` naming one or the default) as a
  /// session's would be answered; `reply` may be called on any thread.
  void answer_request(const nlohmann::json& m, std::function<void(nlohmann::json)> reply);

 private:
  /// One mission and its link back to the io thread.
  struct FanOut;
  struct Hub {
    std::unique_ptr<Mission> mission;
    std::unique_ptr<History> history;  // written from the tick thread's publish, read by queries
    std::mutex mutex;
    std::shared_ptr<const MissionSnapshot> pending;  // newest snapshot not yet fanned out
    bool posted = false;
    std::shared_ptr<FanOut> fanning;  // the fan-out under way (io thread); a newer one replaces it
  };

  asio::awaitable<void> accept_loop();
  /// A TLS client's handshake, then the session (off the accept loop: a slow peer waits alone).
  asio::awaitable<void> adopt_after_handshake(tcp::socket socket);
  void housekeeping();
  void fan_out(Hub& hub, std::shared_ptr<const MissionSnapshot> snap);
  /// Serves the next few sessions of a fan-out, then yields to the io loop so that commands
  /// which arrived meanwhile are answered between slices, not after every socket is written.
  void fan_out_slice(Hub& hub, const std::shared_ptr<FanOut>& f);
  void broadcast(const std::string& mission, const nlohmann::json& message);
  /// A `notice` to everyone in the mission, stamped with its newest tick; `extra` adds fields.
  void notify(const Mission& mission, const std::string& message,
              const nlohmann::json& extra = nlohmann::json::object());
  /// pause and resume: the admin's, applied at the next tick, announced to the mission.
  void set_paused(Session& s, const nlohmann::json& id, bool paused);
  /// Routes a reply from the tick thread back to a session on the io thread.
  std::function<void(nlohmann::json)> replier(Session& s);
  /// Queues `command` and sends `ok` with its "tick": at once, or, where the mission acknowledges
  /// on disk (`--journal-sync always`), once its journal record is. Returns the tick it applies.
  std::int64_t submit_with_ok(Session& s, Mission& mission, QueuedCommand command,
                              nlohmann::json ok);

  void dispatch(Session& s, const nlohmann::json& m, const nlohmann::json& id);
  using Handler = void (Server::*)(Session&, const nlohmann::json&, const nlohmann::json&);
  static const std::map<std::string, Handler, std::less<>>& handlers();

  void on_hello(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_ping(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_bye(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_list(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_claim(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_release(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_key(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_control(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_subscribe(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_unsubscribe(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_snapshot(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_hud(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_help(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_warp(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_pause(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_resume(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_save(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_load(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_open(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_stats(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_render(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_history(Session&, const nlohmann::json&, const nlohmann::json&);
  /// `render` and `history`, whoever asks (a session, the HTTP gateway).
  void answer_render(Mission& mission, const std::string& sender, const nlohmann::json& m,
                     const nlohmann::json& id, std::function<void(nlohmann::json)> reply);
  void answer_history(Mission& mission, const nlohmann::json& m, const nlohmann::json& id,
                      std::function<void(nlohmann::json)> reply);
  void on_spawn(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_delete(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_weather(Session&, const nlohmann::json&, const nlohmann::json&);  // server_weather.cpp
  void on_profile(Session&, const nlohmann::json&, const nlohmann::json&);  // server_weather.cpp
  // Crew (server_crew.cpp).
  void on_crew(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_crew_add(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_eva(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_board(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_transfer(Session&, const nlohmann::json&, const nlohmann::json&);
  // Cargo (server_cargo.cpp).
  void on_catalogue(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_cargo(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_cargo_add(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_grapple(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_cargo_release(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_cargo_draw(Session&, const nlohmann::json&, const nlohmann::json&);
  void on_cargo_unpack(Session&, const nlohmann::json&, const nlohmann::json&);
  /// Checks that the vessels a crew or cargo action names exist and that the session commands
  /// the one it is done on (server_crew.cpp has who that is), then queues it; the reply names it.
  void submit_action(Session& s, WorldCommand command, const nlohmann::json& id);

  // Checks shared by handlers; each throws ProtocolError.
  Mission& mission_of(const Session& s);
  std::shared_ptr<const MissionSnapshot> snapshot_of(const Session& s);
  const protocol::VesselReport& vessel_in(const MissionSnapshot& snap, const std::string& name);
  void require_admin(const Session& s, std::string_view what);
  void require_commander(const Session& s, const std::string& vessel);
  std::string owner_of(const std::string& mission, const std::string& vessel) const;
  void release_claims(const std::string& session_token, const std::string& mission,
                      std::string_view event);
  void count_warp_votes(const std::string& mission);
  /// A `state` body for `sub`: the vessels and fields asked for, with their owners.
  nlohmann::json state_message(const std::string& mission, const MissionSnapshot& snap,
                               const Subscription& sub) const;
  /// A vessel's owner's name, or null.
  nlohmann::json owner_json(const std::string& mission, const std::string& vessel) const;

  asio::io_context& io_;
  ServerOptions options_;
  tcp::acceptor acceptor_;
  unsigned short bound_port_ = 0;
  asio::steady_timer housekeeping_timer_;
  std::uint64_t next_serial_ = 1;
  bool shutting_down_ = false;

  std::vector<std::unique_ptr<Hub>> hubs_;  // by mission, first is the default
  std::map<std::uint64_t, std::shared_ptr<Session>> sessions_;
  /// mission -> vessel -> the owner's session token
  std::map<std::string, std::map<std::string, std::string>> claims_;
  std::map<std::string, std::string> owner_names_;  // session token -> client name
  std::map<std::string, HeldSession> held_;         // by session token
  std::unique_ptr<RenderGateway> render_;
  std::unique_ptr<HttpGateway> http_;
  std::shared_ptr<asio::ssl::context> tls_;  // set: the TCP port speaks TLS
};

}  // namespace drm1::server
