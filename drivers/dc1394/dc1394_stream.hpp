#pragma once
// One IIDC camera's stream through libdc1394 (behind Dc1394Bus), as a non-blocking state machine
// run by poll(), shared by the mono camera and the Bumblebee2 stereo head:
//   disconnected -> connect (enumerate, find the GUID, open, 1394B / ISO speed, video mode or
//   Format7 ROI, DMA ring, transmission on) -> streaming -> (error, silence) -> disconnected
// Streaming, each poll() waits at most poll_timeout_ms on the ring's descriptor, dequeues with the
// POLL policy and, when the library says frames_behind > 0 (the consumer fell behind the camera),
// drains the ring to the newest frame, giving the older ones back (counted): a late frame is worth
// less than the current one, and a full ring makes the camera drop frames on the bus. A frame the
// library marks corrupt, or shorter than the mode, is counted and given back undelivered. Any
// failing call tears the camera down and gives its ISO channel and bandwidth back (they would stay
// allocated on the bus and make the next set-up fail); it is looked for again every
// reconnect_interval_s, by GUID, so a camera that was unplugged and plugged back is found again.
// Frames are stamped on the robot's monotonic clock: the library's wall-clock stamp (taken when the
// frame was complete in the ring) moved by the current monotonic-minus-wall offset, less one frame
// period (an isochronous frame is spread over its period) and half the exposure, strictly increasing.
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <thread>

#include "drivers/dc1394/dc1394_bus.hpp"
#include "drivers/dc1394/dc1394_params.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"

namespace robot::drivers::dc1394 {

class Dc1394Stream {
 public:
  enum class State : std::uint8_t { Disconnected, Streaming };
  enum class Counter : std::uint8_t {
    Frames,          // handed to the sink
    Corrupt,         // dc1394_capture_is_frame_corrupt said so
    Drained,         // given back unread to catch up with frames_behind
    ShortFrames,     // smaller than the configured mode
    WaitTimeouts,    // no frame within poll_timeout_ms (not an error by itself)
    WaitErrors, DequeueErrors, EnqueueErrors,
    BusUnreadable,   // the bus could not be enumerated (no card, no permission)
    NotFound,        // the GUID is not on the bus
    Connects, ConnectFailures,
    IsoReleases,     // ISO resources given back after a failure
    Disconnects,
    Stalls,          // no frame for lost_after_s
    TimeStepsBack,   // a stamp that would not have increased, emitted 1 ns after the last instead
    kCount
  };
  // Called on the polling thread with each good frame, its monotonic stamp and its sequence number
  // (which counts drained and corrupt frames too, so they leave a gap).
  using Sink = void (*)(void* user, const Dc1394Frame& frame, std::int64_t stamp_ns, std::uint32_t sequence);

  Dc1394Stream(const Dc1394Params& p, Dc1394Bus& bus, const hal::Clock& clock, Sink sink, void* user);
  ~Dc1394Stream();
  Dc1394Stream(const Dc1394Stream&) = delete;
  Dc1394Stream& operator=(const Dc1394Stream&) = delete;

  // Starts polling (on a thread of its own when own_thread); stop() joins it and releases the camera.
  void start() noexcept;
  void stop() noexcept;
  void poll() noexcept;

  State state() const noexcept { return state_.load(std::memory_order_acquire); }
  std::uint64_t counter(Counter c) const noexcept { return counters_.get(c); }
  std::span<const hal::NamedCounter> counters() const noexcept { return counters_.all(); }
  std::uint64_t guid() const noexcept { return guid_; }
  // What the last failed connection said (written by the polling thread; for logs and tests).
  const std::string& last_error() const noexcept { return last_error_; }

 private:
  bool connect() noexcept;
  bool connect_failed(const char* what, bool release_iso) noexcept;
  void release(bool after_error) noexcept;
  void fail(Counter why) noexcept;
  void handle(const Dc1394Frame& f) noexcept;
  std::int64_t stamp(std::uint64_t timestamp_us) noexcept;

  Dc1394Params p_;
  Dc1394Bus& bus_;
  const hal::Clock& clock_;
  Sink sink_;
  void* user_;
  Dc1394Bus::Camera cam_ = nullptr;
  std::uint64_t guid_ = 0;
  std::atomic<State> state_{State::Disconnected};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::int64_t next_connect_ns_ = 0, last_frame_ns_ = 0, last_stamp_ns_ = 0;
  std::uint32_t sequence_ = 0;
  bool sequence_started_ = false;
  std::string last_error_;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"frames", "corrupt_frames", "drained_frames", "short_frames", "wait_timeouts", "wait_errors", "dequeue_errors",
       "enqueue_errors", "bus_unreadable", "not_found", "connects", "connect_failures", "iso_releases", "disconnects",
       "stalls", "time_steps_back"}};
};

}  // namespace robot::drivers::dc1394
