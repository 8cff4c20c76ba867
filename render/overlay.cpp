// The bitmap font (5x7 cells, one byte per row, bit 4 leftmost) and the 2-D overlay.
#include "render/overlay.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

namespace drm1::render {
namespace {

constexpr int kCellW = 6;
constexpr int kCellH = 9;

// Printable ASCII from ' ' (32) to '~' (126).
constexpr std::array<std::array<std::uint8_t, 7>, 95> kGlyphs = {{
    {0, 0, 0, 0, 0, 0, 0},         {4, 4, 4, 4, 4, 0, 4},         {10, 10, 0, 0, 0, 0, 0},
    {10, 31, 10, 10, 31, 10, 0},   {4, 15, 20, 14, 5, 30, 4},     {24, 25, 2, 4, 8, 19, 3},
    {12, 18, 20, 8, 21, 18, 13},   {4, 4, 0, 0, 0, 0, 0},         {2, 4, 8, 8, 8, 4, 2},
    {8, 4, 2, 2, 2, 4, 8},         {0, 4, 21, 14, 21, 4, 0},      {0, 4, 4, 31, 4, 4, 0},
    {0, 0, 0, 0, 12, 4, 8},        {0, 0, 0, 31, 0, 0, 0},        {0, 0, 0, 0, 0, 12, 12},
    {1, 1, 2, 4, 8, 16, 16},       {14, 17, 19, 21, 25, 17, 14},  {4, 12, 4, 4, 4, 4, 14},
    {14, 17, 1, 2, 4, 8, 31},      {31, 2, 4, 2, 1, 17, 14},      {2, 6, 10, 18, 31, 2, 2},
    {31, 16, 30, 1, 1, 17, 14},    {6, 8, 16, 30, 17, 17, 14},    {31, 1, 2, 4, 8, 8, 8},
    {14, 17, 17, 14, 17, 17, 14},  {14, 17, 17, 15, 1, 2, 12},    {0, 12, 12, 0, 12, 12, 0},
    {0, 12, 12, 0, 12, 4, 8},      {2, 4, 8, 16, 8, 4, 2},        {0, 0, 31, 0, 31, 0, 0},
    {8, 4, 2, 1, 2, 4, 8},         {14, 17, 1, 2, 4, 0, 4},       {14, 17, 1, 13, 21, 21, 14},
    {14, 17, 17, 31, 17, 17, 17},  {30, 17, 17, 30, 17, 17, 30},  {14, 17, 16, 16, 16, 17, 14},
    {28, 18, 17, 17, 17, 18, 28},  {31, 16, 16, 30, 16, 16, 31},  {31, 16, 16, 30, 16, 16, 16},
    {14, 17, 16, 23, 17, 17, 15},  {17, 17, 17, 31, 17, 17, 17},  {14, 4, 4, 4, 4, 4, 14},
    {7, 2, 2, 2, 2, 18, 12},       {17, 18, 20, 24, 20, 18, 17},  {16, 16, 16, 16, 16, 16, 31},
    {17, 27, 21, 21, 17, 17, 17},  {17, 17, 25, 21, 19, 17, 17},  {14, 17, 17, 17, 17, 17, 14},
    {30, 17, 17, 30, 16, 16, 16},  {14, 17, 17, 17, 21, 18, 13},  {30, 17, 17, 30, 20, 18, 17},
    {15, 16, 16, 14, 1, 1, 30},    {31, 4, 4, 4, 4, 4, 4},        {17, 17, 17, 17, 17, 17, 14},
    {17, 17, 17, 17, 17, 10, 4},   {17, 17, 17, 21, 21, 21, 10},  {17, 17, 10, 4, 10, 17, 17},
    {17, 17, 17, 10, 4, 4, 4},     {31, 1, 2, 4, 8, 16, 31},      {14, 8, 8, 8, 8, 8, 14},
    {16, 16, 8, 4, 2, 1, 1},       {14, 2, 2, 2, 2, 2, 14},       {4, 10, 17, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 31},        {8, 4, 0, 0, 0, 0, 0},         {0, 0, 14, 1, 15, 17, 15},
    {16, 16, 22, 25, 17, 17, 30},  {0, 0, 14, 16, 16, 17, 14},    {1, 1, 13, 19, 17, 17, 15},
    {0, 0, 14, 17, 31, 16, 14},    {6, 9, 8, 28, 8, 8, 8},        {0, 15, 17, 17, 15, 1, 14},
    {16, 16, 22, 25, 17, 17, 17},  {4, 0, 12, 4, 4, 4, 14},       {2, 0, 6, 2, 2, 18, 12},
    {16, 16, 18, 20, 24, 20, 18},  {12, 4, 4, 4, 4, 4, 14},       {0, 0, 26, 21, 21, 17, 17},
    {0, 0, 22, 25, 17, 17, 17},    {0, 0, 14, 17, 17, 17, 14},    {0, 0, 30, 17, 30, 16, 16},
    {0, 0, 13, 19, 15, 1, 1},      {0, 0, 22, 25, 16, 16, 16},    {0, 0, 14, 16, 14, 1, 30},
    {8, 8, 28, 8, 8, 9, 6},        {0, 0, 17, 17, 17, 19, 13},    {0, 0, 17, 17, 17, 10, 4},
    {0, 0, 17, 17, 21, 21, 10},    {0, 0, 17, 10, 4, 10, 17},     {0, 0, 17, 17, 15, 1, 14},
    {0, 0, 31, 2, 4, 8, 31},       {2, 4, 4, 8, 4, 4, 2},         {4, 4, 4, 4, 4, 4, 4},
    {8, 4, 4, 2, 4, 4, 8},         {0, 0, 8, 21, 2, 0, 0},
}};

void put(Image& img, int x, int y, Rgb8 c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = img.rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                                       static_cast<std::size_t>(x)) * 4;
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
  p[3] = 255;
}

}  // namespace

