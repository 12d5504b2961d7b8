#pragma once
// The last few frames (pixels copied out of the camera's pool, which wants its slots back) with the
// camera pose of each, for the guided matcher and the multi-baseline depth search. A ring of
// buffers allocated in configure(); push() only copies.
#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Geometry>

namespace robot::scene {

struct StoredFrame {
  std::int64_t timestamp_ns = 0;
  std::uint32_t index = 0;  // frame counter of the reconstructor
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  const std::uint8_t* pixels = nullptr;  // width x height, stride = width
};

class FrameHistory {
 public:
  void configure(int width, int height, int depth) {
    width_ = width;
    height_ = height;
    buffers_.assign(static_cast<std::size_t>(depth), std::vector<std::uint8_t>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)));
    frames_.assign(static_cast<std::size_t>(depth), StoredFrame{});
    size_ = 0;
    head_ = 0;
  }
  void reset() { size_ = 0; }
  // Copies the frame in as the newest; the oldest falls out when full.
  StoredFrame& push(const std::uint8_t* img, int stride, std::int64_t t, std::uint32_t index, const Eigen::Isometry3d& T) {
    head_ = (head_ + 1) % static_cast<int>(frames_.size());
    std::vector<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(head_)];
    for (int y = 0; y < height_; ++y)
      std::memcpy(buf.data() + static_cast<std::ptrdiff_t>(y) * width_, img + static_cast<std::ptrdiff_t>(y) * stride, static_cast<std::size_t>(width_));
    StoredFrame& f = frames_[static_cast<std::size_t>(head_)];
    f = {t, index, T, buf.data()};
    if (size_ < static_cast<int>(frames_.size())) ++size_;
    return f;
  }
  int size() const { return size_; }
  // age 0 = the newest.
  StoredFrame& at(int age) {
    const int n = static_cast<int>(frames_.size());
    return frames_[static_cast<std::size_t>(((head_ - age) % n + n) % n)];
  }
  const StoredFrame& at(int age) const { return const_cast<FrameHistory*>(this)->at(age); }

 private:
  int width_ = 0, height_ = 0, size_ = 0, head_ = 0;
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<StoredFrame> frames_;
};

}  // namespace robot::scene
