#include "estimation/vision/fast_detector.hpp"

#include <algorithm>
#include <cstdlib>

namespace robot::vision {

namespace {
// Bresenham circle of radius 3, clockwise from the top.
constexpr int kCircle[16][2] = {{0, -3}, {1, -3}, {2, -2}, {3, -1}, {3, 0}, {3, 1}, {2, 2}, {1, 3},
                                {0, 3}, {-1, 3}, {-2, 2}, {-3, 1}, {-3, 0}, {-3, -1}, {-2, -2}, {-1, -3}};

// Score of a FAST-9 corner at p (0 if none): the best sum over any 9 contiguous brighter or darker pixels.
int fast9_score(const std::uint8_t* p, const int* off, int t) {
  const int c = p[0];
  // Quick rejection: any 9-arc of the 16 contains pixel 0 or 8, and pixel 4 or 12.
  const int a0 = p[off[0]], a8 = p[off[8]], a4 = p[off[4]], a12 = p[off[12]];
  const bool b0 = a0 > c + t || a0 < c - t, b8 = a8 > c + t || a8 < c - t;
  const bool b4 = a4 > c + t || a4 < c - t, b12 = a12 > c + t || a12 < c - t;
  if (!(b0 || b8) || !(b4 || b12)) return 0;
  int d[16];
  for (int i = 0; i < 16; ++i) d[i] = static_cast<int>(p[off[i]]) - c;
  // Score: the sum over the longest contiguous arc (at least 9), so the tip of a corner, whose arc
  // is longest, beats the pixels beside it even on an ideal step.
  int best = 0;
  for (int sign = -1; sign <= 1; sign += 2) {
    int run = 0, sum = 0;
    // Walk the circle twice so an arc may wrap around; a run is capped at the 16 pixels.
    for (int k = 0; k < 32; ++k) {
      const int v = sign * d[k & 15] - t;
      if (v > 0 && run < 16) {
        ++run;
        sum += v;
        if (run >= 9) best = std::max(best, sum);
      } else {
        run = v > 0 ? 1 : 0;
        sum = v > 0 ? v : 0;
      }
    }
  }
  return best;
}
}  // namespace

void FastDetector::configure(int width, int height, const FastParams& p) {
  p_ = p;
  width_ = width;
  height_ = height;
  const int cells = p.grid_cols * p.grid_rows;
  per_cell_ = std::max(1, (p.max_corners + cells - 1) / cells);
  score_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  cell_best_.assign(static_cast<std::size_t>(cells * per_cell_), FastCorner{});
  cell_count_.assign(static_cast<std::size_t>(cells), 0);
  out_.reserve(static_cast<std::size_t>(cells * per_cell_));
}

std::span<const FastCorner> FastDetector::detect(const std::uint8_t* img, int stride) {
  int off[16];
  for (int i = 0; i < 16; ++i) off[i] = kCircle[i][0] + kCircle[i][1] * stride;
  const int b = std::max(3, p_.border_px);
  std::fill(score_.begin(), score_.end(), 0);
  for (int y = b; y < height_ - b; ++y) {
    const std::uint8_t* row = img + static_cast<std::ptrdiff_t>(y) * stride;
    std::int16_t* srow = score_.data() + static_cast<std::ptrdiff_t>(y) * width_;
    for (int x = b; x < width_ - b; ++x) srow[x] = static_cast<std::int16_t>(std::min(32767, fast9_score(row + x, off, p_.threshold)));
  }
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  const int cw = (width_ + p_.grid_cols - 1) / p_.grid_cols, ch = (height_ + p_.grid_rows - 1) / p_.grid_rows;
  for (int y = b; y < height_ - b; ++y) {
    const std::int16_t* s = score_.data() + static_cast<std::ptrdiff_t>(y) * width_;
    for (int x = b; x < width_ - b; ++x) {
      const int v = s[x];
      if (v == 0) continue;
      // 3x3 non-maximum suppression (ties broken by position so exactly one survives).
      if (v < s[x - 1] || v <= s[x + 1] || v < s[x - width_ - 1] || v < s[x - width_] || v < s[x - width_ + 1] ||
          v <= s[x + width_ - 1] || v <= s[x + width_] || v <= s[x + width_ + 1])
        continue;
      const int cell = (y / ch) * p_.grid_cols + (x / cw);
      FastCorner* best = cell_best_.data() + static_cast<std::ptrdiff_t>(cell) * per_cell_;
      std::int32_t& n = cell_count_[static_cast<std::size_t>(cell)];
      if (n == per_cell_ && v <= best[n - 1].score) continue;
      // Insertion into the cell's short sorted list.
      int i = n < per_cell_ ? n++ : n - 1;
      while (i > 0 && best[i - 1].score < v) {
        best[i] = best[i - 1];
        --i;
      }
      best[i] = {static_cast<std::int16_t>(x), static_cast<std::int16_t>(y), static_cast<std::int16_t>(v)};
    }
  }
  out_.clear();
  // Round-robin over the cells, strongest first in each, so the cap cuts evenly across the view.
  for (int rank = 0; rank < per_cell_; ++rank)
    for (std::size_t c = 0; c < cell_count_.size(); ++c)
      if (rank < cell_count_[c] && static_cast<int>(out_.size()) < p_.max_corners)
        out_.push_back(cell_best_[c * static_cast<std::size_t>(per_cell_) + static_cast<std::size_t>(rank)]);
  return {out_.data(), out_.size()};
}

}  // namespace robot::vision
