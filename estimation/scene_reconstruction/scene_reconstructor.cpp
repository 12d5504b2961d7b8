#include "estimation/scene_reconstruction/scene_reconstructor.hpp"
#include "estimation/scene_reconstruction/essential_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "estimation/vision/subpixel_refine.hpp"

namespace robot::scene {

namespace {
Eigen::Vector2d normalised(const CameraRig& rig, const Eigen::Vector2f& px) {
  const Eigen::Vector3d r = rig.ray(px.cast<double>());
  return {r.x(), r.y()};
}
// The angle at the feature's estimate between the camera at its birth and the camera now.
double parallax_rad(const SceneFeature& f, const Eigen::Isometry3d& T_world_cam) {
  const Eigen::Vector3d a = f.born_cam_m - f.ekf.position(), b = T_world_cam.translation() - f.ekf.position();
  return std::atan2(a.cross(b).norm(), a.dot(b));
}
}  // namespace

void SceneReconstructor::configure(const ReconstructionParams& p, const render::CameraIntrinsics& k,
                                   const Eigen::Isometry3d& T_base_optical) {
  p_ = p;
  rig_.set(k, T_base_optical);
  fast_.configure(k.width, k.height, p.fast);
  const int max_c = p.fast.max_corners;
  matcher_.configure(p.matching, p.pool_capacity, max_c, k.width, k.height);
  depth_.configure(p.depth);
  attitude_.configure(p.attitude);
  pool_.configure(p.pool_capacity);
  history_.configure(k.width, k.height, p.depth.max_frames * p.depth.frame_stride + 1);
  candidates_.reserve(static_cast<std::size_t>(max_c));
  queries_.reserve(static_cast<std::size_t>(p.pool_capacity));
  refined_.reserve(static_cast<std::size_t>(p.pool_capacity));
  query_feature_.reserve(static_cast<std::size_t>(p.pool_capacity));
  pairs_.reserve(static_cast<std::size_t>(p.pool_capacity));
  anchors_.reserve(static_cast<std::size_t>(p.pool_capacity));
  corner_used_.reserve(static_cast<std::size_t>(max_c));
  cell_count_.assign(static_cast<std::size_t>(p.fast.grid_cols * p.fast.grid_rows), 0);
  converged_.reserve(static_cast<std::size_t>(p.pool_capacity));
  reset();
}

void SceneReconstructor::reset() {
  pool_.reset();
  history_.reset();
  frame_ = 0;
  roll_ = pitch_ = 0;
  have_base_ = false;
  T_odom_world_.setIdentity();
}

void SceneReconstructor::store_patch(SceneFeature& f, const std::uint8_t* img, int stride, int x, int y) const {
  constexpr int h = kPatchSide / 2;
  for (int r = 0; r < kPatchSide; ++r)
    for (int c = 0; c < kPatchSide; ++c)
      f.patch[static_cast<std::size_t>(r * kPatchSide + c)] = img[static_cast<std::ptrdiff_t>(y - h + r) * stride + (x - h + c)];
}

FrameResult SceneReconstructor::step(const FrameInput& in) {
  FrameResult r;
  r.frame = ++frame_;
  converged_.clear();
  // The prediction keeps the last frame's tilt: vibration is fast, but pitching under braking is not.
  // The base in the reconstruction's frame: the odometry's motion since the last frame on top of the
  // last frame's base, whose heading the images corrected. Without the correction it is the odometry.
  Eigen::Isometry3d T_base = have_base_ ? Eigen::Isometry3d(last_base_ * (last_odom_.inverse() * in.T_world_base)) : in.T_world_base;
  const Eigen::Isometry3d T_pred = camera_pose(T_base, roll_, pitch_, rig_.base_to_optical);
  const bool have_prev = history_.size() > 0;
  const Eigen::Isometry3d T_prev = have_prev ? history_.at(0).T_world_cam : T_pred;
  const std::span<const vision::FastCorner> corners = fast_.detect(in.pixels, in.stride);
  r.corners = static_cast<int>(corners.size());
  candidates_.clear();
  for (const vision::FastCorner& c : corners) {
    const Eigen::Vector2f px(c.x, c.y);
    candidates_.push_back({px, rig_.ideal_from_pixel_at(c.x, c.y).cast<float>()});
  }

  std::span<SceneFeature> feats = pool_.all();
  for (SceneFeature& f : feats) f.updated_this_frame = f.born_this_frame = false;
  const Eigen::Isometry3d T_cur = match_and_correct(in, T_base, T_pred, T_prev, have_prev, r);
  last_odom_ = in.T_world_base;
  last_base_ = T_base;
  have_base_ = true;
  T_odom_world_ = in.T_world_base * T_base.inverse();
  r.T_odom_world = T_odom_world_;
  const std::span<const std::int32_t> match = match_;
  const filters::PinholeK& K = rig_.ideal;
  r.T_world_cam = T_cur;
  history_.push(in.pixels, in.stride, in.timestamp_ns, frame_, T_cur);

  // Filter updates; the rest are lost this frame.
  corner_used_.assign(candidates_.size(), 0);
  std::fill(cell_count_.begin(), cell_count_.end(), 0);
  const int cw = (rig_.width() + p_.fast.grid_cols - 1) / p_.fast.grid_cols;
  const int ch = (rig_.height() + p_.fast.grid_rows - 1) / p_.fast.grid_rows;
  for (std::size_t q = 0; q < match.size(); ++q) {
    SceneFeature& f = feats[static_cast<std::size_t>(query_feature_[q])];
    if (match[q] < 0 || refined_[q].x() < 0) continue;
    const MatchCandidate& c = candidates_[static_cast<std::size_t>(match[q])];
    corner_used_[static_cast<std::size_t>(match[q])] = 1;
    const Eigen::Vector2f px = refined_[q];
    if (!f.ekf.update(rig_.ideal_from_pixel(px.cast<double>()), T_cur, K, p_.ekf)) {
      ++r.gated;
      continue;
    }
    f.state = FeatureState::Active;
    f.px = px;
    f.last_seen_frame = frame_;
    f.lost_frames = 0;
    ++f.updates;
    f.updated_this_frame = true;
    store_patch(f, in.pixels, in.stride, static_cast<int>(c.px.x()), static_cast<int>(c.px.y()));
    ++r.tracked;
    const int cell = std::min(p_.fast.grid_rows - 1, static_cast<int>(c.px.y()) / ch) * p_.fast.grid_cols +
                     std::min(p_.fast.grid_cols - 1, static_cast<int>(c.px.x()) / cw);
    ++cell_count_[static_cast<std::size_t>(cell)];
    if (!f.mapped && f.updates >= p_.map_min_updates) {
      const double s = std::sqrt(f.ekf.covariance().diagonal().maxCoeff());
      if (s < p_.map_max_sigma_m && parallax_rad(f, T_cur) >= p_.map_min_parallax_deg * (M_PI / 180.0)) {
        f.mapped = true;
        converged_.push_back(query_feature_[q]);
      }
    }
  }
  for (SceneFeature& f : feats) {
    if (f.state == FeatureState::Free || f.last_seen_frame == frame_) continue;
    if (f.state == FeatureState::Active) ++r.lost;
    f.state = FeatureState::Inactive;
    ++f.lost_frames;
    const double s = std::sqrt(f.ekf.covariance().diagonal().maxCoeff());
    if (f.lost_frames > p_.max_lost_frames || !(s < p_.max_position_sigma_m)) {
      f.state = FeatureState::Free;
      ++r.retired;
    }
  }
  add_features(corners, in.pixels, in.stride, r);
  r.healthy = r.tracked >= 20;
  return r;
}

void SceneReconstructor::build_queries(const Eigen::Isometry3d& T_pred, const Eigen::Isometry3d& T_prev, bool have_prev) {
  const filters::PinholeK& K = rig_.ideal;
  const Eigen::Matrix3d E = essential_between(T_prev, T_pred);
  queries_.clear();
  query_feature_.clear();
  std::span<SceneFeature> feats = pool_.all();
  const Eigen::Isometry3d T_pred_inv = T_pred.inverse();
  for (std::size_t i = 0; i < feats.size(); ++i) {
    SceneFeature& f = feats[i];
    if (f.state == FeatureState::Free) continue;
    Eigen::Vector2d pred;
    if (!rig_.project_into(f.ekf.position(), T_pred_inv, pred) || pred.x() < 0 || pred.y() < 0 || pred.x() > rig_.width() - 1 ||
        pred.y() > rig_.height() - 1)
      continue;
    MatchQuery q;
    q.predicted_px = pred.cast<float>();
    q.patch = &f.patch;
    q.epipolar_line.setZero();
    if (f.state == FeatureState::Active && have_prev && f.last_seen_frame + 1 == frame_) {
      q.last_px = f.px;
      const Eigen::Vector2d x1 = normalised(rig_, f.px);
      const Eigen::Vector3d l = E * Eigen::Vector3d(x1.x(), x1.y(), 1);
      // The line in ideal pixels: a (u - cx) / fx + b (v - cy) / fy + c = 0.
      Eigen::Vector3d lp(l.x() / K.fx, l.y() / K.fy, l.z() - l.x() * K.cx / K.fx - l.y() * K.cy / K.fy);
      const double n = std::hypot(lp.x(), lp.y());
      if (n > 1e-12 && (T_pred.translation() - T_prev.translation()).norm() > 1e-3) q.epipolar_line = lp / n;
    } else {
      q.last_px = q.predicted_px;  // lost for a while: search around where the estimate says
    }
    queries_.push_back(q);
    query_feature_.push_back(static_cast<std::int32_t>(i));
  }
}

void SceneReconstructor::match_and_refine(const FrameInput& in, bool have_prev) {
  match_ = matcher_.match(queries_, candidates_, in.pixels, in.stride);
  std::span<const SceneFeature> feats = pool_.all();
  // Sub-pixel positions: each match of a feature seen in the last frame refined against that frame.
  refined_.clear();
  for (std::size_t q = 0; q < match_.size(); ++q) {
    Eigen::Vector2f p(-1, -1);
    if (match_[q] >= 0) {
      p = candidates_[static_cast<std::size_t>(match_[q])].px;
      const SceneFeature& f = feats[static_cast<std::size_t>(query_feature_[q])];
      if (p_.subpixel && have_prev && f.state == FeatureState::Active && f.last_seen_frame + 1 == frame_ &&
          !vision::refine_translation(history_.at(0).pixels, rig_.width(), in.pixels, in.stride, rig_.width(), rig_.height(), f.px, p) &&
          p_.drop_unrefined)
        p = Eigen::Vector2f(-1, -1);
    }
    refined_.push_back(p);
  }
  // The correspondences of the features seen in the last frame, for the attitude.
  pairs_.clear();
  anchors_.clear();
  for (std::size_t q = 0; q < match_.size(); ++q) {
    if (match_[q] < 0 || refined_[q].x() < 0 || queries_[q].epipolar_line.squaredNorm() == 0) continue;
    const SceneFeature& f = feats[static_cast<std::size_t>(query_feature_[q])];
    const Eigen::Vector2d cur = normalised(rig_, refined_[q]);
    pairs_.push_back({normalised(rig_, f.px), cur});
    if (p_.anchor_min_updates < 0 || f.updates < p_.anchor_min_updates) continue;
    const double s2 = f.ekf.covariance().diagonal().maxCoeff();
    if (!(s2 < p_.anchor_max_sigma_m * p_.anchor_max_sigma_m)) continue;
    const double depth = std::max(0.3, (f.ekf.position() - history_.at(0).T_world_cam.translation()).norm());
    const double spread_px = rig_.ideal.fx * std::sqrt(s2) / depth;
    anchors_.push_back({f.ekf.position(), cur,
                        std::sqrt(p_.ekf.pixel_sigma * p_.ekf.pixel_sigma + spread_px * spread_px + p_.anchor_floor_px * p_.anchor_floor_px)});
  }
}

Eigen::Isometry3d SceneReconstructor::match_and_correct(const FrameInput& in, Eigen::Isometry3d& T_base, const Eigen::Isometry3d& T_pred,
                                                        const Eigen::Isometry3d& T_prev, bool have_prev, FrameResult& r) {
  build_queries(T_pred, T_prev, have_prev);
  match_and_refine(in, have_prev);
  if (!p_.correct_attitude || !have_prev) return T_pred;
  r.attitude = attitude_.estimate(T_prev, T_base, rig_.base_to_optical, rig_.ideal.fx, pairs_, anchors_);
  // Without a valid estimate the last attitude is kept (the body is still tilted as it was).
  if (r.attitude.valid) {
    roll_ = r.attitude.roll_rad;
    pitch_ = r.attitude.pitch_rad;
    T_base.linear() = T_base.linear() * Eigen::AngleAxisd(r.attitude.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  roll_ *= 1.0 - p_.attitude.level_leak;
  pitch_ *= 1.0 - p_.attitude.level_leak;
  r.attitude.roll_rad = roll_;
  r.attitude.pitch_rad = pitch_;
  return camera_pose(T_base, roll_, pitch_, rig_.base_to_optical);
}

bool SceneReconstructor::initial_position(int x, int y, Eigen::Vector3d& xw, Eigen::Matrix3d& P, FrameResult& r) {
  const Eigen::Isometry3d& T = history_.at(0).T_world_cam;
  const Eigen::Vector3d ray = rig_.ray_at(x, y);
  double depth = p_.constant_depth_m, sigma = p_.constant_depth_sigma_m;
  switch (p_.init) {
    case DepthInit::MultiBaseline: {
      const DepthEstimate d = depth_.search(rig_, history_, x, y);
      if (!d.valid) {
        ++r.depth_refused;
        return false;
      }
      depth = d.depth_m;
      sigma = std::max(d.sigma_depth_m, p_.search_min_sigma_ratio * d.depth_m);
      break;
    }
    case DepthInit::ConstantDepth:
      break;
    case DepthInit::GroundPlane: {
      // Where the ray meets the floor (z = 0 of the world); the constant depth where it does not.
      const Eigen::Vector3d dw = T.linear() * ray;
      if (dw.z() < -1e-6) {
        const double s = -T.translation().z() / dw.z();
        if (s > p_.depth.min_depth_m && s < p_.depth.max_depth_m) {
          depth = s;
          sigma = p_.ground_plane_sigma_ratio * s;
        }
      }
      break;
    }
  }
  xw = T * (ray * depth);
  const Eigen::Vector3d dir = (T.linear() * ray).normalized();
  const double range = depth * ray.norm(), s_range = sigma * ray.norm();
  const double s_lat = range * p_.ekf.pixel_sigma / rig_.ideal.fx;
  P = Eigen::Matrix3d::Identity() * (s_lat * s_lat) + (s_range * s_range - s_lat * s_lat) * dir * dir.transpose();
  return true;
}

void SceneReconstructor::add_features(std::span<const vision::FastCorner> corners, const std::uint8_t* img, int stride,
                                      FrameResult& r) {
  const int cw = (rig_.width() + p_.fast.grid_cols - 1) / p_.fast.grid_cols;
  const int ch = (rig_.height() + p_.fast.grid_rows - 1) / p_.fast.grid_rows;
  // The detector returns corners strongest-first round-robin over the cells.
  for (std::size_t j = 0; j < corners.size() && r.new_features < p_.max_new_per_frame; ++j) {
    if (corner_used_[j]) continue;
    const vision::FastCorner& c = corners[j];
    const int cell = std::min(p_.fast.grid_rows - 1, c.y / ch) * p_.fast.grid_cols + std::min(p_.fast.grid_cols - 1, c.x / cw);
    if (cell_count_[static_cast<std::size_t>(cell)] >= p_.features_per_cell) continue;
    Eigen::Vector3d xw;
    Eigen::Matrix3d P;
    if (!initial_position(c.x, c.y, xw, P, r)) continue;
    SceneFeature* f = pool_.acquire(frame_);
    if (!f) return;
    f->ekf.init(xw, P);
    f->px = f->born_px = Eigen::Vector2f(c.x, c.y);
    f->born_cam_m = history_.at(0).T_world_cam.translation();
    store_patch(*f, img, stride, c.x, c.y);
    ++cell_count_[static_cast<std::size_t>(cell)];
    ++r.new_features;
  }
}

}  // namespace robot::scene
