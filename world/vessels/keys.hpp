// Keys as the protocol and the runner name them, and the per-class key tables that drive the key
// handler, `help` replies and the documentation from one place.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>

namespace drm1 {

class Vessel;
struct StepContext;

/// A key press: single characters ("q", "u", "["), arrows ("up" ...), numpad ("num0".."num9",
/// "num+", "num-", "num*", "num/", "num."), with modifiers.
struct KeyPress {
  std::string key;
  bool shift = false;
  bool ctrl = false;
};

/// What became of a key press; `message` says why when it was not accepted.
struct KeyResult {
  bool accepted = false;
  std::string message;
  static KeyResult ok(std::string msg = {}) { return {true, std::move(msg)}; }
  static KeyResult refused(std::string msg) { return {false, std::move(msg)}; }
};

struct KeyBinding {
  std::string_view key;
  bool shift = false;
  bool ctrl = false;
  std::string_view description;
  std::function<KeyResult(Vessel&, StepContext&)> action;
};

/// True when `k` is one of the key names the protocol accepts at all.
bool is_valid_key_name(std::string_view k);

const KeyBinding* find_binding(std::span<const KeyBinding> table, const KeyPress& press);

}  // namespace drm1
