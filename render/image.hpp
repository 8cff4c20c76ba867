// An RGBA8 picture, top row first, and the error every renderer refusal throws.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace drm1::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, rows top to bottom

  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(x)) * 4;
  }
};

/// Raised for requests the renderer cannot draw (unknown vessel, bad size, no target ...);
/// the message says what was wrong and what is allowed.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kMaxImageWidth = 1920;
inline constexpr int kMaxImageHeight = 1080;

}  // namespace drm1::render
