// Key-name validation and lookup in a vessel class's key table.
#include "world/vessels/keys.hpp"

#include <array>

namespace drm1 {

bool is_valid_key_name(std::string_view k) {
  if (k.size() == 1) return k[0] > ' ' && k[0] < 127;
  static constexpr std::array<std::string_view, 20> named = {
      "up",   "down", "left", "right", "num0", "num1", "num2", "num3", "num4", "num5",
      "num6", "num7", "num8", "num9",  "num+", "num-", "num*", "num/", "num.", "space"};
  for (auto n : named)
    if (n == k) return true;
  return false;
}

const KeyBinding* find_binding(std::span<const KeyBinding> table, const KeyPress& press) {
  for (const auto& b : table)
    if (b.key == press.key && b.shift == press.shift && b.ctrl == press.ctrl) return &b;
  return nullptr;
}

}  // namespace drm1
