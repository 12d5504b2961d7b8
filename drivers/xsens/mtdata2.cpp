#include "drivers/xsens/mtdata2.hpp"

#include <cstring>

namespace robot::drivers::xsens {

namespace {
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}
std::uint64_t be64(const std::uint8_t* p) { return (static_cast<std::uint64_t>(be32(p)) << 32) | be32(p + 4); }

std::size_t width(NumberFormat f) {
  switch (f) {
    case NumberFormat::Float32: return 4;
    case NumberFormat::Fp1220: return 4;
    case NumberFormat::Fp1632: return 6;
    case NumberFormat::Float64: return 8;
  }
  return 4;
}

double number(const std::uint8_t* p, NumberFormat f) {
  switch (f) {
    case NumberFormat::Float32: {
      const std::uint32_t u = be32(p);
      float v;
      std::memcpy(&v, &u, 4);
      return v;
    }
    case NumberFormat::Fp1220:  // signed 32-bit, 20 fractional bits
      return static_cast<double>(static_cast<std::int32_t>(be32(p))) / 1048576.0;
    case NumberFormat::Fp1632: {  // 32-bit fraction first, then the signed 16-bit integer part
      const std::uint32_t frac = be32(p);
      const auto integer = static_cast<std::int16_t>((p[4] << 8) | p[5]);
      const std::int64_t raw = (static_cast<std::int64_t>(integer) << 32) | frac;
      return static_cast<double>(raw) / 4294967296.0;
    }
    case NumberFormat::Float64: {
      const std::uint64_t u = be64(p);
      double v;
      std::memcpy(&v, &u, 8);
      return v;
    }
  }
  return 0;
}

bool vector_of(const std::uint8_t* p, std::size_t size, NumberFormat f, int n, double* out) {
  if (size != width(f) * static_cast<std::size_t>(n)) return false;
  for (int i = 0; i < n; ++i) out[i] = number(p + static_cast<std::size_t>(i) * width(f), f);
  return true;
}
}  // namespace

bool decode_mtdata2(const std::uint8_t* data, std::size_t length, MtData2& out) noexcept {
  out = MtData2{};
  std::size_t pos = 0;
  while (pos < length) {
    if (length - pos < 3) return false;
    const auto xdi = static_cast<std::uint16_t>((data[pos] << 8) | data[pos + 1]);
    const std::size_t size = data[pos + 2];
    pos += 3;
    if (length - pos < size) return false;
    const std::uint8_t* p = data + pos;
    const auto fmt = static_cast<NumberFormat>(xdi & 0x3);
    const auto cs = static_cast<CoordinateSystem>((xdi >> 2) & 0x3);
    switch (xdi & 0xFFF0) {
      case kXdiPacketCounter:
        if (size != 2) return false;
        out.packet_counter = static_cast<std::uint16_t>((p[0] << 8) | p[1]);
        out.has_packet_counter = true;
        break;
      case kXdiSampleTimeFine:
        if (size != 4) return false;
        out.sample_time_fine = be32(p);
        out.has_sample_time_fine = true;
        break;
      case kXdiQuaternion:
        if (!vector_of(p, size, fmt, 4, out.quaternion_wxyz)) return false;
        out.has_quaternion = true;
        out.coordinates = cs;
        break;
      case kXdiAcceleration:
        if (!vector_of(p, size, fmt, 3, out.acceleration_mps2)) return false;
        out.has_acceleration = true;
        out.coordinates = cs;
        break;
      case kXdiRateOfTurn:
        if (!vector_of(p, size, fmt, 3, out.rate_of_turn_radps)) return false;
        out.has_rate_of_turn = true;
        out.coordinates = cs;
        break;
      case kXdiStatusWord:
        if (size != 4) return false;
        out.status = be32(p);
        out.has_status = true;
        break;
      default:
        ++out.unknown_items;
        break;
    }
    pos += size;
  }
  return true;
}

void to_rep103(MtData2& m) noexcept {
  if (m.coordinates != CoordinateSystem::Ned) return;  // ENU and NWU sensor frames are x fwd, y left, z up
  // NED sensor frame is x forward, y right, z down: flip y and z of body vectors.
  m.rate_of_turn_radps[1] = -m.rate_of_turn_radps[1];
  m.rate_of_turn_radps[2] = -m.rate_of_turn_radps[2];
  m.acceleration_mps2[1] = -m.acceleration_mps2[1];
  m.acceleration_mps2[2] = -m.acceleration_mps2[2];
  // Orientation: q_enu_body(flu) = q(NED->ENU) * q_ned_body(frd) * q(frd->flu).
  // NED->ENU is a rotation of pi about (1, 1, 0)/sqrt(2); frd->flu is pi about x.
  const double s = 0.70710678118654752;
  const double a[4] = {0, s, s, 0};  // w, x, y, z
  const double* q = m.quaternion_wxyz;
  auto mul = [](const double* l, const double* r, double* o) {
    o[0] = l[0] * r[0] - l[1] * r[1] - l[2] * r[2] - l[3] * r[3];
    o[1] = l[0] * r[1] + l[1] * r[0] + l[2] * r[3] - l[3] * r[2];
    o[2] = l[0] * r[2] - l[1] * r[3] + l[2] * r[0] + l[3] * r[1];
    o[3] = l[0] * r[3] + l[1] * r[2] - l[2] * r[1] + l[3] * r[0];
  };
  double t[4], res[4];
  const double flip[4] = {0, 1, 0, 0};
  mul(a, q, t);
  mul(t, flip, res);
  for (int i = 0; i < 4; ++i) m.quaternion_wxyz[i] = res[i];
  m.coordinates = CoordinateSystem::Enu;
}

}  // namespace robot::drivers::xsens
