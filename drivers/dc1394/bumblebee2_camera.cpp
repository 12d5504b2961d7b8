#include "drivers/dc1394/bumblebee2_camera.hpp"

#include "drivers/dc1394/stereo_deinterleave.hpp"

namespace robot::drivers::dc1394 {

Bumblebee2Camera::Bumblebee2Camera(const Bumblebee2Params& p, Dc1394Bus& bus, const hal::Clock& clock)
    : p_(p), stream_(p_.camera, bus, clock, &Bumblebee2Camera::on_frame, this) {}

hal::Status Bumblebee2Camera::configure() noexcept {
  const VideoSetup& v = p_.camera.video;
  const RectifiedCamera& r = p_.rectified;
  if (v.coding == ColorCoding::Mono8 || v.width <= 0 || v.height <= 0 || r.width <= 0 || r.height <= 0 ||
      p_.camera.dma_buffers < 2 || p_.camera.pool_slots < 2 || v.frame_rate_hz <= 0)
    return hal::Status::InvalidArgument;
  try {
    if (!left_map_.build(p_.left, v.width, v.height, r) || !right_map_.build(p_.right, v.width, v.height, r))
      return hal::Status::InvalidArgument;
    const std::size_t raw = static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.height);
    raw_left_ = std::make_unique<std::uint8_t[]>(raw);
    raw_right_ = std::make_unique<std::uint8_t[]>(raw);
    if (pool_.configure(static_cast<std::size_t>(p_.camera.pool_slots),
                        2 * static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height)) != hal::Status::Ok)
      return hal::Status::InvalidArgument;
  } catch (...) {
    return hal::Status::Fault;
  }
  return configured();
}

void Bumblebee2Camera::process(const std::uint8_t* stream16, int stride, std::uint8_t* left, std::uint8_t* right,
                               int dst_stride) noexcept {
  const VideoSetup& v = p_.camera.video;
  deinterleave_stereo16(stream16, v.width, v.height, stride, p_.right_first, raw_left_.get(), raw_right_.get(), v.width);
  left_map_.apply(raw_left_.get(), v.width, left, dst_stride);
  right_map_.apply(raw_right_.get(), v.width, right, dst_stride);
}

void Bumblebee2Camera::on_frame(void* self, const Dc1394Frame& f, std::int64_t stamp_ns, std::uint32_t sequence) {
  auto& c = *static_cast<Bumblebee2Camera*>(self);
  hal::StereoPool::Lease lease = c.pool_.acquire_for_write();
  if (!lease.valid()) return;  // every slot held by readers: counted by the pool (exhausted)
  const RectifiedCamera& r = c.p_.rectified;
  std::uint8_t* left = lease.bytes();
  std::uint8_t* right = left + static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
  c.process(f.image, f.width * 2, left, right, r.width);
  hal::StereoFrame& m = lease.meta();
  m.timestamp_ns = stamp_ns;
  m.sequence = sequence;
  m.device_id = c.p_.device_id;
  m.left = hal::ImageView{left, r.width, r.height, r.width, hal::PixelFormat::Mono8};
  m.right = hal::ImageView{right, r.width, r.height, r.width, hal::PixelFormat::Mono8};
  lease.commit();
}

hal::Status Bumblebee2Camera::read(hal::StereoPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::drivers::dc1394
