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
// SetPeriod counts in units of 1/115200 s.
constexpr std::uint16_t legacy_period_for_rate(int rate_hz) { return static_cast<std::uint16_t>(115200 / rate_hz); }

// Decodes into the same record as MTData2 (counter, rates, acceleration, quaternion; ENU sensor frame).
bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept;

}  // namespace robot::drivers::xsens
