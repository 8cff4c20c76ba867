// The bot language's parser and its condition evaluation. Everything a script can get wrong is
// found here, before the runner connects: each error names the line and what was expected.
#include "client_cli/bot.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace drm1::client::bot {

namespace {

struct Token {
  std::string text;
  bool quoted = false;
};

bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// Vessel names as scenarios write them: letters, digits, '_' and '-'.
bool is_vessel_name(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

// A reference: a global name, or VESSEL.field[.field|.index]...
bool is_reference(std::string_view s) {
  if (is_global_name(s)) return true;
  const auto dot = s.find('.');
  if (dot == std::string_view::npos || !is_vessel_name(s.substr(0, dot))) return false;
  std::string_view rest = s.substr(dot + 1);
  if (rest.empty()) return false;
  while (!rest.empty()) {
    const auto d = rest.find('.');
    const std::string_view seg = rest.substr(0, d);
    if (seg.empty()) return false;
    for (char c : seg)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
    if (d == std::string_view::npos) break;
    rest = rest.substr(d + 1);
  }
  return true;
}

std::optional<double> parse_number(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const std::string text(s);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  // strtod also reads "inf", "nan" and hex; a bot's numbers are decimal.
  for (char c : text)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
          c == 'e' || c == 'E'))
      return std::nullopt;
  return v;
}

/// "A,B,C": the numbers, or nothing when one is not a number in its range or when there are not
/// as many as ranges; `in_range` tells the two mistakes apart (each has its own message).
std::optional<std::vector<double>> number_list(
    const std::string& text, std::initializer_list<std::pair<double, double>> ranges,
    bool& in_range) {
  std::stringstream parts(text);
  std::string part;
  std::vector<double> v;
  in_range = true;
  auto range = ranges.begin();
  while (std::getline(parts, part, ',')) {
    const auto x = parse_number(part);
    if (range == ranges.end() || !x || *x < range->first || *x > range->second) in_range = false;
    v.push_back(x.value_or(0.0));
    if (range != ranges.end()) ++range;
  }
  if (!in_range || v.size() != ranges.size()) return std::nullopt;
  return v;
}

std::string quote(std::string_view s) {
  return "'" + std::string(s) + "'";
}

constexpr const char* kStatements =
    "claim, release, key, control, warp, pause, resume, wait, sleep, assert, log, hud, rate, "
    "eva, board, walk, drive, profile, timeout, var";
constexpr const char* kReferenceHelp =
    "a telemetry reference (VESSEL.field such as cargo_lander1.alt_m, or one of t, tick, mjd, "
    "warp, warp_requested, paused)";
constexpr const char* kNavModes[] = {"none",    "killrot", "prograde", "retrograde", "normal+",
                                     "normal-", "radial+", "radial-",  "holdlevel"};

class Parser {
 public:
  Parser(const std::map<std::string, std::string>& vars, std::string file)
      : cli_vars_(vars), file_(std::move(file)) {
    bot_.file = file_;
  }

  Bot parse(std::string_view text) {
    int line_number = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const auto nl = text.find('\n', pos);
      std::string line(
          text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
      ++line_number;
      line_ = line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      parse_line(line);
      if (nl == std::string_view::npos) break;
      pos = nl + 1;
    }
    bot_.fields.insert("status");
    return std::move(bot_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(file_, line_, message);
  }

  // Cuts a comment: '#' at the start or after whitespace, outside a quoted string (so that a
  // key may still be "#", quoted).
  static std::string strip_comment(const std::string& line) {
    bool in_quote = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (in_quote && c == '\\') {
        ++i;
      } else if (c == '"') {
        in_quote = !in_quote;
      } else if (c == '#' && !in_quote &&
                 (i == 0 || std::isspace(static_cast<unsigned char>(line[i - 1])))) {
        return line.substr(0, i);
      }
    }
    return line;
  }

