// Base64 (RFC 4648, with padding): how PNG pictures travel inside JSON replies.
#pragma once

#include <cstdint>
#include <span>
#include <optional>
#include <string>
#include <string_view>

namespace drm1::protocol {

std::string base64_encode(std::span<const std::uint8_t> bytes);

/// Decodes standard base64 with `=` padding; whitespace and line breaks are skipped. Returns
/// nullopt for any other character outside the alphabet, misplaced padding or a truncated group.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace drm1::protocol
