#pragma once
// The target's appearance as a kernel-weighted histogram of grey levels over its image window
// (Comaniciu's colour-histogram model, grey here: the cameras are monochrome), compared by the
// Bhattacharyya coefficient. Beyond the published method: with it, a person crossing in front of
// the target does not capture the track, and a person standing still (who produces no motion)
// is still found. Pixels are sampled on a grid, so the cost per window is bounded.
#include <array>
#include <cmath>
#include <cstdint>

namespace robot::moving_objects {

struct ImageWindow {
  float cx = 0, cy = 0;          // centre (pixels)
  float half_w = 0, half_h = 0;  // half extents (pixels)
};

struct AppearanceHistogram {
  static constexpr int kBins = 16;
  std::array<float, kBins> bin{};
  bool valid = false;
};

// Histogram of img (width x height, stride bytes) over the window, sampled every `step` pixels,
// weighted by the Epanechnikov kernel (the window's edge, where background leaks in, counts least).
inline void window_histogram(const std::uint8_t* img, int stride, int width, int height, const ImageWindow& win, int step,
                             AppearanceHistogram& out) noexcept {
  out.bin.fill(0.0F);
  out.valid = false;
  float total = 0;
  const int x0 = static_cast<int>(win.cx - win.half_w), x1 = static_cast<int>(win.cx + win.half_w);
  const int y0 = static_cast<int>(win.cy - win.half_h), y1 = static_cast<int>(win.cy + win.half_h);
  const float iw = 1.0F / std::max(win.half_w, 1.0F), ih = 1.0F / std::max(win.half_h, 1.0F);
  for (int y = std::max(y0, 0); y <= std::min(y1, height - 1); y += step) {
    const std::uint8_t* row = img + static_cast<std::ptrdiff_t>(y) * stride;
    const float ny = (static_cast<float>(y) - win.cy) * ih;
    for (int x = std::max(x0, 0); x <= std::min(x1, width - 1); x += step) {
      const float nx = (static_cast<float>(x) - win.cx) * iw;
      const float k = 1.0F - (nx * nx + ny * ny);
      if (k <= 0) continue;
      out.bin[static_cast<std::size_t>(row[x] >> 4)] += k;
      total += k;
    }
  }
  if (total <= 0) return;
  for (float& b : out.bin) b /= total;
  out.valid = true;
}

// Bhattacharyya coefficient: 1 for identical histograms, 0 for disjoint ones.
inline double bhattacharyya(const AppearanceHistogram& a, const AppearanceHistogram& b) noexcept {
  if (!a.valid || !b.valid) return 0.0;
  double s = 0;
  for (int i = 0; i < AppearanceHistogram::kBins; ++i) s += std::sqrt(static_cast<double>(a.bin[static_cast<std::size_t>(i)]) * b.bin[static_cast<std::size_t>(i)]);
  return s;
}

// Moves the model towards an observation (rate in [0, 1]).
inline void blend_histogram(AppearanceHistogram& model, const AppearanceHistogram& obs, float rate) noexcept {
  if (!obs.valid) return;
  if (!model.valid) {
    model = obs;
    return;
  }
  for (int i = 0; i < AppearanceHistogram::kBins; ++i)
    model.bin[static_cast<std::size_t>(i)] = (1 - rate) * model.bin[static_cast<std::size_t>(i)] + rate * obs.bin[static_cast<std::size_t>(i)];
}

}  // namespace robot::moving_objects
