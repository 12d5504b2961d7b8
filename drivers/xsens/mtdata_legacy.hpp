#pragma once
// Legacy MTData (0x32) of the 2008-generation MTi. Its layout is not self-describing: it follows
// the output mode (SetOutputMode, 0xD0) and settings (SetOutputSettings, 0xD2) the device was
// given. In order, omitting what is off: raw words (mode 0x4000, alone), temperature (0x0001),
// calibrated acc / gyr / mag xyz (0x0002; settings bits 4-6 leave each out), orientation
// (0x0004; settings bits 2-3: quaternion q0..q3, Euler roll/pitch/yaw, or a 3x3 matrix), AIN1 and
// AIN2 (0x0008; bits 10-11 leave each out), status byte (0x0800), sample counter (settings bit 0).
// Numbers are float32, fp12.20 or fp16.32 (settings bits 8-9), big-endian; the earth frame is
// north-west-up unless bit 31 asks for north-east-down (then the body is x forward, y right,
// z down).
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata2.hpp"

namespace robot::drivers::xsens {

constexpr std::uint16_t kLegacyModeTemperature = 0x0001, kLegacyModeCalibrated = 0x0002, kLegacyModeOrientation = 0x0004,
                        kLegacyModeAuxiliary = 0x0008, kLegacyModeStatus = 0x0800, kLegacyModeRaw = 0x4000;
constexpr std::uint32_t kLegacySettingSampleCounter = 0x00000001, kLegacySettingNoAcc = 0x00000010,
                        kLegacySettingNoGyr = 0x00000020, kLegacySettingNoMagnetometer = 0x00000040,
                        kLegacySettingNoAin1 = 0x00000400, kLegacySettingNoAin2 = 0x00000800, kLegacySettingNed = 0x80000000;

struct LegacyLayout {
  std::uint16_t mode = kLegacyModeCalibrated | kLegacyModeOrientation;
  std::uint32_t settings = kLegacySettingSampleCounter;
};

// The MTData length a layout gives (0 if the settings name a format or orientation mode that
// does not exist).
std::size_t legacy_payload_bytes(const LegacyLayout& l) noexcept;

// Decodes into the same record as MTData2 (counter, rates, acceleration, quaternion, the frame);
// false if the length is not the layout's.
bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, const LegacyLayout& layout, MtData2& out) noexcept;
// The layout robotd used before it configured the magnetometer off: mode 0x0006, settings 1 (54 bytes).
inline bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept {
  return decode_mtdata_legacy(data, length, LegacyLayout{}, out);
}

}  // namespace robot::drivers::xsens
