#pragma once
// The Xsens number formats, big-endian on the wire: IEEE float32 and float64, signed fixed point
// 12.20 (32 bits) and 16.32 (48 bits: the 32-bit fraction word, then the signed 16-bit integer).
// Shared by the MTData2 and legacy MTData decoders.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/xsens/mtdata2.hpp"

namespace robot::drivers::xsens {

inline std::uint32_t read_be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}

constexpr std::size_t number_width(NumberFormat f) {
  return f == NumberFormat::Float64 ? 8 : f == NumberFormat::Fp1632 ? 6 : 4;
}

inline double read_number(const std::uint8_t* p, NumberFormat f) {
  switch (f) {
    case NumberFormat::Float32: {
      const std::uint32_t u = read_be32(p);
      float v;
      std::memcpy(&v, &u, 4);
      return v;
    }
    case NumberFormat::Fp1220:
      return static_cast<double>(static_cast<std::int32_t>(read_be32(p))) / 1048576.0;
    case NumberFormat::Fp1632: {
      const std::uint32_t frac = read_be32(p);
      const auto integer = static_cast<std::int16_t>((p[4] << 8) | p[5]);
      const std::int64_t raw = static_cast<std::int64_t>(static_cast<std::uint64_t>(static_cast<std::int64_t>(integer)) << 32) | frac;
      return static_cast<double>(raw) / 4294967296.0;
    }
    case NumberFormat::Float64: {
      const std::uint64_t u = (static_cast<std::uint64_t>(read_be32(p)) << 32) | read_be32(p + 4);
      double v;
      std::memcpy(&v, &u, 8);
      return v;
    }
  }
  return 0;
}

}  // namespace robot::drivers::xsens
