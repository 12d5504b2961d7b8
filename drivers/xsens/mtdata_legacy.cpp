#include "drivers/xsens/mtdata_legacy.hpp"

#include "drivers/xsens/mtdata2_numbers.hpp"

namespace robot::drivers::xsens {

namespace {
// Bytes of each part of the message, in message order; orientation_values < 0: the layout is invalid.
struct Parts {
  std::size_t w = 4;
  int raw = 0, temp = 0, acc = 0, gyr = 0, mag = 0, orientation = 0, orientation_kind = 0, ain = 0, status = 0, counter = 0;
};

bool parts_of(const LegacyLayout& l, Parts& p) {
  const unsigned fmt = (l.settings >> 8) & 0x3;
  const unsigned orient = (l.settings >> 2) & 0x3;
  if (fmt == 3 || orient == 3) return false;
  p.w = number_width(static_cast<NumberFormat>(fmt));
  p.raw = (l.mode & kLegacyModeRaw) ? 20 : 0;
  p.temp = (l.mode & kLegacyModeTemperature) ? 1 : 0;
  if (l.mode & kLegacyModeCalibrated) {
    p.acc = (l.settings & kLegacySettingNoAcc) ? 0 : 3;
    p.gyr = (l.settings & kLegacySettingNoGyr) ? 0 : 3;
    p.mag = (l.settings & kLegacySettingNoMagnetometer) ? 0 : 3;
  }
  if (l.mode & kLegacyModeOrientation) {
    p.orientation_kind = static_cast<int>(orient);
    p.orientation = orient == 0 ? 4 : orient == 1 ? 3 : 9;
  }
  if (l.mode & kLegacyModeAuxiliary) p.ain = 2 * (!(l.settings & kLegacySettingNoAin1) + !(l.settings & kLegacySettingNoAin2));
  p.status = (l.mode & kLegacyModeStatus) ? 1 : 0;
  p.counter = (l.settings & kLegacySettingSampleCounter) ? 2 : 0;
  return true;
}

std::size_t total(const Parts& p) {
  return static_cast<std::size_t>(p.raw + p.ain + p.status + p.counter) +
         p.w * static_cast<std::size_t>(p.temp + p.acc + p.gyr + p.mag + p.orientation);
}
}  // namespace

std::size_t legacy_payload_bytes(const LegacyLayout& l) noexcept {
  Parts p;
  return parts_of(l, p) ? total(p) : 0;
}

bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, const LegacyLayout& l, MtData2& out) noexcept {
  out = MtData2{};
  Parts p;
  if (!parts_of(l, p) || length != total(p)) return false;
  const auto fmt = static_cast<NumberFormat>((l.settings >> 8) & 0x3);
  const std::uint8_t* at = data + p.raw + p.w * static_cast<std::size_t>(p.temp);
  auto take = [&](int n, double* dst) {
    for (int i = 0; i < n; ++i) dst[i] = read_number(at + p.w * static_cast<std::size_t>(i), fmt);
    at += p.w * static_cast<std::size_t>(n);
  };
  if (p.acc) take(3, out.acceleration_mps2);
  if (p.gyr) take(3, out.rate_of_turn_radps);
  double ignored[9];
  if (p.mag) take(3, ignored);
  if (p.orientation_kind == 0 && p.orientation) {
    take(4, out.quaternion_wxyz);
    out.has_quaternion = true;
  } else if (p.orientation) {
    take(p.orientation, ignored);  // Euler or matrix: robotd asks for the quaternion
  }
  at += p.ain + p.status;
  if (p.counter) {
    out.packet_counter = static_cast<std::uint16_t>((at[0] << 8) | at[1]);
    out.has_packet_counter = true;
  }
  out.has_acceleration = p.acc != 0;
  out.has_rate_of_turn = p.gyr != 0;
  out.coordinates = out.vector_coordinates = (l.settings & kLegacySettingNed) ? CoordinateSystem::Ned : CoordinateSystem::Nwu;
  return true;
}

}  // namespace robot::drivers::xsens
