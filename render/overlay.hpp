// 2-D drawing over a finished image: the built-in 5x7 bitmap font, HUD text panels, markers.
#pragma once

#include <cstdint>
#include <string_view>

#include "render/image.hpp"

namespace drm1::render {

struct Rgb8 {
  std::uint8_t r, g, b;
};

/// Width and height in pixels that `text` (lines split at '\n') takes at `scale`.
int text_width(std::string_view text, int scale);
int text_height(std::string_view text, int scale);

/// Draws text with its top-left corner at (x, y); pixels off the image are skipped.
void draw_text(Image& img, std::string_view text, int x, int y, int scale, Rgb8 colour);
/// Text on a darkened panel, as Orbiter's HUD reads over any background.
void draw_text_panel(Image& img, std::string_view text, int x, int y, int scale, Rgb8 colour);
/// A small diamond marking something too small or far to see, centred at (x, y).
void draw_marker(Image& img, int x, int y, int radius, Rgb8 colour);

}  // namespace drm1::render
