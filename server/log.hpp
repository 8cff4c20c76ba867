// The server's one logger: levelled lines on stderr with a UTC timestamp; thread-safe.
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace drm1::server {

enum class LogLevel { Debug, Info, Warn, Error };

void set_log_level(LogLevel level);
/// Parses "debug", "info", "warn", "error"; false when unknown.
bool parse_log_level(std::string_view text, LogLevel& out);
bool log_enabled(LogLevel level);
void log_line(LogLevel level, std::string_view text);

/// log(LogLevel::Info, "mission ", name, " started") — arguments are streamed.
template <typename... Args>
void log(LogLevel level, const Args&... args) {
  if (!log_enabled(level)) return;
  std::ostringstream s;
  (s << ... << args);
  log_line(level, s.str());
}

}  // namespace drm1::server
