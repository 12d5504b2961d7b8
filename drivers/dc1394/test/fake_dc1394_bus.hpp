#pragma once
// A fake FireWire bus behind the driver's Dc1394Bus seam: cameras by GUID, a DMA ring of the size
// asked for, frames the test produces (with a corrupt flag), POLL-policy dequeue with
// frames_behind, and the bus's ISO resource bookkeeping: capture_setup takes an ISO channel, a
// normal capture_stop gives it back, but a camera that vanished cannot be stopped cleanly, and
// only iso_release_all then frees the channel; while it stays allocated every capture_setup fails,
// as on a real bus whose isochronous resource manager still holds it. Records what the driver
// asked for. Single-threaded: the tests run poll() themselves.
#include <cstdint>
#include <cstring>
#include <vector>

#include "drivers/dc1394/dc1394_bus.hpp"
#include "drivers/hal/clock.hpp"

namespace robot::test {

class FakeDc1394Bus final : public drivers::dc1394::Dc1394Bus {
 public:
  enum class Fail : std::uint8_t { None, Speed, Video, CaptureSetup, TransmissionOn, Dequeue };
  static constexpr std::int64_t kWallOffsetNs = 1'700'000'000'000'000'000;  // wall clock = monotonic + this

  explicit FakeDc1394Bus(const hal::Clock& clock, std::vector<std::uint64_t> guids = {0x00b09d0100a1b2c3ULL})
      : clock_(clock), guids_(std::move(guids)) {}

  // --- the test's side ---
  // The camera captures a frame into the next free ring buffer (dropped on the bus when the ring is
  // full); fill(x, y) gives each byte of the frame.
  template <typename Fill>
  bool produce(std::int64_t capture_mono_ns, Fill fill, bool corrupt = false) {
    if (!streaming_ || free_.empty()) {
      ++bus_drops;
      return false;
    }
    const int i = free_.front();
    free_.pop_front();
    Buffer& b = ring_[static_cast<std::size_t>(i)];
    const int row_bytes = setup.width * static_cast<int>(drivers::dc1394::bytes_per_pixel(setup.coding));
    for (int y = 0; y < setup.height; ++y)
      for (int x = 0; x < row_bytes; ++x) b.bytes[static_cast<std::size_t>(y * row_bytes + x)] = fill(x, y);
    b.corrupt = corrupt;
    b.timestamp_us = static_cast<std::uint64_t>((capture_mono_ns + kWallOffsetNs) / 1000);
    ready_.push_back(i);
    return true;
  }
  void unplug() { present_ = false; }
  void plug() { present_ = true; }
  void fail_next(Fail f) { fail_ = f; }
  int queued_buffers() const { return static_cast<int>(free_.size()); }
  int ready_buffers() const { return static_cast<int>(ready_.size()); }

  drivers::dc1394::VideoSetup setup;  // the last set_video
  int speed_mbps = 0;
  bool b_mode = false;
  int dma_buffers = 0;
  bool transmitting = false;
  bool iso_allocated = false;  // the bus's view: a channel is held
  int opens = 0, closes = 0, iso_release_calls = 0, bus_drops = 0, setup_refusals = 0;

