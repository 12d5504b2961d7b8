#include "estimation/path_following/route_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace robot::path_following {

const char* to_string(RepeatState s) noexcept {
  switch (s) {
    case RepeatState::NotLocalised: return "not_localised";
    case RepeatState::Tracking: return "tracking";
    case RepeatState::Lost: return "lost";
    case RepeatState::GoalReached: return "goal_reached";
  }
  return "?";
}

namespace {
// Grey levels 0..255 to 0..1 with the image's 1st and 99th percentiles at the ends, for a view in
// which SIFT found too few features: its contrast threshold is absolute, and in the repeat's dimmer
// light a view the teach run saw with a hundred features gives a quarter of them, too few to
// re-localise (a corner facing a bare wall held the robot lost for three minutes). A view with
// features enough is left as it is. Allocation-free: a histogram on the stack.
void stretch_contrast(vision::ImageF32& img) noexcept {
  std::uint32_t hist[256] = {};
  for (const float v : img.pixels) ++hist[static_cast<std::size_t>(std::clamp(v, 0.0F, 1.0F) * 255.0F)];
  const std::size_t n = img.pixels.size(), lo_count = n / 100, hi_count = n - n / 100;
  std::size_t acc = 0;
  int lo = 0, hi = 255;
  for (int b = 0; b < 256; ++b) {
    if (acc <= lo_count) lo = b;
    acc += hist[b];
    if (acc >= hi_count) {
      hi = b;
      break;
    }
  }
  const float l = static_cast<float>(lo) / 255.0F, range = static_cast<float>(std::max(hi - lo, 16)) / 255.0F;  // flat stays flat
  for (float& v : img.pixels) v = std::clamp((v - l) / range, 0.0F, 1.0F);
}
}  // namespace

void RouteFollower::configure(const KeyImageMap& map, const RepeatParams& p) {
  if (map.keys.size() < 2 || map.segments.size() + 1 != map.keys.size()) throw std::invalid_argument("RouteFollower: a map needs two key images or more");
  if (p.start_node >= static_cast<int>(map.segments.size())) throw std::invalid_argument("RouteFollower: start node beyond the last segment");
  map_ = &map;
  p_ = p;
  const PinholeCamera& cam = map.camera;
  tracker_.configure(p.tracker);
  cur_.configure(cam.width, cam.height, p.pyramid_levels);
  key_.configure(cam.width, cam.height, p.pyramid_levels);
  vision::SiftParams sp;
  sp.max_features = p.sift_features;
  sift_.configure(cam.width, cam.height, sp);
  matcher_.configure(static_cast<std::size_t>(p.sift_features), p.sift_ratio, true);
  unit_image_.resize(cam.width, cam.height);
  key_features_.assign(map.keys.size(), {});
  for (std::size_t k = 0; k < map.keys.size(); ++k) {
    const std::vector<std::uint8_t>& g = map.keys[k].grey;
    for (std::size_t i = 0; i < g.size(); ++i) unit_image_.pixels[i] = static_cast<float>(g[i]) / 255.0F;
    const auto f = sift_.detect(unit_image_);
    key_features_[k].assign(f.begin(), f.end());
  }
  std::size_t most = 0;
  n_points_.assign(map.segments.size(), 0);
  for (std::size_t s = 0; s < map.segments.size(); ++s) {
    n_points_[s] = std::min<int>(p.max_points, static_cast<int>(map.segments[s].points.size()));
    most = std::max<std::size_t>(most, static_cast<std::size_t>(n_points_[s]));
  }
  // The taught turn (yaw, + left: the forward axis of key s+1 seen from key s) and the length of
  // every segment, for the feed-forward and for speed along the route.
  turn_rad_.assign(map.segments.size(), 0);
  length_.assign(map.segments.size(), 0);
  route_at_.assign(map.segments.size(), 0);
  for (std::size_t s = 0; s < map.segments.size(); ++s) {
    const Eigen::Isometry3d T = map.relative(static_cast<int>(s), static_cast<int>(s) + 1);
    const Eigen::Vector3d z = T.linear().col(2);
    turn_rad_[s] = std::atan2(-z.x(), z.z());
    length_[s] = T.translation().norm();
    if (s > 0) route_at_[s] = route_at_[s - 1] + length_[s - 1];
  }
  double sum_len = 0;
  int n_len = 0;
  for (std::size_t s = 0; s < map.segments.size(); ++s)
    if (!map.segments[s].rotation_only) {
      sum_len += length_[s];
      ++n_len;
    }
  lookahead_units_ = n_len > 0 && sum_len > 0 ? 2.0 * sum_len / n_len : 1.0;
  points_.assign(most, {});
  backup_ = points_;
  dx_.assign(static_cast<std::size_t>(p.sift_features), 0);
  dy_ = dx_;
  reset();
}

