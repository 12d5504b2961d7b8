#pragma once
// The fusion loop at the IMU rate: IMU samples, wheel readings and ToF motions from their queues,
// applied to the ToF odometry filter in time order; the fused odom -> base_link estimate is
// published (latest value) and queued for the recorder.
#include <cstdint>

#include "app/robotd/tof_odometry_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/mailbox.hpp"
#include "estimation/tof_odometry/tof_odometry.hpp"

namespace robot::app {

class OdometryFusionLoop final : public runtime::LoopBody {
 public:
  OdometryFusionLoop(const tof::TofOdometryParams& p, const tof::PlanarPose& start, ImuQueue& imu, FusionWheelQueue& wheels,
                     MotionQueue& motions, hal::Mailbox<FusedOdometry>& out);
  void set_recording_feed(FusedQueue* q) { feed_ = q; }  // start-up only
  void step(hal::timestamp_ns now) noexcept override;

 private:
  static constexpr std::size_t kBatch = 64;
  tof::TofOdometry odo_;
  tof::PlanarPose start_;
  ImuQueue& imu_;
  FusionWheelQueue& wheels_;
  MotionQueue& motions_;
  hal::Mailbox<FusedOdometry>& out_;
  FusedQueue* feed_ = nullptr;
  bool started_ = false;
  // One step's samples, merged by time before they are applied.
  hal::ImuSample imu_batch_[kBatch];
  hal::WheelState wheel_batch_[kBatch];
  tof::PlanarMotion motion_batch_[kBatch];
};

}  // namespace robot::app
