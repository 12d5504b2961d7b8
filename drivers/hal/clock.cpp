#include "drivers/hal/clock.hpp"

#include <ctime>

namespace robot::hal {

timestamp_ns MonotonicClock::now() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<timestamp_ns>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

bool SimClock::advance_to(timestamp_ns t) noexcept {
  timestamp_ns cur = now_.load(std::memory_order_relaxed);
  if (t < cur) return false;
  now_.store(t, std::memory_order_release);
  return true;
}

}  // namespace robot::hal
