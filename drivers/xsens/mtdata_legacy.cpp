#include "drivers/xsens/mtdata_legacy.hpp"

#include <cstring>

namespace robot::drivers::xsens {

namespace {
double f32(const std::uint8_t* p) {
  const std::uint32_t u = (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
                          (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
}  // namespace

bool decode_mtdata_legacy(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept {
  out = MtData2{};
  if (length != kLegacyPayloadBytes) return false;
  for (int i = 0; i < 3; ++i) out.acceleration_mps2[i] = f32(data + 4 * i);
  for (int i = 0; i < 3; ++i) out.rate_of_turn_radps[i] = f32(data + 12 + 4 * i);
  // data + 24 .. 35: magnetic field, not used
  for (int i = 0; i < 4; ++i) out.quaternion_wxyz[i] = f32(data + 36 + 4 * i);
  out.packet_counter = static_cast<std::uint16_t>((data[52] << 8) | data[53]);
  out.has_acceleration = out.has_rate_of_turn = out.has_quaternion = out.has_packet_counter = true;
  out.coordinates = CoordinateSystem::Enu;
  return true;
}

}  // namespace robot::drivers::xsens
