#pragma once
// Dc1394Bus on libdc1394 (libdc1394-2, the Linux juju backend): the real FireWire bus. Built only
// where the library is found (ROBOT_WITH_DC1394). Not exercised on a machine without a FireWire
// card and camera; the driver's state machine is tested against a fake of this seam instead.
#include "drivers/dc1394/dc1394_bus.hpp"

namespace robot::drivers::dc1394 {

class LibDc1394Bus final : public Dc1394Bus {
 public:
  LibDc1394Bus() = default;
  ~LibDc1394Bus() override;
  LibDc1394Bus(const LibDc1394Bus&) = delete;
  LibDc1394Bus& operator=(const LibDc1394Bus&) = delete;

  int enumerate(std::span<std::uint64_t> out) noexcept override;
  Camera open(std::uint64_t guid, int unit) noexcept override;
  void close(Camera cam) noexcept override;
  bool set_speed(Camera cam, int iso_speed_mbps, bool b_mode) noexcept override;
  bool set_video(Camera cam, const VideoSetup& v) noexcept override;
  bool capture_setup(Camera cam, int dma_buffers) noexcept override;
  void capture_stop(Camera cam) noexcept override;
  bool set_transmission(Camera cam, bool on) noexcept override;
  int wait_frame(Camera cam, int timeout_ms) noexcept override;
  bool dequeue(Camera cam, Dc1394Frame& out, bool& got) noexcept override;
  bool is_corrupt(Camera cam, const Dc1394Frame& f) noexcept override;
  bool enqueue(Camera cam, const Dc1394Frame& f) noexcept override;
  void iso_release_all(Camera cam) noexcept override;
  std::int64_t stamp_clock_ns() noexcept override;

 private:
  void* context_ = nullptr;  // dc1394_t, made at the first enumeration (it opens the bus)
};

}  // namespace robot::drivers::dc1394
