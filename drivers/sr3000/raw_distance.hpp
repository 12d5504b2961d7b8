#pragma once
// The SR3000's raw distance word and what it means. The camera measures phase, so its 16-bit
// distance spans one unambiguous range c / (2 f_mod) (7.49 m at 20 MHz; 0xFFFF is full scale) and
// wraps beyond it. Only the upper 14 bits carry range: the two low bits change from frame to frame
// without meaning, so they are masked and the value taken at the middle of its 14-bit step.
#include <cstdint>
#include <optional>

#include "drivers/sr3000/mesa_api.hpp"

namespace robot::drivers::sr3000 {

inline constexpr double kSpeedOfLight_mps = 299'792'458.0;
inline constexpr std::uint16_t kNoRangeBits = 0x0003;  // the two least significant bits
inline constexpr double kRawFullScale = 65536.0;       // one wrap in raw units

// Unambiguous range for a modulation frequency.
constexpr double wrap_distance_m(double modulation_hz) { return kSpeedOfLight_mps / (2.0 * modulation_hz); }

// The ModulationFrq code the SR3000 takes for a frequency; none for one it cannot run at.
constexpr std::optional<mesa::ModulationFrq> modulation_code(double modulation_hz) {
  struct Entry {
    double hz;
    mesa::ModulationFrq code;
  };
  constexpr Entry kSr3000[] = {{40e6, mesa::MF_40MHz}, {30e6, mesa::MF_30MHz}, {21e6, mesa::MF_21MHz},
                               {20e6, mesa::MF_20MHz}, {19e6, mesa::MF_19MHz}};
  for (const Entry& e : kSr3000)
    if (modulation_hz > e.hz - 1e3 && modulation_hz < e.hz + 1e3) return e.code;
  return std::nullopt;
}

// Metres per raw unit for a modulation frequency (multiply a decoded word by it).
constexpr double metres_per_raw_unit(double modulation_hz) { return wrap_distance_m(modulation_hz) / kRawFullScale; }

// A raw word as raw units: the meaningless low bits dropped, the centre of the 14-bit step kept.
// Zero means "no measurement" (the library zeroes pixels under its amplitude threshold).
constexpr double decode_raw_units(std::uint16_t raw) {
  return static_cast<double>(raw & static_cast<std::uint16_t>(~kNoRangeBits)) + 0.5 * (kNoRangeBits + 1);
}

// Radial range along the pixel's ray, in metres, within [0, wrap).
constexpr double raw_to_range_m(std::uint16_t raw, double modulation_hz) {
  return decode_raw_units(raw) * metres_per_raw_unit(modulation_hz);
}

// SR3000 integration time: code 0..255 stands for (code + 1) * 0.2 ms.
constexpr unsigned char integration_code(double ms) {
  const double c = ms / 0.2 - 1.0;
  return static_cast<unsigned char>(c <= 0 ? 0 : (c >= 255 ? 255 : static_cast<int>(c + 0.5)));
}
constexpr double integration_ms(unsigned char code) { return (code + 1) * 0.2; }

}  // namespace robot::drivers::sr3000
