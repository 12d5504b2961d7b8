#pragma once
// The seam between the IIDC (FireWire) driver and libdc1394: the dozen calls a capture client
// makes, in the library's own terms (GUIDs, video modes and Format7 ROIs, ISO speed, a DMA ring
// dequeued with the POLL policy, the corrupt-frame check, ISO resource release). LibDc1394Bus
// passes them to libdc1394; the driver's tests answer them with a fake bus, so the state machine
// (set-up, corrupt frames, frames_behind, a camera that vanishes, ISO resources after a failure)
// runs without a FireWire card.
#include <cstddef>
#include <cstdint>
#include <span>

namespace robot::drivers::dc1394 {

// What one pixel of the stream carries. Raw16 is a Bumblebee2's stereo stream: each 16-bit word
// holds one 8-bit pixel of each of its two cameras.
enum class ColorCoding : std::uint8_t { Mono8, Mono16, Raw16 };

constexpr std::size_t bytes_per_pixel(ColorCoding c) { return c == ColorCoding::Mono8 ? 1 : 2; }

// The video set-up asked of the camera.
struct VideoSetup {
  bool format7 = false;   // false: a fixed IIDC mode of width x height in `coding`
  int format7_mode = 0;   // 0..7 when format7
  int left = 0, top = 0;  // Format7 ROI origin
  int width = 640, height = 480;
  ColorCoding coding = ColorCoding::Mono8;
  double frame_rate_hz = 30;  // fixed modes: the IIDC rate nearest to it; Format7: set by the packet size
  int iso_speed_mbps = 400;   // 100, 200, 400, 800, 1600, 3200 (above 400 needs 1394B)
  bool b_mode = true;         // 1394B operation mode (required above 400 Mb/s)
};

// One dequeued DMA buffer, as libdc1394's dc1394video_frame_t describes it.
struct Dc1394Frame {
  const std::uint8_t* image = nullptr;
  int width = 0, height = 0;
  std::size_t image_bytes = 0;
  std::uint32_t frames_behind = 0;  // frames already in the ring after this one
  std::uint64_t timestamp_us = 0;   // the library's stamp: wall clock (microseconds) at capture into the ring
  void* native = nullptr;           // the library's frame, handed back to enqueue
};

class Dc1394Bus {
 public:
  using Camera = void*;
  virtual ~Dc1394Bus() = default;
  // The cameras' GUIDs (at most out.size()): how many; -1 when the bus cannot be read at all
  // (no FireWire card, no permission on /dev/fw*).
  virtual int enumerate(std::span<std::uint64_t> out) noexcept = 0;
  virtual Camera open(std::uint64_t guid, int unit) noexcept = 0;  // null when it cannot
  virtual void close(Camera cam) noexcept = 0;
  virtual bool set_speed(Camera cam, int iso_speed_mbps, bool b_mode) noexcept = 0;
  virtual bool set_video(Camera cam, const VideoSetup& v) noexcept = 0;
  // Allocates the ISO channel and bandwidth and a ring of dma_buffers frames.
  virtual bool capture_setup(Camera cam, int dma_buffers) noexcept = 0;
  virtual void capture_stop(Camera cam) noexcept = 0;
  virtual bool set_transmission(Camera cam, bool on) noexcept = 0;
  // Waits for the ring's file descriptor: 1 a frame is ready, 0 timeout, -1 error.
  virtual int wait_frame(Camera cam, int timeout_ms) noexcept = 0;
  // DC1394_CAPTURE_POLICY_POLL: false on an error; true with got = false when the ring is empty.
  virtual bool dequeue(Camera cam, Dc1394Frame& out, bool& got) noexcept = 0;
  virtual bool is_corrupt(Camera cam, const Dc1394Frame& f) noexcept = 0;
  virtual bool enqueue(Camera cam, const Dc1394Frame& f) noexcept = 0;
  // Gives back every ISO channel and all bandwidth the camera holds: after a failed set-up or a
  // crash they stay allocated on the bus and the next capture_setup fails.
  virtual void iso_release_all(Camera cam) noexcept = 0;
  // The clock the frames' timestamp_us are on (the wall clock), in nanoseconds.
  virtual std::int64_t stamp_clock_ns() noexcept = 0;
};

}  // namespace robot::drivers::dc1394
