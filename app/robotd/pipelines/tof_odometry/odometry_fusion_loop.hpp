#pragma once
// The fusion loop at the IMU rate: IMU samples, wheel readings and ToF motions from their queues,
// applied to the ToF odometry filter in time order; the fused odom -> base_link estimate is
// published (latest value) and queued for the recorder. On threads the three producers run apart,
// so samples wait here until the IMU, the wheels and the ToF camera have all delivered up to their
// time (the filter cannot go back). A ToF motion reaches the loop a frame transfer and a
// registration after its frame's instant (40-60 ms through the SR3000 driver): applied at the
// filter's time instead, its keyframe-relative pose lands on a pose that many IMU samples later,
// which while the robot turns is centimetres and degrees off. The camera is waited for at most
// camera_wait behind the loop's clock, so that a camera that stops or lags never freezes the
// estimate; a motion later than that is applied at the filter's time and counted.
#include <cstdint>

#include "app/robotd/pipelines/tof_odometry/tof_odometry_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/mailbox.hpp"
#include "estimation/tof_odometry/tof_odometry.hpp"

namespace robot::app {

class OdometryFusionLoop final : public runtime::LoopBody {
 public:
  OdometryFusionLoop(const tof::TofOdometryParams& p, const tof::PlanarPose& start, ImuQueue& imu, WheelFeedQueue& wheels,
                     MotionQueue& motions, hal::Mailbox<FusedOdometry>& out, hal::timestamp_ns camera_wait_ns);
  void set_recording_feed(FusedQueue* q) { feed_ = q; }  // start-up only
  void step(hal::timestamp_ns now) noexcept override;

 private:
  static constexpr std::size_t kPending = 128;
  template <typename T>
  struct Pending {
    T items[kPending];
    std::size_t n = 0;
    void drop_front(std::size_t k) {
      for (std::size_t i = k; i < n; ++i) items[i - k] = items[i];
      n -= k;
    }
  };
  tof::TofOdometry odo_;
  tof::PlanarPose start_;
  ImuQueue& imu_;
  WheelFeedQueue& wheels_;
  MotionQueue& motions_;
  hal::Mailbox<FusedOdometry>& out_;
  FusedQueue* feed_ = nullptr;
  bool started_ = false;
  Pending<hal::ImuSample> imu_pending_;
  Pending<hal::WheelState> wheel_pending_;
  Pending<tof::PlanarMotion> motion_pending_;
  std::int64_t imu_seen_ns_ = INT64_MIN, wheels_seen_ns_ = INT64_MIN, motion_seen_ns_ = INT64_MIN;
  hal::timestamp_ns camera_wait_ns_;
};

}  // namespace robot::app
