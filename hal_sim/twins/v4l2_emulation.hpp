#pragma once
// A V4L2 capture device emulated behind the driver's V4l2Io seam: the ioctls of memory-mapped
// streaming answered as a UVC camera's kernel driver answers them, as strictly. S_FMT adjusts
// (size clamped to the sensor and made even, format replaced by the first supported one) and
// says so; S_PARM keeps the interval within what it can do; REQBUFS may give fewer buffers than
// asked and refuses while streaming or while mapped; QBUF refuses a buffer already queued;
// DQBUF refuses before STREAMON and says EAGAIN on an empty queue (O_NONBLOCK). Frames are made
// only when the test calls produce(), into the oldest queued buffer (none queued: the frame is
// lost and the sequence moves on, as the kernel's does). Faults on request: the error flag on the
// next frame, a sequence gap, a non-monotonic timestamp, and vanish() (ENODEV on every call but
// close/munmap, POLLERR, open fails with ENOENT) with reappear().
#include <linux/videodev2.h>

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/v4l2/v4l2_io.hpp"

namespace robot::sim {

struct V4l2EmulationSpec {
  std::string path = "/dev/video0";
  int sensor_width = 640, sensor_height = 480;
  std::vector<std::uint32_t> formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_GREY};
  double max_rate_hz = 30;
  int max_buffers = 8;
  int bytes_per_line_padding = 0;  // extra bytes at the end of each line, as some devices add
};

class V4l2Emulation final : public drivers::v4l2::V4l2Io {
 public:
  explicit V4l2Emulation(V4l2EmulationSpec spec = {});

  int open(const char* path, int flags) noexcept override;
  int close(int fd) noexcept override;
  int ioctl(int fd, unsigned long request, void* arg) noexcept override;
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) noexcept override;
  int munmap(void* addr, std::size_t length) noexcept override;
  int poll(int fd, short events, int timeout_ms, short& revents) noexcept override;

  // One captured frame stamped t_ns (monotonic). False when no buffer was queued (frame lost).
  bool produce(std::int64_t t_ns);
  void error_on_next_frame() { error_next_ = true; }
  void skip_sequence(std::uint32_t n) { skip_ += n; }
  void realtime_stamp_on_next_frame() { realtime_next_ = true; }
  void vanish() { gone_ = true; }
  void reappear() { gone_ = false; }

  // The luma the emulation writes at (x, y) of frame `sequence`: a pattern the test can check.
  static std::uint8_t luma(int x, int y, std::uint32_t sequence) {
    return static_cast<std::uint8_t>((x * 3 + y * 5 + sequence * 7) & 0xFF);
  }
  bool streaming() const { return streaming_; }
  int open_count() const { return open_fds_; }
  int mapped_count() const;
  std::uint32_t sequence() const { return sequence_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Buffer {
    std::vector<std::uint8_t> memory;
    bool queued = false, done = false, mapped = false;
    v4l2_buffer info{};
  };
  int fd_ok(int fd) const;
  int fail(int err) const;
  int reqbufs(v4l2_requestbuffers& r);
  int s_fmt(v4l2_format& f);

  V4l2EmulationSpec spec_;
  int open_fds_ = 0;
  static constexpr int kFd = 1000;  // the one descriptor this device hands out
  bool gone_ = false, streaming_ = false;
  bool error_next_ = false, realtime_next_ = false;
  std::uint32_t skip_ = 0;
  std::uint32_t fourcc_;
  int width_, height_, bytes_per_line_ = 0;
  double rate_hz_;
  std::vector<Buffer> buffers_;
  std::vector<int> queue_, done_;  // indices in queue order / completion order
  std::uint32_t sequence_ = 0;
};

}  // namespace robot::sim
