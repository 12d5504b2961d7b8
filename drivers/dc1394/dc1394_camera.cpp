#include "drivers/dc1394/dc1394_camera.hpp"

#include <cstring>

namespace robot::drivers::dc1394 {

Dc1394Camera::Dc1394Camera(const Dc1394Params& p, Dc1394Bus& bus, const hal::Clock& clock)
    : p_(p), stream_(p_, bus, clock, &Dc1394Camera::on_frame, this) {}

hal::Status Dc1394Camera::configure() noexcept {
  const VideoSetup& v = p_.video;
  if (v.coding == ColorCoding::Raw16 || v.width <= 0 || v.height <= 0 || p_.dma_buffers < 2 || p_.pool_slots < 2 ||
      v.frame_rate_hz <= 0 || p_.poll_timeout_ms <= 0)
    return hal::Status::InvalidArgument;
  try {
    if (pool_.configure(static_cast<std::size_t>(p_.pool_slots),
                        static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.height) * bytes_per_pixel(v.coding)) !=
        hal::Status::Ok)
      return hal::Status::InvalidArgument;
  } catch (...) {
    return hal::Status::Fault;
  }
  return configured();
}

void Dc1394Camera::on_frame(void* self, const Dc1394Frame& f, std::int64_t stamp_ns, std::uint32_t sequence) {
  auto& c = *static_cast<Dc1394Camera*>(self);
  hal::ImagePool::Lease lease = c.pool_.acquire_for_write();
  if (!lease.valid()) return;  // every slot held by readers: counted by the pool (exhausted)
  const int stride = f.width * static_cast<int>(bytes_per_pixel(c.p_.video.coding));
  std::memcpy(lease.bytes(), f.image, static_cast<std::size_t>(stride) * static_cast<std::size_t>(f.height));
  hal::ImageFrame& m = lease.meta();
  m.timestamp_ns = stamp_ns;
  m.sequence = sequence;
  m.device_id = c.p_.device_id;
  m.image = hal::ImageView{lease.bytes(), f.width, f.height, stride,
                           c.p_.video.coding == ColorCoding::Mono16 ? hal::PixelFormat::Mono16 : hal::PixelFormat::Mono8};
  lease.commit();
}

hal::Status Dc1394Camera::read(hal::ImagePool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::drivers::dc1394
