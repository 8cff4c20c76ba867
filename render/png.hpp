// PNG encoding of rendered images with libpng, tuned for speed over size.
#pragma once

#include <cstdint>
#include <vector>

#include "render/image.hpp"

namespace drm1::render {

/// An 8-bit RGB PNG (alpha dropped: frames are opaque). Throws RenderError on a libpng failure.
std::vector<std::uint8_t> encode_png(const Image& image);

/// Decodes an 8-bit RGB or RGBA PNG into an RGBA image (for tests and tools).
Image decode_png(const std::vector<std::uint8_t>& png);

}  // namespace drm1::render
