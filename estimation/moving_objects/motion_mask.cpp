#include "estimation/moving_objects/motion_mask.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace robot::moving_objects {

namespace {
constexpr int kHistBins = 512;  // |difference| in quarter grey levels, up to 128
constexpr float kHistScale = 4.0F;

// 3x3 min (erode) or max (dilate) of a 0/255 mask, border pixels replicated. The operation is a
// template parameter and the border columns are done apart, so the row loops vectorise.
template <bool Dilate>
inline std::uint8_t pick(std::uint8_t a, std::uint8_t b) {
  return Dilate ? std::max(a, b) : std::min(a, b);
}

template <bool Dilate>
void morph3_t(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h) {
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = src + static_cast<std::ptrdiff_t>(y) * w;
    std::uint8_t* t = tmp + static_cast<std::ptrdiff_t>(y) * w;
    t[0] = pick<Dilate>(s[0], s[std::min(1, w - 1)]);
    for (int x = 1; x < w - 1; ++x) t[x] = pick<Dilate>(pick<Dilate>(s[x - 1], s[x]), s[x + 1]);
    if (w > 1) t[w - 1] = pick<Dilate>(s[w - 2], s[w - 1]);
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* u = tmp + static_cast<std::ptrdiff_t>(std::max(y - 1, 0)) * w;
    const std::uint8_t* m = tmp + static_cast<std::ptrdiff_t>(y) * w;
    const std::uint8_t* d = tmp + static_cast<std::ptrdiff_t>(std::min(y + 1, h - 1)) * w;
    std::uint8_t* o = dst + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) o[x] = pick<Dilate>(pick<Dilate>(u[x], m[x]), d[x]);
  }
}

void morph3(const std::uint8_t* src, std::uint8_t* dst, std::uint8_t* tmp, int w, int h, bool dilate) {
  if (dilate) morph3_t<true>(src, dst, tmp, w, h);
  else morph3_t<false>(src, dst, tmp, w, h);
}
}  // namespace

void MotionMask::configure(int width, int height, const MotionMaskParams& p) {
  p_ = p;
  w_ = width;
  h_ = height;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  warped_.assign(n, 0);
  valid_.assign(n, 0);
  mask_.assign(n, 0);
  tmp_.assign(n, 0);
  diff_.assign(n, 0.0F);
  smooth_.assign(n, 0.0F);
  integral_.assign(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1), 0);
  labels_.assign(n, 0);
  stack_.assign(n, 0);
  blobs_.reserve(static_cast<std::size_t>(std::max(1, p.max_blobs)));
  hist_.assign(kHistBins, 0);
}