void RouteFollower::reset() {
  seg_ = -1;
  lost_frames_ = 0;
  have_pose_ = false;
  T_ = vel_ = Eigen::Isometry3d::Identity();
  min_variance_ = 1e300;
  have_route_pos_ = false;
  route_pos_ = 0;
  anchor_seg_ = -1;
  anchor_T_ = Eigen::Isometry3d::Identity();
  behind_frames_ = 0;
  out_ = {};
}

void RouteFollower::enter_segment(int seg) noexcept {
  seg_ = seg;
  const KeyImage& k = map_->keys[static_cast<std::size_t>(seg)];
  key_.build(k.grey.data(), map_->camera.width);
  const Segment& s = map_->segments[static_cast<std::size_t>(seg)];
  for (int i = 0; i < n_points_[static_cast<std::size_t>(seg)]; ++i) {
    Point& pt = points_[static_cast<std::size_t>(i)];
    const SegmentPoint& sp = s.points[static_cast<std::size_t>(i)];
    pt.templ_ok = tracker_.make_template(key_, sp.a.x(), sp.a.y(), pt.templ);
    pt.warp = {sp.a.x(), sp.a.y(), 1, 1, 0};
    pt.tracked = pt.inlier = false;
  }
  min_variance_ = 1e300;
}

bool RouteFollower::localise() noexcept {
  out_.relocalised = true;
  const vision::ImageF32& l0 = cur_.image(0);
  for (std::size_t i = 0; i < l0.pixels.size(); ++i) unit_image_.pixels[i] = l0.pixels[i] / 255.0F;
  auto feats = sift_.detect(unit_image_);
  int window = p_.relocalisation_window;
  if (static_cast<int>(feats.size()) < p_.few_features_for_stretch) {
    stretch_contrast(unit_image_);
    feats = sift_.detect(unit_image_);
    // A stretched view's features are fewer and weaker: matched only against the key images next
    // to where the robot was, lest a similar view of the same wall metres back wins.
    window = std::min(window, p_.stretched_relocalisation_window);
  }
  int best = -1;
  std::size_t best_n = 0;
  const bool forced = p_.start_node >= 0 && seg_ < 0;
  // Re-localisation looks near where the robot was last tracked: far key images of a repetitive
  // or bare stretch of the route would otherwise compete with the right one (and a wrong answer
  // would move the next search further off).
  const int centre = anchor_seg_ >= 0 ? anchor_seg_ : seg_;
  for (std::size_t k = 0; k < key_features_.size(); ++k) {
    if (forced && static_cast<int>(k) != p_.start_node) continue;
    if (!forced && centre >= 0 && std::abs(static_cast<int>(k) - centre) > window) continue;
    const std::size_t n = matcher_.match(key_features_[k], feats).size();
    if (n > best_n) {
      best_n = n;
      best = static_cast<int>(k);
    }
  }
  if (best < 0 || static_cast<int>(best_n) < p_.min_localisation_matches) return false;
  const auto m = matcher_.match(key_features_[static_cast<std::size_t>(best)], feats);
  const auto& kf = key_features_[static_cast<std::size_t>(best)];
  for (std::size_t i = 0; i < m.size(); ++i) {
    dx_[i] = feats[m[i].b].x - kf[m[i].a].x;
    dy_[i] = feats[m[i].b].y - kf[m[i].a].y;
  }
  const auto mid = static_cast<std::ptrdiff_t>(m.size() / 2);
  std::nth_element(dx_.begin(), dx_.begin() + mid, dx_.begin() + static_cast<std::ptrdiff_t>(m.size()));
  std::nth_element(dy_.begin(), dy_.begin() + mid, dy_.begin() + static_cast<std::ptrdiff_t>(m.size()));
  const float dx = dx_[static_cast<std::size_t>(mid)], dy = dy_[static_cast<std::size_t>(mid)];
  const int nseg = static_cast<int>(map_->segments.size());
  int seg = std::min(best, nseg - 1);
  // A segment without points (the teach run lost its view there) cannot be tracked: the one
  // ending at this key image, or the next one with points.
  if (!usable(seg) && seg > 0 && usable(seg - 1) && best == seg) seg = seg - 1;
  while (!usable(seg) && seg + 1 < nseg) ++seg;
  if (!usable(seg)) return false;
  enter_segment(seg);
  const Segment& s = map_->segments[static_cast<std::size_t>(seg)];
  for (int i = 0; i < n_points_[static_cast<std::size_t>(seg)]; ++i) {
    const SegmentPoint& sp = s.points[static_cast<std::size_t>(i)];
    const Eigen::Vector2f at = best <= seg ? sp.a : sp.b;
    points_[static_cast<std::size_t>(i)].warp = {at.x() + dx, at.y() + dy, 1, 1, 0};
  }
  T_ = map_->relative(std::min(best, seg + 1), seg);  // the camera taken to be at the best key image
  vel_ = Eigen::Isometry3d::Identity();
  have_pose_ = false;
  return true;
}

