#include "estimation/path_following/harris_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace robot::path_following {

void HarrisDetector::configure(int width, int height, const HarrisParams& p) {
  if (p.max_corners < 1 || p.grid_cols < 1 || p.grid_rows < 1) throw std::invalid_argument("HarrisDetector: bad parameters");
  p_ = p;
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  sxx_.assign(n, 0);
  syy_.assign(n, 0);
  sxy_.assign(n, 0);
  tmp_.assign(n, 0);
  response_.assign(n, 0);
  occupied_.assign(n, 0);
  const int cells = p.grid_cols * p.grid_rows;
  per_cell_ = std::max(1, (p.max_corners + cells - 1) / cells * 2);
  cell_best_.assign(static_cast<std::size_t>(cells * per_cell_), {});
  cell_count_.assign(static_cast<std::size_t>(cells), 0);
  out_.reserve(static_cast<std::size_t>(p.max_corners));
}

namespace {
// 5-tap box sum, horizontal then vertical, of src into dst (tmp: scratch).
void box5(const float* src, float* tmp, float* dst, int w, int h) noexcept {
  for (int y = 0; y < h; ++y) {
    const float* r = src + static_cast<std::ptrdiff_t>(y) * w;
    float* t = tmp + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 2; x < w - 2; ++x) t[x] = r[x - 2] + r[x - 1] + r[x] + r[x + 1] + r[x + 2];
  }
  for (int y = 2; y < h - 2; ++y) {
    float* d = dst + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 2; x < w - 2; ++x) {
      float s = 0;
      for (int k = -2; k <= 2; ++k) s += tmp[static_cast<std::ptrdiff_t>(y + k) * w + x];
      d[x] = s;
    }
  }
}
}  // namespace

std::span<const HarrisCorner> HarrisDetector::detect(const ImagePyramid& image, std::span<const HarrisCorner> existing,
                                                     int budget) noexcept {
  out_.clear();
  budget = std::min(budget, p_.max_corners);
  if (budget <= 0) return {};
  const int w = width_, h = height_;
  const vision::ImageF32& gx = image.grad_x(0);
  const vision::ImageF32& gy = image.grad_y(0);
  for (std::size_t i = 0; i < sxx_.size(); ++i) {
    const float a = gx.pixels[i], b = gy.pixels[i];
    response_[i] = a * a;  // products first, summed below
    sxy_[i] = a * b;
    syy_[i] = b * b;
  }
  box5(response_.data(), tmp_.data(), sxx_.data(), w, h);
  box5(sxy_.data(), tmp_.data(), response_.data(), w, h);
  std::swap(sxy_, response_);
  box5(syy_.data(), tmp_.data(), response_.data(), w, h);
  std::swap(syy_, response_);
  float max_r = 0;
  const int b0 = std::max(p_.border_px, 3);
  for (int y = b0; y < h - b0; ++y)
    for (int x = b0; x < w - b0; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      const float det = sxx_[i] * syy_[i] - sxy_[i] * sxy_[i], tr = sxx_[i] + syy_[i];
      const float r = det - static_cast<float>(p_.k) * tr * tr;
      response_[i] = r;
      max_r = std::max(max_r, r);
    }
  // Existing points block a (2 d + 1)^2 neighbourhood.
  std::fill(occupied_.begin(), occupied_.end(), 0);
  const int d = p_.min_distance_px;
  for (const HarrisCorner& e : existing) {
    const int ex = static_cast<int>(std::lround(e.x)), ey = static_cast<int>(std::lround(e.y));
    for (int y = std::max(ey - d, 0); y <= std::min(ey + d, h - 1); ++y)
      for (int x = std::max(ex - d, 0); x <= std::min(ex + d, w - 1); ++x) occupied_[static_cast<std::size_t>(y * w + x)] = 1;
  }
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  const float thr = static_cast<float>(p_.relative_threshold) * max_r;
  const int b = std::max(b0, 1) + 1;
  for (int y = b; y < h - b; ++y)
    for (int x = b; x < w - b; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      const float r = response_[i];
      if (r <= thr || occupied_[i] != 0) continue;
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx != 0 || dy != 0) && response_[i + static_cast<std::size_t>(dy * w + dx)] >= r) {
            is_max = false;
            break;
          }
      if (!is_max) continue;
      // Sub-pixel position from a parabola through the neighbours.
      const float rl = response_[i - 1], rr = response_[i + 1], ru = response_[i - static_cast<std::size_t>(w)],
                  rd = response_[i + static_cast<std::size_t>(w)];
      const float ox = (rl - rr) / (2 * (rl - 2 * r + rr)), oy = (ru - rd) / (2 * (ru - 2 * r + rd));
      const HarrisCorner c{static_cast<float>(x) + (std::isfinite(ox) ? std::clamp(ox, -0.5F, 0.5F) : 0.0F),
                           static_cast<float>(y) + (std::isfinite(oy) ? std::clamp(oy, -0.5F, 0.5F) : 0.0F), r};
      const int cell = std::min(y * p_.grid_rows / h, p_.grid_rows - 1) * p_.grid_cols + std::min(x * p_.grid_cols / w, p_.grid_cols - 1);
      HarrisCorner* slots = cell_best_.data() + static_cast<std::ptrdiff_t>(cell) * per_cell_;
      int& n = cell_count_[static_cast<std::size_t>(cell)];
      if (n == per_cell_ && slots[n - 1].response >= r) continue;
      int k = (n < per_cell_) ? n++ : n - 1;
      while (k > 0 && slots[k - 1].response < r) {
        slots[k] = slots[k - 1];
        --k;
      }
      slots[k] = c;
    }
  // Round robin over the cells: every cell's best first, then every cell's second, ...
  const int cells = p_.grid_cols * p_.grid_rows;
  for (int rank = 0; rank < per_cell_ && static_cast<int>(out_.size()) < budget; ++rank)
    for (int c = 0; c < cells && static_cast<int>(out_.size()) < budget; ++c)
      if (rank < cell_count_[static_cast<std::size_t>(c)]) out_.push_back(cell_best_[static_cast<std::size_t>(c * per_cell_ + rank)]);
  return {out_.data(), out_.size()};
}

}  // namespace robot::path_following
