#pragma once
// Time is a HAL service: everything above the HAL reads time through a Clock.
#include <atomic>

#include "drivers/hal/time.hpp"

namespace robot::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual timestamp_ns now() const noexcept = 0;
};

// The robot PC's CLOCK_MONOTONIC.
class MonotonicClock final : public Clock {
 public:
  timestamp_ns now() const noexcept override;
};

// The monotonic clock seen from an origin (monotonic minus origin): a recording's time base
// replayed at recorded speed. The origin is set once, before the loops start.
class OffsetMonotonicClock final : public Clock {
 public:
  void set_origin(timestamp_ns origin) noexcept { origin_.store(origin, std::memory_order_release); }
  timestamp_ns now() const noexcept override { return mono_.now() - origin_.load(std::memory_order_acquire); }

 private:
  MonotonicClock mono_;
  std::atomic<timestamp_ns> origin_{0};
};

// Simulated time, moved only by the lockstep executor; never moves backwards.
class SimClock final : public Clock {
 public:
  explicit SimClock(timestamp_ns start = 0) : now_(start) {}
  timestamp_ns now() const noexcept override { return now_.load(std::memory_order_acquire); }
  // Returns false (and leaves the clock unchanged) if t is earlier than now().
  bool advance_to(timestamp_ns t) noexcept;

 private:
  std::atomic<timestamp_ns> now_;
};

}  // namespace robot::hal
