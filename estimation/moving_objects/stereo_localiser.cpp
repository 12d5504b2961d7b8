#include "estimation/moving_objects/stereo_localiser.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Cholesky>

namespace robot::moving_objects {

Eigen::Vector3d triangulate_rectified(const StereoRig& rig, double xl, double xr, double y) noexcept {
  // Each image coordinate gives one linear equation in (X, Y, Z): fx X + (cx - u) Z = fx t_x for
  // a camera at x = t_x, and fy Y + (cy - v) Z = 0; four equations, least squares.
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d b;
  A << rig.fx, 0, rig.cx - xl, 0, rig.fy, rig.cy - y, rig.fx, 0, rig.cx - xr, 0, rig.fy, rig.cy - y;
  b << 0, 0, rig.fx * rig.baseline_m, 0;
  return (A.transpose() * A).ldlt().solve(A.transpose() * b);
}

StereoFix StereoLocaliser::locate(const std::uint8_t* left, const std::uint8_t* right, int stride, int width, int height,
                                  const ImageWindow& win, double disparity_prior) const noexcept {
  int dmin = p_.min_disparity_px, dmax = p_.max_disparity_px;
  if (disparity_prior > 0) {
    const double band = std::max(3.0, p_.prior_band * disparity_prior);
    dmin = std::max(dmin, static_cast<int>(std::floor(disparity_prior - band)));
    dmax = std::min(dmax, static_cast<int>(std::ceil(disparity_prior + band)));
  }
  return locate_between(left, right, stride, width, height, win, dmin, dmax);
}

StereoFix StereoLocaliser::locate_between(const std::uint8_t* left, const std::uint8_t* right, int stride, int width, int height,
                                          const ImageWindow& win, int dmin, int dmax, int step_px) const noexcept {
  StereoFix fix;
  constexpr int kMaxMatches = 512;
  std::array<float, kMaxMatches> xl{}, xr{}, yy{}, disp{};
  int n = 0;
  const int r = std::clamp(p_.patch_radius, 1, 7), side = 2 * r + 1;
  const double np = static_cast<double>(side * side);
  dmin = std::max(dmin, p_.min_disparity_px);
  dmax = std::min(dmax, p_.max_disparity_px);
  if (dmax < dmin) return fix;
  const int x0 = std::max(static_cast<int>(win.cx - win.half_w), r + dmin + 1), x1 = std::min(static_cast<int>(win.cx + win.half_w), width - r - 2);
  const int y0 = std::max(static_cast<int>(win.cy - win.half_h), r), y1 = std::min(static_cast<int>(win.cy + win.half_h), height - r - 1);
  const int step = std::max(1, step_px > 0 ? step_px : p_.sample_step);
  for (int y = y0; y <= y1 && n < kMaxMatches; y += step)
    for (int x = x0; x <= x1 && n < kMaxMatches; x += step) {
      // The left patch's mean and spread.
      double sl = 0, sll = 0;
      for (int dy = -r; dy <= r; ++dy) {
        const std::uint8_t* p = left + static_cast<std::ptrdiff_t>(y + dy) * stride + x - r;
        for (int k = 0; k < side; ++k) {
          sl += p[k];
          sll += static_cast<double>(p[k]) * p[k];
        }
      }
      const double ml = sl / np, vl = sll / np - ml * ml;
      if (vl < p_.min_patch_std * p_.min_patch_std) continue;
      ++fix.candidates;
      double best = -2, prev_score = -2, best_prev = -2, best_next = -2;
      int best_d = -1;
      const int dtop = std::min(dmax, x - r);
      for (int d = dmin; d <= dtop; ++d) {
        double sr = 0, srr = 0, slr = 0;
        for (int dy = -r; dy <= r; ++dy) {
          const std::uint8_t* p = left + static_cast<std::ptrdiff_t>(y + dy) * stride + x - r;
          const std::uint8_t* q = right + static_cast<std::ptrdiff_t>(y + dy) * stride + x - d - r;
          for (int k = 0; k < side; ++k) {
            sr += q[k];
            srr += static_cast<double>(q[k]) * q[k];
            slr += static_cast<double>(p[k]) * q[k];
          }
        }
        const double mr = sr / np, vr = srr / np - mr * mr;
        const double ncc = vr > 1e-6 ? (slr / np - ml * mr) / std::sqrt(vl * vr) : -1;
        if (ncc > best) {
          best = ncc;
          best_d = d;
          best_prev = prev_score;
          best_next = -2;
        } else if (d == best_d + 1) {
          best_next = ncc;
        }
        prev_score = ncc;
      }
      if (best_d < 0 || best < p_.min_ncc) continue;
      // Sub-pixel disparity: the parabola through the best score and its neighbours.
      double sub = 0;
      if (best_prev > -2 && best_next > -2) {
        const double den = best_prev - 2 * best + best_next;
        if (den < -1e-9) sub = std::clamp(0.5 * (best_prev - best_next) / den, -0.5, 0.5);
      }
      const double d = best_d + sub;
      if (d <= 0.5) continue;
      xl[static_cast<std::size_t>(n)] = static_cast<float>(x);
      xr[static_cast<std::size_t>(n)] = static_cast<float>(x - d);
      yy[static_cast<std::size_t>(n)] = static_cast<float>(y);
      disp[static_cast<std::size_t>(n)] = static_cast<float>(d);
      ++n;
    }
  fix.matched = n;
  if (n < p_.min_accepted) return fix;
  std::array<float, kMaxMatches> sorted{};
  std::copy(disp.begin(), disp.begin() + n, sorted.begin());
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + n);
  const double med = sorted[static_cast<std::size_t>(n / 2)];
  const double band = std::max(1.0, p_.median_band * med);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sd = 0, sdd = 0, sx = 0, sxx = 0;
  int acc = 0;
  for (int i = 0; i < n; ++i) {
    if (std::abs(disp[static_cast<std::size_t>(i)] - med) > band) continue;
    const Eigen::Vector3d P = triangulate_rectified(rig_, xl[static_cast<std::size_t>(i)], xr[static_cast<std::size_t>(i)], yy[static_cast<std::size_t>(i)]);
    sum += P;
    sd += disp[static_cast<std::size_t>(i)];
    sdd += static_cast<double>(disp[static_cast<std::size_t>(i)]) * disp[static_cast<std::size_t>(i)];
    sx += P.x();
    sxx += P.x() * P.x();
    ++acc;
  }
  fix.accepted = acc;
  if (acc < p_.min_accepted) return fix;
  fix.p_cam = sum / acc;
  fix.disparity_px = sd / acc;
  fix.distance_m = std::hypot(fix.p_cam.x(), fix.p_cam.z());
  fix.bearing_rad = std::atan2(-fix.p_cam.x(), fix.p_cam.z());
  // The mean's uncertainty: the spread of the accepted disparities over sqrt(n), with a floor of
  // a tenth of a pixel for the calibration the spread cannot show.
  const double sdisp = std::sqrt(std::max(0.0, sdd / acc - fix.disparity_px * fix.disparity_px) / acc + 0.01);
  fix.distance_std_m = fix.distance_m * fix.distance_m / (rig_.fx * rig_.baseline_m) * sdisp;
  const double sxs = std::sqrt(std::max(0.0, sxx / acc - (sx / acc) * (sx / acc)) / acc);
  fix.bearing_std_rad = std::atan2(sxs + fix.distance_m * 0.5 / rig_.fx, fix.distance_m);
  fix.ok = true;
  return fix;
}

}  // namespace robot::moving_objects
