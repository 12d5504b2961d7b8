#pragma once
// Test images without the simulator: a continuous multi-octave value-noise texture sampled through
// a homography, so that a known image motion is exact to the sub-pixel.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace robot::moving_objects::test {

inline double hash01(int x, int y, int seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393U + static_cast<std::uint32_t>(y) * 668265263U + static_cast<std::uint32_t>(seed) * 2246822519U;
  h = (h ^ (h >> 13)) * 1274126177U;
  return static_cast<double>(h ^ (h >> 16)) / 4294967295.0;
}

// Smooth value noise with octaves from period 32 px down to 2 px, in [0, 1].
inline double texture(double x, double y, int seed) {
  double v = 0, amp = 0.5, norm = 0;
  for (double period = 32; period >= 2; period /= 2, amp *= 0.75) {
    const double u = x / period, w = y / period;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(w));
    double fu = u - i, fw = w - j;
    fu = fu * fu * (3 - 2 * fu);
    fw = fw * fw * (3 - 2 * fw);
    const int s = seed + static_cast<int>(period);
    const double a = hash01(i, j, s), b = hash01(i + 1, j, s), c = hash01(i, j + 1, s), d = hash01(i + 1, j + 1, s);
    v += amp * ((1 - fw) * ((1 - fu) * a + fu * b) + fw * ((1 - fu) * c + fu * d));
    norm += amp;
  }
  return v / norm;
}

struct Grey {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;
  Grey(int width, int height) : w(width), h(height), px(static_cast<std::size_t>(width * height), 0) {}
  std::uint8_t& at(int x, int y) { return px[static_cast<std::size_t>(y * w + x)]; }
  const std::uint8_t* data() const { return px.data(); }
};

// Pixel (x, y) of the image shows the texture at H^-1 (x, y) (H: texture plane -> image).
inline void render_plane(Grey& img, const Eigen::Matrix3d& H, int seed, double noise = 0.0, int noise_seed = 0) {
  const Eigen::Matrix3d Hi = H.inverse();
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) {
      const Eigen::Vector2d p = (Hi * Eigen::Vector3d(x, y, 1)).hnormalized();
      double v = 30 + 200 * texture(p.x(), p.y(), seed);
      if (noise > 0) v += noise * (hash01(x, y, noise_seed) + hash01(y, x, noise_seed + 7) - 1.0) * 2.45;  // ~uniform sum
      img.at(x, y) = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
}

// Pastes a textured rectangle (its own texture, offset by (ox, oy) in texture space) at (x0, y0).
inline void paste_rect(Grey& img, int x0, int y0, int w, int h, int seed, double ox = 0, double oy = 0, double gain = 1.0) {
  for (int y = std::max(0, y0); y < std::min(img.h, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img.w, x0 + w); ++x)
      img.at(x, y) = static_cast<std::uint8_t>(std::clamp(gain * (20 + 120 * texture(x - x0 + ox, y - y0 + oy, seed)), 0.0, 255.0));
}

inline void paste_square(Grey& img, int x0, int y0, int size, int seed, double ox = 0, double oy = 0, double gain = 1.0) {
  paste_rect(img, x0, y0, size, size, seed, ox, oy, gain);
}

inline Eigen::Matrix3d camera_rotation_homography(double fx, double cx, double cy, double yaw, double pitch, double roll) {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fx, cy, 0, 0, 1;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY())).toRotationMatrix();
  return K * R * K.inverse();
}

}  // namespace robot::moving_objects::test
