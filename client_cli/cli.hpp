// drm1-cli's command line: the commands, their options, and the usage text that documents
// them and the exit codes.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "client_cli/client.hpp"

namespace drm1::client {

struct Invocation {
  ClientOptions client;
  std::string token_file;
  std::string command = "shell";
  bool help = false;

  std::string vessel;  // key, state, hud, record, render, capture
  std::string key;     // key
  bool shift = false;
  bool ctrl = false;
  bool json_output = false;  // state, hud, list

  double rate_hz = 10.0;                 // record, capture
  std::string out;                       // record: CSV file; render: PNG file; capture: folder
  std::optional<double> duration_s;      // record: mission seconds
  std::vector<std::string> fields;       // record: vessel fields (dotted paths)

  std::string bot_file;                        // run
  std::map<std::string, std::string> vars;     // run --var
  std::optional<double> max_time_s;            // run: wall-clock limit

  std::string camera;  // render, capture: chase|target|ground|orbit (empty: the server's default)
  int width = 640;
  int height = 480;
  bool hud = false;
  double every_s = 0.0;  // capture
};

/// Parses the arguments after the program name. Throws UsageError saying what is wrong.
Invocation parse_command_line(const std::vector<std::string>& args);

/// `drm1-cli --help`: commands, options and exit codes.
std::string usage_text();

/// "640x480" -> width, height within the protocol's 16..1920 x 16..1080; throws UsageError.
std::pair<int, int> parse_size(const std::string& text);

}  // namespace drm1::client
