#pragma once
// The person-following loop: the stereo camera's reader. Every pair goes through the moving-object
// tracker (ego-motion homography, motion mask, particle filter, stereo fix); the fix, moved into
// base_link and to the person's centre (half a body's depth behind the surface the stereo sees),
// feeds the following law, whose wish is published as the SteeringCommand the control loop shapes.
// The wheels give the base's forward speed for the law's feed-forward. Each frame's estimate is
// kept in a log allocated at start-up (for the report's ground-truth comparison).
// When the obstacle stop is fed from here (set_obstacle_feed), every pair also goes through the
// corridor ranger and the nearest thing ahead -- the followed person, someone crossing, anything
// standing in the way -- goes to the safety supervisor, which halts the robot short of it.
// Frame-driven: polled at twice the frame rate. step() never allocates.
#include <cstdint>
#include <vector>

#include "app/robotd/loop_messages.hpp"
#include "app/robotd/steering.hpp"
#include "app/runtime/loop_body.hpp"
#include "control/obstacle_guard.hpp"
#include "control/person_follower.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/mailbox.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "estimation/moving_objects/corridor_ranger.hpp"
#include "estimation/moving_objects/moving_object_tracker.hpp"
#include "estimation/render/camera_model.hpp"
#include <Eigen/Geometry>

namespace robot::app {

struct FollowFrame {
  std::int64_t timestamp_ns = 0;
  moving_objects::TrackState state = moving_objects::TrackState::Searching;
  bool healthy = false, fix = false;
  double x_base_m = 0, y_base_m = 0;  // the person's centre estimate in base_link
  double confidence = 0;
  control::FollowMode mode = control::FollowMode::Waiting;
  double linear_mps = 0, angular_radps = 0;
  bool occluded = false;     // the tracker found someone nearer than its target in the target's window
  bool rejected = false;     // ... and withheld the frame's estimate (identity checks)
  bool obstacle = false;     // the corridor ranger found something ahead (when it runs)
  double obstacle_m = 0;     // its forward distance from base_link
};

using FollowFrameQueue = hal::SpscQueue<FollowFrame, 64>;

struct PersonFollowingParams {
  moving_objects::MovingObjectParams tracker;
  control::PersonFollowerParams follower;
  moving_objects::CorridorRangerParams corridor;
  double body_half_depth_m = 0.12;  // from the surface the stereo sees to the person's centre
  std::size_t log_capacity = 20000;
};

class PersonFollowingLoop final : public runtime::LoopBody {
 public:
  PersonFollowingLoop(hal::StereoCameraDevice& camera, const render::CameraIntrinsics& k, double baseline_m,
                      const Eigen::Isometry3d& base_to_optical, const PersonFollowingParams& p, WheelFeedQueue& wheels,
                      hal::Mailbox<SteeringCommand>& steering, double wheel_radius_m);
  void step(hal::timestamp_ns now) noexcept override;
  // Start-up, when recording: a copy of every pair read goes here (the recorder's source).
  void set_recording_pool(hal::StereoPool* pool) { record_ = pool; }
  // Start-up, when recording or serving the live view: each frame's estimate and command.
  void set_output_feed(FollowFrameQueue* q) { out_q_ = q; }
  // Start-up, when recording: each frame's motion mask (Mono8, 255 = moving) goes here.
  void set_mask_feed(hal::ImagePool* pool) { mask_feed_ = pool; }
  // Start-up: feed the safety supervisor's obstacle stop (clearance from the footprint's front).
  void set_obstacle_feed(hal::Mailbox<control::ObstacleAhead>* feed, double footprint_radius_m) {
    obstacle_feed_ = feed;
    footprint_radius_m_ = footprint_radius_m;
  }

  std::uint64_t frames() const { return frames_; }
  const std::vector<FollowFrame>& log() const { return log_; }
  std::uint64_t log_dropped() const { return dropped_; }
  struct CorridorStats {
    std::uint64_t frames = 0, unhealthy = 0, found = 0;
    double nearest_m = 1e9;
  };
  const CorridorStats& corridor_stats() const { return corridor_stats_; }
  bool feeds_obstacle_stop() const { return obstacle_feed_ != nullptr; }

 private:
  hal::StereoCameraDevice& camera_;
  hal::StereoPool* record_ = nullptr;
  FollowFrameQueue* out_q_ = nullptr;
  hal::ImagePool* mask_feed_ = nullptr;
  PersonFollowingParams p_;
  Eigen::Isometry3d base_to_optical_;
  WheelFeedQueue& wheels_;
  hal::Mailbox<SteeringCommand>& steering_;
  double wheel_radius_m_;
  moving_objects::MovingObjectTracker tracker_;
  moving_objects::CorridorRanger corridor_;
  hal::Mailbox<control::ObstacleAhead>* obstacle_feed_ = nullptr;
  double footprint_radius_m_ = 0.3;
  CorridorStats corridor_stats_;
  control::PersonFollower follower_;
  control::FollowObservation last_obs_;
  double robot_speed_mps_ = 0;
  std::vector<FollowFrame> log_;
  std::uint64_t frames_ = 0, dropped_ = 0;
};

}  // namespace robot::app
