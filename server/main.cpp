// drm1-server: one program, subcommands. `run` steps a scenario headless and reports.
#include <cctype>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "server/log.hpp"
#include "server/montecarlo.hpp"
#include "server/replay.hpp"
#include "server/runner.hpp"
#include "server/serve.hpp"
#include "server/users.hpp"
#include "server/wind_section.hpp"
#include "world/scenario/scenario_text.hpp"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "usage: drm1-server [command] [options]\n"
    "commands:\n"
    "  serve [--scenario FILE] [--host 127.0.0.1] [--port 7777] [--tick-hz 50]\n"
    "      [--admin-token-file FILE] [--state-dir DIR] [--max-clients N] [--warp-vote] [--resume]\n"
    "      the mission server (the default command); `serve --help` lists every option\n"
    "  run --scenario FILE [--until SECONDS|landed] [--key VESSEL:KEY[@SIMTIME]]...\n"
    "      [--seed N] [--report FILE.json]   step a scenario headless, as fast as possible\n"
    "  replay --scenario FILE --journal FILE [--until SECONDS] [--report FILE.json]\n"
    "      [--save FILE.scn]                  fly a served mission again from its journal\n"
    "  montecarlo --scenario FILE --vessel NAME --runs N [--seed S] [--threads T]\n"
    "      --report FILE.json [--plot FILE.png] [--disperse LIST] [--first-run K]\n"
    "                                         N dispersed landings in parallel\n"
    "  montecarlo-merge --report FILE.json [--plot FILE.png] [--runs N [--first-run K]]\n"
    "      SHARD.json...                      join shards' reports into the whole run's\n"
    "  wind-section [--ls DEG]... [--top-km 60] [--date MJD] [--plot FILE.png]\n"
    "      [--report FILE.json]               the climate wind's zonal mean by latitude and\n"
    "                                         height, one panel a season (default Ls 90, 270)\n"
    "  user-add --users-file FILE --name NAME [--role pilot|observer|admin]\n"
    "                                         a user for serve --users-file; prints its token\n"
    "  help                                   this text\n";

// Parses a subcommand's options; on a mistake says what and shows the usage.
bool parse_options(const std::vector<std::string>& args, const po::options_description& desc,
                   po::variables_map& vm, const char* command,
                   const po::positional_options_description& positional = {}) {
  try {
    po::store(po::command_line_parser(args).options(desc).positional(positional).run(), vm);
    po::notify(vm);
    return true;
  } catch (const po::error& e) {
    std::cerr << "drm1-server " << command << ": " << e.what() << "\n" << desc;
    return false;
  }
}

int run_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server run");
  std::string until;
  std::string report_path;
  std::vector<std::string> keys;
  drm1::server::RunOptions opts;
  desc.add_options()("scenario", po::value(&opts.scenario_path)->required(), "scenario file")(
      "until", po::value(&until), "mission seconds, or 'landed'")(
      "key", po::value(&keys)->composing(), "VESSEL:KEY[@SIMTIME], repeatable")(
      "seed", po::value(&opts.seed)->default_value(1), "random seed")(
      "report", po::value(&report_path), "write the JSON report here (else to stdout)");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "run")) return 2;
  if (until == "landed") {
    opts.until_landed = true;
  } else if (!until.empty()) {
    char* end = nullptr;
    const double t = std::strtod(until.c_str(), &end);
    if (end != until.c_str() + until.size() || !(t >= 0) || t > 1e9) {
      std::cerr << "drm1-server run: --until expects seconds >= 0 or 'landed', got '" << until
                << "'\n";
      return 2;
    }
    opts.until_s = t;
  } else {
    opts.until_s = 0.0;
  }
  for (const auto& k : keys) {
    std::string err;
    auto spec = drm1::server::parse_key_spec(k, err);
    if (!spec) {
      std::cerr << "drm1-server run: " << err << "\n";
      return 2;
    }
    opts.keys.push_back(*spec);
  }
  try {
    const auto result = drm1::server::run_headless(opts);
    for (const auto& e : result.key_errors) std::cerr << "key refused: " << e << "\n";
    const std::string text = nlohmann::json(result.report).dump(2) + "\n";
    if (report_path.empty()) {
      std::cout << text;
    } else {
      drm1::server::write_text_file_atomic(report_path, text);
      std::cout << "report written to " << report_path << " (mission time "
                << result.report.mission_time_s << " s, wall " << result.report.wall_time_s
                << " s)\n";
    }
    if (!result.reached_goal) {
      std::cerr << "drm1-server run: not every vessel was down by the time limit\n";
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server run: " << e.what() << "\n";
    return 1;
  }
}

