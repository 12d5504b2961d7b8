#pragma once
// A pipeline that is a camera's only reader hands the recorder copies of the frames it reads: the
// bytes go into a slot of the recorder's pool and the frame's views are re-pointed into the copy at
// the same offsets. A full pool drops its oldest unread frame (FramePool counts it): a slow
// recorder never holds up the pipeline. Allocation-free.
#include <algorithm>
#include <cstring>

#include "drivers/hal/camera_devices.hpp"

namespace robot::app {

namespace detail {
inline void repoint(hal::ImageView& v, const std::uint8_t* from, std::uint8_t* to) {
  if (v.data) v.data = to + (v.data - from);
}
inline void repoint_views(hal::ImageFrame& f, const std::uint8_t* from, std::uint8_t* to) { repoint(f.image, from, to); }
inline void repoint_views(hal::StereoFrame& f, const std::uint8_t* from, std::uint8_t* to) {
  repoint(f.left, from, to);
  repoint(f.right, from, to);
}
inline void repoint_views(hal::TofFrame& f, const std::uint8_t* from, std::uint8_t* to) {
  repoint(f.depth_m, from, to);
  repoint(f.amplitude, from, to);
}
// The bytes of the slot the frame's views reach (the device's slot may be larger than its frame).
inline std::size_t reach(const hal::ImageView& v, const std::uint8_t* base) {
  return v.data ? static_cast<std::size_t>(v.data - base) + static_cast<std::size_t>(v.stride_bytes) * static_cast<std::size_t>(v.height) : 0;
}
inline std::size_t used_bytes(const hal::ImageFrame& f, const std::uint8_t* base) { return reach(f.image, base); }
inline std::size_t used_bytes(const hal::StereoFrame& f, const std::uint8_t* base) {
  return std::max(reach(f.left, base), reach(f.right, base));
}
inline std::size_t used_bytes(const hal::TofFrame& f, const std::uint8_t* base) {
  return std::max(reach(f.depth_m, base), reach(f.amplitude, base));
}
}  // namespace detail

// False when the copy's slot is smaller than the frame (the pool was sized for another camera).
template <typename Frame>
bool copy_frame_into(hal::FramePool<Frame>& pool, const typename hal::FramePool<Frame>::Lease& src) noexcept {
  const std::size_t n = detail::used_bytes(src.meta(), src.bytes());
  if (n > src.size_bytes()) return false;  // views outside their own slot: not a frame to copy
  typename hal::FramePool<Frame>::Lease copy = pool.acquire_for_write();
  if (!copy.valid() || copy.size_bytes() < n) return false;
  std::memcpy(copy.bytes(), src.bytes(), n);
  Frame& c = copy.meta();
  c = src.meta();
  detail::repoint_views(c, src.bytes(), copy.bytes());
  copy.commit();
  return true;
}

}  // namespace robot::app
