#include "drivers/xsens/mtdata2.hpp"

#include "drivers/xsens/mtdata2_numbers.hpp"

namespace robot::drivers::xsens {

namespace {
std::uint32_t be32(const std::uint8_t* p) { return read_be32(p); }
std::size_t width(NumberFormat f) { return number_width(f); }
double number(const std::uint8_t* p, NumberFormat f) { return read_number(p, f); }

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
        out.vector_coordinates = cs;
        break;
      case kXdiRateOfTurn:
        if (!vector_of(p, size, fmt, 3, out.rate_of_turn_radps)) return false;
        out.has_rate_of_turn = true;
        out.vector_coordinates = cs;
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

namespace {
void mul(const double* l, const double* r, double* o) {
  o[0] = l[0] * r[0] - l[1] * r[1] - l[2] * r[2] - l[3] * r[3];
  o[1] = l[0] * r[1] + l[1] * r[0] + l[2] * r[3] - l[3] * r[2];
  o[2] = l[0] * r[2] - l[1] * r[3] + l[2] * r[0] + l[3] * r[1];
  o[3] = l[0] * r[3] + l[1] * r[2] - l[2] * r[1] + l[3] * r[0];
}
}  // namespace

void to_rep103(MtData2& m) noexcept {
  // Body vectors: NED output has the body x forward, y right, z down; ENU and NWU x forward,
  // y left, z up, as REP-103.
  if (m.vector_coordinates == CoordinateSystem::Ned) {
    m.rate_of_turn_radps[1] = -m.rate_of_turn_radps[1];
    m.rate_of_turn_radps[2] = -m.rate_of_turn_radps[2];
    m.acceleration_mps2[1] = -m.acceleration_mps2[1];
    m.acceleration_mps2[2] = -m.acceleration_mps2[2];
  }
  m.vector_coordinates = CoordinateSystem::Enu;
  // Orientation: q_enu_flu = q(earth -> ENU) * q_device * q(FLU -> device body).
  const double s = 0.70710678118654752;
  double t[4], res[4];
  const double* q = m.quaternion_wxyz;
  if (m.coordinates == CoordinateSystem::Ned) {
    const double ned_to_enu[4] = {0, s, s, 0};  // pi about (1, 1, 0)/sqrt(2)
    const double flu_to_frd[4] = {0, 1, 0, 0};  // pi about x
    mul(ned_to_enu, q, t);
    mul(t, flu_to_frd, res);
  } else if (m.coordinates == CoordinateSystem::Nwu) {
    const double nwu_to_enu[4] = {s, 0, 0, s};  // +pi/2 about z: north becomes y
    mul(nwu_to_enu, q, res);
  } else {
    return;
  }
  for (int i = 0; i < 4; ++i) m.quaternion_wxyz[i] = res[i];
  m.coordinates = CoordinateSystem::Enu;
}

}  // namespace robot::drivers::xsens
