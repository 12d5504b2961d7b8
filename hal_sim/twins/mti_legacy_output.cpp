#include "hal_sim/twins/mti_legacy_output.hpp"

#include "hal_sim/twins/mti_device_frames.hpp"
#include "hal_sim/twins/mti_generation.hpp"
#include "hal_sim/twins/mti_wire_numbers.hpp"

namespace robot::sim {

namespace w = mti_wire;

std::uint8_t MtiLegacyOutput::check_period(std::uint16_t p) { return p >= 225 && p <= 1152 ? 0 : kMtiErrInvalidPeriod; }

std::uint8_t MtiLegacyOutput::check_mode(std::uint16_t m) {
  // Position, velocity and raw GPS (0x0010, 0x0020, 0x1000) belong to the MTi-G, not the MTi.
  constexpr std::uint16_t kKnown = 0x0001 | 0x0002 | 0x0004 | 0x0008 | 0x0800 | 0x4000;
  if (m & ~kKnown) return kMtiErrInvalidParameter;
  if ((m & 0x4000) && (m & ~0x4000)) return kMtiErrInvalidParameter;  // raw data goes alone
  return 0;
}

std::uint8_t MtiLegacyOutput::check_settings(std::uint32_t s) {
  if ((s & 0x3) > 1) return kMtiErrInvalidParameter;          // no timestamp or the sample counter
  if (((s >> 2) & 0x3) == 3) return kMtiErrInvalidParameter;  // quaternion, Euler or matrix
  if (((s >> 8) & 0x3) == 3) return kMtiErrInvalidParameter;  // float, fp12.20, fp16.32
  if (s & 0x7FFFF080u) return kMtiErrInvalidParameter;        // reserved bits
  return 0;
}

std::vector<std::uint8_t> MtiLegacyOutput::packet(std::uint16_t counter, const hal::ImuSample& truth) const {
  const auto fmt = static_cast<w::Format>((settings >> 8) & 0x3);
  const MtiDeviceMotion m = to_device_frame(truth, (settings & 0x80000000u) ? MtiFrame::Ned : MtiFrame::Nwu);
  std::vector<std::uint8_t> v;
  if (mode & 0x4000) {  // raw 16-bit ADC words: acc, gyr, mag xyz and temperature, around mid-scale
    const double* groups[3] = {m.acceleration, m.rate_of_turn, m.magnetic};
    const double scale[3] = {1000.0, 3000.0, 10000.0};
    for (int g = 0; g < 3; ++g)
      for (int i = 0; i < 3; ++i) w::be16(v, static_cast<std::uint16_t>(32768 + static_cast<int>(groups[g][i] * scale[g])));
    w::be16(v, 2000);
  }
  if (mode & 0x0001) w::number(v, 36.5, fmt);
  if (mode & 0x0002) {
    if (!(settings & 0x10)) for (double a : m.acceleration) w::number(v, a, fmt);
    if (!(settings & 0x20)) for (double g : m.rate_of_turn) w::number(v, g, fmt);
    if (!(settings & 0x40)) for (double b : m.magnetic) w::number(v, b, fmt);
  }
  if (mode & 0x0004) {
    switch ((settings >> 2) & 0x3) {
      case 0: for (double q : m.quaternion_wxyz) w::number(v, q, fmt); break;
      case 1: for (double e : m.euler_deg) w::number(v, e, fmt); break;
      default:  // matrix a..i, column by column
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 3; ++r) w::number(v, m.rotation[r][c], fmt);
        break;
    }
  }
  if (mode & 0x0008) {
    if (!(settings & 0x400)) w::be16(v, 0);
    if (!(settings & 0x800)) w::be16(v, 0);
  }
  if (mode & 0x0800) v.push_back(0x01);  // self test passed
  if (settings & 0x1) w::be16(v, counter);
  return v;
}

}  // namespace robot::sim