void MotionMask::step(const std::uint8_t* prev, int prev_stride, const std::uint8_t* cur, int cur_stride,
                      const Eigen::Matrix3d& H) noexcept {
  const Eigen::Matrix3d Hi = H.inverse();  // current pixel -> where it was in the previous frame
  const int w = w_, h = h_;
  const float bx = static_cast<float>(p_.border_px);
  // Warp and difference, row by row with the projective map advanced incrementally in x.
  for (int y = 0; y < h; ++y) {
    double sx = Hi(0, 1) * y + Hi(0, 2), sy = Hi(1, 1) * y + Hi(1, 2), sw = Hi(2, 1) * y + Hi(2, 2);
    const std::uint8_t* c = cur + static_cast<std::ptrdiff_t>(y) * cur_stride;
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x, sx += Hi(0, 0), sy += Hi(1, 0), sw += Hi(2, 0)) {
      const std::ptrdiff_t i = row + x;
      bool ok = sw > 1e-9 && x >= p_.border_px && y >= p_.border_px && x < w - p_.border_px && y < h - p_.border_px;
      float u = 0, v = 0;
      if (ok) {
        const double iw = 1.0 / sw;
        u = static_cast<float>(sx * iw);
        v = static_cast<float>(sy * iw);
        ok = u >= bx && v >= bx && u < static_cast<float>(w - 1) - bx && v < static_cast<float>(h - 1) - bx;
      }
      if (!ok) {
        valid_[i] = 0;
        warped_[i] = c[x];
        diff_[i] = 0;
        continue;
      }
      const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
      const float fx = u - static_cast<float>(x0), fy = v - static_cast<float>(y0);
      const std::uint8_t* p0 = prev + static_cast<std::ptrdiff_t>(y0) * prev_stride + x0;
      const std::uint8_t* p1 = p0 + prev_stride;
      const float s = (1 - fy) * ((1 - fx) * p0[0] + fx * p0[1]) + fy * ((1 - fx) * p1[0] + fx * p1[1]);
      valid_[i] = 1;
      warped_[i] = static_cast<std::uint8_t>(s + 0.5F);
      diff_[i] = static_cast<float>(c[x]) - s;
    }
  }
  // 3x3 Gaussian ([1 2 1] / 4 each way) of the signed difference, then its robust noise level.
  std::fill(hist_.begin(), hist_.end(), 0U);
  std::uint32_t counted = 0;
  for (int y = 0; y < h; ++y) {
    const float* u = diff_.data() + static_cast<std::ptrdiff_t>(std::max(y - 1, 0)) * w;
    const float* m = diff_.data() + static_cast<std::ptrdiff_t>(y) * w;
    const float* d = diff_.data() + static_cast<std::ptrdiff_t>(std::min(y + 1, h - 1)) * w;
    float* o = smooth_.data() + static_cast<std::ptrdiff_t>(y) * w;
    const std::uint8_t* val = valid_.data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const int xm = std::max(x - 1, 0), xp = std::min(x + 1, w - 1);
      const float col_m = u[xm] + 2 * m[xm] + d[xm], col_c = u[x] + 2 * m[x] + d[x], col_p = u[xp] + 2 * m[xp] + d[xp];
      o[x] = std::abs(col_m + 2 * col_c + col_p) * (1.0F / 16.0F);
      if (val[x]) {
        ++hist_[static_cast<std::size_t>(std::min(kHistBins - 1, static_cast<int>(o[x] * kHistScale)))];
        ++counted;
      }
    }
  }
  std::uint32_t acc = 0;
  int med_bin = 0;
  for (; med_bin < kHistBins; ++med_bin) {
    acc += hist_[static_cast<std::size_t>(med_bin)];
    if (2 * acc >= counted) break;
  }
  // The median of |N(0, s)| is 0.6745 s.
  sigma_ = (static_cast<double>(med_bin) + 0.5) / kHistScale / 0.6745;
  threshold_ = std::max(p_.min_threshold, p_.threshold_sigmas * sigma_);
  const auto thr = static_cast<float>(threshold_);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  for (std::size_t i = 0; i < n; ++i) mask_[i] = valid_[i] && smooth_[i] > thr ? 255 : 0;
  morphology();
  // Integral image for the window counts.
  moving_ = 0;
  for (int y = 0; y < h; ++y) {
    std::int32_t row = 0;
    const std::uint8_t* m = mask_.data() + static_cast<std::ptrdiff_t>(y) * w;
    std::int32_t* out = integral_.data() + static_cast<std::ptrdiff_t>(y + 1) * (w + 1);
    const std::int32_t* above = out - (w + 1);
    out[0] = 0;
    for (int x = 0; x < w; ++x) {
      row += m[x] ? 1 : 0;
      out[x + 1] = above[x + 1] + row;
    }
    moving_ += row;
  }
  label_blobs();
}

void MotionMask::morphology() noexcept {
  std::uint8_t* m = mask_.data();
  std::vector<std::uint8_t>& t = tmp_;
  std::uint8_t* a = labels_.empty() ? nullptr : reinterpret_cast<std::uint8_t*>(labels_.data());  // scratch (w*h*4 bytes)
  // Opening: erode then dilate.
  morph3(m, a, t.data(), w_, h_, false);
  morph3(a, m, t.data(), w_, h_, true);
  // Closing: dilate k times, erode k times.
  for (int k = 0; k < p_.close_iterations; ++k) {
    morph3(m, a, t.data(), w_, h_, true);
    std::copy(a, a + static_cast<std::ptrdiff_t>(w_) * h_, m);
  }
  for (int k = 0; k < p_.close_iterations; ++k) {
    morph3(m, a, t.data(), w_, h_, false);
    std::copy(a, a + static_cast<std::ptrdiff_t>(w_) * h_, m);
  }
  // The morphology can grow into the undefined border: clear it again.
  const std::size_t n = static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_);
  for (std::size_t i = 0; i < n; ++i)
    if (!valid_[i]) m[i] = 0;
}

