#include "app/robotd/pipelines/person_following/person_following_loop.hpp"

#include "app/robotd/frame_copy.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace robot::app {

PersonFollowingLoop::PersonFollowingLoop(hal::StereoCameraDevice& camera, const render::CameraIntrinsics& k, double baseline_m,
                                         const Eigen::Isometry3d& base_to_optical, const PersonFollowingParams& p, WheelFeedQueue& wheels,
                                         hal::Mailbox<SteeringCommand>& steering, double wheel_radius_m)
    : camera_(camera), p_(p), base_to_optical_(base_to_optical), wheels_(wheels), steering_(steering), wheel_radius_m_(wheel_radius_m) {
  tracker_.configure(k.width, k.height, {k.fx, k.fy, k.cx, k.cy, baseline_m}, p.tracker);
  corridor_.configure(k.width, k.height, {k.fx, k.fy, k.cx, k.cy, baseline_m}, base_to_optical, p.corridor);
  follower_.configure(p.follower);
  log_.reserve(p.log_capacity);
}

void PersonFollowingLoop::step(hal::timestamp_ns now) noexcept {
  hal::WheelState w;
  while (wheels_.try_pop(w)) robot_speed_mps_ = 0.5 * wheel_radius_m_ * (w.velocity_radps[hal::kLeft] + w.velocity_radps[hal::kRight]);
  hal::StereoPool::Lease lease;
  while (camera_.read(lease) == hal::Status::Ok) {
    const hal::StereoFrame& f = lease.meta();
    ++frames_;
    if (record_) copy_frame_into(*record_, lease);
    if (f.left.format != hal::PixelFormat::Mono8 || f.right.format != hal::PixelFormat::Mono8 || f.left.stride_bytes != f.right.stride_bytes)
      continue;
    const moving_objects::TargetObservation& o = tracker_.step(f.timestamp_ns, f.left.data, f.right.data, f.left.stride_bytes);
    if (mask_feed_) {
      // The recorder has not taken the last ones: it gets the next (a slot is a frame's mask).
      hal::ImagePool::Lease slot = mask_feed_->acquire_for_write();
      if (slot.valid()) {
        const int mw = tracker_.width(), mh = tracker_.height();
        std::memcpy(slot.bytes(), tracker_.mask().mask(), static_cast<std::size_t>(mw) * static_cast<std::size_t>(mh));
        hal::ImageFrame& m = slot.meta();
        m.timestamp_ns = f.timestamp_ns;
        m.sequence = static_cast<std::uint32_t>(frames_);
        m.image = {slot.bytes(), mw, mh, mw, hal::PixelFormat::Mono8};
        slot.commit();
      }
    }
    FollowFrame rec;
    rec.timestamp_ns = f.timestamp_ns;
    rec.state = o.track.state;
    rec.healthy = o.healthy;
    rec.fix = o.fix.ok;
    rec.confidence = o.track.confidence;
    rec.occluded = o.occluded;
    rec.rejected = o.depth_rejected;
    control::FollowObservation obs;
    obs.timestamp_ns = f.timestamp_ns;
    obs.robot_speed_mps = robot_speed_mps_;
    if (o.fix.ok) {
      const Eigen::Vector3d pb = base_to_optical_ * o.fix.p_cam;
      const double r = std::hypot(pb.x(), pb.y());
      const double s = r > 1e-6 ? (r + p_.body_half_depth_m) / r : 1.0;
      rec.x_base_m = s * pb.x();
      rec.y_base_m = s * pb.y();
      obs.valid = o.track.state == moving_objects::TrackState::Tracking;
      obs.distance_m = std::hypot(rec.x_base_m, rec.y_base_m);
      obs.bearing_rad = std::atan2(rec.y_base_m, rec.x_base_m);
      obs.confidence = o.healthy ? o.track.confidence : 0.0;
      last_obs_ = obs;
    }
    const control::FollowCommand c = follower_.step(f.timestamp_ns, o.fix.ok ? obs : last_obs_);
    rec.mode = c.mode;
    rec.linear_mps = c.linear_mps;
    rec.angular_radps = c.angular_radps;
    if (obstacle_feed_) {
      const moving_objects::CorridorRange cr = corridor_.range(f.left.data, f.right.data, f.left.stride_bytes);
      control::ObstacleAhead a;
      a.timestamp_ns = f.timestamp_ns;
      a.healthy = cr.healthy;
      a.found = cr.found;
      a.clearance_m = cr.distance_m - footprint_radius_m_;
      obstacle_feed_->publish(a);
      rec.obstacle = cr.found;
      rec.obstacle_m = cr.distance_m;
      ++corridor_stats_.frames;
      corridor_stats_.unhealthy += !cr.healthy;
      corridor_stats_.found += cr.found;
      if (cr.found) corridor_stats_.nearest_m = std::min(corridor_stats_.nearest_m, cr.distance_m);
    }
    SteeringCommand cmd;
    cmd.timestamp_ns = f.timestamp_ns;
    cmd.linear_mps = c.linear_mps;
    cmd.angular_radps = c.angular_radps;
    cmd.hold = c.hold;
    cmd.done = false;
    steering_.publish(cmd);
    if (log_.size() < log_.capacity()) log_.push_back(rec);
    else ++dropped_;
    if (out_q_) out_q_->try_push(rec);  // full: the recorder fell behind; the queue counts it
  }
  (void)now;
}

}  // namespace robot::app