// One line for the terminal; wall_time_s is a merge's sum of the shards' wall times.
void print_montecarlo_summary(const nlohmann::json& report) {
  std::cout << "runs " << report["runs"] << ", landed " << report["landed"] << ", crashed "
            << report["crashed"] << ", failed " << report["failed"] << ", touchdown miss p99 "
            << report["touchdown_miss_m"]["p99"] << " m, release miss p99 "
            << report["release_miss_m"]["p99"] << " m, " << report["wall_time_s"] << " s wall\n";
}

int montecarlo_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server montecarlo");
  drm1::server::MonteCarloOptions opts;
  std::string report_path, plot_path, disperse;
  bool no_sounding = false;
  desc.add_options()("scenario", po::value(&opts.scenario_path)->required(), "scenario file")(
      "vessel", po::value(&opts.vessel)->required(), "the lander to fly")(
      "runs", po::value(&opts.runs)->required(), "number of dispersed runs")(
      "seed", po::value(&opts.seed)->default_value(1), "master seed")(
      "first-run", po::value(&opts.first_run)->default_value(0),
      "number of the first run (to fly run K again: --first-run K --runs 1)")(
      "threads", po::value(&opts.threads)->default_value(0), "worker threads (0: all cores)")(
      "report", po::value(&report_path)->required(), "JSON report file")(
      "plot", po::value(&plot_path), "PNG plot of the touchdown points")(
      "disperse", po::value(&disperse),
      "comma-separated dispersions to apply (density,wind,lift,drag,chute,mass,fpa,thrust,isp, or "
      "none); default all")(
      "no-wind-sounding", po::bool_switch(&no_sounding),
      "fly without the sounding of the target's air that the lander's entry program is given "
      "as the deorbit burn starts");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "montecarlo")) return 2;
  if (opts.runs < 1 || opts.runs > 1000000 || opts.threads < 0 || opts.threads > 1024 ||
      opts.first_run < 0 || opts.first_run > 1000000000) {
    std::cerr << "drm1-server montecarlo: --runs must be 1..1000000, --threads 0..1024 and "
                 "--first-run 0..1e9\n";
    return 2;
  }
  if (vm.count("disperse")) {
    try {
      opts.dispersions = drm1::server::parse_dispersions(disperse);
    } catch (const std::invalid_argument& e) {
      std::cerr << "drm1-server montecarlo: --disperse: " << e.what() << "\n";
      return 2;
    }
  }
  opts.wind_sounding = !no_sounding;
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto progress = [&](int done, int total) {
    if (!tty) return;
    const int width = 40;
    const int filled = width * done / total;
    std::fprintf(stderr, "\r[%s%s] %d/%d",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
  try {
    const auto result = drm1::server::run_montecarlo(opts, progress);
    const nlohmann::json report = drm1::server::montecarlo_report(opts, result);
    drm1::server::write_text_file_atomic(report_path, report.dump(2) + "\n");
    if (!plot_path.empty()) drm1::server::write_touchdown_plot(result, plot_path);
    print_montecarlo_summary(report);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server montecarlo: " << e.what() << "\n";
    return 1;
  }
}

int montecarlo_merge_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server montecarlo-merge");
  std::string report_path, plot_path;
  std::vector<std::string> shard_paths;
  int runs = 0, first_run = 0;
  desc.add_options()("report", po::value(&report_path)->required(), "the merged JSON report")(
      "plot", po::value(&plot_path), "PNG plot of all the touchdown points")(
      "runs", po::value(&runs),
      "the whole Monte Carlo's --runs: refuse unless the shards hold exactly its runs "
      "(a shard missing at an end leaves no gap to see)")(
      "first-run", po::value(&first_run)->default_value(0),
      "the whole Monte Carlo's first run, with --runs")(
      "shard", po::value(&shard_paths), "a shard's report (the arguments without an option name)");
  po::positional_options_description positional;
  positional.add("shard", -1);
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "montecarlo-merge", positional)) return 2;
  if (shard_paths.empty()) {
    std::cerr << "drm1-server montecarlo-merge: no shard reports given\n" << desc;
    return 2;
  }
  if ((vm.count("runs") && (runs < 1 || runs > 1000000)) || first_run < 0 ||
      first_run > 1000000000) {
    std::cerr << "drm1-server montecarlo-merge: --runs must be 1..1000000 and --first-run 0..1e9\n";
    return 2;
  }
  if (!vm.count("runs") && !vm["first-run"].defaulted()) {
    std::cerr << "drm1-server montecarlo-merge: --first-run says where --runs starts: give both\n";
    return 2;
  }
  std::vector<drm1::server::MonteCarloShard> shards;
  for (const auto& path : shard_paths) {
    if (std::filesystem::is_directory(path)) {
      std::cerr << "drm1-server montecarlo-merge: " << path << " is a folder, not a report\n";
      return 1;
    }
    try {
      shards.push_back(drm1::server::read_montecarlo_report(
          nlohmann::json::parse(drm1::server::read_text_file(path))));
    } catch (const nlohmann::json::parse_error& e) {
      // nlohmann's text after its "[json.exception.parse_error.101] " tag says where and what.
      const std::string what = e.what();
      std::cerr << "drm1-server montecarlo-merge: " << path
                << " is not JSON: " << what.substr(what.find(']') + 2) << "\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "drm1-server montecarlo-merge: " << path << ": " << e.what() << "\n";
      return 1;
    }
  }
  try {
    const auto merged = drm1::server::merge_montecarlo_shards(
        shards, shard_paths, vm.count("runs") ? std::optional<int>(runs) : std::nullopt, first_run);
    const nlohmann::json report = drm1::server::montecarlo_report(merged.options, merged.result);
    drm1::server::write_text_file_atomic(report_path, report.dump(2) + "\n");
    if (!plot_path.empty()) drm1::server::write_touchdown_plot(merged.result, plot_path);
    std::cout << "merged " << shards.size() << " shards: ";
    print_montecarlo_summary(report);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server montecarlo-merge: " << e.what() << "\n";
    return 1;
  }
}

