#include "drivers/dc1394/rectification_map.hpp"

#include <cmath>

namespace robot::drivers::dc1394 {

bool RectificationMap::source_of(const RawCameraCalibration& raw, const RectifiedCamera& rect, double u, double v,
                                 double& x, double& y) noexcept {
  const double xr = (u - rect.cx) / rect.fx, yr = (v - rect.cy) / rect.fy;
  // R maps raw rays to rectified ones; its transpose maps back.
  const auto& R = raw.rectify_rotation;
  const double X = R[0] * xr + R[3] * yr + R[6];
  const double Y = R[1] * xr + R[4] * yr + R[7];
  const double Z = R[2] * xr + R[5] * yr + R[8];
  if (Z <= 1e-9) return false;
  const double xn = X / Z, yn = Y / Z;
  const auto& d = raw.distortion;  // k1 k2 p1 p2 k3
  const double r2 = xn * xn + yn * yn;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = xn * radial + 2 * d[2] * xn * yn + d[3] * (r2 + 2 * xn * xn);
  const double yd = yn * radial + d[2] * (r2 + 2 * yn * yn) + 2 * d[3] * xn * yn;
  x = raw.fx * xd + raw.cx;
  y = raw.fy * yd + raw.cy;
  return true;
}

bool RectificationMap::build(const RawCameraCalibration& raw, int raw_width, int raw_height, const RectifiedCamera& rect) {
  if (raw_width < 2 || raw_height < 2 || raw_width > 32767 || raw_height > 32767 || rect.width <= 0 || rect.height <= 0 || raw.fx <= 0 || raw.fy <= 0 ||
      rect.fx <= 0 || rect.fy <= 0)
    return false;
  rect_ = rect;
  raw_width_ = raw_width;
  raw_height_ = raw_height;
  taps_ = std::make_unique<Tap[]>(static_cast<std::size_t>(rect.width) * static_cast<std::size_t>(rect.height));
  for (int v = 0; v < rect.height; ++v)
    for (int u = 0; u < rect.width; ++u) {
      Tap& t = taps_[static_cast<std::size_t>(v) * static_cast<std::size_t>(rect.width) + static_cast<std::size_t>(u)];
      double x = 0, y = 0;
      if (!source_of(raw, rect, u, v, x, y) || !(x >= 0) || !(y >= 0) || x > raw_width - 1 || y > raw_height - 1) continue;
      int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      double ax = x - x0, ay = y - y0;
      // The last column/row: step back one so that the 2x2 taps stay inside, with weight on x + 1.
      if (x0 == raw_width - 1) { x0 -= 1; ax = 1.0; }
      if (y0 == raw_height - 1) { y0 -= 1; ay = 1.0; }
      t.x0 = static_cast<std::int16_t>(x0);
      t.y0 = static_cast<std::int16_t>(y0);
      const auto q = [](double a) { return static_cast<std::uint8_t>(std::lround(std::fmin(a * 256.0, 255.0))); };
      t.fx = q(ax);
      t.fy = q(ay);
    }
  return true;
}

void RectificationMap::apply(const std::uint8_t* raw, int raw_stride, std::uint8_t* dst, int dst_stride) const noexcept {
  const Tap* t = taps_.get();
  for (int v = 0; v < rect_.height; ++v) {
    std::uint8_t* out = dst + static_cast<std::ptrdiff_t>(v) * dst_stride;
    for (int u = 0; u < rect_.width; ++u, ++t) {
      if (t->x0 < 0) {
        out[u] = 0;
        continue;
      }
      const std::uint8_t* p = raw + static_cast<std::ptrdiff_t>(t->y0) * raw_stride + t->x0;
      const std::uint32_t fx = t->fx, fy = t->fy;
      const std::uint32_t top = p[0] * (256 - fx) + p[1] * fx;
      const std::uint32_t bottom = p[raw_stride] * (256 - fx) + p[raw_stride + 1] * fx;
      out[u] = static_cast<std::uint8_t>((top * (256 - fy) + bottom * fy + 32768) >> 16);
    }
  }
}

}  // namespace robot::drivers::dc1394
