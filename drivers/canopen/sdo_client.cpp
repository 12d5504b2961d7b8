#include "drivers/canopen/sdo_client.hpp"

namespace robot::drivers::canopen {

const char* sdo_abort_text(std::uint32_t code) {
  switch (code) {
    case 0x05030000: return "toggle bit not alternated";
    case 0x05040000: return "SDO protocol timed out";
    case 0x05040001: return "command specifier not valid";
    case 0x06010000: return "unsupported access to an object";
    case 0x06010002: return "attempt to write a read-only object";
    case 0x06020000: return "object does not exist in the object dictionary";
    case 0x06040041: return "object cannot be mapped to the PDO";
    case 0x06070010: return "data type does not match, length of service parameter does not match";
    case 0x06070012: return "data type does not match, length of service parameter too high";
    case 0x06070013: return "data type does not match, length of service parameter too low";
    case 0x06090011: return "sub-index does not exist";
    case 0x06090030: return "invalid value for parameter";
    case 0x08000000: return "general error";
    case 0x08000022: return "data cannot be transferred because of the present device state";
    default: return "unknown abort code";
  }
}

hal::Status SdoClient::send(const std::uint8_t data[8], hal::timestamp_ns now) noexcept {
  socketcan::CanFrame f;
  f.id = 0x600u + node_;
  f.dlc = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = data[i];
  const hal::Status s = bus_.write(f);
  if (s != hal::Status::Ok) {
    state_ = State::Failed;
    return s;
  }
  state_ = State::Waiting;
  sent_at_ = now;
  return hal::Status::Ok;
}

hal::Status SdoClient::write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size,
                             hal::timestamp_ns now) noexcept {
  if (busy()) return hal::Status::Overflow;
  if (size < 1 || size > 4) return hal::Status::InvalidArgument;
  index_ = index;
  sub_ = sub;
  reading_ = false;
  // Initiate download, expedited (e = 1), size indicated (s = 1), n = 4 - size unused bytes.
  const std::uint8_t d[8] = {static_cast<std::uint8_t>(0x23 | ((4 - size) << 2)), static_cast<std::uint8_t>(index & 0xFF),
                             static_cast<std::uint8_t>(index >> 8), sub, static_cast<std::uint8_t>(value & 0xFF),
                             static_cast<std::uint8_t>((value >> 8) & 0xFF), static_cast<std::uint8_t>((value >> 16) & 0xFF),
                             static_cast<std::uint8_t>(value >> 24)};
  return send(d, now);
}

hal::Status SdoClient::read(std::uint16_t index, std::uint8_t sub, hal::timestamp_ns now) noexcept {
  if (busy()) return hal::Status::Overflow;
  index_ = index;
  sub_ = sub;
  reading_ = true;
  const std::uint8_t d[8] = {0x40, static_cast<std::uint8_t>(index & 0xFF), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0};
  return send(d, now);
}

bool SdoClient::on_frame(const socketcan::CanFrame& f) noexcept {
  if (f.id != 0x580u + node_ || f.dlc < 8 || !busy()) return false;
  const std::uint16_t index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  if (index != index_ || f.data[3] != sub_) return false;  // someone else's transfer
  const std::uint8_t cmd = f.data[0];
  const std::uint32_t payload = static_cast<std::uint32_t>(f.data[4]) | (static_cast<std::uint32_t>(f.data[5]) << 8) |
                                (static_cast<std::uint32_t>(f.data[6]) << 16) | (static_cast<std::uint32_t>(f.data[7]) << 24);
  if (cmd == 0x80) {
    abort_ = payload;
    state_ = State::Aborted;
    return true;
  }
  if (!reading_ && cmd == 0x60) {
    state_ = State::Done;
    return true;
  }
  if (reading_ && (cmd & 0xE0) == 0x40) {
    if (!(cmd & 0x02)) {  // not expedited: a segmented upload we do not do
      state_ = State::Failed;
      return true;
    }
    const int unused = (cmd & 0x01) ? (cmd >> 2) & 0x3 : 0;
    const std::uint32_t mask = unused == 0 ? 0xFFFFFFFFu : (1u << (8 * (4 - unused))) - 1;
    value_ = payload & mask;
    state_ = State::Done;
    return true;
  }
  state_ = State::Failed;
  return true;
}

void SdoClient::poll(hal::timestamp_ns now) noexcept {
  if (busy() && now - sent_at_ > timeout_ns_) state_ = State::TimedOut;
}

}  // namespace robot::drivers::canopen