  std::string substitute(const std::string& line) const {
    std::string out;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] != '$' || i + 1 >= line.size() || line[i + 1] != '{') {
        out += line[i];
        continue;
      }
      const auto close = line.find('}', i + 2);
      if (close == std::string::npos)
        fail("expected '}' to close '${' (variables are written ${name})");
      const std::string name = line.substr(i + 2, close - i - 2);
      if (!is_identifier(name))
        fail("bad variable name " + quote(name) + ": expected letters, digits and '_'");
      if (auto it = cli_vars_.find(name); it != cli_vars_.end()) {
        out += it->second;
      } else if (auto d = defaults_.find(name); d != defaults_.end()) {
        out += d->second;
      } else {
        fail("undefined variable " + quote(name) + ": give it with --var " + name +
             "=VALUE or define it earlier with `var " + name + " = VALUE`");
      }
      i = close;
    }
    return out;
  }

  std::vector<Token> tokenize(const std::string& line) const {
    std::vector<Token> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
      const char c = line[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      Token t;
      if (c == '"') {
        t.quoted = true;
        ++i;
        bool closed = false;
        while (i < line.size()) {
          if (line[i] == '\\' && i + 1 < line.size()) {
            t.text += line[i + 1] == 'n' ? '\n' : line[i + 1];
            i += 2;
          } else if (line[i] == '"') {
            closed = true;
            ++i;
            break;
          } else {
            t.text += line[i++];
          }
        }
        if (!closed) fail("unterminated string: expected a closing '\"'");
        tokens.push_back(std::move(t));
        continue;
      }
      // Comparison operators stand alone even when written against their operands.
      auto op_at = [&](std::size_t k) -> std::size_t {
        if (k + 1 < line.size()) {
          const std::string two = line.substr(k, 2);
          if (two == "<=" || two == ">=" || two == "==" || two == "!=") return 2;
        }
        return (line[k] == '<' || line[k] == '>') ? 1 : 0;
      };
      if (const std::size_t n = op_at(i); n > 0) {
        t.text = line.substr(i, n);
        i += n;
        tokens.push_back(std::move(t));
        continue;
      }
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) &&
             line[i] != '"' && op_at(i) == 0)
        t.text += line[i++];
      tokens.push_back(std::move(t));
    }
    return tokens;
  }

  void parse_line(const std::string& raw) {
    const std::string line = substitute(strip_comment(raw));
    std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) return;
    std::size_t last = line.find_last_not_of(" \t");
    const std::string source = line.substr(first, last - first + 1);
    const auto kw_end = source.find_first_of(" \t");
    const std::string keyword = source.substr(0, kw_end);
    const std::string rest = kw_end == std::string::npos
                                 ? std::string{}
                                 : source.substr(source.find_first_not_of(" \t", kw_end));

    Statement st;
    st.line = line_;
    st.source = source;
    if (keyword == "log") {
      st.kind = StatementKind::Log;
      st.text = parse_text(rest);
      bot_.statements.push_back(std::move(st));
      return;
    }
    const std::vector<Token> tokens = tokenize(rest);
    auto arity = [&](std::size_t n, const char* usage) {
      if (tokens.size() != n) fail(std::string("expected `") + usage + "`");
    };
    auto vessel_at = [&](std::size_t i, const char* usage) {
      if (i >= tokens.size()) fail(std::string("expected a vessel name: `") + usage + "`");
      if (!is_vessel_name(tokens[i].text))
        fail("expected a vessel name (letters, digits, '_', '-'), got " + quote(tokens[i].text));
      return tokens[i].text;
    };

    if (keyword == "var") {
      std::vector<Token> t = tokens;
      // `var name=value` as well as `var name = value`.
      if (!t.empty() && !t[0].quoted && t[0].text.find('=') != std::string::npos &&
          t[0].text[0] != '=') {
        const std::string all = t[0].text;
        const auto eq = all.find('=');
        t[0].text = all.substr(0, eq);
        t.insert(t.begin() + 1, Token{"=", false});
        if (eq + 1 < all.size()) t.insert(t.begin() + 2, Token{all.substr(eq + 1), false});
      }
      if (t.size() < 3 || t[1].text != "=" || t[1].quoted) fail("expected `var NAME = VALUE`");
      if (!is_identifier(t[0].text))
        fail("bad variable name " + quote(t[0].text) + ": expected letters, digits and '_'");
      std::string value;
      for (std::size_t i = 2; i < t.size(); ++i) value += (i > 2 ? " " : "") + t[i].text;
      // --var wins over the script's default.
      defaults_[t[0].text] = value;
      return;
    }
    if (keyword == "timeout") {
      if (bot_.overall_timeout) fail("a second overall `timeout` (the bot has one already)");
      std::size_t i = 0;
      bot_.overall_timeout = parse_duration(tokens, i, "timeout SECONDS [wall]");
      if (i != tokens.size())
        fail("expected `timeout SECONDS [wall]`, got " + quote(tokens[i].text) + " after it");
      return;
    }
    if (keyword == "rate") {
      arity(1, "rate HZ");
      const auto hz = parse_number(tokens[0].text);
      if (!hz || *hz < 0.1 || *hz > 50)
        fail("expected a rate in Hz from 0.1 to 50, got " + quote(tokens[0].text));
      st.kind = StatementKind::Rate;
      st.number = *hz;
      // Before any statement it is the starting rate; later it changes the subscription.
      if (bot_.statements.empty()) {
        bot_.rate_hz = *hz;
        return;
      }
    } else if (keyword == "claim" || keyword == "release" || keyword == "hud") {
      const std::string usage = keyword + " VESSEL";
      arity(1, usage.c_str());
      st.kind = keyword == "claim"
                    ? StatementKind::Claim
                    : (keyword == "release" ? StatementKind::Release : StatementKind::Hud);
      st.vessel = vessel_at(0, usage.c_str());
    } else if (keyword == "key") {
      constexpr const char* usage = "key VESSEL KEY [shift] [ctrl]";
      if (tokens.size() < 2 || tokens.size() > 4) fail(std::string("expected `") + usage + "`");
      st.kind = StatementKind::Key;
      st.vessel = vessel_at(0, usage);
      st.key = tokens[1].text;
      if (st.key.empty()) fail("expected a key name, got an empty string");
      for (std::size_t i = 2; i < tokens.size(); ++i) {
        if (tokens[i].text == "shift" && !tokens[i].quoted && !st.shift) {
          st.shift = true;
        } else if (tokens[i].text == "ctrl" && !tokens[i].quoted && !st.ctrl) {
          st.ctrl = true;
        } else {
          fail("expected `shift` or `ctrl` after the key, got " + quote(tokens[i].text));
        }
      }
    } else if (keyword == "eva" || keyword == "board") {
      const std::string usage = keyword == "eva" ? "eva VESSEL MEMBER" : "board WALKER INTO";
      arity(2, usage.c_str());
      st.kind = keyword == "eva" ? StatementKind::Eva : StatementKind::Board;
      st.vessel = vessel_at(0, usage.c_str());
      st.key = vessel_at(1, usage.c_str());
    } else if (keyword == "walk" || keyword == "drive") {
      const bool walking = keyword == "walk";
      const char* usage =
          walking ? "walk WALKER to VESSEL [within METRES] [timeout SECONDS [wall]]"
                  : "drive VEHICLE to VESSEL|LON,LAT [within METRES] [timeout SECONDS [wall]]";
      if (tokens.size() < 3 || tokens[1].text != "to")
        fail(std::string("expected `") + usage + "`");
      st.kind = walking ? StatementKind::Walk : StatementKind::Drive;
      st.vessel = vessel_at(0, usage);
      if (!walking && tokens[2].text.find(',') != std::string::npos) {
        // A waypoint: LON,LAT in degrees.
        const std::string& t = tokens[2].text;
        const auto comma = t.find(',');
        const auto lon = parse_number(t.substr(0, comma));
        const auto lat = parse_number(t.substr(comma + 1));
        if (!lon || !lat || *lon < -360 || *lon > 360 || *lat < -90 || *lat > 90)
          fail("a waypoint is LON,LAT in degrees (-360..360, -90..90), got " + quote(t));
        st.waypoint = std::array<double, 2>{*lon, *lat};
      } else {
        st.key = vessel_at(2, usage);
      }
      st.number = walking ? 2.0 : 10.0;
      std::size_t i = 3;
      if (i < tokens.size() && tokens[i].text == "within") {
        const auto m = i + 1 < tokens.size() ? parse_number(tokens[i + 1].text) : std::nullopt;
        if (!m || *m < 0.1 || *m > 1000) fail("`within` expects metres from 0.1 to 1000");
        st.number = *m;
        i += 2;
      }
      if (i < tokens.size() && tokens[i].text == "timeout") {
        ++i;
        st.timeout = parse_duration(tokens, i, usage);
      }
      if (i != tokens.size())
        fail(std::string("expected `") + usage + "`, got " + quote(tokens[i].text));
      for (const char* f : {"lon_deg", "lat_deg", "attitude", "crew", "v_horizontal_mps", "docked"})
        bot_.fields.insert(f);
    } else if (keyword == "control") {
      parse_control(tokens, st);
      st.vessel = vessel_at(0, "control VESSEL FIELD=VALUE...");
    } else if (keyword == "warp") {
      arity(1, "warp FACTOR");
      const auto f = parse_number(tokens[0].text);
      if (!f || *f < 1 || *f > 100000)
        fail("expected a warp factor from 1 to 100000, got " + quote(tokens[0].text));
      st.kind = StatementKind::Warp;
      st.number = *f;
    } else if (keyword == "pause" || keyword == "resume") {
      arity(0, keyword.c_str());
      st.kind = keyword == "pause" ? StatementKind::Pause : StatementKind::Resume;
    } else if (keyword == "wait" || keyword == "assert") {
      st.kind = keyword == "wait" ? StatementKind::Wait : StatementKind::Assert;
      std::size_t end = tokens.size();
      for (std::size_t i = 0; i < tokens.size(); ++i)
        if (tokens[i].text == "timeout" && !tokens[i].quoted) {
          end = i;
          break;
        }
      if (end < tokens.size()) {
        if (st.kind == StatementKind::Assert)
          fail("`assert` takes no timeout (use `wait CONDITION timeout SECONDS`)");
        std::size_t i = end + 1;
        st.timeout = parse_duration(tokens, i, "wait CONDITION timeout SECONDS [wall]");
        if (i != tokens.size())
          fail("expected nothing after the timeout, got " + quote(tokens[i].text));
      }
      st.condition = parse_condition(tokens, end, keyword);
      st.condition.source = join(tokens, 0, end);
    } else if (keyword == "profile") {
      constexpr const char* usage = "profile VESSEL [min COUNT]";
      if (tokens.size() != 1 && tokens.size() != 3) fail(std::string("expected `") + usage + "`");
      st.kind = StatementKind::Profile;
      st.vessel = vessel_at(0, usage);
      if (tokens.size() == 3) {
        const auto n = parse_number(tokens[2].text);
        if (tokens[1].text != "min" || tokens[1].quoted || !n || *n < 0 || *n != std::floor(*n))
          fail("expected `min COUNT` (a whole number of samples) after the vessel, got " +
               quote(tokens[1].text + " " + tokens[2].text));
        st.number = *n;
      }
    } else if (keyword == "sleep") {
      std::size_t i = 0;
      st.kind = StatementKind::Sleep;
      st.duration = parse_duration(tokens, i, "sleep SECONDS [wall]");
      if (i != tokens.size())
        fail("expected `sleep SECONDS [wall]`, got " + quote(tokens[i].text) + " after it");
    } else {
      fail("unknown statement " + quote(keyword) + ": expected one of " + kStatements);
    }
    bot_.statements.push_back(std::move(st));
  }

  static std::string join(const std::vector<Token>& tokens, std::size_t from, std::size_t to) {
    std::string out;
    for (std::size_t i = from; i < to; ++i) {
      if (i > from) out += ' ';
      out += tokens[i].quoted ? "\"" + tokens[i].text + "\"" : tokens[i].text;
    }
    return out;
  }

  Duration parse_duration(const std::vector<Token>& tokens, std::size_t& i,
                          const char* usage) const {
    if (i >= tokens.size()) fail(std::string("expected a number of seconds: `") + usage + "`");
    const auto v = parse_number(tokens[i].text);
    if (!v || *v < 0) fail("expected a number of seconds >= 0, got " + quote(tokens[i].text));
    Duration d;
    d.seconds = *v;
    ++i;
    if (i < tokens.size() && tokens[i].text == "wall" && !tokens[i].quoted) {
      d.wall = true;
      ++i;
    }
    return d;
  }

  void note_reference(const std::string& ref) {
    const auto [vessel, path] = split_reference(ref);
    if (!vessel.empty()) bot_.fields.insert(path.substr(0, path.find('.')));
  }

  Operand parse_operand(const Token& t) {
    Operand o;
    const auto number = t.quoted ? std::nullopt : parse_number(t.text);
    if (!t.quoted && (t.text == "true" || t.text == "false")) {
      o.kind = Operand::Kind::Bool;
      o.boolean = t.text == "true";
    } else if (number) {
      o.kind = Operand::Kind::Number;
      o.number = *number;
    } else if (!t.quoted && is_reference(t.text)) {
      o.kind = Operand::Kind::Reference;
      o.text = t.text;
      note_reference(t.text);
    } else {
      o.kind = Operand::Kind::String;  // quoted, or a bare word: `status == landed`
      o.text = t.text;
    }
    return o;
  }

  static std::optional<CompareOp> parse_op(const Token& t) {
    if (t.quoted) return std::nullopt;
    if (t.text == "<") return CompareOp::Less;
    if (t.text == "<=") return CompareOp::LessEqual;
    if (t.text == ">") return CompareOp::Greater;
    if (t.text == ">=") return CompareOp::GreaterEqual;
    if (t.text == "==") return CompareOp::Equal;
    if (t.text == "!=") return CompareOp::NotEqual;
    return std::nullopt;
  }

  Condition parse_condition(const std::vector<Token>& tokens, std::size_t end,
                            const std::string& keyword) {
    Condition c;
    if (end == 0)
      fail("expected a condition after `" + keyword +
           "`, such as cargo_lander1.alt_m < 1000 or event cargo_lander1 touchdown");
    std::vector<Atom> group;
    std::size_t i = 0;
    for (;;) {
      Atom atom;
      if (i < end && tokens[i].text == "not" && !tokens[i].quoted) {
        atom.negated = true;
        ++i;
      }
      if (i >= end) fail("expected a condition after " + quote(tokens[i - 1].text));
      if (tokens[i].text == "event" && !tokens[i].quoted) {
        if (i + 2 >= end)
          fail("expected `event VESSEL EVENT_NAME`, such as event cargo_lander1 touchdown");
        if (!is_vessel_name(tokens[i + 1].text))
          fail("expected a vessel name after `event`, got " + quote(tokens[i + 1].text));
        if (!is_identifier(tokens[i + 2].text))
          fail("expected an event name (such as touchdown) after the vessel, got " +
               quote(tokens[i + 2].text));
        atom.test = EventTest{tokens[i + 1].text, tokens[i + 2].text};
        bot_.fields.insert("events");
        i += 3;
      } else {
        Comparison cmp;
        cmp.lhs = parse_operand(tokens[i]);
        if (i + 1 >= end)
          fail("expected a comparison (<, <=, >, >=, ==, !=) after " + quote(tokens[i].text));
        const auto op = parse_op(tokens[i + 1]);
        if (!op)
          fail("expected a comparison (<, <=, >, >=, ==, !=) after " + quote(tokens[i].text) +
               ", got " + quote(tokens[i + 1].text));
        cmp.op = *op;
        if (i + 2 >= end) fail("expected a value after " + quote(tokens[i + 1].text));
        cmp.rhs = parse_operand(tokens[i + 2]);
        const bool lhs_ref = cmp.lhs.kind == Operand::Kind::Reference;
        const bool rhs_ref = cmp.rhs.kind == Operand::Kind::Reference;
        if (!lhs_ref && !rhs_ref) {
          const Token& bad = cmp.lhs.kind == Operand::Kind::String && !tokens[i].quoted
                                 ? tokens[i]
                                 : tokens[i + 2];
          fail(quote(bad.text) + " is not " + kReferenceHelp);
        }
        const bool ordering = cmp.op != CompareOp::Equal && cmp.op != CompareOp::NotEqual;
        for (const Operand* o : {&cmp.lhs, &cmp.rhs})
          if (ordering && (o->kind == Operand::Kind::String || o->kind == Operand::Kind::Bool))
            fail(quote(tokens[i + 1].text) + " compares numbers, and " +
                 quote(o->kind == Operand::Kind::Bool ? (o->boolean ? "true" : "false") : o->text) +
                 " is not a number (strings and true/false take == or !=)");
        atom.test = std::move(cmp);
        i += 3;
      }
      group.push_back(std::move(atom));
      if (i >= end) break;
      if (tokens[i].quoted || (tokens[i].text != "and" && tokens[i].text != "or"))
        fail("expected `and`, `or`" + std::string(keyword == "wait" ? ", `timeout`" : "") +
             " or the end of the line, got " + quote(tokens[i].text));
      if (tokens[i].text == "or") {
        c.any_of.push_back(std::move(group));
        group.clear();
      }
      ++i;
      if (i >= end) fail("expected a condition after " + quote(tokens[i - 1].text));
    }
    c.any_of.push_back(std::move(group));
    return c;
  }

  void parse_control(const std::vector<Token>& tokens, Statement& st) {
    st.kind = StatementKind::Control;
    if (tokens.size() < 2)
      fail(
          "expected `control VESSEL FIELD=VALUE...` (main, hover, retro, rcs_mode, rcs_rot, "
          "rcs_lin, nav)");
    st.control = json::object();
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      const std::string& t = tokens[i].text;
      const auto eq = t.find('=');
      if (eq == std::string::npos || eq == 0) fail("expected FIELD=VALUE, got " + quote(t));
      const std::string name = t.substr(0, eq);
      const std::string value = t.substr(eq + 1);
      if (st.control.contains(name)) fail(quote(name) + " is given twice");
      if (name == "main" || name == "hover" || name == "retro") {
        const auto v = parse_number(value);
        if (!v || *v < 0 || *v > 1)
          fail(quote(name) + " expects a throttle from 0 to 1, got " + quote(value));
        st.control[name] = *v;
      } else if (name == "rcs_mode") {
        if (value != "0" && value != "1" && value != "2")
          fail("rcs_mode expects 0 (off), 1 (rotation) or 2 (translation), got " + quote(value));
        st.control[name] = std::stoi(value);
      } else if (name == "rcs_rot" || name == "rcs_lin") {
        bool in_range = false;
        const auto v = number_list(value, {{-1, 1}, {-1, 1}, {-1, 1}}, in_range);
        if (!in_range) fail(quote(name) + " expects X,Y,Z each from -1 to 1, got " + quote(value));
        if (!v) fail(quote(name) + " expects three numbers X,Y,Z, got " + quote(value));
        st.control[name] = *v;
      } else if (name == "nav") {
        bool ok = false;
        for (const char* m : kNavModes) ok = ok || value == m;
        if (!ok)
          fail(
              "nav expects none, killrot, prograde, retrograde, normal+, normal-, radial+, radial- "
              "or holdlevel, got " +
              quote(value));
        st.control[name] = value;
      } else if (name == "walk") {
        bool in_range = false;
        const auto v = number_list(value, {{-1, 1}, {-1, 1}}, in_range);
        if (!in_range) fail("walk expects FORWARD,TURN each from -1 to 1, got " + quote(value));
        if (!v) fail("walk expects two numbers FORWARD,TURN, got " + quote(value));
        st.control[name] = {{"forward", (*v)[0]}, {"turn", (*v)[1]}};
      } else if (name == "drive") {
        bool in_range = false;
        const auto v = number_list(value, {{-1, 1}, {-1, 1}, {0, 1}}, in_range);
        if (!in_range)
          fail("drive expects THROTTLE,STEER,BRAKE (-1..1, -1..1, 0..1), got " + quote(value));
        if (!v) fail("drive expects three numbers THROTTLE,STEER,BRAKE, got " + quote(value));
        st.control[name] = {{"throttle", (*v)[0]}, {"steer", (*v)[1]}, {"brake", (*v)[2]}};
      } else {
        fail("unknown control " + quote(name) +
             ": expected main, hover, retro, rcs_mode, rcs_rot, rcs_lin, nav, walk or drive");
      }
    }
  }

  std::vector<LogPiece> parse_text(const std::string& text) {
    std::vector<LogPiece> pieces;
    std::string literal;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
        literal += c;
        ++i;
        continue;
      }
      if (c == '}') fail("unmatched '}' in the log text (write }} for a literal brace)");
      if (c != '{') {
        literal += c;
        continue;
      }
      const auto close = text.find('}', i + 1);
      if (close == std::string::npos)
        fail("expected '}' to close '{' in the log text (write {{ for a literal brace)");
      std::string inside = text.substr(i + 1, close - i - 1);
      LogPiece p;
      if (const auto colon = inside.find(':'); colon != std::string::npos) {
        const std::string digits = inside.substr(colon + 1);
        if (digits.empty() || digits.size() > 2 ||
            digits.find_first_not_of("0123456789") != std::string::npos)
          fail("expected {REFERENCE:DECIMALS} with 0 to 99 decimals, got {" + inside + "}");
        p.decimals = std::stoi(digits);
        inside = inside.substr(0, colon);
      }
      if (!is_reference(inside)) fail("{" + inside + "} is not " + kReferenceHelp);
      note_reference(inside);
      if (!literal.empty()) pieces.push_back(LogPiece{std::move(literal), {}, -1});
      literal.clear();
      p.reference = inside;
      pieces.push_back(std::move(p));
      i = close;
    }
    if (!literal.empty()) pieces.push_back(LogPiece{std::move(literal), {}, -1});
    return pieces;
  }

  const std::map<std::string, std::string>& cli_vars_;
  std::map<std::string, std::string> defaults_;
  std::string file_;
  int line_ = 0;
  Bot bot_;
};

