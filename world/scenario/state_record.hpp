// A state record: one scenario line of exact values (a flight computer's filters, triggers and
// plans; a class's timers). A class lists its fields once, in one exchange function, and the
// same list writes the line (StateWriter) and reads it back (StateReader): the order is the
// format, so a field can never be written and forgotten on reading.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "world/math.hpp"

namespace drm1::scenario {

class StateIo {
 public:
  virtual ~StateIo() = default;
  /// Doubles travel as 17 significant digits (inf and nan included): read back bit for bit.
  virtual void value(double& v) = 0;
  virtual void value(std::int64_t& v) = 0;
  virtual void value(std::uint64_t& v) = 0;  // a seed
  /// A name without blanks ("-" stands for the empty one).
  virtual void value(std::string& v) = 0;
  virtual bool reading() const = 0;

  void value(int& v);
  void value(bool& v);
  void value(char& v);
  void value(Vec3& v);
  void value(Quat& v);
  template <class E>
  requires std::is_enum_v<E>
  void value(E& e) {
    auto i = static_cast<std::int64_t>(e);
    value(i);
    e = static_cast<E>(i);
  }
  template <class T>
  void value(std::optional<T>& v) {
    bool has = v.has_value();
    value(has);
    if (!has) {
      v.reset();
      return;
    }
    if (!v) v.emplace();
    value(*v);
  }
  template <class... T>
  void values(T&... v) {
    (value(v), ...);
  }
};

/// Collects the values of one record as the line's text.
class StateWriter final : public StateIo {
 public:
  using StateIo::value;
  void value(double& v) override;
  void value(std::int64_t& v) override;
  void value(std::uint64_t& v) override;
  void value(std::string& v) override;
  bool reading() const override { return false; }
  const std::string& text() const { return text_; }

 private:
  void word(std::string_view w);
  std::string text_;
};

/// Reads a record's line back into the same fields; the first fault is kept (a word that is not
/// a number, too few or too many words) and the fields read after it are left as they were.
class StateReader final : public StateIo {
 public:
  explicit StateReader(std::string_view text);
  using StateIo::value;
  void value(double& v) override;
  void value(std::int64_t& v) override;
  void value(std::uint64_t& v) override;
  void value(std::string& v) override;
  bool reading() const override { return true; }
  /// Nothing when the record was read whole; else what was wrong (the caller names the key).
  std::optional<std::string> error() const;

 private:
  const std::string* next();
  template <class Int>
  void whole(Int& v);
  std::vector<std::string> words_;
  std::size_t at_ = 0;
  std::string error_;
};

/// Writes a record with `exchange(io)` and returns its text.
template <class F>
std::string record_text(F&& exchange) {
  StateWriter w;
  exchange(w);
  return w.text();
}

/// Reads `text` with `exchange(io)`; the fault, as "KEY: ...", if any.
template <class F>
std::optional<std::string> read_record(std::string_view key, std::string_view text, F&& exchange) {
  StateReader r(text);
  exchange(r);
  if (auto e = r.error()) return std::string(key) + ": " + *e;
  return std::nullopt;
}

}  // namespace drm1::scenario
