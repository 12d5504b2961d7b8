#include "drivers/xsens/output_configuration.hpp"

#include <cstring>

namespace robot::drivers::xsens {

OutputRequest make_output_request(int imu_rate_hz, int orientation_rate_hz, NumberFormat f, CoordinateSystem c) noexcept {
  const auto bits = static_cast<std::uint16_t>(static_cast<unsigned>(f) | (static_cast<unsigned>(c) << 2));
  const auto imu = static_cast<std::uint16_t>(imu_rate_hz);
  const auto orient = static_cast<std::uint16_t>(orientation_rate_hz);
  // (identifier, rate) pairs, big-endian; 0xFFFF = with every packet.
  const std::uint16_t cfg[OutputRequest::kItems * 2] = {
      kXdiPacketCounter, 0xFFFF, kXdiSampleTimeFine, 0xFFFF, static_cast<std::uint16_t>(kXdiQuaternion | bits), orient,
      static_cast<std::uint16_t>(kXdiRateOfTurn | bits), imu, static_cast<std::uint16_t>(kXdiAcceleration | bits), imu};
  OutputRequest r{};
  for (std::size_t i = 0; i < OutputRequest::kItems * 2; ++i) {
    r.bytes[2 * i] = static_cast<std::uint8_t>(cfg[i] >> 8);
    r.bytes[2 * i + 1] = static_cast<std::uint8_t>(cfg[i] & 0xFF);
  }
  return r;
}

bool output_ack_matches(const OutputRequest& asked, const std::uint8_t* ack, std::size_t len) noexcept {
  return len == asked.size() && std::memcmp(asked.bytes, ack, len) == 0;
}

}  // namespace robot::drivers::xsens