// An operand's current value as JSON (literals become JSON too), or nullptr when unknown.
const json* operand_value(const Operand& o, const Telemetry& telemetry, json& scratch) {
  switch (o.kind) {
    case Operand::Kind::Number:
      scratch = o.number;
      return &scratch;
    case Operand::Kind::String:
      scratch = o.text;
      return &scratch;
    case Operand::Kind::Bool:
      scratch = o.boolean;
      return &scratch;
    case Operand::Kind::Reference:
      return telemetry.lookup(o.text);
  }
  return nullptr;
}

bool compare(const Comparison& c, const Telemetry& telemetry) {
  json a_scratch, b_scratch;
  const json* a = operand_value(c.lhs, telemetry, a_scratch);
  const json* b = operand_value(c.rhs, telemetry, b_scratch);
  if (a == nullptr || b == nullptr || a->is_null() || b->is_null()) return false;
  if (a->is_number() && b->is_number()) {
    const double x = a->get<double>();
    const double y = b->get<double>();
    switch (c.op) {
      case CompareOp::Less:
        return x < y;
      case CompareOp::LessEqual:
        return x <= y;
      case CompareOp::Greater:
        return x > y;
      case CompareOp::GreaterEqual:
        return x >= y;
      case CompareOp::Equal:
        return x == y;
      case CompareOp::NotEqual:
        return x != y;
    }
  }
  // Other types compare only for (in)equality, and only with their own kind.
  if (c.op == CompareOp::Equal) return *a == *b;
  if (c.op == CompareOp::NotEqual) return a->type() == b->type() && *a != *b;
  return false;
}

}  // namespace

