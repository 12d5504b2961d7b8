#pragma once
// The 2008-generation MTi's output: the sampling period (SetPeriod, ticks of 1/115200 s, 225..1152,
// i.e. 512..100 Hz), the output skip factor (every (skip+1)-th sample is sent; 0xFFFF: only on
// ReqData), the output mode (what: temperature 0x0001, calibrated data 0x0002, orientation
// 0x0004, auxiliary 0x0008, status 0x0800, raw 0x4000 alone) and the output settings (how:
// bits 0-1 sample counter, 2-3 quaternion/Euler/matrix, 4-6 leave out acc/gyr/mag, 8-9 float32 /
// fp12.20 / fp16.32, 10-11 leave out AIN1/AIN2, bit 31 NED instead of the default NWU). The
// MTData message carries, in this order and omitting what is off: raw, temperature, acc, gyr,
// mag, orientation, AIN1, AIN2, status, sample counter. Power-up default: orientation quaternion
// + sample counter, float, at 100 Hz (18 bytes).
#include <cstdint>
#include <vector>

#include "drivers/hal/imu_sample.hpp"

namespace robot::sim {

struct MtiLegacyOutput {
  std::uint16_t period = 1152;
  std::uint16_t skip = 0;
  std::uint16_t mode = 0x0004;
  std::uint32_t settings = 0x00000001;

  static constexpr int kTicksPerS = 115'200;
  // 0 when the value is one the device takes, else its Error code.
  static std::uint8_t check_period(std::uint16_t p);
  static std::uint8_t check_mode(std::uint16_t m);
  static std::uint8_t check_settings(std::uint32_t s);
  // Device ticks (1/115200 s) between two MTData messages; 0: none sent by themselves.
  std::uint64_t output_period_ticks() const { return skip == 0xFFFF ? 0 : static_cast<std::uint64_t>(period) * (skip + 1u); }
  std::vector<std::uint8_t> packet(std::uint16_t counter, const hal::ImuSample& truth) const;
  std::size_t data_length() const { return packet(0, hal::ImuSample{}).size(); }
};

}  // namespace robot::sim
