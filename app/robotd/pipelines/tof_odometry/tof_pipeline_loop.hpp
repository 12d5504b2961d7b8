#pragma once
// The ToF pipeline loop: takes every new ToF frame, runs the ego-motion on it and queues the
// motion for the fusion loop. It is the ToF device's only reader; when recording, it copies each
// frame into a pool the recorder drains, so that the recorder never holds the device's slots.
// Polled at twice the camera's frame rate: a frame waits at most half a frame period.
#include <cstdint>

#include "app/robotd/pipelines/tof_odometry/tof_odometry_messages.hpp"
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "estimation/tof_odometry/tof_ego_motion.hpp"

namespace robot::app {

class TofPipelineLoop final : public runtime::LoopBody {
 public:
  TofPipelineLoop(hal::TofDevice& device, const tof::TofIntrinsics& k, const Eigen::Isometry3d& base_to_optical,
                  MotionQueue& out);
  // Start-up only: frames also go to this pool (for the recorder).
  void set_recording_pool(hal::TofPool* pool) { record_ = pool; }
  void step(hal::timestamp_ns now) noexcept override;

  std::uint64_t frames() const { return frames_; }
  std::uint64_t queue_overflows() const { return overflows_; }

 private:
  hal::TofDevice& device_;
  tof::TofEgoMotion ego_;
  MotionQueue& out_;
  hal::TofPool* record_ = nullptr;
  std::uint64_t frames_ = 0, overflows_ = 0;
};

}  // namespace robot::app
