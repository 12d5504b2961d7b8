#pragma once
// An RGB raster for plots: lines, dots, rectangles and 5x7 text; saved as PNG.
#include <cstdint>
#include <string>
#include <vector>

namespace robot::app {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255});
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const;
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1, int dash_px = 0);
  void dot(double x, double y, int radius, Rgb c);
  void ring(double x, double y, int radius, Rgb c);
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);
  // Text with its top-left corner at (x, y); scale multiplies the 5x7 glyph size (6x8 cell).
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  static int text_width(const std::string& s, int scale = 1) { return static_cast<int>(s.size()) * 6 * scale; }

  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<std::uint8_t>& rgb() const { return px_; }

 private:
  void stamp(int x, int y, int thickness, Rgb c);
  int w_, h_;
  std::vector<std::uint8_t> px_;
};

// Writes an 8-bit RGB PNG; returns false (with errno-style message) on failure.
bool write_png(const std::string& path, const Canvas& canvas, std::string* error = nullptr);

}  // namespace robot::app
