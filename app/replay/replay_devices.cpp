#include "app/replay/replay_devices.hpp"

#include <cstring>

#include "app/recording/cdr.hpp"

namespace robot::app {

hal::Status ReplayImuDevice::read(hal::ImuSample& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  if (next_ >= samples_.size() || samples_[next_].timestamp_ns > clock_.now()) return hal::Status::NoData;
  out = samples_[next_++];
  counters_.increment(0);
  return hal::Status::Ok;
}

hal::Status ReplayDigitalInputs::read(hal::DigitalInputs& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  while (next_ < changes_.size() && changes_[next_].timestamp_ns <= now) {
    ++next_;
    counters_.increment(0);
  }
  if (changes_.empty()) return hal::Status::NoData;
  // Before the first recorded reading (a replay's clock starts up to a second before a robot's
  // recording does) the lines are taken at the level they were recorded with: a silence the live
  // loop never saw must not latch an e-stop the live run did not have.
  const RecordedInputs& r = changes_[next_ == 0 ? 0 : next_ - 1];
  out = r.inputs;
  out.timestamp_ns = now;
  return r.read_ok ? hal::Status::Ok : hal::Status::Fault;
}

hal::Status ReplayTofDevice::configure() noexcept {
  if (!cal_.have) return hal::Status::InvalidArgument;
  const std::size_t n = static_cast<std::size_t>(cal_.info.width) * cal_.info.height;
  if (pool_.configure(4, n * (sizeof(float) + sizeof(std::uint16_t))) != hal::Status::Ok) return hal::Status::InvalidArgument;
  return configured();
}

namespace {
// The rows of a recorded image of the expected size and bytes per pixel, or null.
const std::uint8_t* rows(const RecordedImage& img, std::uint32_t w, std::uint32_t h, std::size_t bpp) {
  // decode_image allocates the encoding string: the header is skipped in place instead (stamp,
  // frame id, height, width, encoding, is_bigendian, step, data).
  recording::CdrReader r(img.message, img.size);
  std::int64_t stamp = 0;
  std::uint32_t height = 0, width = 0, text = 0, step = 0, data_len = 0;
  std::uint8_t big_endian = 0;
  if (!r.stamp(stamp) || !r.bytes(text) || !r.get(height) || !r.get(width) || !r.bytes(text) || !r.get(big_endian) || !r.get(step))
    return nullptr;
  const std::uint8_t* data = r.bytes(data_len);
  if (!data || width != w || height != h || step != w * bpp || data_len != static_cast<std::uint64_t>(step) * h) return nullptr;
  return data;
}
}  // namespace

bool ReplayTofDevice::decode(const RecordedTofFrame& f, hal::TofPool::Lease& slot) noexcept {
  const std::uint32_t w = cal_.info.width, h = cal_.info.height;
  const std::uint8_t* depth = rows(f.depth, w, h, sizeof(float));
  const std::uint8_t* amp = rows(f.amplitude, w, h, sizeof(std::uint16_t));
  if (!depth || !amp) return false;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::memcpy(slot.bytes(), depth, n * sizeof(float));
  std::memcpy(slot.bytes() + n * sizeof(float), amp, n * sizeof(std::uint16_t));
  hal::TofFrame& m = slot.meta();
  m.timestamp_ns = f.depth.timestamp_ns;
  m.sequence = ++sequence_;
  m.depth_m = {slot.bytes(), static_cast<int>(w), static_cast<int>(h), static_cast<int>(w * sizeof(float)), hal::PixelFormat::Float32};
  m.amplitude = {slot.bytes() + n * sizeof(float), static_cast<int>(w), static_cast<int>(h), static_cast<int>(w * sizeof(std::uint16_t)),
                 hal::PixelFormat::Mono16};
  m.modulation_frequency_hz = modulation_hz_;
  m.integration_time_ms = 10.0F;
  return true;
}

hal::Status ReplayTofDevice::read(hal::TofPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  // Frames whose time has come go into the pool, as the camera would have delivered them.
  const hal::timestamp_ns now = clock_.now();
  while (next_ < frames_.size() && frames_[next_].depth.timestamp_ns <= now) {
    hal::TofPool::Lease slot = pool_.acquire_for_write();
    if (!slot.valid()) {
      counters_.increment(2);
      ++next_;
      continue;
    }
    if (decode(frames_[next_++], slot)) {
      slot.commit();
      counters_.increment(0);
    } else {
      counters_.increment(1);
    }
  }
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

hal::Status ReplayCameraDevice::configure() noexcept {
  if (width_ <= 0 || height_ <= 0) return hal::Status::InvalidArgument;
  if (pool_.configure(4, static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) != hal::Status::Ok)
    return hal::Status::InvalidArgument;
  return configured();
}

hal::Status ReplayCameraDevice::read(hal::ImagePool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  const auto w = static_cast<std::uint32_t>(width_), h = static_cast<std::uint32_t>(height_);
  while (next_ < frames_.size() && frames_[next_].timestamp_ns <= now) {
    const RecordedImage& f = frames_[next_++];
    const std::uint8_t* px = rows(f, w, h, 1);
    if (!px) {
      counters_.increment(1);
      continue;
    }
    hal::ImagePool::Lease slot = pool_.acquire_for_write();
    if (!slot.valid()) {
      counters_.increment(2);
      continue;
    }
    std::memcpy(slot.bytes(), px, static_cast<std::size_t>(w) * h);
    hal::ImageFrame& m = slot.meta();
    m.timestamp_ns = f.timestamp_ns;
    m.sequence = ++sequence_;
    m.image = {slot.bytes(), width_, height_, width_, hal::PixelFormat::Mono8};
    slot.commit();
    counters_.increment(0);
  }
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

hal::Status ReplayStereoDevice::configure() noexcept {
  if (width_ <= 0 || height_ <= 0) return hal::Status::InvalidArgument;
  if (pool_.configure(4, 2 * static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) != hal::Status::Ok)
    return hal::Status::InvalidArgument;
  return configured();
}

hal::Status ReplayStereoDevice::read(hal::StereoPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  const auto w = static_cast<std::uint32_t>(width_), h = static_cast<std::uint32_t>(height_);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  while (next_ < frames_.size() && frames_[next_].left.timestamp_ns <= now) {
    const RecordedStereoFrame& f = frames_[next_++];
    const std::uint8_t* l = rows(f.left, w, h, 1);
    const std::uint8_t* r = rows(f.right, w, h, 1);
    if (!l || !r) {
      counters_.increment(1);
      continue;
    }
    hal::StereoPool::Lease slot = pool_.acquire_for_write();
    if (!slot.valid()) {
      counters_.increment(2);
      continue;
    }
    // The layout of the simulated and Bumblebee2 heads: left image, then right, in one buffer.
    std::memcpy(slot.bytes(), l, n);
    std::memcpy(slot.bytes() + n, r, n);
    hal::StereoFrame& m = slot.meta();
    m.timestamp_ns = f.left.timestamp_ns;
    m.sequence = ++sequence_;
    m.left = {slot.bytes(), width_, height_, width_, hal::PixelFormat::Mono8};
    m.right = {slot.bytes() + n, width_, height_, width_, hal::PixelFormat::Mono8};
    slot.commit();
    counters_.increment(0);
  }
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::app
