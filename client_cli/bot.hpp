// The bot language: a script's statements as parsed (before anything is sent), and how its
// conditions read telemetry. BOTS.md documents the language; bot_runner.hpp executes it.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "client_cli/telemetry.hpp"

namespace drm1::client::bot {

using nlohmann::json;

/// A parse error: `line` is 1-based; what() reads "FILE:LINE: message".
struct ParseError : std::runtime_error {
  ParseError(const std::string& file, int line_number, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line_number) + ": " + message),
        line(line_number),
        detail(message) {}
  int line;
  std::string detail;
};

/// A length of time: mission seconds unless `wall` (wall-clock seconds).
struct Duration {
  double seconds = 0.0;
  bool wall = false;
};

/// One side of a comparison.
struct Operand {
  enum class Kind { Number, String, Bool, Reference };
  Kind kind = Kind::Number;
  double number = 0.0;
  bool boolean = false;
  std::string text;  // the string, or the reference ("t", "cargo_lander1.alt_m")
};

enum class CompareOp { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };

struct Comparison {
  Operand lhs;
  CompareOp op = CompareOp::Equal;
  Operand rhs;
};

/// `event VESSEL NAME`: true once the vessel has had that event.
struct EventTest {
  std::string vessel;
  std::string event;
};

struct Atom {
  bool negated = false;
  std::variant<Comparison, EventTest> test;
};

/// Disjunction of conjunctions: `a and b or c` is (a and b) or c.
struct Condition {
  std::vector<std::vector<Atom>> any_of;
  std::string source;  // the condition as written, for messages
};

/// A `log` text: literal pieces and `{reference}` / `{reference:DECIMALS}` interpolations.
struct LogPiece {
  std::string literal;
  std::string reference;  // empty for a literal piece
  int decimals = -1;      // -1: shortest readable form
};

enum class StatementKind {
  Claim,
  Release,
  Key,
  Control,
  Warp,
  Pause,
  Resume,
  Wait,
  Sleep,
  Assert,
  Log,
  Hud,
  Rate,
  Eva,      // eva VESSEL MEMBER
  Board,    // board WALKER INTO
  Walk,     // walk WALKER to VESSEL [within METRES] [timeout DURATION]
  Drive,    // drive VEHICLE to VESSEL|LON,LAT [within METRES] [timeout DURATION]
  Profile,  // profile VESSEL [min COUNT]
};

// clang-tidy 14 takes the implicit constructors of an aggregate holding nlohmann::json as
// throwing.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct Statement {
  StatementKind kind = StatementKind::Log;
  int line = 0;
  std::string source;  // the line as written (after ${var} substitution, without its comment)
  std::string vessel;
  std::string key;  // Key: the key; Eva: the member; Board, Walk, Drive: the other vessel
  std::optional<std::array<double, 2>> waypoint;  // Drive: LON, LAT (degrees) instead of a vessel
  bool shift = false;
  bool ctrl = false;
  json control;         // Control: the fields of the `control` message besides type and vessel
  double number = 0.0;  // Warp: factor; Rate: Hz; Walk: how near (m); Profile: fewest samples
  Condition condition;  // Wait, Assert
  std::optional<Duration> timeout;  // Wait, Walk
  Duration duration;                // Sleep
  std::vector<LogPiece> text;       // Log
};

struct Bot {
  std::string file;
  std::vector<Statement> statements;
  std::optional<Duration> overall_timeout;
  double rate_hz = 20.0;  // telemetry rate until a `rate` statement changes it
  // What the telemetry subscription must carry: the top-level vessel fields the script names
  // (always `status`; `events` when an event test is used).
  std::set<std::string> fields;
};

/// Parses a whole script; `vars` (from --var) override the script's own `var` defaults. Throws
/// ParseError naming the first bad line and what was expected there.
Bot parse(std::string_view text, const std::map<std::string, std::string>& vars,
          const std::string& file = "bot");

/// Reads and parses a file (a missing file is a ParseError at line 0).
Bot parse_file(const std::string& path, const std::map<std::string, std::string>& vars);

/// A condition's truth over the telemetry; a comparison with an unknown value is false.
bool evaluate(const Condition& condition, const Telemetry& telemetry);

/// The values a condition's references have now, for failure messages:
/// "cargo_lander1.touchdown.miss_m = 153.2, t = 7490".
std::string explain(const Condition& condition, const Telemetry& telemetry);

/// A value as `log` prints it: numbers to `decimals` places (shortest form when -1), strings
/// bare, anything else as JSON; `?` when unknown.
std::string format_value(const json* value, int decimals = -1);

/// A `log` text with its references filled in from the telemetry.
std::string interpolate(const std::vector<LogPiece>& pieces, const Telemetry& telemetry);

}  // namespace drm1::client::bot
