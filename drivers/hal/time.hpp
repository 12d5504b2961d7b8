#pragma once
// Time on the robot: int64 nanoseconds on the robot PC's monotonic clock.
#include <cstdint>

namespace robot::hal {

using timestamp_ns = std::int64_t;
using duration_ns = std::int64_t;

constexpr duration_ns kNsPerUs = 1'000;
constexpr duration_ns kNsPerMs = 1'000'000;
constexpr duration_ns kNsPerS = 1'000'000'000;

constexpr double to_seconds(duration_ns d) { return static_cast<double>(d) * 1e-9; }
constexpr duration_ns from_seconds(double s) { return static_cast<duration_ns>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
constexpr duration_ns period_from_rate_hz(double rate_hz) { return from_seconds(1.0 / rate_hz); }

}  // namespace robot::hal
