#include "app/robotd/pipelines/tof_odometry/tof_pipeline_loop.hpp"

#include <cstring>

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
    if (record_) {
      hal::TofPool::Lease copy = record_->acquire_for_write();
      if (copy.valid() && copy.size_bytes() >= lease.size_bytes()) {
        std::memcpy(copy.bytes(), lease.bytes(), lease.size_bytes());
        hal::TofFrame& c = copy.meta();
        c = f;
        // The views point into the copy, at the same offsets.
        c.depth_m.data = copy.bytes() + (f.depth_m.data - lease.bytes());
        c.amplitude.data = copy.bytes() + (f.amplitude.data - lease.bytes());
        copy.commit();
      }
    }
  }
}

}  // namespace robot::app
