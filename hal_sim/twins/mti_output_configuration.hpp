#pragma once
// The MTi-300's output configuration (SetOutputConfiguration, MTData2) as the device keeps it:
// a list of (data identifier, output frequency) in the order given. An identifier carries its
// number format (bits 0-1: float32, fp12.20, fp16.32, float64) and, for orientation and body
// vectors, its coordinate system (bits 2-3: ENU, NED, NWU). The device uses what it can and says
// so in the ack: an identifier it does not support, or with rate 0, is left out; a rate is
// lowered to the nearest that divides the group's maximum (400 Hz for inertial data and
// orientation, 100 Hz for the magnetometer, 2000 Hz for time and status), which may be 0xFFFF
// ("with every packet") for time and status. A packet goes out at each instant when some item is
// due and carries those items, plus the every-packet ones, in the configured order.
#include <cstdint>
#include <vector>

#include "drivers/hal/imu_sample.hpp"

namespace robot::sim {

struct MtiOutputItem {
  std::uint16_t xdi;
  std::uint16_t rate_hz;  // 0xFFFF: with every packet
  bool operator==(const MtiOutputItem&) const = default;
};

class MtiOutputConfiguration {
 public:
  static constexpr int kTicksPerS = 10'000;  // SampleTimeFine
  // Power-up default of an MTi-300: packet counter, sample time fine and status word with every
  // packet, the orientation quaternion (float32, ENU) at 100 Hz.
  static std::vector<MtiOutputItem> factory_default();

  MtiOutputConfiguration() : items_(factory_default()) {}
  // A SetOutputConfiguration payload; 0 when taken (items() is what the device now uses), else
  // an Error code and nothing changed.
  std::uint8_t set(const std::uint8_t* data, std::size_t len);
  void restore_defaults() { items_ = factory_default(); }
  const std::vector<MtiOutputItem>& items() const { return items_; }
  std::vector<std::uint8_t> encode() const;  // the list as the ack and the request form carry it

  // The first device tick (10 kHz) after `tick` at which a packet is due; UINT64_MAX if none is.
  std::uint64_t next_due(std::uint64_t tick) const;
  // The MTData2 payload for device tick `tick` (all items when `everything`, as ReqData asks).
  std::vector<std::uint8_t> packet(std::uint64_t tick, std::uint16_t counter, const hal::ImuSample& truth,
                                   bool everything = false) const;
  int fastest_rate_hz() const;  // the packet rate: the highest explicit item rate

 private:
  std::vector<MtiOutputItem> items_;
};

}  // namespace robot::sim
