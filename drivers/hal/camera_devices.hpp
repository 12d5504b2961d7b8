#pragma once
// Frame-producing devices. Frames live in the device's fixed pool; read() hands out the oldest
// unread frame as a lease, and the slot goes back to the pool when the lease is dropped.
#include "drivers/hal/device.hpp"
#include "drivers/hal/frame_pool.hpp"
#include "drivers/hal/image_frame.hpp"
#include "drivers/hal/tof_frame.hpp"

namespace robot::hal {

using ImagePool = FramePool<ImageFrame>;
using StereoPool = FramePool<StereoFrame>;
using TofPool = FramePool<TofFrame>;

class CameraDevice : public Device {
 public:
  virtual Status read(ImagePool::Lease& out) noexcept = 0;
};

class StereoCameraDevice : public Device {
 public:
  virtual Status read(StereoPool::Lease& out) noexcept = 0;
};

class TofDevice : public Device {
 public:
  virtual Status read(TofPool::Lease& out) noexcept = 0;
};

}  // namespace robot::hal
