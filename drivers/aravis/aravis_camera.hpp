#pragma once
// GigE Vision camera through Aravis (libaravis-0.8): a state machine
//   disconnected -> connect (open, pixel format, region, rate, exposure, gain, packet size, stream
//   with a fixed set of buffers pushed once, acquisition started) -> streaming -> (lost) -> disconnected
// run by poll(): each call waits at most pop_timeout_s for one buffer, checks its status (missing
// packets, size mismatch, timeout... each counted), copies or converts it into the pool (Mono8,
// Mono16; Bayer to grey) and always pushes the buffer back. A camera that stops delivering
// (control lost, or no frame for lost_after_s) is torn down and reconnected every
// reconnect_interval_s; consumers see NoData meanwhile, never a blocked read().
// poll() runs on the driver's own (normal-priority) thread unless own_thread is false; read() only
// takes the oldest committed frame from the pool and never blocks.
// Frames are stamped on the monotonic clock: Aravis's system timestamp (wall clock, taken when the
// frame's leader packet arrived) moved by the current monotonic-minus-realtime offset, less half the
// exposure time (the leader follows the end of the exposure), and kept strictly increasing.
// Sequence numbers follow the camera's block ids, so a lost frame leaves a gap; they go on from the
// last one after a reconnection.
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>

#include "drivers/aravis/aravis_params.hpp"
#include "drivers/aravis/grey_conversion.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::drivers::aravis {

class AravisCamera final : public hal::DeviceBase<hal::CameraDevice> {
 public:
  enum class State : std::uint8_t { Disconnected, Streaming };
  enum class Counter : std::uint8_t {
    Frames,           // committed to the pool
    Failed,           // buffers that came back with any status but success (the next ones say why)
    MissingPackets, SizeMismatch, BufferTimeouts, WrongPacketId, Aborted,
    FormatErrors,     // a successful buffer of another size, format or payload type than configured
    PopTimeouts,      // poll() found no buffer within pop_timeout_s (not an error by itself)
    Underruns,        // Aravis had no free buffer for an arriving frame (stream statistics)
    StreamCompleted,  // Aravis's completed-buffer count (stream statistics, summed over connections)
    StreamFailures,   // Aravis's failed-buffer count (stream statistics)
    FramesLost,       // block ids never seen at all
    Connects, ConnectFailures, Disconnects,
    ControlLost,      // Aravis's heartbeat lost the camera
    SilentTimeouts,   // no frame for lost_after_s while streaming
    TimeStepsBack,    // a stamp that would not have increased, emitted 1 ns after the last instead
    kCount
  };

  explicit AravisCamera(AravisParams p);
  ~AravisCamera() override;
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  const char* name() const noexcept override { return "aravis"; }
  // Connects once to learn the frame size when width/height are 0 (Unavailable if it cannot),
  // allocates the pool and the stream buffers' memory.
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  // The oldest unread frame; NoData when none.
  hal::Status read(hal::ImagePool::Lease& out) noexcept override;

  // One step of the state machine (blocks for at most pop_timeout_s, or a connection attempt).
  void poll() noexcept;
  State machine_state() const noexcept { return state_.load(std::memory_order_acquire); }
  std::uint64_t counter(Counter c) const noexcept { return counters_.get(c); }
  const hal::ImagePool& pool() const noexcept { return pool_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  // What the last failed connection attempt said (for logs; written by the polling thread).
  const std::string& last_error() const noexcept { return last_error_; }

 private:
  struct Arv;  // the GLib objects, kept out of this header
  void on_activate() noexcept override;
  void on_deactivate() noexcept override;
  bool connect() noexcept;
  void disconnect(bool camera_gone = false) noexcept;
  void handle_buffer(void* buffer) noexcept;
  void update_statistics() noexcept;
  std::int64_t stamp(std::uint64_t system_timestamp_ns) noexcept;

  AravisParams p_;
  SourceLayout layout_ = SourceLayout::Unknown;
  std::unique_ptr<Arv> arv_;
  hal::ImagePool pool_;
  std::unique_ptr<std::uint8_t[]> buffer_memory_;
  std::size_t buffer_capacity_ = 0;  // bytes per stream buffer
  int width_ = 0, height_ = 0;
  std::size_t payload_ = 0;
  double exposure_us_ = 0;
  std::atomic<State> state_{State::Disconnected};
  std::atomic<bool> control_lost_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::thread reaper_;  // releases a vanished camera's objects (slow) off the polling thread
  std::int64_t next_connect_ns_ = 0, last_frame_ns_ = 0, last_stamp_ns_ = 0;
  bool have_block_id_ = false;
  std::uint64_t last_block_id_ = 0;
  std::uint32_t sequence_ = 0;
  bool sequence_started_ = false;
  // Stream statistics already counted for the current stream (Aravis's counts start at 0 per stream).
  std::uint64_t seen_completed_ = 0, seen_failures_ = 0, seen_underruns_ = 0;
  std::string last_error_;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"frames", "failed", "missing_packets", "size_mismatch", "buffer_timeouts", "wrong_packet_id", "aborted",
       "format_errors", "pop_timeouts", "underruns", "stream_completed", "stream_failures", "frames_lost",
       "connects", "connect_failures", "disconnects", "control_lost", "silent_timeouts", "time_steps_back"}};
};

}  // namespace robot::drivers::aravis
