#include "estimation/scene_reconstruction/multi_baseline_depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/vision/patch_sad.hpp"

namespace robot::scene {

double MultiBaselineDepth::cost_at(const CameraRig& rig, const FrameHistory& h, int x, int y, const Eigen::Vector3d& ray,
                                   double inv_depth, int frames) const {
  const StoredFrame& cur = h.at(0);
  const Eigen::Vector3d xw = cur.T_world_cam * (ray / inv_depth);
  const int hw = p_.window_half_px, w = rig.width(), ht = rig.height();
  double sum = 0;
  for (int k = 1; k <= frames; ++k) {
    const StoredFrame& f = h.at(k * p_.frame_stride);
    Eigen::Vector2d px;
    if (!rig.project_into(xw, cam_world_[static_cast<std::size_t>(k)], px)) return std::numeric_limits<double>::infinity();
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (!vision::window_inside(u, v, hw, w, ht)) return std::numeric_limits<double>::infinity();
    sum += vision::patch_sad(cur.pixels, w, x, y, f.pixels, w, u, v, hw);
  }
  return sum / (frames * 4.0 * hw * hw);
}

DepthEstimate MultiBaselineDepth::search(const CameraRig& rig, const FrameHistory& h, int x, int y) {
  DepthEstimate out;
  const int frames = std::min(p_.max_frames, (h.size() - 1) / p_.frame_stride);
  if (frames < 1) {
    out.refusal = DepthEstimate::Refusal::NoBaseline;
    return out;
  }
  const Eigen::Vector3d c0 = h.at(0).T_world_cam.translation();
  if ((h.at(frames * p_.frame_stride).T_world_cam.translation() - c0).norm() < p_.min_baseline_m) {
    out.refusal = DepthEstimate::Refusal::NoBaseline;
    return out;
  }
  if (!vision::window_inside(x, y, p_.window_half_px, rig.width(), rig.height())) {
    out.refusal = DepthEstimate::Refusal::OutOfView;
    return out;
  }
  const Eigen::Vector3d ray = rig.ray_at(x, y);
  for (int k = 1; k <= frames; ++k) cam_world_[static_cast<std::size_t>(k)] = h.at(k * p_.frame_stride).T_world_cam.inverse();
  const double i0 = 1.0 / p_.max_depth_m, i1 = 1.0 / p_.min_depth_m;
  const int n = p_.hypotheses;
  const double step = (i1 - i0) / (n - 1);
  int best = -1, finite = 0;
  for (int i = 0; i < n; ++i) {
    cost_[static_cast<std::size_t>(i)] = cost_at(rig, h, x, y, ray, i0 + step * i, frames);
    if (std::isfinite(cost_[static_cast<std::size_t>(i)])) {
      sorted_[static_cast<std::size_t>(finite++)] = cost_[static_cast<std::size_t>(i)];
      if (best < 0 || cost_[static_cast<std::size_t>(i)] < cost_[static_cast<std::size_t>(best)]) best = i;
    }
  }
  if (best < 0 || finite < 5) {
    out.refusal = DepthEstimate::Refusal::OutOfView;
    return out;
  }
  const double cmin = cost_[static_cast<std::size_t>(best)];
  std::nth_element(sorted_.begin(), sorted_.begin() + finite / 2, sorted_.begin() + finite);
  const double median = sorted_[static_cast<std::size_t>(finite / 2)];
  if (median <= 0 || (median - cmin) / median < p_.flat_ratio) {
    out.refusal = DepthEstimate::Refusal::Flat;
    return out;
  }
  // Ambiguity: the best local minimum away from the winner.
  for (int i = 0; i < n; ++i) {
    if (std::abs(i - best) <= p_.ambiguity_exclusion) continue;
    const double c = cost_[static_cast<std::size_t>(i)];
    const bool local_min = (i == 0 || c <= cost_[static_cast<std::size_t>(i - 1)]) && (i == n - 1 || c <= cost_[static_cast<std::size_t>(i + 1)]);
    if (local_min && (c - cmin) < (1.0 - p_.ambiguity_ratio) * (median - cmin)) {
      out.refusal = DepthEstimate::Refusal::Ambiguous;
      return out;
    }
  }
  // Refinement: a fine sweep of a coarse step either side, then a parabola through the fine minimum.
  constexpr int kFine = 8;
  double fbest_i = i0 + step * best, fbest = cmin;
  double fc[2 * kFine + 1];
  for (int j = -kFine; j <= kFine; ++j) {
    // The sweep's ends and middle are coarse hypotheses, already costed (the same inverse depths).
    if (j % kFine == 0 && best + j / kFine >= 0 && best + j / kFine < n) {
      fc[j + kFine] = cost_[static_cast<std::size_t>(best + j / kFine)];
      continue;
    }
    const double inv = i0 + step * (best + static_cast<double>(j) / kFine);
    fc[j + kFine] = inv > 0 ? cost_at(rig, h, x, y, ray, inv, frames) : std::numeric_limits<double>::infinity();
  }
  int jb = kFine;
  for (int j = 0; j <= 2 * kFine; ++j)
    if (fc[j] < fc[jb]) jb = j;
  fbest = fc[jb];
  fbest_i = i0 + step * (best + static_cast<double>(jb - kFine) / kFine);
  const double fstep = step / kFine;
  if (jb > 0 && jb < 2 * kFine && std::isfinite(fc[jb - 1]) && std::isfinite(fc[jb + 1])) {
    const double den = fc[jb - 1] - 2 * fc[jb] + fc[jb + 1];
    if (den > 1e-9) fbest_i += 0.5 * (fc[jb - 1] - fc[jb + 1]) / den * fstep;
  }
  if (fbest_i <= 0) {
    out.refusal = DepthEstimate::Refusal::OutOfView;
    return out;
  }
  // The width of the basin says how well the depth is determined: the inverse-depth interval
  // around the minimum where the cost stays within basin_fraction of the way up to the median.
  // A narrow minimum on a wide, shallow valley (little parallax) is no depth at all.
  const double level = fbest + p_.basin_fraction * (median - fbest);
  int lo = best, hi = best;
  while (lo > 0 && cost_[static_cast<std::size_t>(lo - 1)] < level) --lo;
  while (hi < n - 1 && cost_[static_cast<std::size_t>(hi + 1)] < level) ++hi;
  const double half_width_inv = std::max(0.5 * (hi - lo) * step, fstep);
  const double depth = 1.0 / fbest_i;
  const double sigma = depth * depth * half_width_inv;
  if (sigma > p_.max_relative_sigma * depth) {
    out.refusal = DepthEstimate::Refusal::Flat;
    return out;
  }
  out.valid = true;
  out.depth_m = depth;
  out.cost = fbest;
  out.sigma_depth_m = std::max(0.01 * depth, sigma);
  return out;
}

}  // namespace robot::scene
