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