// Exit codes: 0 replayed, 1 a file cannot be read or the scenario is bad, 2 bad usage,
// 4 the journal is refused (not a journal, corrupt before its end, another scenario's).
int replay_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server replay");
  drm1::server::ReplayOptions opts;
  std::string report_path, save_path;
  double until = -1;
  desc.add_options()("scenario", po::value(&opts.scenario_path)->required(),
                     "the scenario the mission began with (or the save its journal names)")(
      "journal", po::value(&opts.journal_path)->required(), "the mission's journal.drm1j")(
      "until", po::value(&until), "stop at this mission time, seconds")(
      "report", po::value(&report_path), "write the JSON report here (else to stdout)")(
      "save", po::value(&save_path), "write the world at the end here, as a scenario");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "replay")) return 2;
  if (vm.count("until")) {
    if (!(until >= 0 && until <= 1e9)) {
      std::cerr << "drm1-server replay: --until expects seconds 0..1e9\n";
      return 2;
    }
    opts.until_s = until;
  }
  try {
    const auto result = drm1::server::replay_journal(opts);
    if (result.torn_bytes > 0)
      std::cerr << "drm1-server replay: " << opts.journal_path << ": dropped a torn last record ("
                << result.torn_bytes << " bytes)\n";
    if (result.summary.resumes > 0)
      std::cerr << "drm1-server replay: the mission was resumed " << result.summary.resumes
                << " time(s) from a save: the replay is exact as far as the saves are\n";
    const std::string text = nlohmann::json(result.report).dump(2) + "\n";
    if (!save_path.empty()) drm1::server::write_text_file_atomic(save_path, result.world_text);
    if (report_path.empty()) {
      std::cout << text;
    } else {
      drm1::server::write_text_file_atomic(report_path, text);
      std::cout << "replayed " << result.summary.commands << " commands, ticks "
                << result.summary.first_tick << " to " << result.summary.last_tick
                << " (mission time " << result.report.mission_time_s << " s); report written to "
                << report_path << "\n";
    }
    return 0;
  } catch (const drm1::server::JournalError& e) {
    std::cerr << "drm1-server replay: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server replay: " << e.what() << "\n";
    return 1;
  }
}

