#include "estimation/tof_odometry/tof_ego_motion.hpp"

#include <algorithm>
#include <cmath>

namespace robot::tof {

PlanarMotion summarize(const TofMotion& m) {
  PlanarMotion p;
  p.timestamp_ns = m.timestamp_ns;
  p.previous_ns = m.previous_ns;
  p.has_previous = m.has_previous;
  p.valid = m.valid();
  p.planar = m.planar;
  p.keyframe_ns = m.keyframe_ns;
  p.keyframe_delta = m.keyframe_delta;
  p.becomes_keyframe = m.becomes_keyframe;
  p.rms_m = m.registration.rms_m;
  p.spread_m = m.registration.spread_m;
  p.inliers = m.registration.inliers;
  const Eigen::Quaterniond q(m.base_delta.linear());
  for (int i = 0; i < 3; ++i) p.translation[i] = m.base_delta.translation()(i);
  p.rotation_xyzw[0] = q.x();
  p.rotation_xyzw[1] = q.y();
  p.rotation_xyzw[2] = q.z();
  p.rotation_xyzw[3] = q.w();
  return p;
}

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
    point_sigma_[i].assign(cap, 0.0);
  }
  matcher_.configure(cap, p.ratio, p.mutual_check);
  ransac_.configure(cap, p.ransac);
  src_.assign(cap, Eigen::Vector3d::Zero());
  dst_.assign(cap, Eigen::Vector3d::Zero());
  pair_sigma_.assign(cap, 0.0);
  reset();
}

void TofEgoMotion::reset() {
  have_kf_ = false;
  kf_ = 0;
  kf_reference_inliers_ = 0;
  kf_from_prev_ = Eigen::Isometry3d::Identity();
  features_[0] = features_[1] = {};
}

bool TofEgoMotion::lift(const hal::ImageView& depth, const hal::ImageView& amplitude, double u, double v,
                        Eigen::Vector3d& out, double& sigma_m) const noexcept {
  const int r = p_.depth_window_radius;
  const int xc = static_cast<int>(std::lround(u)), yc = static_cast<int>(std::lround(v));
  if (xc < r || yc < r || xc + r >= depth.width || yc + r >= depth.height) return false;
  const double amp = amplitude.row<const std::uint16_t>(yc)[xc];
  if (amp <= 0) return false;
  // Least-squares plane over the window's valid pixels, fitted to 1 / z, which is linear in the
  // pixel coordinates for a plane (fitting z itself overestimates depth on slanted surfaces).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int n = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const float* row = depth.row<const float>(yc + dy);
    for (int dx = -r; dx <= r; ++dx) {
      const float z = row[xc + dx];
      if (!std::isfinite(z) || z < p_.min_depth_m || z > p_.max_depth_m) continue;
      const Eigen::Vector3d g(1.0, dx, dy);
      A += g * g.transpose();
      rhs += g * (1.0 / z);
      ++n;
    }
  }
  const int side = 2 * r + 1;
  if (n < static_cast<int>(std::ceil(p_.min_valid_fraction * side * side)) || n < 4) return false;
  const Eigen::Vector3d plane = A.ldlt().solve(rhs);
  double res2 = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const float* row = depth.row<const float>(yc + dy);
    for (int dx = -r; dx <= r; ++dx) {
      const float z = row[xc + dx];
      if (!std::isfinite(z) || z < p_.min_depth_m || z > p_.max_depth_m) continue;
      const double e = z - 1.0 / (plane(0) + plane(1) * dx + plane(2) * dy);
      res2 += e * e;
    }
  }
  const double sigma = p_.noise_at_reference_m * std::sqrt(p_.reference_amplitude / amp);
  if (std::sqrt(res2 / (n - 3 > 0 ? n - 3 : 1)) > p_.edge_residual_sigmas * sigma + p_.edge_residual_floor_m) return false;
  const double z = 1.0 / (plane(0) + plane(1) * (u - xc) + plane(2) * (v - yc));
  if (!std::isfinite(z) || z < p_.min_depth_m || z > p_.max_depth_m) return false;
  out = Eigen::Vector3d((u - k_.cx) / k_.fx * z, (v - k_.cy) / k_.fy * z, z);
  const double lateral = p_.feature_localisation_px * z / k_.fx;
  sigma_m = std::sqrt(sigma * sigma / n + 2 * lateral * lateral);
  return true;
}

