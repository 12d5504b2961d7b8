#pragma once
// Legacy MTData (0x32) of the 2008-generation MTi, configured with SetOutputMode (0xD0),
// SetOutputSettings (0xD2) and SetPeriod (0x04). robotd uses output mode 0x0006 (calibrated data
// + orientation) and settings 0x00000001 (sample counter, quaternion, float32), giving
//   acc xyz, gyr xyz, mag xyz (9 x float32), quaternion q0 q1 q2 q3 (4 x float32), counter (uint16)
// all big-endian: 54 bytes.
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata2.hpp"

namespace robot::drivers::xsens {

constexpr std::uint16_t kLegacyOutputMode = 0x0006;
constexpr std::uint32_t kLegacyOutputSettings = 0x00000001;
constexpr std::size_t kLegacyPayloadBytes = 54;
// SetPeriod takes the sample period as 16 bits in units of 1/115200 s. Returns the period nearest
// to 1/rate, or 0 when it does not fit: below kLegacyMinRateHz it overflows 16 bits (1 Hz would be
// 115200, which truncated to 16 bits is 49664, i.e. 2.32 Hz). Devices of that generation document
// 225..1152 (512..100 Hz) for the sampling period itself and reach lower output rates with an output
// skip factor, which robotd does not send.
constexpr int kLegacyPeriodTicksPerS = 115200;
constexpr std::uint16_t legacy_period_for_rate(int rate_hz) {
  if (rate_hz <= 0) return 0;
  const long period = (kLegacyPeriodTicksPerS + rate_hz / 2) / rate_hz;
  return period >= 1 && period <= 0xFFFF ? static_cast<std::uint16_t>(period) : 0;
}
constexpr int kLegacyMinRateHz = 2;  // 57600 x 1/115200 s
static_assert(legacy_period_for_rate(kLegacyMinRateHz) != 0 && legacy_period_for_rate(kLegacyMinRateHz - 1) == 0);

// Decodes into the same record as MTData2 (counter, rates, acceleration, quaternion; ENU sensor frame).
bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept;

}  // namespace robot::drivers::xsens
