#include "estimation/moving_objects/block_matcher.hpp"

#include <algorithm>
#include <cmath>

namespace robot::moving_objects {

void BlockMatcher::configure(int width, int height, const BlockMatcherParams& p) {
  p_ = p;
  w_ = width;
  h_ = height;
  D_ = std::max(1, p.max_disparity_px + 1);
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  cost_.assign(n * static_cast<std::size_t>(D_), 0.0F);
  diff_.assign(n, 0.0F);
  tmp_.assign(n, 0.0F);
  texture_.assign(n, 0.0F);
  right_best_.assign(n, -1);
}

void BlockMatcher::box(const float* src, float* dst) noexcept {
  // Mean over the (2r + 1)^2 window, replicated border, by running sums.
  const int r = p_.window_radius, w = w_, h = h_;
  const float norm = 1.0F / static_cast<float>((2 * r + 1) * (2 * r + 1));
  for (int y = 0; y < h; ++y) {
    const float* s = src + static_cast<std::ptrdiff_t>(y) * w;
    float* t = tmp_.data() + static_cast<std::ptrdiff_t>(y) * w;
    float acc = 0;
    for (int k = -r; k <= r; ++k) acc += s[std::clamp(k, 0, w - 1)];
    for (int x = 0; x < w; ++x) {
      t[x] = acc;
      acc += s[std::min(x + r + 1, w - 1)] - s[std::max(x - r, 0)];
    }
  }
  for (int x = 0; x < w; ++x) {
    float acc = 0;
    for (int k = -r; k <= r; ++k) acc += tmp_[static_cast<std::size_t>(std::clamp(k, 0, h - 1) * w + x)];
    for (int y = 0; y < h; ++y) {
      dst[static_cast<std::ptrdiff_t>(y) * w + x] = acc * norm;
      acc += tmp_[static_cast<std::size_t>(std::min(y + r + 1, h - 1) * w + x)] - tmp_[static_cast<std::size_t>(std::max(y - r, 0) * w + x)];
    }
  }
}

DisparityStats BlockMatcher::compute(const std::uint8_t* left, const std::uint8_t* right, int stride, std::uint16_t* out) noexcept {
  const int w = w_, h = h_;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  for (int d = 0; d < D_; ++d) {
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* l = left + static_cast<std::ptrdiff_t>(y) * stride;
      const std::uint8_t* rr = right + static_cast<std::ptrdiff_t>(y) * stride;
      float* o = diff_.data() + static_cast<std::ptrdiff_t>(y) * w;
      for (int x = 0; x < w; ++x) o[x] = x - d >= 0 ? std::abs(static_cast<float>(l[x]) - static_cast<float>(rr[x - d])) : 255.0F;
    }
    box(diff_.data(), cost_.data() + static_cast<std::size_t>(d) * n);
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* l = left + static_cast<std::ptrdiff_t>(y) * stride;
    float* o = diff_.data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) o[x] = std::abs(static_cast<float>(l[std::min(x + 1, w - 1)]) - static_cast<float>(l[std::max(x - 1, 0)])) * 0.5F;
  }
  box(diff_.data(), texture_.data());
  // The right image's winners: right pixel xr matches left xr + d at cost C(xr + d, d).
  for (int y = 0; y < h; ++y)
    for (int xr = 0; xr < w; ++xr) {
      float best = 1e30F;
      int bd = -1;
      for (int d = 0; d < D_ && xr + d < w; ++d) {
        const float c = cost_[static_cast<std::size_t>(d) * n + static_cast<std::size_t>(y * w + xr + d)];
        if (c < best) best = c, bd = d;
      }
      right_best_[static_cast<std::size_t>(y * w + xr)] = static_cast<std::int16_t>(bd);
    }
  DisparityStats st;
  st.pixels = w * h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      out[i] = 0;
      if (texture_[i] < p_.min_texture) continue;
      float best = 1e30F;
      int bd = -1;
      const int dtop = std::min(D_ - 1, x);
      for (int d = 0; d <= dtop; ++d) {
        const float c = cost_[static_cast<std::size_t>(d) * n + i];
        if (c < best) best = c, bd = d;
      }
      if (bd <= 0 || bd >= dtop) continue;  // at the ends of the range: no parabola, probably wrong
      float second = 1e30F;
      for (int d = 0; d <= dtop; ++d)
        if (std::abs(d - bd) > 1) second = std::min(second, cost_[static_cast<std::size_t>(d) * n + i]);
      if (second < best * static_cast<float>(1.0 + p_.uniqueness)) continue;
      const int xr = x - bd;
      if (xr < 0 || std::abs(right_best_[static_cast<std::size_t>(y * w + xr)] - bd) > p_.lr_tolerance_px) continue;
      const float cm = cost_[static_cast<std::size_t>(bd - 1) * n + i], cp = cost_[static_cast<std::size_t>(bd + 1) * n + i];
      const float den = cm - 2 * best + cp;
      const float sub = den > 1e-6F ? std::clamp(0.5F * (cm - cp) / den, -0.5F, 0.5F) : 0.0F;
      const float disp = static_cast<float>(bd) + sub;
      out[i] = static_cast<std::uint16_t>(std::clamp(disp * 256.0F + 0.5F, 1.0F, 65535.0F));
      ++st.valid;
    }
  st.valid_fraction = st.pixels > 0 ? static_cast<double>(st.valid) / st.pixels : 0.0;
  return st;
}

}  // namespace robot::moving_objects
