// The commands: one-shot requests, record, run, render, capture and the interactive shell.
#include "client_cli/commands.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "protocol/base64.hpp"
#include "client_cli/bot.hpp"
#include "client_cli/bot_runner.hpp"
#include "client_cli/csv.hpp"
#include "client_cli/errors.hpp"
#include "client_cli/format.hpp"
#include "client_cli/telemetry.hpp"

namespace drm1::client {

namespace {

extern "C" void on_stop_signal(int) {
  stop_flag().store(true);
}

std::string read_token(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read the token file '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  // Files end with a newline; the token is what is between the whitespace.
  const auto b = t.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) throw UsageError("the token file '" + path + "' is empty");
  const auto e = t.find_last_not_of(" \t\r\n");
  return t.substr(b, e - b + 1);
}

bool is_down(const std::string& status) {
  return status == "landed" || status == "crashed";
}

const json* find_vessel(const json& state, const std::string& name) {
  if (auto vs = state.find("vessels"); vs != state.end() && vs->is_array())
    for (const auto& v : *vs)
      if (v.is_object() && v.value("name", std::string{}) == name) return &v;
  return nullptr;
}

bool has_png_signature(const std::string& bytes) {
  static const std::string sig = "\x89PNG\r\n\x1a\n";
  return bytes.compare(0, sig.size(), sig) == 0;
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw UsageError("cannot write '" + path.string() + "'");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw UsageError("cannot write '" + path.string() + "'");
}

json render_message(const Invocation& inv) {
  json m = {{"type", "render"}, {"width", inv.width}, {"height", inv.height}};
  if (inv.hud) m["hud"] = true;
  if (inv.camera.empty())
    m["vessel"] = inv.vessel;
  else
    m["camera"] = {{"mode", inv.camera}, {"vessel", inv.vessel}};
  return m;
}

// A render, asked again while the renderer says `busy`; returns the reply and the PNG bytes.
std::pair<json, std::string> render_png(Client& client, const Invocation& inv, int tries) {
  for (int attempt = 1;; ++attempt) {
    try {
      json reply = client.request(render_message(inv));
      const auto png = protocol::base64_decode(reply.value("png_base64", std::string{}));
      if (!png || !has_png_signature(*png))
        throw Refused("the server's render reply holds no PNG (png_base64 is not base64 of a PNG)");
      return {std::move(reply), *png};
    } catch (const ServerError& e) {
      if (e.code != "busy" || attempt >= tries || stop_flag().load()) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

int cmd_ping(Client& client, std::ostream& out) {
  client.connect();
  const auto t0 = Clock::now();
  const json pong = client.request({{"type", "ping"}});
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", ms);
  out << "pong from " << client.options().host << ":" << client.options().port << ": tick "
      << pong.value("tick", json()).dump() << ", t " << pong.value("t", json()).dump()
      << " s, round trip " << buf << " ms\n";
  client.bye();
  return kExitOk;
}

int cmd_key(Client& client, const Invocation& inv, std::ostream& out) {
  client.connect_and_hello();
  if (!client.is_admin()) client.request({{"type", "claim"}, {"vessel", inv.vessel}});
  json m = {{"type", "key"}, {"vessel", inv.vessel}, {"key", inv.key}};
  if (inv.shift) m["shift"] = true;
  if (inv.ctrl) m["ctrl"] = true;
  const json ok = client.request(m);
  const json id = ok.value("id", json());
  const auto deadline = Clock::now() + client.options().timeout;
  for (;;) {
    auto msg = client.next_message(deadline);
    if (!msg)
      throw TimeoutError("no key_applied for " + inv.vessel + " " + inv.key +
                         " (it was to apply at tick " + ok.value("tick", json()).dump() + ")");
    if (msg->value("type", std::string{}) != "key_applied") continue;
    if (msg->value("ref", json()) != id) continue;
    out << format_message(*msg);
    client.bye();
    if (!msg->value("accepted", false))
      throw Refused("key " + inv.key + " refused by " + inv.vessel);
    return kExitOk;
  }
}

/// Says bye, then prints a one-shot reply: its results as JSON with --json, else readable.
template <typename Format>
int print_reply(json reply, Client& client, const Invocation& inv, std::ostream& out,
                Format format) {
  client.bye();
  if (inv.json_output) {
    reply.erase("id");
    reply.erase("type");
    out << reply.dump(2) << "\n";
  } else {
    out << format(reply);
  }
  return kExitOk;
}

int cmd_state(Client& client, const Invocation& inv, std::ostream& out) {
  client.connect_and_hello();
  json m = {{"type", "snapshot"}};
  if (!inv.vessel.empty()) m["vessels"] = json::array({inv.vessel});
  return print_reply(client.request(m), client, inv, out,
                     [](const json& r) { return format_state(r); });
}

int cmd_hud(Client& client, const Invocation& inv, std::ostream& out) {
  client.connect_and_hello();
  return print_reply(client.request({{"type", "hud"}, {"vessel", inv.vessel}}), client, inv, out,
                     [](const json& r) { return r.value("text", std::string{}) + "\n"; });
}

int cmd_list(Client& client, const Invocation& inv, std::ostream& out) {
  client.connect_and_hello();
  return print_reply(client.request({{"type", "list"}}), client, inv, out,
                     [](const json& r) { return format_list(r); });
}

int cmd_record(Client& client, const Invocation& inv, std::ostream& out) {
  const std::vector<std::string> fields = inv.fields.empty() ? default_record_fields() : inv.fields;
  std::vector<std::string> subscribed = top_level_fields(fields);
  // `status` says when the vessel is down, even when it is not a column.
  if (std::find(subscribed.begin(), subscribed.end(), "status") == subscribed.end())
    subscribed.push_back("status");
  std::ofstream file(inv.out, std::ios::trunc);
  if (!file) throw UsageError("cannot write '" + inv.out + "'");
  client.connect_and_hello();
  client.request({{"type", "subscribe"},
                  {"vessels", json::array({inv.vessel})},
                  {"rate", inv.rate_hz},
                  {"fields", subscribed}});
  CsvWriter csv(file, fields);
  csv.header();
  std::optional<double> t0;
  // No state for this long means the stream stopped.
  const auto silence =
      std::chrono::milliseconds(static_cast<long>(std::max(10000.0, 5000.0 / inv.rate_hz)));
  auto deadline = Clock::now() + silence;
  bool done = false;
  while (!done && !stop_flag().load()) {
    auto m = client.next_message(std::min(deadline, Clock::now() + std::chrono::milliseconds(200)));
    if (!m) {
      if (Clock::now() >= deadline)
        throw TimeoutError("no state message for " + inv.vessel + " in " +
                           std::to_string(silence.count() / 1000) + " s");
      continue;
    }
    if (m->value("type", std::string{}) != "state") continue;
    if (!csv.row(*m, inv.vessel)) continue;
    file.flush();
    deadline = Clock::now() + silence;
    const double t = m->value("t", 0.0);
    if (!t0) t0 = t;
    const json* v = find_vessel(*m, inv.vessel);
    if (inv.duration_s)
      done = t - *t0 >= *inv.duration_s;
    else
      done = v && is_down(v->value("status", std::string{}));
  }
  client.bye();
  if (!file) throw UsageError("cannot write '" + inv.out + "'");
  out << "recorded " << csv.rows() << " rows of " << inv.vessel << " to " << inv.out << "\n";
  return kExitOk;
}

int cmd_run(Client& client, const Invocation& inv, std::ostream& out, std::ostream& err) {
  // Every script error is found before we connect.
  bot::Bot b;
  try {
    b = bot::parse_file(inv.bot_file, inv.vars);
  } catch (const bot::ParseError& e) {
    err << e.what() << "\n";
    return kExitUsage;
  }
  client.connect_and_hello();
  Telemetry telemetry;
  telemetry.update(client.welcome());
  bot::RunnerOptions ro;
  ro.out = &out;
  ro.err = &err;
  ro.stop_requested = [] { return stop_flag().load(); };
  ro.wall_timeout_s = inv.max_time_s;
  const int rc = bot::run(b, client, telemetry, ro);
  client.bye();
  return rc;
}

int cmd_render(Client& client, const Invocation& inv, std::ostream& out) {
  client.connect_and_hello();
  auto [reply, png] = render_png(client, inv, 20);
  client.bye();
  write_file(inv.out, png);
  out << "wrote " << inv.out << " (" << reply.value("width", json()).dump() << "x"
      << reply.value("height", json()).dump() << ", tick " << reply.value("tick", json()).dump()
      << ", t " << reply.value("t", json()).dump() << " s, " << png.size() << " bytes)\n";
  return kExitOk;
}

int cmd_capture(Client& client, const Invocation& inv, std::ostream& out) {
  std::error_code ec;
  std::filesystem::create_directories(inv.out, ec);
  if (ec) throw UsageError("cannot create the folder '" + inv.out + "': " + ec.message());
  client.connect_and_hello();
  client.request({{"type", "subscribe"},
                  {"vessels", json::array({inv.vessel})},
                  {"rate", inv.rate_hz},
                  {"fields", json::array({"status"})}});
  int frame = 0;
  std::optional<double> start, next;
  double last_frame_t = -1e300;
  bool done = false;
  auto capture = [&]() {
    auto [reply, png] = render_png(client, inv, 40);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame++);
    write_file(std::filesystem::path(inv.out) / name, png);
    const double t = reply.value("t", 0.0);
    last_frame_t = t;
    out << name << "  t " << reply.value("t", json()).dump() << " s\n" << std::flush;
    // The next frame is due at the next multiple of --every after this one: a render that took
    // long skips frames rather than bunching them.
    while (*next <= t) *next += inv.every_s;
  };
  const auto silence = std::chrono::seconds(30);
  auto deadline = Clock::now() + silence;
  while (!done && !stop_flag().load()) {
    auto m = client.next_message(std::min(deadline, Clock::now() + std::chrono::milliseconds(200)));
    if (!m) {
      if (Clock::now() >= deadline)
        throw TimeoutError("no state message for " + inv.vessel + " in 30 s");
      continue;
    }
    if (m->value("type", std::string{}) != "state") continue;
    const json* v = find_vessel(*m, inv.vessel);
    if (!v) continue;
    deadline = Clock::now() + silence;
    const double t = m->value("t", 0.0);
    if (!start) start = next = t;
    const bool down = is_down(v->value("status", std::string{}));
    if (t >= *next || (down && t > last_frame_t)) capture();
    done = down;
  }
  client.bye();
  out << "captured " << frame << " frames of " << inv.vessel << " to " << inv.out << "\n";
  return kExitOk;
}

// ---- the interactive shell ----

constexpr const char* kShellHelp =
    "commands:\n"
    "  list                          vessels, owners, bases\n"
    "  state [VESSEL]                a snapshot (all vessels, or one)\n"
    "  hud VESSEL                    the vessel's HUD\n"
    "  claim VESSEL | release VESSEL\n"
    "  key VESSEL KEY [shift] [ctrl] press a key (q, u, num8, up ...)\n"
    "  control VESSEL FIELD=VALUE... main= hover= retro= (0..1), rcs_mode= (0,1,2),\n"
    "                                rcs_rot=X,Y,Z rcs_lin=X,Y,Z (-1..1), nav=prograde ...\n"
    "  watch VESSEL [HZ]             a state line for VESSEL at HZ (default 1) until unwatch\n"
    "  unwatch                       stop every watch\n"
    "  warp FACTOR | pause | resume  time warp (admin, or every pilot with --warp-vote)\n"
    "  save NAME | load NAME         (admin)\n"
    "  keys VESSEL                   the vessel's keys (server help)\n"
    "  ping                          round trip to the server\n"
    "  send JSON                     send a raw protocol message (an id is added)\n"
    "  sleep SECONDS                 show what arrives for SECONDS (wall clock) before reading on\n"
    "  help                          this list\n"
    "  quit | exit                   say bye and leave (end of input does too)\n";

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream s(line);
  std::string x;
  while (s >> x) w.push_back(x);
  return w;
}

class Shell {
 public:
  Shell(Client& client, std::ostream& out, std::ostream& err, int fd)
      : client_(client), out_(out), err_(err), fd_(fd) {}

  int run() {
    const json welcome = client_.connect_and_hello();
    out_ << "connected to " << client_.options().host << ":" << client_.options().port << " as "
         << welcome.value("role", std::string{"?"}) << " in mission "
         << welcome.value("mission", json()).dump() << " (session "
         << welcome.value("session", std::string{}) << "), t " << welcome.value("t", json()).dump()
         << " s; vessels:";
    if (auto vs = welcome.find("vessels"); vs != welcome.end() && vs->is_array())
      for (const auto& v : *vs) out_ << " " << (v.is_string() ? v.get<std::string>() : v.dump());
    out_ << "\ntype `help` for the commands\n";
    const bool tty = isatty(fd_) != 0;
    std::string input;
    bool eof = false;
    while (!quit_ && !stop_flag().load()) {
      if (tty && prompt_) {
        out_ << "drm1> " << std::flush;
        prompt_ = false;
      }
      // Server messages first, then whatever the user typed.
      while (auto m = client_.next_message(Clock::now())) show(*m);
      if (eof) break;
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, 100);
      if (r < 0 && errno != EINTR) break;
      if (r <= 0) {
        // Give the server a moment's attention between polls of the input.
        if (auto m = client_.next_message(Clock::now() + std::chrono::milliseconds(20))) show(*m);
        continue;
      }
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) {
        eof = true;
        if (!input.empty()) input += '\n';
      } else {
        input.append(buf, static_cast<std::size_t>(n));
      }
      std::size_t nl;
      while (!quit_ && (nl = input.find('\n')) != std::string::npos) {
        std::string line = input.substr(0, nl);
        input.erase(0, nl + 1);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        command(line);
        prompt_ = true;
      }
    }
    client_.bye();
    return kExitOk;
  }

