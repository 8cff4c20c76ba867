// Load driver for drm1-server: starts a server, measures it unloaded, then with N clients
// subscribed at R Hz each sending C commands a second, and prints tick duration, command
// acknowledgement latency, bytes a second, CPU and resident memory for both runs. `--ws`: the
// clients speak the protocol over WebSocket (`/ws` on the HTTP port) instead of TCP lines.
#include <utility>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/server_process.hpp"

namespace {

namespace asio = boost::asio;
namespace websocket = boost::beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  int clients = 200;
  double rate_hz = 20;
  double commands_per_s = 1;
  double duration_s = 20;
  double warmup_s = 3;
  std::string server = DRM1_SERVER_BINARY;
  std::string scenario = std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn";
  std::string json_out;
  bool ws = false;           // the clients over WebSocket
  std::string journal_sync;  // empty: no state directory, so no journal
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), p * static_cast<double>(v.size())));
  return v[k];
}

// ---- the server process ----------------------------------------------------------------

/// A drm1-server of its own for one measurement: state directory off, an admin token, room for
/// the clients; SIGTERM (not the helper's SIGKILL) ends it, so it shuts down as in service.
class LoadServer {
 public:
  explicit LoadServer(const Options& o)
      : dir_(std::filesystem::temp_directory_path() / ("drm1-load-" + std::to_string(::getpid()))),
        http_port_(o.ws ? drm1::test::free_port() : 0),
        process_(make(o, dir_, http_port_)) {
    if (process_.port() == 0) throw std::runtime_error("the server did not come up");
  }
  ~LoadServer() {
    process_.stop(SIGTERM, std::chrono::seconds(30));
    std::filesystem::remove_all(dir_);
  }
  unsigned short port() { return process_.port(); }
  unsigned short http_port() const { return http_port_; }
  double cpu_s() const { return process_.cpu_s(); }
  double rss_mib() const { return process_.rss_mib(); }

 private:
  static drm1::test::ServerProcess make(const Options& o, const std::filesystem::path& dir,
                                        unsigned short http_port) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "token") << "load-token\n";
    // A journal needs a state directory; no autosaves, so that the journal is all that differs.
    const bool journal = !o.journal_sync.empty();
    std::vector<std::string> args = {"--state-dir",        journal ? (dir / "state").string() : "",
                                     "--admin-token-file", (dir / "token").string(),
                                     "--scenario",         o.scenario,
                                     "--max-clients",      std::to_string(o.clients + 16),
                                     "--log-level",        "warn",
                                     "--http-port",        std::to_string(http_port)};
    if (journal) args.insert(args.end(), {"--autosave", "0", "--journal-sync", o.journal_sync});
    return drm1::test::ServerProcess(o.server, dir / "port", args);
  }
  std::filesystem::path dir_;
  unsigned short http_port_;
  drm1::test::ServerProcess process_;
};

// ---- one simulated client --------------------------------------------------------------

struct Totals {
  std::uint64_t bytes = 0;
  std::uint64_t states = 0;
  std::uint64_t errors = 0;
  std::vector<double> ack_ms;
  bool measuring = false;
};

class Client : public std::enable_shared_from_this<Client> {
 public:
  Client(asio::io_context& io, Totals& totals, const Options& o, int index)
      : socket_(io), ws_(io), timer_(io), totals_(totals), options_(o), index_(index) {}

  void start(unsigned short port) {
    if (options_.ws) {
      ws_.next_layer().connect(tcp::endpoint(asio::ip::address_v4::loopback(), port));
      ws_.next_layer().set_option(tcp::no_delay(true));
      ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
      ws_.text(true);
    } else {
      socket_.connect(tcp::endpoint(asio::ip::address_v4::loopback(), port));
      socket_.set_option(tcp::no_delay(true));
    }
    write(json{{"type", "hello"},
               {"protocol", 1},
               {"name", "load" + std::to_string(index_)},
               {"token", "load-token"},
               {"id", "hello"}}
              .dump() +
          "\n");
    if (options_.rate_hz > 0)
      write(
          json{{"type", "subscribe"}, {"vessels", {"*"}}, {"rate", options_.rate_hz}, {"id", "sub"}}
              .dump() +
          "\n");
    read();
    if (options_.commands_per_s > 0) schedule();
  }