TofMotion TofEgoMotion::step(const hal::TofFrame& frame) noexcept {
  TofMotion m;
  m.timestamp_ns = frame.timestamp_ns;
  ++frames_;
  if (frame.depth_m.format != hal::PixelFormat::Float32 || frame.depth_m.width != k_.width || frame.depth_m.height != k_.height ||
      !normaliser_.apply(frame.amplitude, image_)) {
    m.registration.status = vision::RegistrationStatus::TooFewPairs;
    have_kf_ = false;  // nothing to register the next frame against
    return m;
  }
  const int cur = 1 - kf_;
  features_[cur] = detector_[cur].detect(image_);
  m.features = static_cast<int>(features_[cur].size());
  for (std::size_t i = 0; i < features_[cur].size(); ++i)
    point_ok_[cur][i] = lift(frame.depth_m, frame.amplitude, features_[cur][i].x, features_[cur][i].y, points_[cur][i],
                              point_sigma_[cur][i]) ? 1 : 0;
  auto become_keyframe = [&] {
    kf_ = cur;
    kf_from_prev_ = Eigen::Isometry3d::Identity();
    kf_reference_inliers_ = 0;
    have_kf_ = true;
    prev_ns_ = frame.timestamp_ns;
    kf_ns_ = frame.timestamp_ns;
    m.becomes_keyframe = true;
  };
  const bool gap_ok = have_kf_ && frame.timestamp_ns > prev_ns_ &&
                      static_cast<double>(frame.timestamp_ns - prev_ns_) * 1e-9 <= p_.max_frame_gap_s;
  if (!gap_ok) {
    become_keyframe();
    return m;
  }
  m.has_previous = true;
  m.previous_ns = prev_ns_;
  m.keyframe_ns = kf_ns_;
  const auto matches = matcher_.match(features_[cur], features_[kf_]);
  m.matches = static_cast<int>(matches.size());
  std::size_t n = 0;
  for (const vision::DescriptorMatch& mm : matches) {
    if (!point_ok_[cur][mm.a] || !point_ok_[kf_][mm.b]) continue;
    src_[n] = points_[cur][mm.a];
    dst_[n] = points_[kf_][mm.b];
    pair_sigma_[n] = std::hypot(point_sigma_[cur][mm.a], point_sigma_[kf_][mm.b]);
    ++n;
  }
  m.pairs_3d = static_cast<int>(n);
  m.registration = ransac_.estimate({src_.data(), n}, {dst_.data(), n}, {pair_sigma_.data(), n});
  if (!m.registration.valid()) {
    become_keyframe();  // start over from this frame; its motion from the last one is unknown
    return m;
  }
  // The motion from the previous frame, through the keyframe: errors do not add up frame by frame.
  const Eigen::Isometry3d kf_from_cur = m.registration.transform;
  m.registration.transform = kf_from_prev_.inverse() * kf_from_cur;
  // Camera motion (prev <- now) seen from base_link: B = M C M^-1.
  m.base_delta = base_to_optical_ * m.registration.transform * base_to_optical_.inverse();
  m.planar.dx_m = m.base_delta.translation().x();
  m.planar.dy_m = m.base_delta.translation().y();
  m.planar.dyaw_rad = std::atan2(m.base_delta.linear()(1, 0), m.base_delta.linear()(0, 0));
  const Eigen::Isometry3d kf_base = base_to_optical_ * kf_from_cur * base_to_optical_.inverse();
  m.keyframe_delta.dx_m = kf_base.translation().x();
  m.keyframe_delta.dy_m = kf_base.translation().y();
  m.keyframe_delta.dyaw_rad = std::atan2(kf_base.linear()(1, 0), kf_base.linear()(0, 0));
  if (kf_reference_inliers_ == 0) kf_reference_inliers_ = m.registration.inliers;
  const double moved = kf_from_cur.translation().norm();
  const double turned = Eigen::AngleAxisd(kf_from_cur.linear()).angle();
  if (m.registration.inliers < p_.keyframe_inlier_share * kf_reference_inliers_ || moved > p_.keyframe_max_translation_m ||
      turned > p_.keyframe_max_rotation_rad) {
    become_keyframe();
  } else {
    kf_from_prev_ = kf_from_cur;
    prev_ns_ = frame.timestamp_ns;
  }
  return m;
}

}  // namespace robot::tof
