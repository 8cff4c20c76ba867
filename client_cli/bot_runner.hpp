// Runs a parsed bot against a server: its telemetry subscription, its statements in order, and
// the exit code it ends with (0 done, 1 refused or assertion failed, 4 out of time).
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <ostream>

#include "client_cli/bot.hpp"
#include "client_cli/client.hpp"
#include "client_cli/telemetry.hpp"

namespace drm1::client::bot {

struct RunnerOptions {
  std::ostream* out = nullptr;  // progress, logs, events
  std::ostream* err = nullptr;  // why it failed
  std::function<bool()> stop_requested;      // Ctrl-C: stop between messages
  std::chrono::milliseconds key_timeout{30000};  // wall time for a key to be applied
  std::optional<double> wall_timeout_s;      // drm1-cli run --timeout: the whole bot
};

/// Exit code 130 when stopped by stop_requested.
constexpr int kExitInterrupted = 130;

/// Subscribes, runs every statement and returns the exit code; the caller has said hello and
/// says bye. A lost connection throws ConnectionError.
int run(const Bot& bot, MessageLink& link, Telemetry& telemetry, const RunnerOptions& options);

}  // namespace drm1::client::bot
