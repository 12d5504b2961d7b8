#include "estimation/moving_objects/corridor_ranger.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace robot::moving_objects {

namespace {
constexpr int kMaxDisparity = 255;
// |a - b| of two bytes, in a form the compiler turns into saturating byte subtractions.
inline std::uint8_t absdiff(std::uint8_t a, std::uint8_t b) { return a > b ? static_cast<std::uint8_t>(a - b) : static_cast<std::uint8_t>(b - a); }
}

void CorridorRanger::configure(int width, int height, const StereoRig& rig, const Eigen::Isometry3d& base_to_optical,
                               const CorridorRangerParams& p) {
  p_ = p;
  p_.max_disparity_px = std::clamp(p.max_disparity_px, 2, kMaxDisparity);
  p_.min_disparity_px = std::clamp(p.min_disparity_px, 1, p_.max_disparity_px - 1);
  p_.window_radius = std::clamp(p.window_radius, 1, 7);  // 15 x 15 x 255 still fits the 16-bit costs
  w_ = width;
  h_ = height;
  rig_ = rig;
  base_to_optical_ = base_to_optical;
  xs_.clear();
  ys_.clear();
  const int r = p_.window_radius;
  const double lo = p_.min_elevation_deg * M_PI / 180, hi = p_.max_elevation_deg * M_PI / 180;
  // Only points whose match can reach min_disparity_px inside the right image are sampled.
  for (int y = r; y < height - r; y += std::max(1, p_.step_y_px))
    for (int x = r + p_.min_disparity_px + 1; x < width - r - 1; x += std::max(1, p_.step_x_px)) {
      const Eigen::Vector3d ray = base_to_optical.linear() * Eigen::Vector3d((x - rig.cx) / rig.fx, (y - rig.cy) / rig.fy, 1.0);
      const double elevation = std::atan2(ray.z(), std::hypot(ray.x(), ray.y()));
      if (ray.x() <= 0 || elevation < lo || elevation > hi) continue;
      xs_.push_back(static_cast<std::int16_t>(x));
      ys_.push_back(static_cast<std::int16_t>(y));
    }
  ahead_.assign(xs_.size(), 0.0F);
}

