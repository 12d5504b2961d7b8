#include "app/robotd/pipelines/tof_odometry/tof_pipeline_loop.hpp"

#include "app/robotd/frame_copy.hpp"

namespace robot::app {

TofPipelineLoop::TofPipelineLoop(hal::TofDevice& device, const tof::TofIntrinsics& k, const Eigen::Isometry3d& base_to_optical,
                                 MotionQueue& out)
    : device_(device), out_(out) {
  ego_.configure(k, base_to_optical);
}

void TofPipelineLoop::step(hal::timestamp_ns) noexcept {
  hal::TofPool::Lease lease;
  while (device_.read(lease) == hal::Status::Ok) {
    const hal::TofFrame& f = lease.meta();
    if (!out_.try_push(tof::summarize(ego_.step(f)))) ++overflows_;
    ++frames_;
    if (record_) copy_frame_into(*record_, lease);
  }
}

}  // namespace robot::app
