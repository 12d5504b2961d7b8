#include "app/report/canvas.hpp"

#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "app/report/font5x7.hpp"

namespace robot::app {

Canvas::Canvas(int width, int height, Rgb bg) : w_(width), h_(height), px_(static_cast<std::size_t>(width * height * 3)) {
  for (std::size_t i = 0; i < px_.size(); i += 3) {
    px_[i] = bg.r;
    px_[i + 1] = bg.g;
    px_[i + 2] = bg.b;
  }
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x)) * 3;
  px_[i] = c.r;
  px_[i + 1] = c.g;
  px_[i + 2] = c.b;
}

Rgb Canvas::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return {};
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x)) * 3;
  return {px_[i], px_[i + 1], px_[i + 2]};
}

void Canvas::stamp(int x, int y, int t, Rgb c) {
  const int r0 = -(t - 1) / 2;
  for (int dy = r0; dy < r0 + t; ++dy)
    for (int dx = r0; dx < r0 + t; ++dx) set(x + dx, y + dy, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, int thickness, int dash_px) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (dash_px > 0 && (static_cast<int>(t * len) / dash_px) % 2 == 1) continue;
    stamp(static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))),
          thickness, c);
  }
}

void Canvas::dot(double x, double y, int radius, Rgb c) {
  const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (dx * dx + dy * dy <= radius * radius) set(cx + dx, cy + dy, c);
}

void Canvas::ring(double x, double y, int radius, Rgb c) {
  const int n = std::max(16, radius * 8);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    set(static_cast<int>(std::lround(x + radius * std::cos(a))), static_cast<int>(std::lround(y + radius * std::sin(a))), c);
  }
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) set(x, y, c);
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int ch = static_cast<unsigned char>(s[k]);
    if (ch < 32 || ch > 126) continue;
    for (int col = 0; col < 5; ++col) {
      const std::uint8_t bits = kFont5x7[ch - 32][col];
      for (int row = 0; row < 8; ++row) {
        if (!(bits & (1u << row))) continue;
        const int px = x + (static_cast<int>(k) * 6 + col) * scale;
        fill_rect(px, y + row * scale, px + scale - 1, y + row * scale + scale - 1, c);
      }
    }
  }
}

bool write_png(const std::string& path, const Canvas& canvas, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    if (error) *error = "libpng failed while writing " + path;
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(canvas.width()), static_cast<png_uint_32>(canvas.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < canvas.height(); ++y) {
    auto* row = const_cast<png_bytep>(canvas.rgb().data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas.width()) * 3);
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool ok = std::fclose(f) == 0;
  if (!ok && error) *error = "cannot finish " + path + ": " + std::strerror(errno);
  return ok;
}

}  // namespace robot::app
