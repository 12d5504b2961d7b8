#include "estimation/tof_odometry/tof_ego_motion.hpp"

#include <algorithm>
#include <cmath>

namespace robot::tof {

void TofEgoMotion::configure(const TofIntrinsics& k, const Eigen::Isometry3d& base_to_optical, const TofEgoMotionParams& p) {
  k_ = k;
  p_ = p;
  base_to_optical_ = base_to_optical;
  normaliser_.configure(k.width, k.height);
  image_.resize(k.width, k.height);
  const std::size_t cap = static_cast<std::size_t>(p.sift.max_features * std::max(1, p.sift.max_orientations));
  for (int i = 0; i < 2; ++i) {
    detector_[i].configure(k.width, k.height, p.sift);
    points_[i].assign(cap, Eigen::Vector3d::Zero());
    point_ok_[i].assign(cap, 0);
  }
  matcher_.configure(cap, p.ratio, p.mutual_check);
  ransac_.configure(cap, p.ransac);
  src_.assign(cap, Eigen::Vector3d::Zero());
  dst_.assign(cap, Eigen::Vector3d::Zero());
  reset();
}

void TofEgoMotion::reset() {
  have_prev_ = false;
  cur_ = 0;
  features_[0] = features_[1] = {};
}

bool TofEgoMotion::lift(const hal::ImageView& depth, double u, double v, Eigen::Vector3d& out) const noexcept {
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  if (x0 < 1 || y0 < 1 || x0 + 2 >= depth.width || y0 + 2 >= depth.height) return false;
  // The 4 x 4 pixels around the feature must all be valid and smooth: a depth step means an edge,
  // where ToF pixels mix foreground and background ("flying pixels").
  const float zc = depth.row<const float>(y0)[x0];
  if (!std::isfinite(zc) || zc < p_.min_depth_m || zc > p_.max_depth_m) return false;
  const double step = p_.max_depth_step_m + p_.max_depth_step_per_m * zc;
  for (int y = y0 - 1; y <= y0 + 2; ++y) {
    const float* r = depth.row<const float>(y);
    for (int x = x0; x <= x0 + 1; ++x) {
      const float a = r[x - 1], b = r[x], c = r[x + 1];
      if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || std::abs(b - a) > step || std::abs(c - b) > step) return false;
    }
    if (y > y0 - 1) {
      const float* up = depth.row<const float>(y - 1);
      for (int x = x0; x <= x0 + 1; ++x)
        if (std::abs(r[x] - up[x]) > step) return false;
    }
  }
  // Bilinear depth at the sub-pixel feature position: on a slanted floor the nearest pixel is off
  // by half a pixel's depth gradient, a bias that accumulates over a run.
  const double fx = u - x0, fy = v - y0;
  const float* r0 = depth.row<const float>(y0);
  const float* r1 = depth.row<const float>(y0 + 1);
  const double z = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  out = Eigen::Vector3d((u - k_.cx) / k_.fx * z, (v - k_.cy) / k_.fy * z, z);
  return true;
}

TofMotion TofEgoMotion::step(const hal::TofFrame& frame) noexcept {
  TofMotion m;
  m.timestamp_ns = frame.timestamp_ns;
  ++frames_;
  if (frame.depth_m.format != hal::PixelFormat::Float32 || frame.depth_m.width != k_.width || frame.depth_m.height != k_.height ||
      !normaliser_.apply(frame.amplitude, image_)) {
    m.registration.status = vision::RegistrationStatus::TooFewPairs;
    have_prev_ = false;  // nothing to register the next frame against
    return m;
  }
  const int cur = cur_, prev = 1 - cur_;
  features_[cur] = detector_[cur].detect(image_);
  m.features = static_cast<int>(features_[cur].size());
  for (std::size_t i = 0; i < features_[cur].size(); ++i)
    point_ok_[cur][i] = lift(frame.depth_m, features_[cur][i].x, features_[cur][i].y, points_[cur][i]) ? 1 : 0;

  const bool gap_ok = have_prev_ && static_cast<double>(frame.timestamp_ns - prev_ns_) * 1e-9 <= p_.max_frame_gap_s &&
                      frame.timestamp_ns > prev_ns_;
  if (gap_ok) {
    m.has_previous = true;
    m.previous_ns = prev_ns_;
    const auto matches = matcher_.match(features_[cur], features_[prev]);
    m.matches = static_cast<int>(matches.size());
    std::size_t n = 0;
    for (const vision::DescriptorMatch& mm : matches) {
      if (!point_ok_[cur][mm.a] || !point_ok_[prev][mm.b]) continue;
      src_[n] = points_[cur][mm.a];
      dst_[n] = points_[prev][mm.b];
      ++n;
    }
    m.pairs_3d = static_cast<int>(n);
    m.registration = ransac_.estimate({src_.data(), n}, {dst_.data(), n});
    // Camera motion (prev <- now) seen from base_link: B = M C M^-1.
    m.base_delta = base_to_optical_ * m.registration.transform * base_to_optical_.inverse();
    m.planar.dx_m = m.base_delta.translation().x();
    m.planar.dy_m = m.base_delta.translation().y();
    m.planar.dyaw_rad = std::atan2(m.base_delta.linear()(1, 0), m.base_delta.linear()(0, 0));
  }
  have_prev_ = true;
  prev_ns_ = frame.timestamp_ns;
  cur_ = prev;
  return m;
}

}  // namespace robot::tof
