#pragma once
#include <cstddef>
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::hal {

enum class PixelFormat : std::uint8_t { Mono8, Mono16, Float32 };

constexpr std::size_t bytes_per_pixel(PixelFormat f) {
  return f == PixelFormat::Mono8 ? 1 : (f == PixelFormat::Mono16 ? 2 : 4);
}

// A view of pixels owned by a FramePool slot (or by whoever made the view).
struct ImageView {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
  PixelFormat format = PixelFormat::Mono8;

  bool valid() const { return data != nullptr && width > 0 && height > 0; }
  template <typename T>
  T* row(int y) const { return reinterpret_cast<T*>(data + static_cast<std::ptrdiff_t>(y) * stride_bytes); }
};

// One camera image (camera optical frame: z forward, x right, y down).
struct ImageFrame {
  std::int64_t timestamp_ns = 0;  // mid-exposure, robot monotonic clock
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  ImageView image;
};

// A rectified stereo pair captured together.
struct StereoFrame {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  ImageView left;
  ImageView right;
};

}  // namespace robot::hal
