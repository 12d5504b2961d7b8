#include "estimation/vision/amplitude_image.hpp"

#include <algorithm>
#include <cmath>

namespace robot::vision {

void AmplitudeNormaliser::configure(int width, int height, double low_percentile, double high_percentile) {
  width_ = width;
  height_ = height;
  low_ = low_percentile;
  high_ = high_percentile;
  hist_.assign(4096, 0);
}

bool AmplitudeNormaliser::apply(const hal::ImageView& a, ImageF32& out) noexcept {
  if (a.format != hal::PixelFormat::Mono16 || a.width != width_ || a.height != height_ || !a.valid() ||
      out.width != width_ || out.height != height_)
    return false;
  std::fill(hist_.begin(), hist_.end(), 0u);
  std::uint32_t nonzero = 0;
  for (int y = 0; y < height_; ++y) {
    const std::uint16_t* r = a.row<const std::uint16_t>(y);
    for (int x = 0; x < width_; ++x) {
      if (r[x] == 0) continue;
      ++hist_[r[x] >> 4];
      ++nonzero;
    }
  }
  auto percentile = [&](double q) {
    const auto target = static_cast<std::uint32_t>(q * nonzero);
    std::uint32_t acc = 0;
    std::size_t bin = 0;
    for (; bin + 1 < hist_.size(); ++bin) {
      acc += hist_[bin];
      if (acc > target) break;
    }
    return static_cast<double>(bin * 16 + 8);
  };
  floor_ = std::max(1.0, percentile(low_));
  scale_ = std::max(floor_ * 1.01, percentile(high_));
  const float lo = static_cast<float>(std::log(floor_));
  const float inv = nonzero > 0 ? static_cast<float>(1.0 / (std::log(scale_) - std::log(floor_))) : 0.0F;
  for (int y = 0; y < height_; ++y) {
    const std::uint16_t* r = a.row<const std::uint16_t>(y);
    float* d = out.row(y);
    for (int x = 0; x < width_; ++x)
      d[x] = r[x] == 0 ? 0.0F : std::clamp((std::log(static_cast<float>(r[x])) - lo) * inv, 0.0F, 1.0F);
  }
  return true;
}

}  // namespace robot::vision