int RouteFollower::track_points(bool predict_from_pose, const Eigen::Isometry3d& T_pred, bool only_outliers) noexcept {
  const Segment& s = map_->segments[static_cast<std::size_t>(seg_)];
  const PinholeCamera& cam = map_->camera;
  // Gain and bias of the tracked points: the start for points tracked afresh.
  float gain = 1, bias = 0;
  int ng = 0;
  for (int i = 0; i < n_points_[static_cast<std::size_t>(seg_)]; ++i) {
    const Point& pt = points_[static_cast<std::size_t>(i)];
    if (pt.tracked) {
      gain += pt.warp.gain;
      bias += pt.warp.bias;
      ++ng;
    }
  }
  if (ng > 0) {
    gain = (gain - 1) / static_cast<float>(ng);
    bias /= static_cast<float>(ng);
  }
  int tracked = 0;
  const double margin = p_.tracker.patch_size / 2 + 1;
  for (int i = 0; i < n_points_[static_cast<std::size_t>(seg_)]; ++i) {
    Point& pt = points_[static_cast<std::size_t>(i)];
    const SegmentPoint& sp = s.points[static_cast<std::size_t>(i)];
    if (only_outliers && pt.inlier) {
      ++tracked;
      continue;
    }
    pt.inlier = false;
    if (!pt.templ_ok) {
      pt.tracked = false;
      continue;
    }
    WarpState guess = pt.warp;
    if (predict_from_pose) {
      // Point transfer: where the point must be, and how large, seen from the predicted pose.
      const Eigen::Vector3d Xc = T_pred * sp.X.cast<double>();
      Eigen::Vector2d px;
      if (!cam.project(Xc, px)) {
        pt.tracked = false;
        continue;
      }
      const double sc = std::clamp(static_cast<double>(sp.X.z()) / Xc.z(), p_.tracker.min_scale, p_.tracker.max_scale);
      if (!cam.inside(px, margin * sc)) {
        pt.tracked = false;
        continue;
      }
      if (!pt.tracked) {
        guess.gain = gain;
        guess.bias = bias;
      }
      guess.x = static_cast<float>(px.x());
      guess.y = static_cast<float>(px.y());
      guess.scale = static_cast<float>(sc);
    }
    const TrackResult r = tracker_.track(cur_, pt.templ, guess);
    pt.tracked = r.ok();
    if (pt.tracked) {
      pt.warp = r.warp;
      ++tracked;
    }
  }
  return tracked;
}

