#pragma once
// FAST-9 corners (Rosten & Drummond 2006) on an 8-bit image, selected with a cap and a spatial
// spread: the image is cut into a grid of cells and each cell keeps only its strongest corners, so
// a textured patch cannot take the whole budget and every part of the view keeps features.
// Buffers are allocated in configure(); detect() never allocates.
#include <cstdint>
#include <span>
#include <vector>

namespace robot::vision {

struct FastCorner {
  std::int16_t x = 0, y = 0;
  std::int16_t score = 0;  // V: the larger sum of |I(p) - I(c)| - threshold, brighter or darker
};

struct FastParams {
  int threshold = 15;      // grey levels
  int max_corners = 500;   // cap over the whole image
  int grid_cols = 16, grid_rows = 12;
  int border_px = 10;      // corners nearer the edge are not reported (room for matching windows)
};

class FastDetector {
 public:
  void configure(int width, int height, const FastParams& p);
  // Corners of `img` (row stride in bytes), at most max_corners, at most ceil(cap / cells) per cell,
  // 3x3 non-maximum suppressed. The span stays valid until the next call.
  std::span<const FastCorner> detect(const std::uint8_t* img, int stride);
  const FastParams& params() const { return p_; }

 private:
  FastParams p_;
  int width_ = 0, height_ = 0, per_cell_ = 1;
  std::vector<std::int16_t> score_;      // per pixel, 0 = not a corner
  std::vector<std::uint8_t> cand_;       // one row: passed the compass test
  std::vector<FastCorner> cell_best_;    // grid cells x per_cell_, sorted by score within a cell
  std::vector<std::int32_t> cell_count_;
  std::vector<FastCorner> out_;
};

}  // namespace robot::vision
