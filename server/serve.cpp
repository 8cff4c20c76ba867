// The serve process: one io thread for every client, one tick thread per mission.
#include "server/serve.hpp"

#include <csignal>
#include <iostream>

#include "server/log.hpp"
#include "server/runner.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1::server {

int serve(const ServeOptions& options) {
  asio::io_context io(1);
  Server server(io, options.server);
  try {
    server.add_mission(
        server.make_mission(options.mission_name, options.scenario_path, options.resume));
    server.listen();
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "drm1-server serve: " << e.what() << "\n";
    return 1;
  } catch (const boost::system::system_error& e) {
    std::cerr << "drm1-server serve: cannot listen on " << options.server.host << ":"
              << options.server.port
              << (options.server.http ? " and HTTP port " + std::to_string(options.server.http_port)
                                      : std::string())
              << ": " << e.code().message() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "drm1-server serve: " << e.what() << "\n";
    return 1;
  }
  if (!options.port_file.empty())
    write_text_file_atomic(options.port_file, std::to_string(server.port()) + "\n");
  if (!options.http_port_file.empty())
    write_text_file_atomic(options.http_port_file, std::to_string(server.http_port()) + "\n");
  std::cout << "drm1-server: mission '" << options.mission_name << "' (" << options.scenario_path
            << ") on " << options.server.host << ":" << server.port() << "\n"
            << "  connect:  drm1-cli --host " << options.server.host << " --port " << server.port()
            << (options.server.tls_cert.empty() ? "" : " --tls --ca CERT.pem") << " shell\n";
  if (server.http_port() != 0)
    std::cout << "  http:     " << (options.server.tls_cert.empty() ? "http" : "https") << "://"
              << options.server.host << ":" << server.http_port() << "/  (/ws, /history, /render"
              << (options.server.users ? ": the users file's users" : "") << ")\n";
  std::cout << "  stop:     Ctrl-C (the mission is saved"
            << (options.server.state_dir.empty() ? " nowhere: no --state-dir"
                                                 : " in " + options.server.state_dir.string())
            << ")" << std::endl;
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (!ec) server.shutdown(sig == SIGINT ? "SIGINT" : "SIGTERM");
  });
  io.run();
  return 0;
}

}  // namespace drm1::server
