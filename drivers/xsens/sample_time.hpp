#pragma once
// Converts the MTi's SampleTimeFine (10 kHz ticks since power-up, wrapping at 2^32) to the robot's
// monotonic clock. The offset between the two clocks is the smallest (receive time - sample time)
// seen, because transport delay only ever adds; it is allowed to creep upwards slowly so that the
// drift between the crystal and the PC clock is followed instead of accumulating.
//
// The offset belongs to one power-up of the device. The driver restarts the conversion whenever it
// (re)configures the device, and the converter restarts it by itself when a sample contradicts the
// lock (see convert()): a device that rebooted without the driver noticing a silence would
// otherwise have every later sample stamped at (old power-up time + new uptime), hours in the past,
// and a fusion that waits for every input to reach a time would wait forever.
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::drivers::xsens {

class SampleTimeConverter {
 public:
  // drift_ppm_allowance: how fast the offset may creep up (the clocks' worst relative drift).
  // max_age: the oldest a sample may be when it arrives (the driver passes its data timeout).
  explicit SampleTimeConverter(double drift_ppm_allowance = 200.0, hal::duration_ns max_age = 200 * hal::kNsPerMs)
      : creep_per_ns_(drift_ppm_allowance * 1e-6), max_age_(max_age) {}
  // Forgets the lock; returns whether there was one (so the caller can count lost locks).
  bool reset() noexcept {
    const bool had = have_;
    have_ = false;
    return had;
  }
  // Returns the sample's time on the monotonic clock, never after `received` and never more than
  // max_age before it. Sets `relocked` when the sample contradicted the lock held so far (the
  // device clock went back, ran ahead of the arrivals by more than max_age, or the stamp would be
  // older than max_age) and the conversion started over from this sample.
  hal::timestamp_ns convert(std::uint32_t sample_time_fine, hal::timestamp_ns received, bool& relocked) noexcept;
  hal::timestamp_ns convert(std::uint32_t sample_time_fine, hal::timestamp_ns received) noexcept {
    bool ignored = false;
    return convert(sample_time_fine, received, ignored);
  }
  bool locked() const { return have_; }
  std::uint64_t wraps() const { return wraps_; }
  // Current estimate of (monotonic - device) in ns.
  hal::duration_ns offset_ns() const { return offset_; }

 private:
  double creep_per_ns_;
  hal::duration_ns max_age_;
  bool have_ = false;
  std::uint32_t last_stf_ = 0;
  std::uint64_t wraps_ = 0;
  hal::duration_ns offset_ = 0;
  hal::timestamp_ns last_rx_ = 0;
};

}  // namespace robot::drivers::xsens
