#include "drivers/xsens/sample_time.hpp"

namespace robot::drivers::xsens {

hal::timestamp_ns SampleTimeConverter::convert(std::uint32_t stf, hal::timestamp_ns received) noexcept {
  if (have_ && stf < last_stf_ && last_stf_ - stf > 0x80000000u) ++wraps_;  // 2^32 ticks: about 4.97 days
  const std::uint64_t ticks = (wraps_ << 32) | stf;
  const auto device_ns = static_cast<hal::timestamp_ns>(ticks * 100'000ULL);  // 10 kHz ticks
  const hal::duration_ns candidate = received - device_ns;
  if (!have_) {
    offset_ = candidate;
    have_ = true;
  } else {
    // Let the offset creep up by at most the drift allowance since the last sample, then take the
    // minimum: a late (queued) sample never drags the estimate, an early one pulls it down at once.
    const auto creep = static_cast<hal::duration_ns>(creep_per_ns_ * static_cast<double>(received - last_rx_));
    const hal::duration_ns allowed = offset_ + (creep > 0 ? creep : 0);
    offset_ = candidate < allowed ? candidate : allowed;
  }
  last_stf_ = stf;
  last_rx_ = received;
  return device_ns + offset_;
}

}  // namespace robot::drivers::xsens
