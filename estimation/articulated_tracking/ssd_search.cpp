#include "estimation/articulated_tracking/ssd_search.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace robot::articulated {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

void SsdSearch::configure(const SsdParams& p) {
  p_ = p;
  p_.template_px |= 1;
  p_.search_px |= 1;
  p_.max_search_px = std::max(p_.max_search_px | 1, p_.search_px);
  const auto t = static_cast<std::size_t>(p_.template_px);
  const auto side = static_cast<std::size_t>(p_.template_px + p_.max_search_px - 1);
  tz_.assign(t * t, 0.0F);
  w_.assign(t * t, 0.0F);
  win_.assign(side * side, 0.0F);
  surface_.assign(static_cast<std::size_t>(p_.max_search_px) * static_cast<std::size_t>(p_.max_search_px), kInf);
}

SsdMatch SsdSearch::search(const float* tpl, const float* mask, const std::uint8_t* image, int width, int height, int stride,
                           int cx, int cy, int radius) {
  SsdMatch out;
  radius = std::clamp(radius, 1, (p_.max_search_px - 1) / 2);
  radius_ = radius;
  const int T = p_.template_px, half = T / 2, n = 2 * radius + 1, side = T + 2 * radius;
  // Zero-mean template over its mask, and its energy (what a match removes).
  double wsum = 0, mean = 0;
  for (int i = 0; i < T * T; ++i) {
    wsum += mask[i];
    mean += mask[i] * tpl[i];
  }
  out.mask_pixels = static_cast<int>(wsum + 0.5);
  if (out.mask_pixels < p_.min_mask_pixels) return out;
  mean /= wsum;
  double energy = 0;
  for (int i = 0; i < T * T; ++i) {
    tz_[static_cast<std::size_t>(i)] = static_cast<float>(tpl[i] - mean);
    w_[static_cast<std::size_t>(i)] = mask[i];
    energy += mask[i] * (tpl[i] - mean) * (tpl[i] - mean);
  }
  // The image window as floats (outside the image: NaN, which marks a displacement invalid).
  const int x0 = cx - half - radius, y0 = cy - half - radius;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int ix = x0 + x, iy = y0 + y;
      win_[static_cast<std::size_t>(y * side + x)] =
          ix < 0 || iy < 0 || ix >= width || iy >= height ? std::numeric_limits<float>::quiet_NaN()
                                                          : static_cast<float>(image[static_cast<std::ptrdiff_t>(iy) * stride + ix]);
    }
  const float inv_w = static_cast<float>(1.0 / wsum);
  float best = kInf;
  int bx = 0, by = 0;
  for (int dy = 0; dy < n; ++dy)
    for (int dx = 0; dx < n; ++dx) {
      float s1 = 0, s2 = 0;
      bool valid = true;
      for (int ty = 0; ty < T; ++ty) {
        const float* row = &win_[static_cast<std::size_t>((dy + ty) * side + dx)];
        const float* tr = &tz_[static_cast<std::size_t>(ty * T)];
        const float* wr = &w_[static_cast<std::size_t>(ty * T)];
        for (int tx = 0; tx < T; ++tx) {
          const float e = row[tx] - tr[tx];
          s1 += wr[tx] * e;
          s2 += wr[tx] * e * e;
        }
      }
      float s = s2 - s1 * s1 * inv_w;
      if (!(s == s)) valid = false;  // NaN: the template left the image
      s = valid ? std::max(s, 0.0F) : kInf;
      surface_[static_cast<std::size_t>(dy * n + dx)] = s;
      if (s < best) {
        best = s;
        bx = dx;
        by = dy;
      }
    }
  if (!std::isfinite(best) || bx == 0 || by == 0 || bx == n - 1 || by == n - 1) return out;
  auto S = [&](int dx, int dy) { return static_cast<double>(surface_[static_cast<std::size_t>((by + dy) * n + bx + dx)]); };
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (!std::isfinite(S(dx, dy))) return out;
  out.found = true;
  out.ssd_min = best;
  out.residual_ratio = energy > 0 ? best / energy : 1.0;
  // Quadratic fit on the 3x3 neighbourhood: gradient and Hessian by central differences.
  const Eigen::Vector2d g(0.5 * (S(1, 0) - S(-1, 0)), 0.5 * (S(0, 1) - S(0, -1)));
  Eigen::Matrix2d H;
  H(0, 0) = S(1, 0) - 2 * S(0, 0) + S(-1, 0);
  H(1, 1) = S(0, 1) - 2 * S(0, 0) + S(0, -1);
  H(0, 1) = H(1, 0) = 0.25 * (S(1, 1) - S(1, -1) - S(-1, 1) + S(-1, -1));
  Eigen::Vector2d sub = Eigen::Vector2d::Zero();
  const double det = H.determinant();
  const bool bowl = H(0, 0) > 0 && det > 0;
  if (bowl) sub = (-H.inverse() * g).cwiseMax(-0.5).cwiseMin(0.5);
  out.displacement = Eigen::Vector2d(bx - radius, by - radius) + sub;
  // Residual per pixel: the noise the surface's curvature is measured against.
  const double sigma2 = std::max(best / std::max(1.0, wsum - 1.0), p_.pixel_noise_grey * p_.pixel_noise_grey);
  // S(d) - S_min ~ d' (H / 2) d, and for a least-squares fit cov = 2 sigma^2 H^-1.
  Eigen::Matrix2d cov_curv = bowl ? Eigen::Matrix2d(2.0 * sigma2 * H.inverse()) : Eigen::Matrix2d(1e4 * Eigen::Matrix2d::Identity());
  // The low-SSD positions and their spread about the minimum.
  const double low = best + p_.low_ssd_chi2 * sigma2;
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  int count = 0, valid_positions = 0;
  for (int dy = 0; dy < n; ++dy)
    for (int dx = 0; dx < n; ++dx) {
      const float s = surface_[static_cast<std::size_t>(dy * n + dx)];
      if (!std::isfinite(s)) continue;
      ++valid_positions;
      if (s > low) continue;
      const Eigen::Vector2d d(dx - bx, dy - by);
      spread += d * d.transpose();
      ++count;
    }
  spread /= std::max(1, count);
  out.low_fraction = static_cast<double>(count) / std::max(1, valid_positions);
  Eigen::Matrix2d cov = cov_curv;
  if (count > 9 && spread.trace() > cov.trace()) cov = spread;
  cov = p_.covariance_scale * cov + p_.covariance_floor_px * p_.covariance_floor_px * Eigen::Matrix2d::Identity();
  out.high_minimum = out.residual_ratio > p_.occlusion_residual_ratio;
  out.flat = out.low_fraction > p_.flat_fraction || !bowl;
  out.occluded = out.high_minimum || out.flat;
  if (out.occluded) cov *= p_.occlusion_inflation;
  out.covariance = cov;
  return out;
}

}  // namespace robot::articulated