Bot parse(std::string_view text, const std::map<std::string, std::string>& vars,
          const std::string& file) {
  Parser p(vars, file);
  return p.parse(text);
}

Bot parse_file(const std::string& path, const std::map<std::string, std::string>& vars) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot read the bot file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse(s.str(), vars, path);
}

bool evaluate(const Condition& condition, const Telemetry& telemetry) {
  for (const auto& group : condition.any_of) {
    bool all = true;
    for (const auto& atom : group) {
      bool v = false;
      if (const auto* cmp = std::get_if<Comparison>(&atom.test)) {
        v = compare(*cmp, telemetry);
      } else {
        const auto& ev = std::get<EventTest>(atom.test);
        v = telemetry.has_event(ev.vessel, ev.event);
      }
      if (atom.negated) v = !v;
      if (!v) {
        all = false;
        break;
      }
    }
    if (all) return true;
  }
  return false;
}

std::string format_value(const json* value, int decimals) {
  if (value == nullptr || value->is_null()) return "?";
  if (value->is_string()) return value->get<std::string>();
  if (value->is_number_integer()) return value->dump();
  if (value->is_number()) {
    char buf[64];
    const double x = value->get<double>();
    if (decimals >= 0)
      std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    else
      std::snprintf(buf, sizeof buf, "%.9g", x);
    return buf;
  }
  return value->dump();
}

std::string explain(const Condition& condition, const Telemetry& telemetry) {
  std::string out;
  std::set<std::string> seen;
  auto add = [&](const std::string& s) {
    if (!seen.insert(s).second) return;
    if (!out.empty()) out += ", ";
    out += s;
  };
  for (const auto& group : condition.any_of)
    for (const auto& atom : group) {
      if (const auto* cmp = std::get_if<Comparison>(&atom.test)) {
        for (const Operand* o : {&cmp->lhs, &cmp->rhs})
          if (o->kind == Operand::Kind::Reference) {
            const json* v = telemetry.lookup(o->text);
            add(o->text + " = " + (v ? format_value(v) : "unknown"));
          }
      } else {
        const auto& ev = std::get<EventTest>(atom.test);
        add("event " + ev.vessel + " " + ev.event +
            (telemetry.has_event(ev.vessel, ev.event) ? " seen" : " not seen"));
      }
    }
  return out;
}

std::string interpolate(const std::vector<LogPiece>& pieces, const Telemetry& telemetry) {
  std::string out;
  for (const auto& p : pieces)
    out +=
        p.reference.empty() ? p.literal : format_value(telemetry.lookup(p.reference), p.decimals);
  return out;
}

}  // namespace drm1::client::bot