  // --- the driver's side ---
  int enumerate(std::span<std::uint64_t> out) noexcept override {
    if (!present_) return 0;
    std::size_t n = 0;
    for (std::uint64_t g : guids_)
      if (n < out.size()) out[n++] = g;
    return static_cast<int>(n);
  }
  Camera open(std::uint64_t guid, int) noexcept override {
    if (!present_ || open_) return nullptr;
    for (std::uint64_t g : guids_)
      if (g == guid) {
        open_ = true;
        ++opens;
        return this;
      }
    return nullptr;
  }
  void close(Camera) noexcept override {
    open_ = false;
    streaming_ = false;
    ++closes;
  }
  bool set_speed(Camera, int mbps, bool b) noexcept override {
    if (take(Fail::Speed) || !present_) return false;
    speed_mbps = mbps;
    b_mode = b;
    return true;
  }
  bool set_video(Camera, const drivers::dc1394::VideoSetup& v) noexcept override {
    if (take(Fail::Video) || !present_) return false;
    setup = v;
    return true;
  }
  bool capture_setup(Camera, int n) noexcept override {
    if (!present_ || iso_allocated) {  // a leaked channel: the bus has no resources to give
      ++setup_refusals;
      return false;
    }
    iso_allocated = true;  // taken before the ring, as libdc1394 does
    if (take(Fail::CaptureSetup)) return false;
    dma_buffers = n;
    const std::size_t bytes = static_cast<std::size_t>(setup.width) * static_cast<std::size_t>(setup.height) *
                              drivers::dc1394::bytes_per_pixel(setup.coding);
    ring_.assign(static_cast<std::size_t>(n), Buffer{});
    free_.clear();
    ready_.clear();
    for (int i = 0; i < n; ++i) {
      ring_[static_cast<std::size_t>(i)].bytes.assign(bytes, 0);
      free_.push_back(i);
    }
    streaming_ = true;
    return true;
  }
  void capture_stop(Camera) noexcept override {
    streaming_ = false;
    if (present_) iso_allocated = false;  // a vanished camera's channel stays held on the bus
  }
  bool set_transmission(Camera, bool on) noexcept override {
    if (on && take(Fail::TransmissionOn)) return false;
    if (!present_) return false;
    transmitting = on;
    return true;
  }
  int wait_frame(Camera, int) noexcept override {
    if (!present_) return -1;  // the descriptor reports an error once the camera is gone
    return ready_.empty() ? 0 : 1;
  }
  bool dequeue(Camera, drivers::dc1394::Dc1394Frame& out, bool& got) noexcept override {
    got = false;
    if (take(Fail::Dequeue) || !present_) return false;
    if (ready_.empty()) return true;
    const int i = ready_.front();
    ready_.pop_front();
    Buffer& b = ring_[static_cast<std::size_t>(i)];
    out.image = b.bytes.data();
    out.width = setup.width;
    out.height = setup.height;
    out.image_bytes = b.bytes.size();
    out.frames_behind = static_cast<std::uint32_t>(ready_.size());
    out.timestamp_us = b.timestamp_us;
    out.native = &b;
    got = true;
    return true;
  }
  bool is_corrupt(Camera, const drivers::dc1394::Dc1394Frame& f) noexcept override {
    return static_cast<const Buffer*>(f.native)->corrupt;
  }
  bool enqueue(Camera, const drivers::dc1394::Dc1394Frame& f) noexcept override {
    for (std::size_t i = 0; i < ring_.size(); ++i)
      if (&ring_[i] == f.native) {
        free_.push_back(static_cast<int>(i));
        return true;
      }
    return false;
  }
  void iso_release_all(Camera) noexcept override {
    ++iso_release_calls;
    iso_allocated = false;
  }
  std::int64_t stamp_clock_ns() noexcept override { return clock_.now() + kWallOffsetNs; }

 private:
  struct Buffer {
    std::vector<std::uint8_t> bytes;
    bool corrupt = false;
    std::uint64_t timestamp_us = 0;
  };
  bool take(Fail f) {
    if (fail_ != f) return false;
    fail_ = Fail::None;
    return true;
  }
  // A fixed circular queue of ring indices: the fake allocates nothing while the driver streams,
  // so the driver's allocation test counts only the driver.
  struct IndexQueue {
    int items[64] = {};
    std::size_t head = 0, count = 0;
    bool empty() const { return count == 0; }
    std::size_t size() const { return count; }
    int front() const { return items[head]; }
    void pop_front() { head = (head + 1) % 64; --count; }
    void push_back(int i) { items[(head + count++) % 64] = i; }
    void clear() { head = count = 0; }
  };
  const hal::Clock& clock_;
  std::vector<std::uint64_t> guids_;
  bool present_ = true, open_ = false, streaming_ = false;
  Fail fail_ = Fail::None;
  std::vector<Buffer> ring_;
  IndexQueue free_, ready_;
};

}  // namespace robot::test
