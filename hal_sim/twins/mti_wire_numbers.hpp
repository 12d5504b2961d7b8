#pragma once
// Big-endian writers for what an MTi puts on the wire: integers and the four number formats
// (IEEE float32 and float64, signed fixed point 12.20 in 32 bits, signed fixed point 16.32 in 48
// bits sent as the 32-bit fraction word followed by the 16-bit integer word). The twin's own
// encoders, kept apart from the driver's decoder.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace robot::sim::mti_wire {

enum class Format : std::uint8_t { Float32 = 0, Fp1220 = 1, Fp1632 = 2, Float64 = 3 };

inline std::size_t width(Format f) { return f == Format::Float64 ? 8 : f == Format::Fp1632 ? 6 : 4; }

inline void be16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x >> 8));
  v.push_back(static_cast<std::uint8_t>(x));
}
inline void be32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  be16(v, static_cast<std::uint16_t>(x >> 16));
  be16(v, static_cast<std::uint16_t>(x));
}
inline void be64(std::vector<std::uint8_t>& v, std::uint64_t x) {
  be32(v, static_cast<std::uint32_t>(x >> 32));
  be32(v, static_cast<std::uint32_t>(x));
}

inline void number(std::vector<std::uint8_t>& v, double d, Format f) {
  switch (f) {
    case Format::Float32: {
      const auto x = static_cast<float>(d);
      std::uint32_t u;
      std::memcpy(&u, &x, 4);
      be32(v, u);
      return;
    }
    case Format::Fp1220:
      be32(v, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(d * 1048576.0))));
      return;
    case Format::Fp1632: {
      const auto raw = static_cast<std::uint64_t>(std::llround(d * 4294967296.0));
      be32(v, static_cast<std::uint32_t>(raw));                     // fraction
      be16(v, static_cast<std::uint16_t>((raw >> 32) & 0xFFFFu));  // integer part, two's complement
      return;
    }
    case Format::Float64: {
      std::uint64_t u;
      std::memcpy(&u, &d, 8);
      be64(v, u);
      return;
    }
  }
}

}  // namespace robot::sim::mti_wire