void MotionMask::label_blobs() noexcept {
  blobs_.clear();
  const int w = w_, h = h_;
  std::fill(labels_.begin(), labels_.end(), 0);
  std::int32_t next = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::ptrdiff_t i0 = static_cast<std::ptrdiff_t>(y) * w + x;
      if (!mask_[static_cast<std::size_t>(i0)] || labels_[static_cast<std::size_t>(i0)]) continue;
      ++next;
      // Flood fill (8-connected) with an explicit stack.
      MotionBlob b{x, y, x, y, 0, 0, 0};
      double sx = 0, sy = 0;
      std::size_t top = 0;
      stack_[top++] = static_cast<std::int32_t>(i0);
      labels_[static_cast<std::size_t>(i0)] = next;
      while (top > 0) {
        const std::int32_t i = stack_[--top];
        const int px = i % w, py = i / w;
        ++b.area;
        sx += px;
        sy += py;
        b.x0 = std::min(b.x0, px), b.x1 = std::max(b.x1, px), b.y0 = std::min(b.y0, py), b.y1 = std::max(b.y1, py);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = px + dx, qy = py + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const std::size_t j = static_cast<std::size_t>(qy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(qx);
            if (!mask_[j] || labels_[j]) continue;
            labels_[j] = next;
            stack_[top++] = static_cast<std::int32_t>(j);
          }
      }
      b.cx = static_cast<float>(sx / b.area);
      b.cy = static_cast<float>(sy / b.area);
      if (b.area >= p_.min_blob_px && b.area <= p_.max_blob_px && static_cast<int>(blobs_.size()) < p_.max_blobs) blobs_.push_back(b);
    }
}

int merge_blobs(std::span<const MotionBlob> in, int margin_px, std::span<MotionBlob> out) noexcept {
  int n = 0;
  for (const MotionBlob& b : in) {
    if (n < static_cast<int>(out.size())) out[static_cast<std::size_t>(n++)] = b;
  }
  // Repeated pairwise merging until nothing overlaps (n is small: at most max_blobs).
  for (bool merged = true; merged;) {
    merged = false;
    for (int i = 0; i < n && !merged; ++i)
      for (int j = i + 1; j < n && !merged; ++j) {
        MotionBlob& a = out[static_cast<std::size_t>(i)];
        const MotionBlob& b = out[static_cast<std::size_t>(j)];
        if (a.x1 + margin_px < b.x0 || b.x1 + margin_px < a.x0 || a.y1 + margin_px < b.y0 || b.y1 + margin_px < a.y0) continue;
        const int area = a.area + b.area;
        a.cx = (a.cx * static_cast<float>(a.area) + b.cx * static_cast<float>(b.area)) / static_cast<float>(area);
        a.cy = (a.cy * static_cast<float>(a.area) + b.cy * static_cast<float>(b.area)) / static_cast<float>(area);
        a.x0 = std::min(a.x0, b.x0), a.y0 = std::min(a.y0, b.y0), a.x1 = std::max(a.x1, b.x1), a.y1 = std::max(a.y1, b.y1);
        a.area = area;
        out[static_cast<std::size_t>(j)] = out[static_cast<std::size_t>(n - 1)];
        --n;
        merged = true;
      }
  }
  std::sort(out.begin(), out.begin() + n, [](const MotionBlob& a, const MotionBlob& b) { return a.area > b.area; });
  return n;
}

int MotionMask::count_in(int x0, int y0, int x1, int y1) const noexcept {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, w_ - 1), y1 = std::min(y1, h_ - 1);
  if (x1 < x0 || y1 < y0) return 0;
  const auto at = [&](int x, int y) { return integral_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(x)]; };
  return at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0);
}

}  // namespace robot::moving_objects
