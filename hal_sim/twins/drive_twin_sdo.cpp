// The drive twin's SDO server (CiA 301): expedited download and upload, segmented upload for
// objects longer than 4 bytes (the device name 0x1008), the abort codes a real server gives, and
// the NMT rule that a stopped node answers no SDO. A client's abort ends a transfer silently.
//
// Frame length: CiA 301 sends every SDO frame with 8 data bytes, and stacks differ on shorter
// ones (CANopenNode drops them, lely pads them with zeros and answers). This server answers as
// lely does: a shorter request it can read is served, one too short to hold what its command
// says (no multiplexer, fewer data bytes than the size it indicates) is refused with an abort,
// so a master's short frame is never mistaken for a silent drive.
#include <algorithm>
#include <cstring>

#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::sim {

namespace {
namespace ac = drive_twin::abort_code;
}

void Cia402DriveTwin::on_sdo(Node& n, const std::uint8_t* frame, std::uint8_t dlc, hal::timestamp_ns now) {
  if (n.nmt != drive_twin::nmt::kPreOperational && n.nmt != drive_twin::nmt::kOperational) return;
  std::uint8_t d[8] = {};
  std::memcpy(d, frame, std::min<std::uint8_t>(dlc, 8));
  const std::uint8_t cs = d[0] >> 5;
  if (dlc >= 1 && cs == 4) {  // the client aborts: no answer, the transfer is over
    n.seg_active = false;
    return;
  }
  std::uint16_t index = static_cast<std::uint16_t>(d[1] | (d[2] << 8));
  std::uint8_t sub = d[3];
  auto reply = [&](const std::uint8_t (&r)[8]) { send(0x580u + n.id, r, 8); };
  auto abort = [&](std::uint32_t code) {
    n.seg_active = false;
    std::uint8_t r[8] = {0x80, static_cast<std::uint8_t>(index & 0xFF), static_cast<std::uint8_t>(index >> 8), sub};
    std::memcpy(r + 4, &code, 4);  // little endian, as CANopen sends
    reply(r);
  };

  if (cs == 3) {  // upload segment
    if (!n.seg_active) return abort(ac::kCommand);
    index = n.seg_index;
    sub = n.seg_sub;
    const std::uint8_t toggle = (d[0] >> 4) & 1;
    if (toggle != n.seg_toggle) return abort(ac::kToggle);
    const char* text = drive_twin::device_name();
    const auto length = static_cast<std::uint8_t>(std::strlen(text));
    const std::uint8_t bytes = std::min<std::uint8_t>(7, static_cast<std::uint8_t>(length - n.seg_offset));
    const bool last = n.seg_offset + bytes >= length;
    std::uint8_t r[8] = {static_cast<std::uint8_t>(toggle << 4 | (7 - bytes) << 1 | (last ? 1 : 0))};
    std::memcpy(r + 1, text + n.seg_offset, bytes);
    n.seg_offset = static_cast<std::uint8_t>(n.seg_offset + bytes);
    n.seg_toggle ^= 1;
    if (last) n.seg_active = false;
    return reply(r);
  }
  if (dlc < 4 || (cs != 1 && cs != 2)) return abort(ac::kCommand);  // no multiplexer, or a service this server lacks

  std::uint32_t current = 0;
  std::uint8_t size = 0;
  const std::uint32_t missing = read_object(n, index, sub, current, size);
  if (missing != 0) return abort(missing);
  n.seg_active = false;  // a new request ends an unfinished upload

  if (cs == 2) {  // initiate upload
    if (size <= 4) {
      std::uint8_t r[8] = {static_cast<std::uint8_t>(0x43 | (4 - size) << 2), d[1], d[2], d[3]};
      std::memcpy(r + 4, &current, size);
      return reply(r);
    }
    n.seg_active = true;
    n.seg_index = index;
    n.seg_sub = sub;
    n.seg_offset = 0;
    n.seg_toggle = 0;
    const std::uint32_t length = size;
    std::uint8_t r[8] = {0x41, d[1], d[2], d[3]};  // segmented, size indicated
    std::memcpy(r + 4, &length, 4);
    return reply(r);
  }

  // Initiate download. Only expedited: every writable object here fits in 4 bytes.
  if (!(d[0] & 0x02)) return abort(ac::kUnsupported);
  if (!drive_twin::writable(index, sub)) return abort(ac::kReadOnly);
  const bool size_indicated = d[0] & 0x01;
  const std::uint8_t given = size_indicated ? static_cast<std::uint8_t>(4 - ((d[0] >> 2) & 0x03)) : size;
  if (dlc < 4 + given) return abort(ac::kCommand);  // the frame ends before its data
  if (size_indicated && given != size) return abort(given > size ? ac::kLengthTooHigh : ac::kLengthTooLow);
  std::uint32_t value = 0;
  std::memcpy(&value, d + 4, size);
  const std::uint32_t refused = write_object(n, index, sub, value, now);
  if (refused != 0) return abort(refused);
  const std::uint8_t r[8] = {0x60, d[1], d[2], d[3]};
  reply(r);
}

}  // namespace robot::sim