int serve_command(const std::vector<std::string>& args) {
  drm1::server::ServeOptions o;
  auto& so = o.server;
  std::string token_file, users_file, state_dir = "state", log_level = "info",
                                      journal_sync = "everysec";
  bool no_journal = false;
  int port = so.port;
  int http_port = 0;
  std::string web_root = "web/build";
  po::options_description desc("drm1-server serve");
  desc.add_options()("help", "this text")(
      "scenario", po::value(&o.scenario_path)->default_value(o.scenario_path),
      "scenario of the default mission")(
      "mission", po::value(&o.mission_name)->default_value(o.mission_name),
      "name of the default mission")("host", po::value(&so.host)->default_value(so.host),
                                     "address to listen on (loopback unless told otherwise)")(
      "port", po::value(&port)->default_value(port), "TCP port (0: any free port)")(
      "port-file", po::value(&o.port_file), "write the bound port to this file")(
      "http-port", po::value(&http_port)->default_value(http_port),
      "HTTP port on --host: /ws (the protocol over WebSocket), /history, /render (0: none)")(
      "http-port-file", po::value(&o.http_port_file), "write the bound HTTP port to this file")(
      "web-root", po::value(&web_root)->default_value(web_root),
      "folder served at / on the HTTP port: the mission-control web app (make web builds it)")(
      "history-period-s", po::value(&so.history.period_s)->default_value(so.history.period_s),
      "mission seconds between two history samples of a vessel")(
      "history-retention-s",
      po::value(&so.history.retention_s)->default_value(so.history.retention_s),
      "mission seconds of telemetry history kept behind the newest sample")(
      "history-max-rows", po::value(&so.history.max_rows)->default_value(so.history.max_rows),
      "history samples kept at most (events likewise); the oldest go first")(
      "tick-hz", po::value(&so.mission.tick_hz)->default_value(so.mission.tick_hz),
      "ticks per wall second")("admin-token-file", po::value(&token_file),
                               "file holding the admin token")(
      "users-file", po::value(&users_file),
      "users and their token hashes (drm1-server user-add): hello must give a user's token; "
      "needed to listen on an address other machines reach")(
      "tls-cert", po::value(&so.tls_cert), "PEM certificate chain: the TCP port speaks TLS")(
      "tls-key", po::value(&so.tls_key), "PEM private key of --tls-cert")(
      "state-dir", po::value(&state_dir)->default_value(state_dir),
      "saves live here ('' for none)")("resume", po::bool_switch(&o.resume),
                                       "continue from the newest save in the state directory "
                                       "and the journal after it")(
      "journal-sync", po::value(&journal_sync)->default_value(journal_sync),
      "when journal records reach the disk: always (before their ok), everysec, no (the OS)")(
      "no-journal", po::bool_switch(&no_journal), "keep saves but no command journal")(
      "autosave",
      po::value(&so.mission.autosave_period_s)->default_value(so.mission.autosave_period_s),
      "wall seconds between autosaves (0: only on shutdown)")(
      "max-clients", po::value(&so.max_clients)->default_value(so.max_clients),
      "connections at most")("warp-vote", po::bool_switch(&so.warp_vote),
                             "pilots may set warp when every connected pilot asks")(
      "claim-grace", po::value(&so.claim_grace_s)->default_value(so.claim_grace_s),
      "seconds a disconnected owner keeps its claims")(
      "stall-timeout",
      po::value(&so.limits.stall_timeout_s)->default_value(so.limits.stall_timeout_s),
      "seconds a client may leave data unread before it is disconnected")(
      "rate-limit", po::value(&so.limits.rate_per_s)->default_value(so.limits.rate_per_s),
      "messages a second a client may send")(
      "log-level", po::value(&log_level)->default_value(log_level), "debug, info, warn or error");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "serve")) return 2;
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  drm1::server::LogLevel level{};
  if (!drm1::server::parse_log_level(log_level, level)) {
    std::cerr << "drm1-server serve: --log-level must be debug, info, warn or error\n";
    return 2;
  }
  drm1::server::set_log_level(level);
  const auto sync = drm1::server::parse_journal_sync(journal_sync);
  if (!sync) {
    std::cerr << "drm1-server serve: --journal-sync must be always, everysec or no\n";
    return 2;
  }
  so.mission.journal_sync = *sync;
  so.mission.journal = !no_journal;
  if (http_port < 0 || http_port > 65535 || !(so.history.period_s >= 0.01) ||
      !(so.history.retention_s > 0) || so.history.max_rows < 1) {
    std::cerr << "drm1-server serve: --http-port 0..65535, --history-period-s >= 0.01, "
                 "--history-retention-s > 0, --history-max-rows >= 1\n";
    return 2;
  }
  so.http = http_port > 0;
  so.http_port = static_cast<unsigned short>(http_port);
  so.web_root = web_root;
  if (port < 0 || port > 65535 || !(so.mission.tick_hz >= 1 && so.mission.tick_hz <= 1000) ||
      so.max_clients < 1 || !(so.claim_grace_s >= 0) || !(so.limits.stall_timeout_s > 0) ||
      !(so.limits.rate_per_s > 0) || !(so.mission.autosave_period_s >= 0)) {
    std::cerr << "drm1-server serve: --port 0..65535, --tick-hz 1..1000, --max-clients >= 1, "
                 "positive limits\n";
    return 2;
  }
  so.port = static_cast<unsigned short>(port);
  so.limits.burst = 2 * so.limits.rate_per_s;
  so.state_dir = state_dir;
  if (!token_file.empty()) {
    try {
      so.admin_token = drm1::server::read_text_file(token_file);
    } catch (const std::exception& e) {
      std::cerr << "drm1-server serve: " << e.what() << "\n";
      return 1;
    }
    while (!so.admin_token.empty() &&
           std::isspace(static_cast<unsigned char>(so.admin_token.back())))
      so.admin_token.pop_back();
    if (so.admin_token.empty()) {
      std::cerr << "drm1-server serve: the admin token file '" << token_file << "' is empty\n";
      return 2;
    }
  }
  if (so.tls_cert.empty() != so.tls_key.empty()) {
    std::cerr << "drm1-server serve: TLS needs both --tls-cert and --tls-key\n";
    return 2;
  }
  if (!users_file.empty()) {
    try {
      so.users = std::make_shared<const drm1::server::UserTable>(
          drm1::server::UserTable::load(users_file));
    } catch (const drm1::server::UsersFileError& e) {
      std::cerr << "drm1-server serve: " << e.what() << "\n";
      return 2;
    }
  } else if (!drm1::server::is_loopback_host(so.host)) {
    // Both ports: the TCP port and --http-port (its /ws, /history and /render) follow one rule.
    std::cerr << "drm1-server serve: --host " << so.host
              << " is reachable from other machines, and without --users-file anyone there "
                 "could fly"
              << (so.http ? " and read the mission over --http-port" : "")
              << ": give --users-file FILE (drm1-server user-add makes one), or "
                 "listen on 127.0.0.1\n";
    return 2;
  }
  return drm1::server::serve(o);
}

