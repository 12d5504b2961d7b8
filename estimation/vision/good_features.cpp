#include "estimation/vision/good_features.hpp"

#include <algorithm>
#include <cmath>

namespace robot::vision {

namespace {
// 5-wide box sum along x then y, of src into dst (tmp scratch), zero outside.
void box5(const ImageF32& src, ImageF32& tmp, ImageF32& dst) noexcept {
  const int w = src.width, h = src.height;
  for (int y = 0; y < h; ++y) {
    const float* s = src.row(y);
    float* t = tmp.row(y);
    float acc = 0;
    for (int x = 0; x < std::min(2, w); ++x) acc += s[x];
    for (int x = 0; x < w; ++x) {
      if (x + 2 < w) acc += s[x + 2];
      if (x - 3 >= 0) acc -= s[x - 3];
      t[x] = acc;
    }
  }
  // The vertical running sums row by row (the previous output row is each column's accumulator):
  // the same additions in the same order as column by column, without striding down the image.
  if (h == 0) return;
  {
    float* d = dst.row(0);
    for (int x = 0; x < w; ++x) {
      float acc = 0;
      for (int y = 0; y < std::min(2, h); ++y) acc += tmp.row(y)[x];
      if (2 < h) acc += tmp.row(2)[x];
      d[x] = acc;
    }
  }
  for (int y = 1; y < h; ++y) {
    const float* prev = dst.row(y - 1);
    float* d = dst.row(y);
    const float* add = y + 2 < h ? tmp.row(y + 2) : nullptr;
    const float* sub = y - 3 >= 0 ? tmp.row(y - 3) : nullptr;
    if (add && sub)
      for (int x = 0; x < w; ++x) d[x] = (prev[x] + add[x]) - sub[x];
    else if (add)
      for (int x = 0; x < w; ++x) d[x] = prev[x] + add[x];
    else if (sub)
      for (int x = 0; x < w; ++x) d[x] = prev[x] - sub[x];
    else
      for (int x = 0; x < w; ++x) d[x] = prev[x];
  }
}
}  // namespace

void GoodFeatures::configure(int width, int height, const GoodFeaturesParams& p) {
  p_ = p;
  width_ = width;
  height_ = height;
  xx_.resize(width, height);
  xy_.resize(width, height);
  yy_.resize(width, height);
  tmp_.resize(width, height);
  score_.resize(width, height);
  const int cells = std::max(1, p.grid_cols * p.grid_rows);
  per_cell_ = std::max(1, (p.max_corners + cells - 1) / cells);
  cell_best_.assign(static_cast<std::size_t>(cells * per_cell_), {});
  cell_count_.assign(static_cast<std::size_t>(cells), 0);
  out_.reserve(static_cast<std::size_t>(cells * per_cell_));
}

std::span<const CornerPoint> GoodFeatures::detect(const ImageF32& gx, const ImageF32& gy, const std::uint8_t* exclude) noexcept {
  out_.clear();
  if (gx.width != width_ || gx.height != height_) return out_;
  const int w = width_, h = height_;
  for (int y = 0; y < h; ++y) {
    const float* ax = gx.row(y);
    const float* ay = gy.row(y);
    float* pxx = tmp_.row(y);
    float* pxy = xy_.row(y);
    float* pyy = yy_.row(y);
    for (int x = 0; x < w; ++x) {
      pxx[x] = ax[x] * ax[x];
      pxy[x] = ax[x] * ay[x];
      pyy[x] = ay[x] * ay[x];
    }
  }
  // xx_ <- box(tmp_) needs a scratch other than both: use score_ as scratch and fix the order.
  box5(tmp_, score_, xx_);
  box5(xy_, score_, tmp_);
  std::swap(xy_, tmp_);
  box5(yy_, score_, tmp_);
  std::swap(yy_, tmp_);
  float best = 0;
  for (int y = 0; y < h; ++y) {
    const float* a = xx_.row(y);
    const float* b = xy_.row(y);
    const float* c = yy_.row(y);
    float* s = score_.row(y);
    for (int x = 0; x < w; ++x) {
      const float half = 0.5F * (a[x] + c[x]), d = 0.5F * (a[x] - c[x]);
      s[x] = (half - std::sqrt(d * d + b[x] * b[x])) * (1.0F / 25.0F);
      best = std::max(best, s[x]);
    }
  }
  const float floor = std::max(static_cast<float>(p_.min_score), static_cast<float>(p_.quality) * best);
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  const int b = std::max(p_.border_px, 1);
  for (int y = b; y < h - b; ++y) {
    const float* up = score_.row(y - 1);
    const float* s = score_.row(y);
    const float* dn = score_.row(y + 1);
    const int cy = std::min(p_.grid_rows - 1, y * p_.grid_rows / h);
    for (int x = b; x < w - b; ++x) {
      const float v = s[x];
      if (v < floor) continue;
      // 3x3 non-maximum suppression (ties broken towards the first in raster order).
      if (v < s[x - 1] || v <= s[x + 1] || v < up[x - 1] || v < up[x] || v < up[x + 1] || v <= dn[x - 1] || v <= dn[x] ||
          v <= dn[x + 1])
        continue;
      if (exclude && exclude[static_cast<std::ptrdiff_t>(y) * w + x]) continue;
      const int cx = std::min(p_.grid_cols - 1, x * p_.grid_cols / w);
      const int cell = cy * p_.grid_cols + cx;
      CornerPoint* list = cell_best_.data() + static_cast<std::ptrdiff_t>(cell) * per_cell_;
      std::int32_t& n = cell_count_[static_cast<std::size_t>(cell)];
      if (n == per_cell_ && list[n - 1].score >= v) continue;
      int k = n < per_cell_ ? n++ : per_cell_ - 1;
      while (k > 0 && list[k - 1].score < v) {
        list[k] = list[k - 1];
        --k;
      }
      list[k] = {static_cast<float>(x), static_cast<float>(y), v};
    }
  }
  for (std::size_t c = 0; c < cell_count_.size(); ++c)
    for (int k = 0; k < cell_count_[c]; ++k) out_.push_back(cell_best_[c * static_cast<std::size_t>(per_cell_) + static_cast<std::size_t>(k)]);
  return out_;
}

}  // namespace robot::vision
