#include "drivers/xsens/sample_time.hpp"

namespace robot::drivers::xsens {

namespace {
constexpr hal::duration_ns kNsPerTick = 100'000;  // 10 kHz
}

hal::timestamp_ns SampleTimeConverter::convert(std::uint32_t stf, hal::timestamp_ns received, bool& relocked) noexcept {
  relocked = false;
  if (have_) {
    // Advance modulo 2^32, so a wrap (every 4.97 days) is an ordinary step forward. A step back
    // (the upper half) is a device clock that restarted: a power cycle seen without a silence
    // long enough to time out. A step forward by more than the arrivals allow is one too (after
    // more than 2^31 ticks, 2.5 days, of uptime a restart looks like a step forward): successive
    // arrivals differ from successive sample times by at most the change in transport delay,
    // which the age bound below keeps under max_age.
    const std::uint32_t advance = stf - last_stf_;
    const auto advance_ns = static_cast<hal::duration_ns>(advance) * kNsPerTick;
    if (advance >= 0x80000000u || advance_ns > received - last_rx_ + max_age_) {
      have_ = false;
      relocked = true;
    } else if (stf < last_stf_) {
      ++wraps_;
    }
  }
  // wraps_ is not cleared by a restart: the new offset absorbs it.
  const std::uint64_t ticks = (wraps_ << 32) | stf;
  const auto device_ns = static_cast<hal::timestamp_ns>(ticks * static_cast<std::uint64_t>(kNsPerTick));
  const hal::duration_ns candidate = received - device_ns;
  if (!have_) {
    offset_ = candidate;
    have_ = true;
  } else {
    // Let the offset creep up by at most the drift allowance since the last sample, then take the
    // minimum: a late (queued) sample never drags the estimate, an early one pulls it down at once.
    // Taking the minimum also means no stamp is ever after its arrival: a sample cannot have been
    // taken after it was received, and a stamp in the future would make a fusion that orders its
    // inputs by time process it early and then see the next one go back.
    const auto creep = static_cast<hal::duration_ns>(creep_per_ns_ * static_cast<double>(received - last_rx_));
    const hal::duration_ns allowed = offset_ + (creep > 0 ? creep : 0);
    offset_ = candidate < allowed ? candidate : allowed;
    // The stamp is candidate - offset_ before its arrival. More than max_age (the driver's data
    // timeout) is not a sample that was queued: the driver would have declared the device lost
    // after that long a silence. It is a lock that no longer describes this device's clock (a
    // restart the checks above missed, or a crystal slower than the drift allowance), so the
    // conversion starts over here, accepting this sample's transport delay as the new offset's
    // error, rather than hand the fusion stamps that fall further and further behind.
    if (candidate - offset_ > max_age_) {
      offset_ = candidate;
      relocked = true;
    }
  }
  last_stf_ = stf;
  last_rx_ = received;
  return device_ns + offset_;
}

}  // namespace robot::drivers::xsens