int text_width(std::string_view text, int scale) {
  std::size_t longest = 0, current = 0;
  for (char ch : text) {
    current = ch == '\n' ? 0 : current + 1;
    longest = std::max(longest, current);
  }
  return static_cast<int>(longest) * kCellW * scale;
}

int text_height(std::string_view text, int scale) {
  if (text.empty()) return 0;
  const auto lines = 1 + std::count(text.begin(), text.end(), '\n');
  return static_cast<int>(lines) * kCellH * scale;
}

void draw_text(Image& img, std::string_view text, int x, int y, int scale, Rgb8 colour) {
  int cx = x, cy = y;
  for (char ch : text) {
    if (ch == '\n') {
      cx = x;
      cy += kCellH * scale;
      continue;
    }
    const int code = static_cast<unsigned char>(ch);
    const auto& g = kGlyphs[static_cast<std::size_t>(code >= 32 && code <= 126 ? code - 32 : '?' - 32)];
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g[static_cast<std::size_t>(row)] & (16 >> col))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) put(img, cx + col * scale + sx, cy + row * scale + sy, colour);
    cx += kCellW * scale;
  }
}

void draw_text_panel(Image& img, std::string_view text, int x, int y, int scale, Rgb8 colour) {
  const int pad = 3 * scale;
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(img.width, x + text_width(text, scale) + 2 * pad);
  const int y1 = std::min(img.height, y + text_height(text, scale) + 2 * pad);
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      std::uint8_t* p = img.rgba.data() + (static_cast<std::size_t>(py) * static_cast<std::size_t>(img.width) +
                                           static_cast<std::size_t>(px)) * 4;
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(p[k] * 2 / 5);
    }
  draw_text(img, text, x + pad, y + pad, scale, colour);
}

void draw_marker(Image& img, int x, int y, int radius, Rgb8 colour) {
  for (int dy = -radius; dy <= radius; ++dy) {
    const int dx = radius - std::abs(dy);
    put(img, x - dx, y + dy, colour);
    put(img, x + dx, y + dy, colour);
  }
  put(img, x, y, colour);
}

}  // namespace drm1::render
