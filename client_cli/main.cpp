// drm1-cli: the thin client's program, a main over client_cli's library.
#include <iostream>
#include <string>
#include <vector>

#include "client_cli/cli.hpp"
#include "client_cli/commands.hpp"
#include "client_cli/errors.hpp"

int main(int argc, char** argv) {
  using namespace drm1::client;
  std::vector<std::string> args(argv + 1, argv + argc);
  Invocation inv;
  try {
    inv = parse_command_line(args);
  } catch (const UsageError& e) {
    std::cerr << "drm1-cli: " << e.what() << "\n";
    return kExitUsage;
  }
  install_stop_signals();
  return execute(inv, std::cout, std::cerr, 0);
}
