// drm1-cli's commands over a Client: each returns the program's exit code and prints what a
// user (or a script reading stdout) needs; failures go to `err` as one clear line.
#pragma once

#include <atomic>
#include <ostream>

#include "client_cli/cli.hpp"

namespace drm1::client {

/// Set by SIGINT/SIGTERM (see install_stop_signals); loops check it between messages.
std::atomic<bool>& stop_flag();

/// SIGINT and SIGTERM set stop_flag() instead of killing the program, so that `record` and
/// `capture` finish their files and say bye.
void install_stop_signals();

/// Runs one invocation. `input_fd` is the shell's input (stdin in drm1-cli).
int execute(const Invocation& invocation, std::ostream& out, std::ostream& err, int input_fd = 0);

}  // namespace drm1::client
