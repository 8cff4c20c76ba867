// Touchdown scatter plot as a PNG: target at the centre, rings at 10 m and 50 m (and at 100 m,
// 500 m, 1, 2, 5, 10 and 20 km when the spread reaches them), landed runs green, crashes red.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "server/montecarlo.hpp"

namespace drm1::server {
namespace {

struct Canvas {
  int w, h;
  std::vector<unsigned char> rgb;
  Canvas(int width, int height) : w(width), h(height), rgb(static_cast<std::size_t>(width * height * 3), 255) {}
  void put(int x, int y, unsigned char r, unsigned char g, unsigned char b) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const auto i = static_cast<std::size_t>((y * w + x) * 3);
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
  void disc(int cx, int cy, int rad, unsigned char r, unsigned char g, unsigned char b) {
    for (int y = -rad; y <= rad; ++y)
      for (int x = -rad; x <= rad; ++x)
        if (x * x + y * y <= rad * rad) put(cx + x, cy + y, r, g, b);
  }
  void ring(int cx, int cy, double rad, unsigned char shade) {
    const int n = std::max(64, static_cast<int>(rad * 8));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * 3.14159265358979 * i / n;
      put(cx + static_cast<int>(std::lround(rad * std::cos(a))), cy + static_cast<int>(std::lround(rad * std::sin(a))),
          shade, shade, shade);
    }
  }
};

}  // namespace

void write_touchdown_plot(const MonteCarloResult& result, const std::string& path) {
  constexpr int kSize = 640;
  double extent = 60.0;
  for (const auto& s : result.samples)
    if (s.landed || s.crashed) extent = std::max(extent, 1.1 * std::hypot(s.touchdown_east_m, s.touchdown_north_m));
  const double px_per_m = (kSize / 2 - 20) / extent;
  Canvas c(kSize, kSize);
  const int cx = kSize / 2, cy = kSize / 2;
  for (int i = 0; i < kSize; ++i) {
    c.put(i, cy, 200, 200, 200);
    c.put(cx, i, 200, 200, 200);
  }
  c.ring(cx, cy, 10 * px_per_m, 120);
  c.ring(cx, cy, 50 * px_per_m, 160);
  for (double r : {100.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0})
    if (r < extent) c.ring(cx, cy, r * px_per_m, 210);
  for (const auto& s : result.samples) {
    if (!s.landed && !s.crashed) continue;
    const int x = cx + static_cast<int>(std::lround(s.touchdown_east_m * px_per_m));
    const int y = cy - static_cast<int>(std::lround(s.touchdown_north_m * px_per_m));
    if (s.crashed)
      c.disc(x, y, 3, 200, 30, 30);
    else
      c.disc(x, y, 2, 20, 140, 40);
  }
  c.disc(cx, cy, 2, 0, 0, 0);

  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("PNG encoding failed for '" + path + "'");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, kSize, kSize, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < kSize; ++y) png_write_row(png, &c.rgb[static_cast<std::size_t>(y * kSize * 3)]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace drm1::server
