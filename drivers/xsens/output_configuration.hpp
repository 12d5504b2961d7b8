#pragma once
// What robotd asks an MTData2 device for (SetOutputConfiguration), and the check of the device's
// answer: the ack lists the identifiers and rates the device actually uses, and a device that
// dropped an item, changed its format or coordinate system or lowered a rate does not give the
// samples robotd was configured for.
//   PacketCounter and SampleTimeFine with every packet; the quaternion at the orientation rate;
//   rate of turn and acceleration at the IMU rate; all in the configured number format and
//   coordinate system.
#include <cstddef>
#include <cstdint>

#include "drivers/xsens/mtdata2.hpp"

namespace robot::drivers::xsens {

struct OutputRequest {
  static constexpr std::size_t kItems = 5;
  std::uint8_t bytes[kItems * 4];
  std::size_t size() const { return sizeof bytes; }
};

OutputRequest make_output_request(int imu_rate_hz, int orientation_rate_hz, NumberFormat f, CoordinateSystem c) noexcept;
// True if the ack (SetOutputConfigurationAck payload) is exactly what was asked.
bool output_ack_matches(const OutputRequest& asked, const std::uint8_t* ack, std::size_t len) noexcept;
// An MTi 100-series outputs at integer divisors of 400 Hz; any other rate it lowers.
constexpr bool mtdata2_rate_supported(int hz) { return hz >= 1 && hz <= 400 && 400 % hz == 0; }

}  // namespace robot::drivers::xsens
