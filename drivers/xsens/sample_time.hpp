#pragma once
// Converts the MTi's SampleTimeFine (10 kHz ticks since power-up, wrapping at 2^32) to the robot's
// monotonic clock. The offset between the two clocks is the smallest (receive time - sample time)
// seen, because transport delay only ever adds; it is allowed to creep upwards slowly so that the
// drift between the crystal and the PC clock is followed instead of accumulating.
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::drivers::xsens {

class SampleTimeConverter {
 public:
  // drift_ppm_allowance: how fast the offset may creep up (the clocks' worst relative drift).
  explicit SampleTimeConverter(double drift_ppm_allowance = 200.0) : creep_per_ns_(drift_ppm_allowance * 1e-6) {}
  void reset() { have_ = false; }
  // Returns the sample's time on the monotonic clock.
  hal::timestamp_ns convert(std::uint32_t sample_time_fine, hal::timestamp_ns received) noexcept;
  std::uint64_t wraps() const { return wraps_; }
  // Current estimate of (monotonic - device) in ns.
  hal::duration_ns offset_ns() const { return offset_; }

 private:
  double creep_per_ns_;
  bool have_ = false;
  std::uint32_t last_stf_ = 0;
  std::uint64_t wraps_ = 0;
  hal::duration_ns offset_ = 0;
  hal::timestamp_ns last_rx_ = 0;
};

}  // namespace robot::drivers::xsens
