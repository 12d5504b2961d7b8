#pragma once
// The one way robotd's real-time threads read the clock and sleep: CLOCK_MONOTONIC, absolute
// deadlines (a relative sleep would add each cycle's cost to the period and drift).
#include <cerrno>
#include <ctime>

#include "drivers/hal/time.hpp"

namespace robot::runtime {

inline hal::timestamp_ns monotonic_now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<hal::timestamp_ns>(ts.tv_sec) * hal::kNsPerS + ts.tv_nsec;
}

inline void sleep_until(hal::timestamp_ns t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / hal::kNsPerS);
  ts.tv_nsec = static_cast<long>(t % hal::kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace robot::runtime
