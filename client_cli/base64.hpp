// Base64 (RFC 4648, standard alphabet) decoding, for the PNGs the server sends in `render` replies.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace drm1::client {

/// Decodes standard base64 with `=` padding; whitespace and line breaks are skipped. Returns
/// nullopt for any other character outside the alphabet, misplaced padding or a truncated group.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace drm1::client
