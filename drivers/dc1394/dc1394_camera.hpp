#pragma once
// A mono FireWire IIDC camera (FireFly, Marlin, ...) as a HAL camera: Dc1394Stream runs the
// camera, each good frame is copied from the DMA ring into the fixed pool (the ring buffer goes
// straight back to the camera, so a slow reader never holds up the bus), and read() takes the
// oldest committed frame without blocking. Mono8 and Mono16 streams; a Raw16 stereo stream
// belongs to Bumblebee2Camera.
#include <span>

#include "drivers/dc1394/dc1394_stream.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::drivers::dc1394 {

class Dc1394Camera final : public hal::DeviceBase<hal::CameraDevice> {
 public:
  Dc1394Camera(const Dc1394Params& p, Dc1394Bus& bus, const hal::Clock& clock);
  const char* name() const noexcept override { return "dc1394"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return stream_.counters(); }
  hal::Status read(hal::ImagePool::Lease& out) noexcept override;

  void poll() noexcept { stream_.poll(); }
  const Dc1394Stream& stream() const noexcept { return stream_; }
  const hal::ImagePool& pool() const noexcept { return pool_; }

 private:
  static void on_frame(void* self, const Dc1394Frame& f, std::int64_t stamp_ns, std::uint32_t sequence);
  void on_activate() noexcept override { stream_.start(); }
  void on_deactivate() noexcept override { stream_.stop(); }

  Dc1394Params p_;
  Dc1394Stream stream_;
  hal::ImagePool pool_;
};

}  // namespace robot::drivers::dc1394
