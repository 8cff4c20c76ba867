// Command-line parsing with Boost.Program_options: common options anywhere on the line, the
// command's own options and positional arguments after it.
#include "client_cli/cli.hpp"

#include <cmath>
#include <sstream>

#include <boost/program_options.hpp>

#include "client_cli/errors.hpp"

namespace drm1::client {

namespace po = boost::program_options;

namespace {

constexpr const char* kCommands[] = {"shell",  "key", "state",  "hud",     "list", "ping",
                                     "record", "run", "render", "capture", "help"};

// Common options that take a value: their value is never the command.
constexpr const char* kValueOptions[] = {"--host",    "--port",    "--name", "--token-file",
                                         "--mission", "--timeout", "--ca"};

bool takes_value(const std::string& arg) {
  for (const char* o : kValueOptions)
    if (arg == o) return true;
  return false;
}

double positive(const std::string& what, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << what << " must be from " << lo << " to " << hi;
    throw UsageError(s.str());
  }
  return v;
}

}  // namespace

std::string usage_text() {
  return R"(usage: drm1-cli [OPTIONS] [COMMAND [ARGS]]

A thin client for drm1-server serve: one JSON object per line over TCP.

options (anywhere on the line):
  --host HOST          server address (default 127.0.0.1)
  --port PORT          server port (default 7777)
  --name NAME          the name other users see (default drm1-cli)
  --token-file FILE    the token to say hello with, read from FILE: the admin token (commands
                       any vessel, sets warp alone), or on a server with users the token of
                       the user --name names
  --tls                speak TLS (a server started with --tls-cert and --tls-key)
  --ca FILE            with --tls: trust the server's certificate if FILE (PEM) signed it
                       (default: the system's certificate authorities)
  --mission M          join mission M instead of the server's default one
  --observer           join as an observer (reads everything, commands nothing)
  --timeout SECONDS    connect and reply timeout (default 10; ping: 5)
  -h, --help           this text

commands:
  shell                               interactive prompt (the default); type `help` in it
  key VESSEL KEY [--shift] [--ctrl]   claim VESSEL (unless admin), press KEY, print the
                                      key_applied; a key that starts with '-': key V -- -
  state [VESSEL] [--json]             one snapshot of the mission (or one vessel)
  hud VESSEL [--json]                 the vessel's HUD as text
  list [--json]                       vessels with class, status and owner; bases; missions
  ping                                answer within the timeout: exit 0 (health check)
  record --vessel V --rate HZ --out FILE.csv [--duration S] [--fields F1,F2,...]
                                      one CSV row per state message, until S mission seconds
                                      passed, or else until V lands or crashes (or Ctrl-C)
  run BOT [--var NAME=VALUE]... [--max-time S]
                                      run a bot script (client_cli/BOTS.md); S: wall seconds
  render VESSEL [--camera chase|target|ground|orbit] [--size 640x480] [--hud] -o FILE.png
                                      one picture of the mission, as PNG
  capture VESSEL --every SIM_SECONDS --out DIR [--camera C] [--size WxH] [--hud] [--rate HZ]
                                      DIR/frame_00000.png ... each SIM_SECONDS of mission time,
                                      until VESSEL lands or crashes, or Ctrl-C / SIGTERM

exit codes:
  0  done
  1  the server refused (prints `error CODE: message`), a key was refused, an assertion failed
  2  bad usage: command line, bot script, files
  3  cannot connect, or the connection was lost
  4  timeout: no reply, a bot's wait or time limit ran out
  130  a bot stopped by Ctrl-C
)";
}

std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw UsageError("--size expects WIDTHxHEIGHT such as 640x480, got '" + text + "'");
  }
  if (w < 16 || w > 1920 || h < 16 || h > 1080)
    throw UsageError("--size must be within 16x16 and 1920x1080, got '" + text + "'");
  return {w, h};
}

