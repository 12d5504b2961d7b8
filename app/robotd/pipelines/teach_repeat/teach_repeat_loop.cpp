#include "app/robotd/pipelines/teach_repeat/teach_repeat_loop.hpp"

#include "app/robotd/frame_copy.hpp"

namespace robot::app {

TeachLoop::TeachLoop(hal::CameraDevice& camera, const path_following::PinholeCamera& cam, hal::Mailbox<TeachRepeatStatus>& status)
    : camera_(camera), status_(status) {
  builder_.configure(cam, path_following::TeachParams{});  // the 8-point solver: robotd links no OpenCV
}

void TeachLoop::step(hal::timestamp_ns) noexcept {
  hal::ImagePool::Lease lease;
  while (camera_.read(lease) == hal::Status::Ok) {
    const hal::ImageFrame& f = lease.meta();
    if (record_) copy_frame_into(*record_, lease);
    if (f.image.format != hal::PixelFormat::Mono8) continue;
    builder_.step(f.image.data, f.image.stride_bytes, static_cast<std::int64_t>(s_.frames), f.timestamp_ns);
    ++s_.frames;
    s_.timestamp_ns = f.timestamp_ns;
    s_.tracked_points = builder_.tracked_points();
    s_.tracked_sum += static_cast<std::uint64_t>(builder_.tracked_points());
    s_.key_images = static_cast<int>(builder_.map().keys.size());
    s_.next_node = s_.key_images - 1;
    status_.publish(s_);
  }
}

RepeatLoop::RepeatLoop(hal::CameraDevice& camera, const path_following::KeyImageMap& map, const path_following::RepeatParams& rp,
                       const control::ImageSteeringParams& sp, hal::Mailbox<SteeringCommand>& steering,
                       hal::Mailbox<TeachRepeatStatus>& status, double intervention_s)
    : camera_(camera), map_(map), sp_(sp), steering_(steering), status_(status),
      intervention_ns_(static_cast<std::int64_t>(intervention_s * 1e9)) {
  follower_.configure(map, rp);
  s_.key_images = static_cast<int>(map.keys.size());
}

void RepeatLoop::step(hal::timestamp_ns) noexcept {
  hal::ImagePool::Lease lease;
  while (camera_.read(lease) == hal::Status::Ok) {
    const hal::ImageFrame& f = lease.meta();
    if (record_) copy_frame_into(*record_, lease);
    if (f.image.format != hal::PixelFormat::Mono8) continue;
    const path_following::RepeatOutput& o = follower_.step(f.image.data, f.image.stride_bytes);
    control::ImageSteeringInput in;
    in.localised = o.state == path_following::RepeatState::Tracking;
    in.goal_reached = o.state == path_following::RepeatState::GoalReached;
    in.centroid_error_px = o.centroid_error_px;
    // The frame interval turns the taught turn per frame into a yaw rate.
    if (last_frame_ns_ > 0 && f.timestamp_ns > last_frame_ns_) frame_dt_s_ = 1e-9 * static_cast<double>(f.timestamp_ns - last_frame_ns_);
    last_frame_ns_ = f.timestamp_ns;
    in.feed_forward_radps = o.turn_per_frame_rad / frame_dt_s_;
    in.turn_ahead_rad = o.turn_ahead_rad;
    in.lateral_over_lookahead = o.lateral_over_lookahead;
    in.turn_on_spot = o.turn_on_spot;
    in.fx_px = map_.camera.fx;
    const control::ImageSteeringCommand c = control::image_based_steering(sp_, in);
    SteeringCommand cmd;
    cmd.timestamp_ns = f.timestamp_ns;
    cmd.linear_mps = c.linear_mps;
    cmd.angular_radps = c.angular_radps;
    cmd.hold = c.hold;
    cmd.done = c.done;
    steering_.publish(cmd);
    ++s_.frames;
    s_.timestamp_ns = f.timestamp_ns;
    if (in.localised || in.goal_reached) {
      ++s_.localised_frames;
      if (s_.first_tracking_ns < 0) s_.first_tracking_ns = f.timestamp_ns;
    }
    // A hold longer than intervention_s once the robot has been driving is where a person would
    // have had to step in.
    if (c.hold && !c.done && s_.first_tracking_ns >= 0) {
      if (hold_since_ns_ < 0) hold_since_ns_ = f.timestamp_ns;
      if (!counted_hold_ && f.timestamp_ns - hold_since_ns_ > intervention_ns_) {
        ++s_.interventions;
        counted_hold_ = true;
      }
    } else {
      hold_since_ns_ = -1;
      counted_hold_ = false;
    }
    s_.relocalisations += o.relocalised ? 1 : 0;
    s_.tracked_points = o.tracked_points;
    s_.tracked_sum += static_cast<std::uint64_t>(o.tracked_points);
    s_.prev_node = o.prev_node;
    s_.next_node = o.next_node;
    s_.progress = o.progress;
    if (c.done && !s_.done) s_.done_ns = f.timestamp_ns;
    s_.done = s_.done || c.done;
    status_.publish(s_);
  }
}

}  // namespace robot::app
