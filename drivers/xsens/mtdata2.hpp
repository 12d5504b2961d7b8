#pragma once
// MTData2 payload decoding: a sequence of (XDI: 16-bit big-endian data identifier, size: 8 bits,
// data). The low bits of an XDI give the number format (float32, fixed-point 12.20 or 16.32,
// double) and the output coordinate system (ENU, NED, NWU). Values are big-endian.
#include <cstddef>
#include <cstdint>

namespace robot::drivers::xsens {

enum Xdi : std::uint16_t {
  kXdiPacketCounter = 0x1020,
  kXdiSampleTimeFine = 0x1060,
  kXdiQuaternion = 0x2010,
  kXdiAcceleration = 0x4020,
  kXdiRateOfTurn = 0x8020,
  kXdiStatusWord = 0xE020,
};

enum class NumberFormat : std::uint8_t { Float32 = 0, Fp1220 = 1, Fp1632 = 2, Float64 = 3 };
enum class CoordinateSystem : std::uint8_t { Enu = 0, Ned = 1, Nwu = 2 };

struct MtData2 {
  bool has_packet_counter = false;
  std::uint16_t packet_counter = 0;
  bool has_sample_time_fine = false;
  std::uint32_t sample_time_fine = 0;  // 10 kHz ticks
  bool has_quaternion = false;
  double quaternion_wxyz[4] = {1, 0, 0, 0};
  bool has_rate_of_turn = false;
  double rate_of_turn_radps[3] = {0, 0, 0};
  bool has_acceleration = false;
  double acceleration_mps2[3] = {0, 0, 0};
  bool has_status = false;
  std::uint32_t status = 0;
  CoordinateSystem coordinates = CoordinateSystem::Enu;         // of the orientation
  CoordinateSystem vector_coordinates = CoordinateSystem::Enu;  // of rate of turn and acceleration
  std::uint32_t unknown_items = 0;  // identifiers we do not use (skipped, not an error)
};

// False if the payload is malformed (an item overruns it, or a known item has the wrong size).
bool decode_mtdata2(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept;

// Converts body vectors and orientation to REP-103 (body x forward, y left, z up; world ENU)
// from the ENU, NED (body forward-right-down) or NWU output of the device.
void to_rep103(MtData2& m) noexcept;

}  // namespace robot::drivers::xsens