Invocation parse_command_line(const std::vector<std::string>& args) {
  Invocation inv;
  // The command is the first argument that is neither an option nor a common option's value.
  std::vector<std::string> rest;
  bool found = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!found && !a.empty() && a[0] != '-') {
      inv.command = a;
      found = true;
      continue;
    }
    rest.push_back(a);
    if (!found && takes_value(a) && i + 1 < args.size()) rest.push_back(args[++i]);
    if (a == "--") {
      for (++i; i < args.size(); ++i) rest.push_back(args[i]);
    }
  }
  bool known = false;
  for (const char* c : kCommands) known = known || inv.command == c;
  if (!known) throw UsageError("unknown command '" + inv.command + "' (see drm1-cli --help)");

  int port = 7777;
  double timeout_s = inv.command == "ping" ? 5.0 : 10.0;
  std::string size, fields;
  std::vector<std::string> vars, positional;
  std::optional<double> duration, max_time;
  po::options_description desc;
  desc.add_options()("help,h", po::bool_switch(&inv.help))("host", po::value(&inv.client.host))(
      "port", po::value(&port))("name", po::value(&inv.client.name))(
      "token-file", po::value(&inv.token_file))("mission", po::value(&inv.client.mission))(
      "observer", po::bool_switch(&inv.client.observer))("timeout", po::value(&timeout_s))(
      "tls", po::bool_switch(&inv.client.tls.enabled))("ca", po::value(&inv.client.tls.ca_file))(
      "pos", po::value(&positional));
  const std::string& c = inv.command;
  if (c == "key")
    desc.add_options()("shift", po::bool_switch(&inv.shift))("ctrl", po::bool_switch(&inv.ctrl));
  if (c == "state" || c == "hud" || c == "list")
    desc.add_options()("json", po::bool_switch(&inv.json_output));
  if (c == "record")
    desc.add_options()("vessel", po::value(&inv.vessel))("rate", po::value(&inv.rate_hz))(
        "out", po::value(&inv.out))("duration", po::value<double>())("fields", po::value(&fields));
  if (c == "run") desc.add_options()("var", po::value(&vars))("max-time", po::value<double>());
  if (c == "render" || c == "capture")
    desc.add_options()("camera", po::value(&inv.camera))("size", po::value(&size))(
        "hud", po::bool_switch(&inv.hud));
  if (c == "render") desc.add_options()("output,o", po::value(&inv.out));
  if (c == "capture")
    desc.add_options()("every", po::value<double>())("out", po::value(&inv.out))(
        "rate", po::value(&inv.rate_hz));
  po::positional_options_description pos;
  pos.add("pos", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(rest).options(desc).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(std::string(e.what()) + " (drm1-cli " + c + ": see drm1-cli --help)");
  }
  if (inv.help || c == "help") {
    inv.help = true;
    return inv;
  }
  if (vm.count("duration")) duration = vm["duration"].as<double>();
  if (vm.count("max-time")) max_time = vm["max-time"].as<double>();
  if (vm.count("every")) inv.every_s = vm["every"].as<double>();

  if (port < 1 || port > 65535) throw UsageError("--port must be from 1 to 65535");
  if (!inv.client.tls.ca_file.empty() && !inv.client.tls.enabled)
    throw UsageError("--ca goes with --tls");
  inv.client.port = static_cast<std::uint16_t>(port);
  positive("--timeout", timeout_s, 0.001, 86400);
  inv.client.timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  if (inv.client.name.empty() || inv.client.name.size() > 64)
    throw UsageError("--name must be 1 to 64 characters");

  auto want_positional = [&](std::size_t lo, std::size_t hi, const char* usage) {
    if (positional.size() < lo || positional.size() > hi)
      throw UsageError(std::string("usage: drm1-cli ") + usage);
  };
  if (c == "shell" || c == "list" || c == "ping") {
    want_positional(0, 0, c == "shell" ? "shell" : (c == "list" ? "list [--json]" : "ping"));
  } else if (c == "key") {
    want_positional(2, 2, "key VESSEL KEY [--shift] [--ctrl]");
    inv.vessel = positional[0];
    inv.key = positional[1];
  } else if (c == "state") {
    want_positional(0, 1, "state [VESSEL] [--json]");
    if (!positional.empty()) inv.vessel = positional[0];
  } else if (c == "hud") {
    want_positional(1, 1, "hud VESSEL [--json]");
    inv.vessel = positional[0];
  } else if (c == "record") {
    want_positional(0, 0,
                    "record --vessel V --rate HZ --out FILE.csv [--duration S] [--fields F1,F2]");
    if (inv.vessel.empty() || inv.out.empty())
      throw UsageError(
          "usage: drm1-cli record --vessel V --rate HZ --out FILE.csv [--duration S] [--fields "
          "F1,F2]");
    positive("--rate", inv.rate_hz, 0.1, 50);
    if (duration) inv.duration_s = positive("--duration", *duration, 0, 1e9);
    std::stringstream s(fields);
    std::string f;
    while (std::getline(s, f, ','))
      if (!f.empty()) inv.fields.push_back(f);
    if (!fields.empty() && inv.fields.empty())
      throw UsageError("--fields expects names such as lat_deg,alt_m");
  } else if (c == "run") {
    want_positional(1, 1, "run BOT [--var NAME=VALUE]... [--max-time S]");
    inv.bot_file = positional[0];
    for (const auto& v : vars) {
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("--var expects NAME=VALUE, got '" + v + "'");
      inv.vars[v.substr(0, eq)] = v.substr(eq + 1);
    }
    if (max_time) inv.max_time_s = positive("--max-time", *max_time, 0.001, 1e9);
  } else if (c == "render" || c == "capture") {
    want_positional(1, 1,
                    c == "render"
                        ? "render VESSEL [--camera C] [--size WxH] [--hud] -o FILE.png"
                        : "capture VESSEL --every SIM_SECONDS --out DIR [--camera C] [--size WxH]");
    inv.vessel = positional[0];
    if (!inv.camera.empty() && inv.camera != "chase" && inv.camera != "target" &&
        inv.camera != "ground" && inv.camera != "orbit")
      throw UsageError("--camera expects chase, target, ground or orbit, got '" + inv.camera + "'");
    if (!size.empty()) std::tie(inv.width, inv.height) = parse_size(size);
    if (inv.out.empty())
      throw UsageError(c == "render" ? "drm1-cli render needs -o FILE.png"
                                     : "drm1-cli capture needs --out DIR");
    if (c == "capture") {
      if (!vm.count("every")) throw UsageError("drm1-cli capture needs --every SIM_SECONDS");
      positive("--every", inv.every_s, 0.001, 1e9);
      positive("--rate", inv.rate_hz, 0.1, 50);
    }
  }
  return inv;
}

}  // namespace drm1::client