CorridorRange CorridorRanger::range(const std::uint8_t* left, const std::uint8_t* right, int stride) noexcept {
  CorridorRange out;
  out.samples = static_cast<int>(xs_.size());
  const int r = p_.window_radius;
  const float np = static_cast<float>((2 * r + 1) * (2 * r + 1));
  // 16-bit costs ((2 r + 1)^2 x 255 < 65536 for r <= 7): twice the lanes of 32-bit ones.
  std::array<std::uint16_t, kMaxDisparity + 1> cost{};
  int n = 0;
  for (std::size_t s = 0; s < xs_.size(); ++s) {
    const int x = xs_[s], y = ys_[s];
    // A flat window matches anywhere.
    int texture = 0;
    for (int j = -r; j <= r; ++j) {
      const std::uint8_t* l = left + static_cast<std::ptrdiff_t>(y + j) * stride;
      for (int i = -r; i <= r; ++i) texture += std::abs(static_cast<int>(l[x + i + 1]) - static_cast<int>(l[x + i - 1]));
    }
    if (0.5F * static_cast<float>(texture) / np < p_.min_texture) continue;
    ++out.textured;
    const int dtop = std::min(p_.max_disparity_px, x - r);
    // cost[k] is the SAD at disparity dtop - k: the right window's pixels run contiguously in k.
    std::fill(cost.begin(), cost.begin() + dtop + 1, std::uint16_t{0});
    for (int j = -r; j <= r; ++j) {
      const std::uint8_t* l = left + static_cast<std::ptrdiff_t>(y + j) * stride;
      const std::uint8_t* rr = right + static_cast<std::ptrdiff_t>(y + j) * stride;
      for (int i = -r; i <= r; ++i) {
        const std::uint8_t lv = l[x + i];
        const std::uint8_t* rp = rr + (x + i - dtop);
        for (int k = 0; k <= dtop; ++k) cost[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(cost[static_cast<std::size_t>(k)] + absdiff(lv, rp[k]));
      }
    }
    int best = 1 << 30, bk = -1;
    for (int k = 0; k <= dtop; ++k)
      if (cost[static_cast<std::size_t>(k)] < best) best = cost[static_cast<std::size_t>(k)], bk = k;
    const int bd = dtop - bk;
    if (bk <= 0 || bk >= dtop) continue;  // at the ends of the range: no parabola, probably wrong
    int second = 1 << 30;
    for (int k = 0; k <= dtop; ++k)
      if (std::abs(k - bk) > 1) second = std::min(second, static_cast<int>(cost[static_cast<std::size_t>(k)]));
    if (static_cast<double>(second) < (1.0 + p_.uniqueness) * static_cast<double>(best)) continue;
    // Sub-pixel: a parabola through the best and its neighbours (k runs against d).
    const double cm = cost[static_cast<std::size_t>(bk + 1)], c0 = best, cp = cost[static_cast<std::size_t>(bk - 1)];
    const double den = cm - 2 * c0 + cp;
    const double d = bd + (den > 1e-9 ? std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) : 0.0);
    // Left-right consistency: the right window's own best match must point back. A background
    // point whose match is hidden behind a near object in the right image (beside every near
    // obstacle) otherwise matches something at random, often at a large disparity.
    if (bd >= p_.min_disparity_px) {
      const int xr = x - bd;
      const int dback = std::min(p_.max_disparity_px, w_ - 1 - r - xr);
      std::fill(cost.begin(), cost.begin() + dback + 1, std::uint16_t{0});
      for (int j = -r; j <= r; ++j) {
        const std::uint8_t* l = left + static_cast<std::ptrdiff_t>(y + j) * stride;
        const std::uint8_t* rr = right + static_cast<std::ptrdiff_t>(y + j) * stride;
        for (int i = -r; i <= r; ++i) {
          const std::uint8_t rv = rr[xr + i];
          const std::uint8_t* lp = l + (xr + i);
          for (int k = 0; k <= dback; ++k) cost[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(cost[static_cast<std::size_t>(k)] + absdiff(rv, lp[k]));
        }
      }
      int back = 1 << 30, bdb = -1;
      for (int k = 0; k <= dback; ++k)
        if (cost[static_cast<std::size_t>(k)] < back) back = cost[static_cast<std::size_t>(k)], bdb = k;
      if (std::abs(bdb - bd) > 1) continue;
    }
    ++out.matched;
    if (bd < p_.min_disparity_px) continue;  // a match, but far beyond anything the stop cares about
    const double Z = rig_.fx * rig_.baseline_m / d;
    const Eigen::Vector3d pc((x - rig_.cx) * Z / rig_.fx, (y - rig_.cy) * Z / rig_.fy, Z);
    const Eigen::Vector3d pb = base_to_optical_ * pc;
    if (pb.x() <= 0 || pb.x() > p_.look_ahead_m || std::abs(pb.y()) > p_.corridor_half_width_m || pb.z() < p_.min_height_m ||
        pb.z() > p_.max_height_m)
      continue;
    ahead_[static_cast<std::size_t>(n)] = static_cast<float>(pb.x());
    ++n;
  }
  out.in_corridor = n;
  out.healthy = out.textured > 0 && static_cast<double>(out.matched) >= p_.min_matched_fraction * out.textured;
  if (n == 0) return out;
  // The nearest point with min_support corridor points (itself included) within support_depth_m
  // behind it.
  std::sort(ahead_.begin(), ahead_.begin() + n);
  const int need = std::max(1, p_.min_support);
  for (int i = 0; i + need - 1 < n; ++i) {
    if (ahead_[static_cast<std::size_t>(i + need - 1)] - ahead_[static_cast<std::size_t>(i)] <= p_.support_depth_m) {
      out.found = true;
      out.distance_m = ahead_[static_cast<std::size_t>(i)];
      int support = 0;
      while (i + support < n && ahead_[static_cast<std::size_t>(i + support)] - ahead_[static_cast<std::size_t>(i)] <= p_.support_depth_m) ++support;
      out.support = support;
      break;
    }
  }
  return out;
}

}  // namespace robot::moving_objects
