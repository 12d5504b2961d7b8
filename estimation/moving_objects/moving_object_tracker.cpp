#include "estimation/moving_objects/moving_object_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace robot::moving_objects {

void MovingObjectTracker::configure(int width, int height, const StereoRig& rig, const MovingObjectParams& p) {
  p_ = p;
  w_ = width;
  h_ = height;
  rig_ = rig;
  ego_.configure(width, height, p.ego);
  mask_.configure(width, height, p.mask);
  ParticleTrackerParams tp = p.tracker;
  tp.learn_in_step = tp.learn_in_step && !p.identity_checks;  // learnt after the identity check
  tracker_.configure(width, height, tp);
  stereo_.configure(rig, p.stereo);
  prev_left_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  reset();
}

void MovingObjectTracker::reset() {
  ego_.reset();
  tracker_.reset();
  has_prev_ = false;
  obs_ = {};
  prior_disparity_ = 0;
  prior_t_ = 0;
  identity_z_ = 0;
  identity_t_ = 0;
}

void MovingObjectTracker::check_identity(std::int64_t t_ns, const std::uint8_t* left, const std::uint8_t* right, int stride) noexcept {
  obs_.occluded = obs_.depth_rejected = false;
  obs_.occluder = {};
  const double age = 1e-9 * static_cast<double>(t_ns - identity_t_);
  if (!(identity_z_ > 0) || age > p_.identity_memory_s) {
    tracker_.confirm(left, stride, true);
    return;
  }
  const ImageWindow& win = obs_.track.window;
  const double d_target = rig_.fx * rig_.baseline_m / identity_z_;
  const int dlo = static_cast<int>(std::ceil(d_target * (1.0 + p_.occluder_margin))) + 1;
  const StereoFix near = stereo_.locate_between(left, right, stride, w_, h_, win, dlo, p_.stereo.max_disparity_px, p_.occluder_sample_step);
  // The target's own points on the same grid's scale (the fix samples p_.stereo.sample_step).
  const double grid = static_cast<double>(p_.occluder_sample_step) / std::max(1, p_.stereo.sample_step);
  const double target_points = obs_.fix.ok ? obs_.fix.accepted / (grid * grid) : 0.0;
  ImageWindow occ = win;
  if (near.ok && near.accepted >= p_.occluder_min_points && near.accepted >= p_.occluder_share * target_points) {
    obs_.occluded = true;
    obs_.occluder = near;
    const double z = near.p_cam.z();
    occ.cx = static_cast<float>(rig_.fx * near.p_cam.x() / z + rig_.cx);
    occ.half_w = static_cast<float>(rig_.fx * 1.5 * p_.target_half_width_m / z);
    occ.half_h = static_cast<float>(rig_.fy * 1.5 * p_.target_half_height_m / z);
  }
  const double gate = p_.depth_gate_m + p_.depth_gate_rate_mps * age;
  const bool off_depth = obs_.fix.ok && std::abs(obs_.fix.p_cam.z() - identity_z_) > gate;
  const bool covered = obs_.occluded && (!obs_.fix.ok || near.accepted > p_.occluder_reject_share * target_points);
  obs_.depth_rejected = off_depth || covered;
  if (obs_.occluded || obs_.depth_rejected) tracker_.mark_occluder(occ, obs_.depth_rejected);
  if (!obs_.depth_rejected) tracker_.confirm(left, stride, !obs_.occluded);
}

const TargetObservation& MovingObjectTracker::step(std::int64_t t_ns, const std::uint8_t* left, const std::uint8_t* right,
                                                   int stride) noexcept {
  obs_.timestamp_ns = t_ns;
  const TrackEstimate& before = tracker_.estimate();
  const bool tracking = before.state != TrackState::Searching;
  const ImageWindow exclude{before.window.cx, before.window.cy, 1.6F * before.window.half_w, 2.5F * before.window.half_h};
  obs_.ego = ego_.step(left, stride, tracking ? &exclude : nullptr);
  // An unhealthy homography (too few background corners) falls back to no motion: the mask then
  // shows the robot's own motion too, which the tracker's appearance term tolerates for a frame.
  const Eigen::Matrix3d H = obs_.ego.healthy ? obs_.ego.H : Eigen::Matrix3d::Identity();
  if (has_prev_) mask_.step(prev_left_.data(), w_, left, stride, H);
  for (int y = 0; y < h_; ++y) std::memcpy(prev_left_.data() + static_cast<std::ptrdiff_t>(y) * w_, left + static_cast<std::ptrdiff_t>(y) * stride, static_cast<std::size_t>(w_));
  const bool had_prev = has_prev_;
  has_prev_ = true;
  obs_.moving_pixels = had_prev ? mask_.moving_pixels() : 0;
  obs_.blobs = had_prev ? static_cast<int>(mask_.blobs().size()) : 0;
  if (!had_prev) {
    obs_.track = tracker_.estimate();
    obs_.fix = {};
    obs_.healthy = false;
    return obs_;
  }
  obs_.track = tracker_.step(t_ns, H, mask_, left, stride);
  obs_.fix = {};
  obs_.occluded = obs_.depth_rejected = false;
  if (obs_.track.state != TrackState::Searching) {
    const bool fresh = prior_disparity_ > 0 && 1e-9 * static_cast<double>(t_ns - prior_t_) < p_.prior_max_age_s;
    obs_.fix = stereo_.locate(left, right, stride, w_, h_, obs_.track.window, fresh ? prior_disparity_ : 0.0);
    if (p_.identity_checks) {
      check_identity(t_ns, left, right, stride);
      obs_.track = tracker_.estimate();
      if (obs_.depth_rejected) obs_.fix.ok = false;
    }
    if (obs_.fix.ok && obs_.track.healthy) {
      prior_disparity_ = obs_.fix.disparity_px;
      prior_t_ = t_ns;
      identity_z_ = obs_.fix.p_cam.z();
      identity_t_ = t_ns;
    }
    if (obs_.fix.ok && obs_.fix.p_cam.z() > 0.3) {
      const double z = obs_.fix.p_cam.z();
      tracker_.set_window_size(static_cast<float>(rig_.fx * p_.target_half_width_m / z), static_cast<float>(rig_.fy * p_.target_half_height_m / z));
    }
  }
  obs_.healthy = obs_.track.healthy && obs_.fix.ok;
  return obs_;
}

}  // namespace robot::moving_objects