 private:
  void show(const json& m) {
    const std::string type = m.value("type", std::string{});
    if (type == "state") {
      if (auto vs = m.find("vessels"); vs != m.end() && vs->is_array())
        for (const auto& v : *vs)
          out_ << "[t=" << bot::format_value(m.contains("t") ? &m["t"] : nullptr, 1) << "] "
               << format_vessel_line(v) << "\n";
    } else {
      out_ << format_message(m);
    }
    prompt_ = true;
  }

  void resubscribe() {
    client_.request({{"type", "unsubscribe"}});
    if (watched_.empty()) return;
    json names = json::array();
    double rate = 0.1;
    for (const auto& [name, hz] : watched_) {
      names.push_back(name);
      rate = std::max(rate, hz);
    }
    client_.request({{"type", "subscribe"}, {"vessels", names}, {"rate", rate}});
  }

  void command(const std::string& line) {
    const auto w = words(line);
    if (w.empty()) return;
    const std::string& c = w[0];
    try {
      if (c == "quit" || c == "exit") {
        quit_ = true;
      } else if (c == "help" || c == "?") {
        out_ << kShellHelp;
      } else if (c == "list") {
        out_ << format_list(client_.request({{"type", "list"}}));
      } else if (c == "state") {
        json m = {{"type", "snapshot"}};
        if (w.size() > 1) m["vessels"] = json(std::vector<std::string>(w.begin() + 1, w.end()));
        out_ << format_state(client_.request(m));
      } else if (c == "hud" && w.size() == 2) {
        out_ << client_.request({{"type", "hud"}, {"vessel", w[1]}}).value("text", std::string{})
             << "\n";
      } else if (c == "keys" && w.size() == 2) {
        out_ << format_help(client_.request({{"type", "help"}, {"vessel", w[1]}}));
      } else if ((c == "claim" || c == "release") && w.size() == 2) {
        client_.request({{"type", c}, {"vessel", w[1]}});
        out_ << (c == "claim" ? "claimed " : "released ") << w[1] << "\n";
      } else if (c == "key" && (w.size() >= 3 && w.size() <= 5)) {
        json m = {{"type", "key"}, {"vessel", w[1]}, {"key", w[2]}};
        for (std::size_t i = 3; i < w.size(); ++i) {
          if (w[i] != "shift" && w[i] != "ctrl")
            throw UsageError("usage: key VESSEL KEY [shift] [ctrl]");
          m[w[i]] = true;
        }
        const json r = client_.request(m);
        out_ << "key " << w[2] << " queued for tick " << r.value("tick", json()).dump() << "\n";
      } else if (c == "control") {
        // The bot language's parser checks the fields and ranges.
        const bot::Bot b = bot::parse(line, {}, "control");
        json m = b.statements.at(0).control;
        m["type"] = "control";
        m["vessel"] = b.statements.at(0).vessel;
        client_.request(m);
        out_ << "ok\n";
      } else if (c == "watch" && (w.size() == 2 || w.size() == 3)) {
        double hz = 1.0;
        if (w.size() == 3) hz = std::stod(w[2]);
        if (!(hz >= 0.1 && hz <= 50)) throw UsageError("watch: HZ must be from 0.1 to 50");
        watched_[w[1]] = hz;
        resubscribe();
      } else if (c == "unwatch") {
        watched_.clear();
        resubscribe();
      } else if (c == "warp" && w.size() == 2) {
        const json r = client_.request({{"type", "warp"}, {"factor", std::stod(w[1])}});
        out_ << "warp requested " << r.value("requested", json()).dump() << ", effective "
             << r.value("effective", json()).dump();
        if (r.contains("votes"))
          out_ << " (votes " << r["votes"].dump() << " of " << r.value("voters", json()).dump()
               << ")";
        out_ << "\n";
      } else if ((c == "pause" || c == "resume") && w.size() == 1) {
        const json r = client_.request({{"type", c}});
        out_ << (r.value("paused", false) ? "paused" : "running") << " at tick "
             << r.value("tick", json()).dump() << "\n";
      } else if ((c == "save" || c == "load") && w.size() == 2) {
        json r = client_.request({{"type", c}, {"name", w[1]}});
        r.erase("id");
        r.erase("type");
        out_ << c << ": " << r.dump() << "\n";
      } else if (c == "ping") {
        const auto t0 = Clock::now();
        const json r = client_.request({{"type", "ping"}});
        out_ << "pong at tick " << r.value("tick", json()).dump() << " after "
             << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count()
             << " ms\n";
      } else if (c == "sleep" && w.size() == 2) {
        const double seconds = std::stod(w[1]);
        if (!(seconds >= 0 && seconds <= 3600))
          throw UsageError("sleep: SECONDS must be from 0 to 3600");
        const auto end =
            Clock::now() + std::chrono::milliseconds(static_cast<long>(seconds * 1000));
        while (Clock::now() < end && !stop_flag().load())
          if (auto m = client_.next_message(
                  std::min(end, Clock::now() + std::chrono::milliseconds(200))))
            show(*m);
      } else if (c == "send") {
        json m = json::parse(line.substr(line.find("send") + 4), nullptr, false);
        if (m.is_discarded() || !m.is_object()) throw UsageError("send: expected a JSON object");
        json r = client_.request(m);
        out_ << r.dump() << "\n";
      } else {
        throw UsageError("unknown command or wrong arguments: '" + line + "' (type help)");
      }
    } catch (const ServerError& e) {
      out_ << describe_server_error(e.code, e.what()) << "\n";
    } catch (const UsageError& e) {
      out_ << e.what() << "\n";
    } catch (const bot::ParseError& e) {
      out_ << e.detail << "\n";
    } catch (const std::invalid_argument&) {
      out_ << "expected a number in '" << line << "'\n";
    } catch (const std::out_of_range&) {
      out_ << "number out of range in '" << line << "'\n";
    }
  }