bool RouteFollower::estimate_pose(Eigen::Isometry3d& T) noexcept {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  const Segment& s = map_->segments[static_cast<std::size_t>(seg_)];
  const PinholeCamera& cam = map_->camera;
  const int n = n_points_[static_cast<std::size_t>(seg_)];
  // Two passes: Huber-weighted on every tracked point, then on the consistent ones only.
  for (int pass = 0; pass < 2; ++pass) {
    const int iters = pass == 0 ? p_.pose_iterations : 4;
    for (int it = 0; it < iters; ++it) {
      Mat6 H = Mat6::Zero();
      Vec6 g = Vec6::Zero();
      int used = 0;
      for (int i = 0; i < n; ++i) {
        const Point& pt = points_[static_cast<std::size_t>(i)];
        if (!pt.tracked || (pass == 1 && !pt.inlier)) continue;
        const Eigen::Vector3d Xc = T * s.points[static_cast<std::size_t>(i)].X.cast<double>();
        if (Xc.z() <= 1e-6) continue;
        const double iz = 1.0 / Xc.z();
        const Eigen::Vector2d r(cam.fx * Xc.x() * iz + cam.cx - pt.warp.x, cam.fy * Xc.y() * iz + cam.cy - pt.warp.y);
        Eigen::Matrix<double, 2, 3> dp;
        dp << cam.fx * iz, 0, -cam.fx * Xc.x() * iz * iz, 0, cam.fy * iz, -cam.fy * Xc.y() * iz * iz;
        Eigen::Matrix<double, 3, 6> dX;
        dX << 0, Xc.z(), -Xc.y(), 1, 0, 0,  //
            -Xc.z(), 0, Xc.x(), 0, 1, 0,     //
            Xc.y(), -Xc.x(), 0, 0, 0, 1;
        const Eigen::Matrix<double, 2, 6> J = dp * dX;
        const double e = r.norm();
        const double w = e <= p_.huber_px ? 1.0 : p_.huber_px / e;
        H.noalias() += w * J.transpose() * J;
        g.noalias() += w * J.transpose() * r;
        ++used;
      }
      if (used < p_.min_inliers) return false;
      const Vec6 d = -(H + 1e-9 * Mat6::Identity()).ldlt().solve(g);
      if (!d.allFinite()) return false;
      const double angle = d.head<3>().norm();
      const Eigen::Matrix3d dR =
          angle > 1e-12 ? Eigen::AngleAxisd(angle, d.head<3>() / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = dR;
      step.translation() = d.tail<3>();
      T = step * T;
      if (d.norm() < 1e-7) break;
    }
    // Consistency: a point far from its transferred position is not used.
    double ss = 0;
    int inl = 0;
    for (int i = 0; i < n; ++i) {
      Point& pt = points_[static_cast<std::size_t>(i)];
      pt.inlier = false;
      if (!pt.tracked) continue;
      Eigen::Vector2d px;
      if (!cam.project(T * s.points[static_cast<std::size_t>(i)].X.cast<double>(), px)) continue;
      const double e2 = (px - Eigen::Vector2d(pt.warp.x, pt.warp.y)).squaredNorm();
      if (e2 > p_.inlier_px * p_.inlier_px) continue;
      pt.inlier = true;
      ss += e2;
      ++inl;
    }
    out_.inliers = inl;
    out_.reprojection_rms_px = inl > 0 ? std::sqrt(ss / inl) : 0;
    if (inl < p_.min_inliers) return false;
  }
  return true;
}

void RouteFollower::steering_inputs(double progress) noexcept {
  const Segment& s = map_->segments[static_cast<std::size_t>(seg_)];
  const double p = std::clamp(progress, 0.0, 1.0);
  double se = 0, sdx = 0, sdy = 0, sdx2 = 0, sdy2 = 0;
  int n = 0;
  for (int i = 0; i < n_points_[static_cast<std::size_t>(seg_)]; ++i) {
    const Point& pt = points_[static_cast<std::size_t>(i)];
    if (!pt.inlier) continue;
    const SegmentPoint& sp = s.points[static_cast<std::size_t>(i)];
    se += pt.warp.x - (sp.a.x() + p * (sp.b.x() - sp.a.x()));
    const double dx = pt.warp.x - sp.b.x(), dy = pt.warp.y - sp.b.y();
    sdx += dx;
    sdy += dy;
    sdx2 += dx * dx;
    sdy2 += dy * dy;
    ++n;
  }
  if (n == 0) return;
  out_.centroid_error_px = se / n;
  out_.centroid_variance_px2 = (sdx2 - sdx * sdx / n + sdy2 - sdy * sdy / n) / n;
}

double RouteFollower::progress_on(int seg, const Eigen::Isometry3d& T) const noexcept {
  if (map_->segments[static_cast<std::size_t>(seg)].rotation_only) {
    // Turning on the spot: the share of the segment's rotation made so far.
    const Eigen::AngleAxisd an(map_->relative(seg, seg + 1).linear()), ac(Eigen::Matrix3d(T.linear().transpose()));
    const Eigen::Vector3d wn = an.angle() * an.axis(), wc = ac.angle() * ac.axis();
    return wc.dot(wn) / std::max(wn.squaredNorm(), 1e-12);
  }
  const Eigen::Vector3d C = -(T.linear().transpose() * T.translation());  // camera centre in key seg
  const Eigen::Vector3d Cn = map_->relative(seg, seg + 1).translation();
  return C.dot(Cn) / std::max(Cn.squaredNorm(), 1e-12);
}

void RouteFollower::turn_inputs() noexcept {
  const auto s = static_cast<std::size_t>(seg_);
  // Speed along the route from successive poses (smoothed: a pose jitters by a few per cent of a
  // segment), and the taught turn at that speed.
  const double pos = route_at_[s] + std::clamp(out_.progress, -0.5, 1.5) * length_[s];
  if (have_route_pos_) {
    const double v = std::clamp(pos - route_pos_, -0.5 * length_[s], 0.5 * length_[s]);
    out_.speed_units_per_frame += 0.2 * (v - out_.speed_units_per_frame);
  }
  route_pos_ = pos;
  have_route_pos_ = true;
  const bool spot = map_->segments[s].rotation_only;
  out_.turn_on_spot = spot ? (turn_rad_[s] >= 0 ? 1 : -1) : 0;
  out_.turn_per_frame_rad =
      spot || length_[s] <= 0 ? 0.0 : turn_rad_[s] / length_[s] * std::max(out_.speed_units_per_frame, 0.0);
  // Offset from the segment's line in the ground plane (camera x right, z forward).
  // Smoothed: a pose from few or far points jitters sideways by a tenth of a segment.
  double lateral = 0;
  const Eigen::Vector3d Cn = map_->relative(seg_, seg_ + 1).translation();
  const Eigen::Vector2d u(Cn.x(), Cn.z());
  if (!spot && u.norm() > 0.2 * length_[s] && u.norm() > 1e-9) {
    const Eigen::Vector3d C = -(T_.linear().transpose() * T_.translation());
    const Eigen::Vector2d un = u.normalized(), right(un.y(), -un.x());
    lateral = Eigen::Vector2d(C.x(), C.z()).dot(right) / lookahead_units_;
  }
  out_.lateral_over_lookahead += 0.3 * (lateral - out_.lateral_over_lookahead);
  out_.turn_ahead_rad = std::max(std::abs(turn_rad_[s]), s + 1 < turn_rad_.size() ? std::abs(turn_rad_[s + 1]) : 0.0);
}

const RepeatOutput& RouteFollower::step(const std::uint8_t* grey, int stride) noexcept {
  cur_.build(grey, stride);
  out_.relocalised = out_.switched = false;
  out_.tracked_points = out_.inliers = 0;
  if (out_.state == RepeatState::GoalReached) return out_;
  bool predicted = have_pose_;
  if (seg_ < 0 || !out_.localised) {
    if (localise()) {
      predicted = false;
    } else if (anchor_seg_ >= 0 && usable(anchor_seg_)) {
      // No SIFT match (a view with few corners, most of them lost behind a cart): the points of
      // the last tracked segment are sought where the last pose puts them -- the robot stands
      // still while lost.
      // Every other frame the next segment with points is tried instead: stopped near the end of
      // a segment with few points, the view may hold more of the next one's.
      int try_seg = anchor_seg_;
      Eigen::Isometry3d try_T = anchor_T_;
      int next = anchor_seg_ + 1;
      const int nseg = static_cast<int>(map_->segments.size());
      while (next < nseg && !usable(next)) ++next;
      if (lost_frames_ % 2 == 1 && next < nseg) {
        try_T = anchor_T_ * map_->relative(anchor_seg_, next);
        try_seg = next;
      }
      if (seg_ != try_seg) enter_segment(try_seg);
      T_ = try_T;
      predicted = true;
      vel_ = Eigen::Isometry3d::Identity();
    } else {
      out_.state = RepeatState::NotLocalised;
      out_.localised = false;
      return out_;
    }
  }
  Eigen::Isometry3d T_pred = predicted ? vel_ * T_ : T_;
  out_.tracked_points = track_points(predicted, T_pred, false);
  Eigen::Isometry3d T = T_pred;
  bool ok = estimate_pose(T);
  // A pose that jumped more than half a segment from the prediction is not believed either.
  const double seg_len = std::max(map_->relative(seg_, seg_ + 1).translation().norm(), 0.2 * map_->relative(0, 1).translation().norm());
  const bool jumped = ok && predicted &&
                      ((T.inverse().translation() - T_pred.inverse().translation()).norm() > p_.max_jump_fraction * seg_len);
  const bool degraded = ok && (jumped || out_.inliers < p_.min_inlier_fraction * out_.tracked_points);
  if ((degraded || (!ok && lost_frames_ + 1 >= p_.lost_frames_to_relocalise)) && !out_.relocalised) {
    // Most points lost, or most tracks inconsistent: matched afresh against the nearby key images
    // on this very frame; a degraded estimate is replaced only by a better one.
    const int seg_before = seg_, inliers_before = ok ? out_.inliers : 0;
    const Eigen::Isometry3d T_before = T_;
    if (degraded) backup_ = points_;  // same size: no allocation
    if (localise()) {
      out_.tracked_points = track_points(false, T_, false);
      Eigen::Isometry3d T2 = T_;
      const bool ok2 = estimate_pose(T2);
      if (ok2 && out_.inliers > inliers_before) {
        T = T2;
        ok = true;
        have_pose_ = false;
      } else if (degraded) {
        seg_ = seg_before;
        T_ = T_before;
        points_ = backup_;
        out_.inliers = inliers_before;
      } else {
        ok = false;
      }
    }
  }
  if (ok && out_.inliers < out_.tracked_points) {
    // Points that converged away from their transferred position (a poor prediction, a passing
    // object) are sought again from the pose just found, and the pose refined with them.
    out_.tracked_points = track_points(true, T, true);
    Eigen::Isometry3d T2 = T;
    if (estimate_pose(T2)) T = T2;
  }
  if (!ok) {
    ++lost_frames_;
    out_.state = RepeatState::Lost;
    have_pose_ = false;  // the next frame tracks from the last positions
    if (lost_frames_ >= p_.lost_frames_to_relocalise) out_.localised = false;
    out_.prev_node = seg_;
    out_.next_node = seg_ + 1;
    return out_;
  }
  vel_ = have_pose_ ? T * T_.inverse() : Eigen::Isometry3d::Identity();
  T_ = T;
  have_pose_ = true;
  lost_frames_ = 0;
  out_.localised = true;
  out_.state = RepeatState::Tracking;
  steering_inputs(progress_on(seg_, T_));
  const int nseg = static_cast<int>(map_->segments.size());
  for (int hop = 0; hop < 3; ++hop) {
    out_.progress = progress_on(seg_, T_);
    int ahead = seg_ + 1;  // segments without points are passed over
    while (ahead + 1 < nseg && !usable(ahead)) ++ahead;
    int behind = seg_ - 1;
    while (behind > 0 && !usable(behind)) --behind;
    if (out_.progress > 1.0 && ahead < nseg && usable(ahead)) {
      T_ = T_ * map_->relative(seg_, ahead);
      enter_segment(ahead);
      out_.switched = true;
    } else if (out_.progress < -p_.backward_hysteresis && behind >= 0 && usable(behind) && ++behind_frames_ >= p_.backward_frames) {
      T_ = T_ * map_->relative(seg_, behind);
      enter_segment(behind);
      out_.switched = true;
      behind_frames_ = 0;
    } else {
      if (out_.progress >= -p_.backward_hysteresis) behind_frames_ = 0;
      break;
    }
  }
  out_.prev_node = seg_;
  out_.next_node = seg_ + 1;
  out_.camera_from_prev = T_;
  anchor_seg_ = seg_;
  anchor_T_ = T_;
  turn_inputs();
  if (seg_ == nseg - 1 && !out_.switched) {
    if (out_.progress > 0.5) min_variance_ = std::min(min_variance_, out_.centroid_variance_px2);
    if (out_.progress >= p_.goal_progress ||
        (out_.progress > 0.8 && out_.centroid_variance_px2 > p_.goal_variance_rise * min_variance_ && min_variance_ < 1e300))
      out_.state = RepeatState::GoalReached;
  }
  return out_;
}

}  // namespace robot::path_following
