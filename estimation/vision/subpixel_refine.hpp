#pragma once
// Sub-pixel refinement of a match: the integer corner the guided matcher chose is moved to where a
// small window of the previous frame, around the feature's previous sub-pixel position, fits best
// (translational Lucas-Kanade, inverse compositional, a few Gauss-Newton steps). The matcher does
// the search, so there is no pyramid and no risk of sliding to a neighbour; this only removes the
// corner detector's whole-pixel quantisation. Allocation-free (fixed-size windows on the stack).
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace robot::vision {

inline float bilinear(const std::uint8_t* img, int stride, float x, float y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const std::uint8_t* p = img + static_cast<std::ptrdiff_t>(y0) * stride + x0;
  return (1 - ay) * ((1 - ax) * p[0] + ax * p[1]) + ay * ((1 - ax) * p[stride] + ax * p[stride + 1]);
}

// Returns false (p_cur unchanged) when the window leaves an image, the texture is too weak or the
// result moves further than max_shift_px from the corner.
inline bool refine_translation(const std::uint8_t* prev, int prev_stride, const std::uint8_t* cur, int cur_stride, int width, int height,
                               const Eigen::Vector2f& p_prev, Eigen::Vector2f& p_cur, float max_shift_px = 1.5F) {
  constexpr int h = 4, n = 2 * h + 1;
  const float margin = h + 2.0F;
  auto inside = [&](const Eigen::Vector2f& p) {
    return p.x() >= margin && p.y() >= margin && p.x() < width - margin && p.y() < height - margin;
  };
  if (!inside(p_prev) || !inside(p_cur)) return false;
  float T[n][n], gx[n][n], gy[n][n];
  Eigen::Matrix2f H = Eigen::Matrix2f::Zero();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = p_prev.x() + static_cast<float>(i - h), y = p_prev.y() + static_cast<float>(j - h);
      T[j][i] = bilinear(prev, prev_stride, x, y);
      gx[j][i] = 0.5F * (bilinear(prev, prev_stride, x + 1, y) - bilinear(prev, prev_stride, x - 1, y));
      gy[j][i] = 0.5F * (bilinear(prev, prev_stride, x, y + 1) - bilinear(prev, prev_stride, x, y - 1));
      H(0, 0) += gx[j][i] * gx[j][i];
      H(0, 1) += gx[j][i] * gy[j][i];
      H(1, 1) += gy[j][i] * gy[j][i];
    }
  H(1, 0) = H(0, 1);
  const float det = H.determinant();
  if (det < 1e-3F * H.trace() * H.trace() || H.trace() < 100.0F) return false;  // an edge or no texture
  const Eigen::Matrix2f Hi = H.inverse();
  const Eigen::Vector2f start = p_cur;
  Eigen::Vector2f p = p_cur;
  for (int it = 0; it < 5; ++it) {
    if (!inside(p)) return false;
    Eigen::Vector2f b = Eigen::Vector2f::Zero();
    // The brightness offset between the windows is removed (lighting changes between frames).
    float mean_i = 0, mean_t = 0;
    float I[n][n];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        I[j][i] = bilinear(cur, cur_stride, p.x() + static_cast<float>(i - h), p.y() + static_cast<float>(j - h));
        mean_i += I[j][i];
        mean_t += T[j][i];
      }
    const float off = (mean_i - mean_t) / (n * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float e = I[j][i] - off - T[j][i];
        b.x() += gx[j][i] * e;
        b.y() += gy[j][i] * e;
      }
    const Eigen::Vector2f dp = Hi * b;
    p -= dp;
    if (dp.squaredNorm() < 1e-4F) break;
  }
  if ((p - start).squaredNorm() > max_shift_px * max_shift_px) return false;
  p_cur = p;
  return true;
}

}  // namespace robot::vision