  Client& client_;
  std::ostream& out_;
  [[maybe_unused]] std::ostream& err_;
  int fd_;
  bool quit_ = false;
  bool prompt_ = true;
  std::map<std::string, double> watched_;
};

}  // namespace

std::atomic<bool>& stop_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

void install_stop_signals() {
  stop_flag();  // constructed before any signal can arrive
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A server that closes while we write must give an error, not kill us.
  signal(SIGPIPE, SIG_IGN);
}

int execute(const Invocation& inv, std::ostream& out, std::ostream& err, int input_fd) {
  if (inv.help) {
    out << usage_text();
    return kExitOk;
  }
  std::optional<Client> client;
  // Whatever failed, leave with `bye` so that our claims are released at once rather than held
  // for the server's grace period.
  auto leave = [&] {
    if (client) client->bye();
  };
  try {
    ClientOptions co = inv.client;
    if (!inv.token_file.empty()) co.token = read_token(inv.token_file);
    client.emplace(co);
    Client& c = *client;
    const std::string& cmd = inv.command;
    if (cmd == "ping") return cmd_ping(c, out);
    if (cmd == "key") return cmd_key(c, inv, out);
    if (cmd == "state") return cmd_state(c, inv, out);
    if (cmd == "hud") return cmd_hud(c, inv, out);
    if (cmd == "list") return cmd_list(c, inv, out);
    if (cmd == "record") return cmd_record(c, inv, out);
    if (cmd == "run") return cmd_run(c, inv, out, err);
    if (cmd == "render") return cmd_render(c, inv, out);
    if (cmd == "capture") return cmd_capture(c, inv, out);
    Shell shell(c, out, err, input_fd);
    return shell.run();
  } catch (const ServerError& e) {
    err << describe_server_error(e.code, e.what()) << "\n";
    leave();
    return kExitRefused;
  } catch (const Refused& e) {
    err << e.what() << "\n";
    leave();
    return kExitRefused;
  } catch (const UsageError& e) {
    err << "drm1-cli: " << e.what() << "\n";
    leave();
    return kExitUsage;
  } catch (const ConnectionError& e) {
    err << "drm1-cli: " << e.what() << "\n";
    leave();
    return kExitConnection;
  } catch (const TimeoutError& e) {
    err << "drm1-cli: " << e.what() << "\n";
    leave();
    return kExitTimeout;
  }
}

}  // namespace drm1::client
