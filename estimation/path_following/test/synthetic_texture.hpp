#pragma once
// A smooth random texture defined everywhere on the plane (a sum of seeded sinusoids with
// wavelengths of 6 to 60 px), so an image warped by a known transformation can be rendered
// exactly, without the interpolation error of resampling a stored image.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace robot::path_following::test {

class SyntheticTexture {
 public:
  explicit SyntheticTexture(std::uint32_t seed, int components = 40) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), lambda(std::log(6.0), std::log(60.0)), phase(0, 2 * M_PI);
    for (int i = 0; i < components; ++i) {
      const double a = angle(rng), l = std::exp(lambda(rng));
      waves_.push_back({std::cos(a) * 2 * M_PI / l, std::sin(a) * 2 * M_PI / l, phase(rng), 9.0 * std::sqrt(l / 30.0)});
    }
  }
  double operator()(double x, double y) const {
    double v = 0;
    for (const Wave& w : waves_) v += w.amp * std::sin(w.kx * x + w.ky * y + w.phase);
    return 128 + v;
  }

 private:
  struct Wave { double kx, ky, phase, amp; };
  std::vector<Wave> waves_;
};

// img(x, y) = gain * tex(ref + (x - centre) / scale) + bias + noise: the texture point `ref`
// appears at `centre`, magnified by `scale`. 8-bit, clamped.
inline std::vector<std::uint8_t> render(const SyntheticTexture& tex, int w, int h, double ref_x, double ref_y, double cx,
                                        double cy, double scale, double gain, double bias, double noise = 0,
                                        std::uint32_t seed = 0) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h));
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise > 0 ? noise : 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = gain * tex(ref_x + (x - cx) / scale, ref_y + (y - cy) / scale) + bias;
      if (noise > 0) v += n(rng);
      img[static_cast<std::size_t>(y * w + x)] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  return img;
}

}  // namespace robot::path_following::test