 private:
  void write(std::string line) {
    if (options_.ws) {
      // One frame a message, and one write at a time (a WebSocket stream allows no more).
      line.pop_back();
      outbox_.push_back(std::move(line));
      if (outbox_.size() == 1) write_frame();
      return;
    }
    auto buf = std::make_shared<std::string>(std::move(line));
    asio::async_write(socket_, asio::buffer(*buf),
                      [buf](boost::system::error_code, std::size_t) {});
  }
  void write_frame() {
    ws_.async_write(asio::buffer(outbox_.front()),
                    [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
                      if (ec) return;
                      self->outbox_.pop_front();
                      if (!self->outbox_.empty()) self->write_frame();
                    });
  }
  void schedule() {
    // Spread the clients' commands over the second instead of sending them in lockstep.
    static thread_local std::mt19937 rng(12345);
    std::exponential_distribution<double> gap(options_.commands_per_s);
    timer_.expires_after(std::chrono::microseconds(static_cast<long>(gap(rng) * 1e6)));
    timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec) return;
      self->send_command();
      self->schedule();
    });
  }
  void send_command() {
    const int id = next_id_++;
    sent_at_[id % 64] = Clock::now();
    write(
        json{{"type", "control"}, {"vessel", "cargo_lander1"}, {"rcs_mode", 0}, {"id", id}}.dump() +
        "\n");
  }
  void read() {
    if (options_.ws) {
      ws_.async_read(
          frame_, [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
            if (ec) return;
            const auto data = self->frame_.data();
            self->on_line(std::string_view(static_cast<const char*>(data.data()), data.size()));
            self->frame_.consume(self->frame_.size());
            self->read();
          });
      return;
    }
    asio::async_read_until(
        socket_, asio::dynamic_buffer(buffer_), '\n',
        [self = shared_from_this()](boost::system::error_code ec, std::size_t n) {
          if (ec) return;
          self->on_line(std::string_view(self->buffer_.data(), n));
          self->buffer_.erase(0, n);
          self->read();
        });
  }
  void on_line(std::string_view line) {
    if (totals_.measuring) totals_.bytes += line.size();
    // Replies start with their id (the server writes keys in order); state lines do not.
    if (line.starts_with("{\"id\":")) {
      const json j = json::parse(line);
      if (j["type"] == "error") ++totals_.errors;
      if (j["id"].is_number_integer() && totals_.measuring) {
        const int id = j["id"].get<int>();
        totals_.ack_ms.push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - sent_at_[id % 64]).count());
      }
    } else if (totals_.measuring && line.find("\"type\":\"state\"") != std::string_view::npos) {
      ++totals_.states;
    }
  }

  tcp::socket socket_;
  websocket::stream<tcp::socket> ws_;
  boost::beast::flat_buffer frame_;
  std::deque<std::string> outbox_;
  asio::steady_timer timer_;
  Totals& totals_;
  const Options& options_;
  int index_;
  std::string buffer_;
  int next_id_ = 1;
  Clock::time_point sent_at_[64];
};

json stats_of(unsigned short port, int window) {
  asio::io_context io;
  tcp::socket s(io);
  s.connect(tcp::endpoint(asio::ip::address_v4::loopback(), port));
  const std::string req =
      json{{"type", "hello"}, {"protocol", 1}, {"name", "stats"}, {"id", 1}}.dump() + "\n" +
      json{{"type", "stats"}, {"window", window}, {"id", 2}}.dump() + "\n";
  asio::write(s, asio::buffer(req));
  std::string buf;
  for (;;) {
    const std::size_t n = asio::read_until(s, asio::dynamic_buffer(buf), '\n');
    json j = json::parse(buf.substr(0, n));
    buf.erase(0, n);
    if (j.value("id", 0) == 2) return j;
  }
}

