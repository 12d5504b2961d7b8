#pragma once
// The forward camera's reader for visual teach and repeat, frame-driven (polled at twice the frame
// rate). Teach: every frame goes into the map builder (the mission drives the route meanwhile);
// the map is written when the run ends. Repeat: every frame goes through the route follower, and
// the image-based steering law's command is published to the control loop through the claimed
// steering mailbox: no waypoints and no odometry in the steering. Neither step allocates after
// start-up (the teach's key images come from storage for TeachParams::max_key_images of them).
#include <cstdint>

#include "app/robotd/steering.hpp"
#include "app/runtime/loop_body.hpp"
#include "control/image_based_steering.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/mailbox.hpp"
#include "estimation/path_following/map_builder.hpp"
#include "estimation/path_following/route_follower.hpp"

namespace robot::app {

// What the loop tells the report (latest value).
struct TeachRepeatStatus {
  std::int64_t timestamp_ns = 0;
  std::uint64_t frames = 0, localised_frames = 0, tracked_sum = 0;
  int prev_node = -1, next_node = -1, tracked_points = 0, key_images = 0;
  double progress = 0;
  std::uint64_t interventions = 0;  // holds longer than intervention_s after the first localisation
  std::uint64_t relocalisations = 0;
  bool done = false;
  std::int64_t first_tracking_ns = -1, done_ns = -1;
};

class TeachLoop final : public runtime::LoopBody {
 public:
  TeachLoop(hal::CameraDevice& camera, const path_following::PinholeCamera& cam, hal::Mailbox<TeachRepeatStatus>& status);
  void step(hal::timestamp_ns now) noexcept override;
  path_following::MapBuilder& builder() { return builder_; }

 private:
  hal::CameraDevice& camera_;
  path_following::MapBuilder builder_;

 public:
  // Start-up, when recording: a copy of every frame read goes here (the recorder's source).
  void set_recording_pool(hal::ImagePool* pool) { record_ = pool; }

 private:
  hal::ImagePool* record_ = nullptr;
  hal::Mailbox<TeachRepeatStatus>& status_;
  TeachRepeatStatus s_;
};

class RepeatLoop final : public runtime::LoopBody {
 public:
  RepeatLoop(hal::CameraDevice& camera, const path_following::KeyImageMap& map, const path_following::RepeatParams& rp,
             const control::ImageSteeringParams& sp, hal::Mailbox<SteeringCommand>& steering,
             hal::Mailbox<TeachRepeatStatus>& status, double intervention_s = 2.0);
  void step(hal::timestamp_ns now) noexcept override;

 private:
  hal::CameraDevice& camera_;
  const path_following::KeyImageMap& map_;

 public:
  void set_recording_pool(hal::ImagePool* pool) { record_ = pool; }

 private:
  hal::ImagePool* record_ = nullptr;
  path_following::RouteFollower follower_;
  control::ImageSteeringParams sp_;
  hal::Mailbox<SteeringCommand>& steering_;
  hal::Mailbox<TeachRepeatStatus>& status_;
  TeachRepeatStatus s_;
  std::int64_t hold_since_ns_ = -1, last_frame_ns_ = -1;
  double frame_dt_s_ = 1.0 / 15.0;  // until two frames have been seen
  bool counted_hold_ = false;
  std::int64_t intervention_ns_;
};

}  // namespace robot::app
