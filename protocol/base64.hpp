// Base64 (RFC 4648, with padding): how PNG pictures travel inside JSON replies.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace drm1::protocol {

std::string base64_encode(std::span<const std::uint8_t> bytes);

}  // namespace drm1::protocol