int user_add_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server user-add");
  std::string path, name, role = "pilot";
  desc.add_options()("users-file", po::value(&path)->required(),
                     "the users file (made if missing)")("name", po::value(&name)->required(),
                                                         "the user's name, as it says hello")(
      "role", po::value(&role)->default_value(role), "observer, pilot or admin");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "user-add")) return 2;
  try {
    const std::string token = drm1::server::add_user(path, name, role);
    std::cout << token << "\n";
    std::cerr << "user '" << name << "' (" << role << ") added to " << path
              << "; its token, above, is shown only now\n";
    return 0;
  } catch (const drm1::server::UsersFileError& e) {
    std::cerr << "drm1-server user-add: " << e.what() << "\n";
    return 2;
  }
}

int wind_section_command(const std::vector<std::string>& args) {
  po::options_description desc("drm1-server wind-section");
  drm1::server::WindSectionOptions opts;
  std::vector<double> ls;
  std::string report_path, plot_path;
  desc.add_options()("ls", po::value(&ls)->multitoken(),
                     "season (solar longitude, deg, 0-360), one panel each; default 90 and 270")(
      "top-km", po::value(&opts.top_km)->default_value(60.0), "height of the top, 2-120 km")(
      "date", po::value(&opts.epoch_mjd)->default_value(opts.epoch_mjd),
      "MJD from which the first such season is taken")(
      "plot", po::value(&plot_path), "PNG of the panels")("report", po::value(&report_path),
                                                          "JSON of the numbers");
  po::variables_map vm;
  if (!parse_options(args, desc, vm, "wind-section")) return 2;
  if (plot_path.empty() && report_path.empty()) {
    std::cerr << "drm1-server wind-section: give --plot FILE.png, --report FILE.json or both\n"
              << desc;
    return 2;
  }
  if (!ls.empty()) opts.ls_deg = ls;
  if (!(opts.epoch_mjd > 15000.0 && opts.epoch_mjd < 88000.0)) {
    std::cerr << "drm1-server wind-section: --date must be an MJD between 1900 and 2100\n";
    return 2;
  }
  try {
    const auto section = drm1::server::zonal_wind_section(opts);
    if (!report_path.empty())
      drm1::server::write_text_file_atomic(
          report_path, drm1::server::wind_section_report(section).dump(1) + "\n");
    if (!plot_path.empty()) drm1::server::write_wind_section_plot(section, plot_path);
    for (const auto& p : section.panels) {
      double west = 0.0, east = 0.0;
      for (const auto& row : p.east_mps)
        for (double u : row) west = std::max(west, u), east = std::min(east, u);
      std::cout << "Ls " << p.ls_deg << " (MJD " << p.mjd << "): strongest westerly " << west
                << " m/s, strongest easterly " << -east << " m/s\n";
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "drm1-server wind-section: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server wind-section: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "help" || args[0] == "--help" || args[0] == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  // `serve` is the default: no command, or options straight away, start the server.
  if (args.empty() || args[0].starts_with("-")) return serve_command(args);
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "serve") return serve_command(args);
  if (cmd == "run") return run_command(args);
  if (cmd == "replay") return replay_command(args);
  if (cmd == "montecarlo") return montecarlo_command(args);
  if (cmd == "montecarlo-merge") return montecarlo_merge_command(args);
  if (cmd == "wind-section") return wind_section_command(args);
  if (cmd == "user-add") return user_add_command(args);
  std::cerr << "drm1-server: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
