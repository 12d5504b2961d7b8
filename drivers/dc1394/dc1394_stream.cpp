#include "drivers/dc1394/dc1394_stream.hpp"

#include <time.h>

#include <algorithm>
#include <array>

namespace robot::drivers::dc1394 {

Dc1394Stream::Dc1394Stream(const Dc1394Params& p, Dc1394Bus& bus, const hal::Clock& clock, Sink sink, void* user)
    : p_(p), bus_(bus), clock_(clock), sink_(sink), user_(user) {}

Dc1394Stream::~Dc1394Stream() { stop(); }

void Dc1394Stream::start() noexcept {
  stop_.store(false);
  next_connect_ns_ = 0;
  if (!p_.own_thread) return;
  try {
    thread_ = std::thread([this] {
      while (!stop_.load(std::memory_order_acquire)) poll();
    });
  } catch (...) {
    // No thread: nothing streams, and the counters say the camera never connected.
  }
}

void Dc1394Stream::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  release(false);
}

bool Dc1394Stream::connect_failed(const char* what, bool release_iso) noexcept {
  last_error_ = what;
  if (cam_) {
    if (release_iso) {
      // capture_setup may have taken the channel and bandwidth before the step that failed.
      bus_.iso_release_all(cam_);
      counters_.increment(Counter::IsoReleases);
    }
    bus_.close(cam_);
    cam_ = nullptr;
  }
  counters_.increment(Counter::ConnectFailures);
  return false;
}

bool Dc1394Stream::connect() noexcept {
  std::array<std::uint64_t, 64> guids{};
  const int n = bus_.enumerate(guids);
  if (n < 0) {
    counters_.increment(Counter::BusUnreadable);
    return connect_failed("cannot enumerate the FireWire bus (no card, or no access to /dev/fw*)", false);
  }
  const int count = std::min<int>(n, static_cast<int>(guids.size()));
  guid_ = 0;
  for (int i = 0; i < count && guid_ == 0; ++i)
    if (p_.guid == 0 || guids[static_cast<std::size_t>(i)] == p_.guid) guid_ = guids[static_cast<std::size_t>(i)];
  if (guid_ == 0) {
    counters_.increment(Counter::NotFound);
    return connect_failed(p_.guid == 0 ? "no IIDC camera on the bus" : "the camera's GUID is not on the bus", false);
  }
  cam_ = bus_.open(guid_, p_.unit);
  if (!cam_) return connect_failed("the camera would not open", false);
  // A run that died streaming leaves the camera transmitting: stop it before changing its mode.
  bus_.set_transmission(cam_, false);
  if (!bus_.set_speed(cam_, p_.video.iso_speed_mbps, p_.video.b_mode))
    return connect_failed("1394B operation / ISO speed refused", false);
  if (!bus_.set_video(cam_, p_.video)) return connect_failed("video mode / Format7 ROI refused", false);
  if (!bus_.capture_setup(cam_, p_.dma_buffers)) return connect_failed("capture set-up (ISO channel, bandwidth, DMA ring) failed", true);
  if (!bus_.set_transmission(cam_, true)) {
    bus_.capture_stop(cam_);
    return connect_failed("transmission would not start", true);
  }
  last_frame_ns_ = clock_.now();
  state_.store(State::Streaming, std::memory_order_release);
  counters_.increment(Counter::Connects);
  last_error_.clear();
  return true;
}

void Dc1394Stream::release(bool after_error) noexcept {
  const bool streaming = state_.load(std::memory_order_relaxed) == State::Streaming;
  state_.store(State::Disconnected, std::memory_order_release);
  if (!cam_) return;
  // On a vanished camera these fail; the ring and the ISO resources must go all the same.
  if (streaming) {
    bus_.set_transmission(cam_, false);
    bus_.capture_stop(cam_);
  }
  if (after_error) {
    bus_.iso_release_all(cam_);
    counters_.increment(Counter::IsoReleases);
  }
  bus_.close(cam_);
  cam_ = nullptr;
}