json measure(const Options& o, int clients) {
  LoadServer server(o);
  asio::io_context io;
  Totals totals;
  std::vector<std::shared_ptr<Client>> pool;
  for (int i = 0; i < clients; ++i) {
    pool.push_back(std::make_shared<Client>(io, totals, o, i));
    pool.back()->start(o.ws ? server.http_port() : server.port());
  }
  auto guard = asio::make_work_guard(io);  // with no clients, run() must still wait for the posts
  std::thread runner([&] { io.run(); });
  std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup_s));
  asio::post(io, [&] { totals.measuring = true; });
  const double cpu0 = server.cpu_s();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = server.cpu_s() - cpu0;
  const double rss = server.rss_mib();
  const json st = stats_of(server.port(), static_cast<int>(o.duration_s * 50));
  std::promise<void> stopped;
  asio::post(io, [&] {
    totals.measuring = false;
    stopped.set_value();
  });
  stopped.get_future().wait();
  io.stop();
  runner.join();
  return {{"clients", clients},
          {"transport", o.ws ? "ws" : "tcp"},
          {"rate_hz", o.rate_hz},
          {"commands_per_s", o.commands_per_s},
          {"tick_ms", st["tick_ms"]},
          {"overruns", st["overruns"]},
          {"ack_ms",
           {{"p50", percentile(totals.ack_ms, 0.5)},
            {"p99", percentile(totals.ack_ms, 0.99)},
            {"count", totals.ack_ms.size()}}},
          {"states_per_s", static_cast<double>(totals.states) / wall},
          {"bytes_per_s", static_cast<double>(totals.bytes) / wall},
          {"server_cpu_percent", 100.0 * cpu / wall},
          {"server_rss_mib", rss},
          {"errors", totals.errors}};
}

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  Options o;
  po::options_description desc("load_driver: drm1-server under N clients");
  desc.add_options()("help", "this text")(
      "clients", po::value(&o.clients)->default_value(o.clients), "clients")(
      "rate", po::value(&o.rate_hz)->default_value(o.rate_hz), "state subscription rate, Hz")(
      "commands", po::value(&o.commands_per_s)->default_value(o.commands_per_s),
      "commands a second per client")(
      "duration", po::value(&o.duration_s)->default_value(o.duration_s), "measured seconds")(
      "warmup", po::value(&o.warmup_s)->default_value(o.warmup_s), "seconds before measuring")(
      "server", po::value(&o.server)->default_value(o.server), "drm1-server binary")(
      "json", po::value(&o.json_out), "also write the figures here")(
      "ws", po::bool_switch(&o.ws), "the clients over WebSocket (/ws) instead of TCP lines")(
      "journal-sync", po::value(&o.journal_sync),
      "serve with a state directory and this journal sync (always, everysec, no); default none");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << e.what() << "\n" << desc;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  if (o.clients < 0 || o.clients > 2000 || o.duration_s <= 0 || o.duration_s > 600) {
    std::cerr << "--clients 0..2000, --duration 0..600\n";
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  Options unloaded = o;
  const json base = measure(unloaded, 0);
  const json load = measure(o, o.clients);
  const json report = {{"unloaded", base}, {"loaded", load}};
  std::printf("%-10s %8s %10s %10s %10s %10s %12s %8s %8s\n", "run", "clients", "tick p50",
              "tick p99", "ack p50", "ack p99", "bytes/s", "cpu %", "rss MiB");
  for (const auto& [name, r] : {std::pair{"unloaded", base}, std::pair{"loaded", load}})
    std::printf("%-10s %8d %8.3fms %8.3fms %8.3fms %8.3fms %12.0f %8.1f %8.1f\n", name,
                r["clients"].get<int>(), r["tick_ms"]["p50"].get<double>(),
                r["tick_ms"]["p99"].get<double>(), r["ack_ms"]["p50"].get<double>(),
                r["ack_ms"]["p99"].get<double>(), r["bytes_per_s"].get<double>(),
                r["server_cpu_percent"].get<double>(), r["server_rss_mib"].get<double>());
  std::printf(
      "tick p99 loaded - unloaded: %+.3f ms (limit +2 ms); ack p99 %.3f ms (limit 2 ms); errors "
      "%d\n",
      load["tick_ms"]["p99"].get<double>() - base["tick_ms"]["p99"].get<double>(),
      load["ack_ms"]["p99"].get<double>(), load["errors"].get<int>());
  if (!o.json_out.empty()) std::ofstream(o.json_out) << report.dump(2) << "\n";
  return 0;
}
