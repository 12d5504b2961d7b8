#pragma once
// USB camera through V4L2 memory-mapped streaming, a non-blocking state machine run by poll():
//   closed -> open, QUERYCAP (capture + streaming) -> S_FMT (the device's choice read back; it must
//   be YUYV or GREY and fit the pool) -> S_PARM (frame interval, read back) -> REQBUFS / QUERYBUF /
//   mmap / QBUF each -> STREAMON -> streaming: poll + DQBUF, convert into the pool, QBUF again
// A frame with V4L2_BUF_FLAG_ERROR is counted and requeued; a jump in the buffer's sequence counts
// the frames it skipped; a buffer whose timestamp is not CLOCK_MONOTONIC is refused (counted): the
// robot's stamps are monotonic and V4L2 says which clock it used. ENODEV (the camera unplugged),
// other ioctl failures or no frame for lost_after_s tear everything down and reopen every
// reopen_interval_s; read() meanwhile answers NoData. The kernel is reached only through V4l2Io.
#include <array>
#include <cstdint>
#include <span>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/v4l2/v4l2_io.hpp"
#include "drivers/v4l2/v4l2_params.hpp"

namespace robot::drivers::v4l2 {

class V4l2Camera final : public hal::DeviceBase<hal::CameraDevice> {
 public:
  enum class State : std::uint8_t { Closed, Streaming };
  enum class Counter : std::uint8_t {
    Frames,          // committed to the pool
    ErrorFrames,     // dequeued with V4L2_BUF_FLAG_ERROR (requeued, not delivered)
    SequenceGaps,    // jumps in the buffer sequence ...
    FramesLost,      // ... and the frames they skipped
    TimestampRefused,  // a buffer not stamped on CLOCK_MONOTONIC
    ShortFrames,     // bytesused below the image size
    Opens, OpenFailures,
    NotCapture,      // QUERYCAP without video capture + streaming
    FormatRefused,   // S_FMT answered with a format or size the driver cannot use
    SetupFailures,   // S_PARM, REQBUFS, QUERYBUF, mmap, QBUF or STREAMON failed
    DeviceLost,      // ENODEV: the camera went away
    IoErrors,        // any other failing ioctl or poll while streaming
    Stalls,          // no frame for lost_after_s
    kCount
  };

  V4l2Camera(const V4l2Params& p, V4l2Io& io, const hal::Clock& clock);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  const char* name() const noexcept override { return "v4l2"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::ImagePool::Lease& out) noexcept override;

  void poll() noexcept;
  State machine_state() const noexcept { return state_; }
  std::uint64_t counter(Counter c) const noexcept { return counters_.get(c); }
  const hal::ImagePool& pool() const noexcept { return pool_; }
  // The device's choices, read back at the last set-up.
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  double frame_rate_hz() const noexcept { return actual_rate_hz_; }
  int buffer_count() const noexcept { return buffer_count_; }

 private:
  static constexpr int kMaxBuffers = 32;
  struct Mapping {
    void* addr = nullptr;
    std::size_t length = 0;
  };
  void on_deactivate() noexcept override;
  bool open_and_start() noexcept;
  void teardown() noexcept;
  void fail_streaming(int err) noexcept;
  void deliver(const void* data, std::int64_t stamp_ns) noexcept;

  V4l2Params p_;
  V4l2Io& io_;
  const hal::Clock& clock_;
  std::uint32_t fourcc_ = 0;
  hal::ImagePool pool_;
  std::size_t slot_bytes_ = 0;
  int fd_ = -1;
  State state_ = State::Closed;
  std::array<Mapping, kMaxBuffers> maps_{};
  int buffer_count_ = 0;
  int width_ = 0, height_ = 0, bytes_per_line_ = 0;
  std::uint32_t actual_fourcc_ = 0;
  double actual_rate_hz_ = 0;
  hal::timestamp_ns next_open_ = 0, last_frame_ = 0;
  bool have_device_seq_ = false;
  std::uint32_t last_device_seq_ = 0;
  std::uint32_t sequence_ = 0;
  bool sequence_started_ = false;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"frames", "error_frames", "sequence_gaps", "frames_lost", "timestamp_refused", "short_frames", "opens",
       "open_failures", "not_capture", "format_refused", "setup_failures", "device_lost", "io_errors", "stalls"}};
};

}  // namespace robot::drivers::v4l2
