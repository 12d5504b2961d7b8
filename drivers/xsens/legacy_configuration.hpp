#pragma once
// How robotd configures a 2008-generation MTi, and the check that it took: the set messages of
// that generation are acked without data, so the driver reads the Configuration (ReqConfiguration,
// 118 bytes) back and compares period, skip factor, output mode, output settings and MTData length.
//   Sampling period 225..1152 ticks of 1/115200 s (512..100 Hz) and, below 100 Hz, an output skip
//   factor (every (skip+1)-th sample is sent); output mode 0x0006 (calibrated data +
//   orientation); settings: sample counter, quaternion, magnetometer off (robotd does not use
//   it), the number format, NED (bit 31) or the device's default NWU.
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata_legacy.hpp"

namespace robot::drivers::xsens {

struct LegacyConfiguration {
  std::uint16_t period = 0;  // 0: the rate cannot be made
  std::uint16_t skip = 0;
  LegacyLayout layout;
};

// The configuration for an output rate; period 0 if the rate is outside 1..512 Hz or the number
// format is one the 2008 MTi does not have (float64) or the frame ENU (it knows NWU and NED).
LegacyConfiguration make_legacy_configuration(int rate_hz, NumberFormat f, CoordinateSystem c) noexcept;
// The output rate a configuration gives, in Hz.
double legacy_output_rate_hz(const LegacyConfiguration& c) noexcept;
// True if a Configuration payload (118 bytes) reports exactly this configuration.
bool legacy_configuration_matches(const LegacyConfiguration& c, const std::uint8_t* conf, std::size_t len) noexcept;

}  // namespace robot::drivers::xsens
