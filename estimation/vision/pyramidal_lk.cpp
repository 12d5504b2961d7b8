#include "estimation/vision/pyramidal_lk.hpp"

#include <algorithm>
#include <cmath>

namespace robot::vision {

namespace {
// Bilinear weights of one sub-pixel position, for sampling a window of whole-pixel offsets
// around it (the caller has checked the window lies inside the image).
struct Bilinear {
  int x0, y0;
  float w00, w01, w10, w11;
  Bilinear(float x, float y) noexcept : x0(static_cast<int>(x)), y0(static_cast<int>(y)) {
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    w00 = (1 - fy) * (1 - fx), w01 = (1 - fy) * fx, w10 = fy * (1 - fx), w11 = fy * fx;
  }
  // Row dy of the window of radius r (side pixels) into out.
  void row(const ImageF32& im, int dy, int r, int side, float* out) const noexcept {
    const float* a = im.row(y0 + dy) + (x0 - r);
    const float* b = a + im.width;
    for (int i = 0; i < side; ++i) out[i] = w00 * a[i] + w01 * a[i + 1] + w10 * b[i] + w11 * b[i + 1];
  }
};
}  // namespace

LkStatus PyramidalLk::track_one(const ImagePyramid& a, const ImagePyramid& b, Point2f p, Point2f& q) const noexcept {
  const int r = std::clamp(p_.window_radius, 1, kMaxRadius);
  const int side = 2 * r + 1, n = side * side;
  float T[(2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)], GX[(2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)],
      GY[(2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)];
  const int levels = std::min({p_.max_levels, a.levels(), b.levels()});
  // The flow guess (q - p) at the coarsest level.
  float gx = (q.x - p.x), gy = (q.y - p.y);
  const float scale_top = 1.0F / static_cast<float>(1 << (levels - 1));
  gx *= scale_top;
  gy *= scale_top;
  float residual = 0;
  for (int L = levels - 1; L >= 0; --L) {
    const float s = 1.0F / static_cast<float>(1 << L);
    const ImageF32& I = a.image(L);
    const ImageF32& Ix = a.grad_x(L);
    const ImageF32& Iy = a.grad_y(L);
    const ImageF32& J = b.image(L);
    const float px = p.x * s, py = p.y * s;
    const float lo = static_cast<float>(r) + 1.0F;
    auto inside = [&](const ImageF32& im, float x, float y) {
      return x >= lo && y >= lo && x <= static_cast<float>(im.width) - lo - 1 && y <= static_cast<float>(im.height) - lo - 1;
    };
    if (L == 0 && (px < 0 || py < 0 || px > static_cast<float>(I.width - 1) || py > static_cast<float>(I.height - 1)))
      return LkStatus::OutOfImage;
    // A window over the border samples the replicated edge (slower, so only where needed).
    const bool t_in = inside(I, px, py);
    const auto sample = [](bool in, const ImageF32& im, float x, float y) { return in ? bilinear(im, x, y) : bilinear_clamped(im, x, y); };
    double sxx = 0, sxy = 0, syy = 0;
    int k = 0;
    if (t_in) {
      // Inside the image every window pixel shares the centre's sub-pixel weights: four weights
      // once, then plain row sweeps (the per-pixel bilinear() was half of the pipeline's time).
      const Bilinear w(px, py);
      for (int dy = -r; dy <= r; ++dy, k += side) {
        w.row(I, dy, r, side, T + k);
        w.row(Ix, dy, r, side, GX + k);
        w.row(Iy, dy, r, side, GY + k);
      }
      for (k = 0; k < n; ++k) {
        sxx += GX[k] * GX[k];
        sxy += GX[k] * GY[k];
        syy += GY[k] * GY[k];
      }
    } else {
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx, ++k) {
          const float x = px + static_cast<float>(dx), y = py + static_cast<float>(dy);
          T[k] = sample(t_in, I, x, y);
          GX[k] = sample(t_in, Ix, x, y);
          GY[k] = sample(t_in, Iy, x, y);
          sxx += GX[k] * GX[k];
          sxy += GX[k] * GY[k];
          syy += GY[k] * GY[k];
        }
    }
    const double det = sxx * syy - sxy * sxy;
    const double tr = 0.5 * (sxx + syy);
    const double min_eig = (tr - std::sqrt(std::max(0.0, tr * tr - det))) / n;
    if (min_eig < p_.min_eigen || det <= 0) return LkStatus::Flat;
    const double ixx = syy / det, ixy = -sxy / det, iyy = sxx / det;
    for (int it = 0; it < p_.iterations; ++it) {
      const float qx = px + gx, qy = py + gy;
      if (qx < -lo || qy < -lo || qx > static_cast<float>(J.width) + lo || qy > static_cast<float>(J.height) + lo) return LkStatus::OutOfImage;
      const bool j_in = inside(J, qx, qy);
      double bx = 0, by = 0, res = 0;
      k = 0;
      if (j_in) {
        const Bilinear w(qx, qy);
        float Jw[(2 * kMaxRadius + 1) * (2 * kMaxRadius + 1)];
        for (int dy = -r; dy <= r; ++dy, k += side) w.row(J, dy, r, side, Jw + k);
        float fbx = 0, fby = 0, fres = 0;
        for (k = 0; k < n; ++k) {
          const float e = T[k] - Jw[k];
          fbx += e * GX[k];
          fby += e * GY[k];
          fres += std::abs(e);
        }
        bx = fbx, by = fby, res = fres;
      } else {
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx, ++k) {
            const float e = T[k] - sample(j_in, J, qx + static_cast<float>(dx), qy + static_cast<float>(dy));
            bx += e * GX[k];
            by += e * GY[k];
            res += std::abs(e);
          }
      }
      const double ux = ixx * bx + ixy * by, uy = ixy * bx + iyy * by;
      gx += static_cast<float>(ux);
      gy += static_cast<float>(uy);
      residual = static_cast<float>(res / n);
      if (ux * ux + uy * uy < p_.epsilon_px * p_.epsilon_px) break;
    }
    if (L > 0) {
      gx *= 2;
      gy *= 2;
    }
  }
  q = {p.x + gx, p.y + gy};
  if (q.x < 0 || q.y < 0 || q.x > static_cast<float>(b.width() - 1) || q.y > static_cast<float>(b.height() - 1)) return LkStatus::OutOfImage;
  if (residual > p_.max_residual) return LkStatus::Residual;
  return LkStatus::Ok;
}

int PyramidalLk::track(const ImagePyramid& prev, const ImagePyramid& cur, std::span<const Point2f> from, std::span<Point2f> to,
                       std::span<LkStatus> status, std::span<const Point2f> to_guess) const noexcept {
  const std::size_t n = std::min({from.size(), to.size(), status.size()});
  int ok = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Point2f q = i < to_guess.size() ? to_guess[i] : from[i];
    LkStatus s = track_one(prev, cur, from[i], q);
    if (s == LkStatus::Ok && p_.forward_backward) {
      Point2f back = from[i];
      const LkStatus sb = track_one(cur, prev, q, back);
      const float ex = back.x - from[i].x, ey = back.y - from[i].y;
      if (sb != LkStatus::Ok || ex * ex + ey * ey > static_cast<float>(p_.fb_threshold_px * p_.fb_threshold_px))
        s = LkStatus::ForwardBackward;
    }
    to[i] = q;
    status[i] = s;
    if (s == LkStatus::Ok) ++ok;
  }
  return ok;
}

}  // namespace robot::vision
