#include "hal_sim/twins/mti_output_configuration.hpp"

#include <algorithm>
#include <limits>

#include "hal_sim/twins/mti_device_frames.hpp"
#include "hal_sim/twins/mti_generation.hpp"
#include "hal_sim/twins/mti_wire_numbers.hpp"

namespace robot::sim {

namespace {
namespace w = mti_wire;

struct ItemKind {
  std::uint16_t type;  // identifier without format and coordinate bits
  int values;          // 0: an integer item of `bytes` bytes
  int bytes;
  bool coordinates;    // takes the ENU/NED/NWU bits
  int max_hz;
};

constexpr ItemKind kKinds[] = {
    {0x0810, 1, 0, false, 400},   // Temperature
    {0x1020, 0, 2, false, 2000},  // PacketCounter
    {0x1060, 0, 4, false, 2000},  // SampleTimeFine
    {0x1070, 0, 4, false, 2000},  // SampleTimeCoarse
    {0x2010, 4, 0, true, 400},    // Quaternion
    {0x2020, 9, 0, true, 400},    // RotationMatrix
    {0x2030, 3, 0, true, 400},    // EulerAngles
    {0x4020, 3, 0, true, 400},    // Acceleration
    {0x8020, 3, 0, true, 400},    // RateOfTurn
    {0xC020, 3, 0, true, 100},    // MagneticField
    {0xE010, 0, 1, false, 2000},  // StatusByte
    {0xE020, 0, 4, false, 2000},  // StatusWord
};

const ItemKind* kind_of(std::uint16_t xdi) {
  for (const ItemKind& k : kKinds)
    if (k.type == (xdi & 0xFFF0)) return &k;
  return nullptr;
}

bool every_packet_allowed(const ItemKind& k) { return k.values == 0; }  // time and status

// The rate the device uses for a requested one: at most the maximum, and a divisor of it.
std::uint16_t used_rate(const ItemKind& k, std::uint16_t requested) {
  if (requested == 0xFFFF) return every_packet_allowed(k) ? 0xFFFF : static_cast<std::uint16_t>(k.max_hz);
  int n = (k.max_hz + requested - 1) / requested;
  while (k.max_hz % n) ++n;
  return static_cast<std::uint16_t>(k.max_hz / n);
}

MtiFrame frame_of(std::uint16_t xdi) {
  const int cs = (xdi >> 2) & 0x3;
  return cs == 1 ? MtiFrame::Ned : cs == 2 ? MtiFrame::Nwu : MtiFrame::Enu;
}
}  // namespace

std::vector<MtiOutputItem> MtiOutputConfiguration::factory_default() {
  return {{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x2010, 100}, {0xE020, 0xFFFF}};
}

std::uint8_t MtiOutputConfiguration::set(const std::uint8_t* d, std::size_t len) {
  if (len % 4 != 0) return kMtiErrInvalidMessage;
  if (len / 4 > 32) return kMtiErrInvalidParameter;  // the device holds at most 32 items
  std::vector<MtiOutputItem> used;
  for (std::size_t i = 0; i < len; i += 4) {
    auto xdi = static_cast<std::uint16_t>((d[i] << 8) | d[i + 1]);
    const auto rate = static_cast<std::uint16_t>((d[i + 2] << 8) | d[i + 3]);
    const ItemKind* k = kind_of(xdi);
    if (!k || rate == 0) continue;
    if (k->values == 0) xdi &= 0xFFF0;                          // integers have no format
    if (!k->coordinates) xdi &= 0xFFF3;                         // ... and scalars no frame
    if (((xdi >> 2) & 0x3) == 3) continue;                      // no fourth coordinate system
    const bool duplicate = std::any_of(used.begin(), used.end(), [&](const MtiOutputItem& u) {
      return (u.xdi & 0xFFF0) == (xdi & 0xFFF0);
    });
    if (duplicate) continue;
    used.push_back({xdi, used_rate(*k, rate)});
  }
  items_ = std::move(used);
  return 0;
}

std::vector<std::uint8_t> MtiOutputConfiguration::encode() const {
  std::vector<std::uint8_t> v;
  for (const MtiOutputItem& i : items_) {
    w::be16(v, i.xdi);
    w::be16(v, i.rate_hz);
  }
  return v;
}

int MtiOutputConfiguration::fastest_rate_hz() const {
  int r = 0;
  for (const MtiOutputItem& i : items_)
    if (i.rate_hz != 0xFFFF) r = std::max<int>(r, i.rate_hz);
  return r;
}

std::uint64_t MtiOutputConfiguration::next_due(std::uint64_t tick) const {
  std::uint64_t next = std::numeric_limits<std::uint64_t>::max();
  for (const MtiOutputItem& i : items_) {
    if (i.rate_hz == 0xFFFF) continue;
    const std::uint64_t period = kTicksPerS / i.rate_hz;  // exact: every used rate divides 10 kHz
    next = std::min(next, (tick / period + 1) * period);
  }
  return next;
}

std::vector<std::uint8_t> MtiOutputConfiguration::packet(std::uint64_t tick, std::uint16_t counter,
                                                        const hal::ImuSample& truth, bool everything) const {
  std::vector<std::uint8_t> v;
  for (const MtiOutputItem& i : items_) {
    const bool due = everything || i.rate_hz == 0xFFFF || tick % (kTicksPerS / i.rate_hz) == 0;
    if (!due) continue;
    const ItemKind& k = *kind_of(i.xdi);
    const auto fmt = static_cast<w::Format>(i.xdi & 0x3);
    w::be16(v, i.xdi);
    v.push_back(static_cast<std::uint8_t>(k.values ? k.values * static_cast<int>(w::width(fmt)) : k.bytes));
    const MtiDeviceMotion m = to_device_frame(truth, frame_of(i.xdi));
    switch (k.type) {
      case 0x0810: w::number(v, 36.5, fmt); break;
      case 0x1020: w::be16(v, counter); break;
      case 0x1060: w::be32(v, static_cast<std::uint32_t>(tick)); break;  // wraps at 2^32 like the device's
      case 0x1070: w::be32(v, static_cast<std::uint32_t>(tick / kTicksPerS)); break;
      case 0x2010: for (double q : m.quaternion_wxyz) w::number(v, q, fmt); break;
      case 0x2020:  // column by column: a b c = first column
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 3; ++r) w::number(v, m.rotation[r][c], fmt);
        break;
      case 0x2030: for (double e : m.euler_deg) w::number(v, e, fmt); break;
      case 0x4020: for (double a : m.acceleration) w::number(v, a, fmt); break;
      case 0x8020: for (double g : m.rate_of_turn) w::number(v, g, fmt); break;
      case 0xC020: for (double b : m.magnetic) w::number(v, b, fmt); break;
      case 0xE010: v.push_back(0x03); break;        // self test and filter valid
      case 0xE020: w::be32(v, 0x00000003); break;
      default: break;
    }
  }
  return v;
}

}  // namespace robot::sim
