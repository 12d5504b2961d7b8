#pragma once
// Writes robotd's status lines to stdout (the journal, under systemd) from a thread of its own, so
// that a slow or blocked journal never delays the housekeeping loop, which feeds the watchdog.
// Lines go through a bounded lock-free queue; when it is full a line is dropped and counted.
#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "drivers/hal/spsc_queue.hpp"

namespace robot::app {

class StatusWriter {
 public:
  explicit StatusWriter(int fd);
  ~StatusWriter();
  StatusWriter(const StatusWriter&) = delete;
  StatusWriter& operator=(const StatusWriter&) = delete;

  // From one thread (housekeeping): never blocks, never allocates.
  void post(const char* text, std::size_t n) noexcept;
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  struct Line {
    std::array<char, 256> text{};
    std::uint16_t n = 0;
  };
  void run() noexcept;
  int fd_;
  hal::SpscQueue<Line, 16> queue_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> dropped_{0}, written_{0};
  std::thread thread_;
};

}  // namespace robot::app
