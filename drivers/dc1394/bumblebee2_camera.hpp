#pragma once
// A Point Grey Bumblebee2 stereo head as a HAL stereo camera: Dc1394Stream runs its Format7
// 16-bit stream; each good frame is de-interleaved into the two raw images (right camera in the
// first byte unless the robot file says otherwise) and each is rectified with its calibration
// into the pool's stereo slot, so consumers get a rectified pair (hal::StereoFrame) in the
// rectified pinhole the robot file describes. The scratch images and the maps are allocated at
// configure; the frame path allocates nothing.
#include <memory>
#include <span>

#include "drivers/dc1394/dc1394_stream.hpp"
#include "drivers/dc1394/rectification_map.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::drivers::dc1394 {

class Bumblebee2Camera final : public hal::DeviceBase<hal::StereoCameraDevice> {
 public:
  Bumblebee2Camera(const Bumblebee2Params& p, Dc1394Bus& bus, const hal::Clock& clock);
  const char* name() const noexcept override { return "bumblebee2"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return stream_.counters(); }
  hal::Status read(hal::StereoPool::Lease& out) noexcept override;

  void poll() noexcept { stream_.poll(); }
  const Dc1394Stream& stream() const noexcept { return stream_; }

  // The frame path without the stream (tests): de-interleave and rectify one 16-bit frame.
  void process(const std::uint8_t* stream16, int stride, std::uint8_t* left, std::uint8_t* right, int dst_stride) noexcept;

 private:
  static void on_frame(void* self, const Dc1394Frame& f, std::int64_t stamp_ns, std::uint32_t sequence);
  void on_activate() noexcept override { stream_.start(); }
  void on_deactivate() noexcept override { stream_.stop(); }

  Bumblebee2Params p_;
  Dc1394Stream stream_;
  RectificationMap left_map_, right_map_;
  std::unique_ptr<std::uint8_t[]> raw_left_, raw_right_;
  hal::StereoPool pool_;
};

}  // namespace robot::drivers::dc1394