void Dc1394Stream::fail(Counter why) noexcept {
  counters_.increment(why);
  counters_.increment(Counter::Disconnects);
  release(true);
  next_connect_ns_ = clock_.now() + static_cast<std::int64_t>(p_.reconnect_interval_s * 1e9);
}

void Dc1394Stream::poll() noexcept {
  const std::int64_t now = clock_.now();
  if (state_.load(std::memory_order_relaxed) == State::Disconnected) {
    if (now < next_connect_ns_) {
      if (p_.own_thread) {  // a caller that polls by hand (tests, simulated time) never sleeps here
        const std::int64_t wait = std::min<std::int64_t>(next_connect_ns_ - now, 50'000'000);
        timespec ts{0, static_cast<long>(wait)};
        nanosleep(&ts, nullptr);
      }
      return;
    }
    next_connect_ns_ = now + static_cast<std::int64_t>(p_.reconnect_interval_s * 1e9);
    connect();
    return;
  }
  const int ready = bus_.wait_frame(cam_, p_.poll_timeout_ms);
  if (ready < 0) return fail(Counter::WaitErrors);
  if (ready == 0) {
    counters_.increment(Counter::WaitTimeouts);
    if (clock_.now() - last_frame_ns_ > static_cast<std::int64_t>(p_.lost_after_s * 1e9)) fail(Counter::Stalls);
    return;
  }
  Dc1394Frame f;
  bool got = false;
  if (!bus_.dequeue(cam_, f, got)) return fail(Counter::DequeueErrors);
  if (!got) return;  // woken without a frame
  // Catch up: every frame the ring holds after this one is newer; keep only the newest.
  while (f.frames_behind > 0) {
    Dc1394Frame next;
    if (!bus_.dequeue(cam_, next, got)) {
      bus_.enqueue(cam_, f);
      return fail(Counter::DequeueErrors);
    }
    if (!got) break;
    if (!bus_.enqueue(cam_, f)) return fail(Counter::EnqueueErrors);
    counters_.increment(Counter::Drained);
    if (sequence_started_) ++sequence_;
    f = next;
  }
  handle(f);
  if (!bus_.enqueue(cam_, f)) return fail(Counter::EnqueueErrors);  // always back to the ring
}

void Dc1394Stream::handle(const Dc1394Frame& f) noexcept {
  if (sequence_started_)
    ++sequence_;
  else
    sequence_started_ = true;
  // The corrupt flag must be read before the frame goes back to the ring.
  if (bus_.is_corrupt(cam_, f)) {
    counters_.increment(Counter::Corrupt);
    return;
  }
  const std::size_t need = static_cast<std::size_t>(p_.video.width) * static_cast<std::size_t>(p_.video.height) *
                           bytes_per_pixel(p_.video.coding);
  if (!f.image || f.width != p_.video.width || f.height != p_.video.height || f.image_bytes < need) {
    counters_.increment(Counter::ShortFrames);
    return;
  }
  last_frame_ns_ = clock_.now();
  counters_.increment(Counter::Frames);
  sink_(user_, f, stamp(f.timestamp_us), sequence_);
}

std::int64_t Dc1394Stream::stamp(std::uint64_t timestamp_us) noexcept {
  // The offset is read per frame, so a wall-clock step (NTP) moves only later frames.
  const std::int64_t offset = clock_.now() - bus_.stamp_clock_ns();
  const auto period_ns = static_cast<std::int64_t>(1e9 / std::max(p_.video.frame_rate_hz, 0.1));
  std::int64_t t = static_cast<std::int64_t>(timestamp_us) * 1000 + offset - period_ns -
                   static_cast<std::int64_t>(p_.exposure_us * 500.0);
  if (timestamp_us == 0) t = clock_.now();  // a backend that does not stamp
  if (t <= last_stamp_ns_) {
    counters_.increment(Counter::TimeStepsBack);
    t = last_stamp_ns_ + 1;
  }
  last_stamp_ns_ = t;
  return t;
}

}  // namespace robot::drivers::dc1394
