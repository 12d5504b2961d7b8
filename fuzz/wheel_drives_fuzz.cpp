// libFuzzer target: the wheel-drive master (drivers/canopen/wheel_drives.cpp) fed arbitrary frames
// through a socketpair bus, between control cycles: TPDOs, heartbeats, EMCYs, SDO replies, error
// frames, at arbitrary times, with operator resets in between.
//
// Input: byte 0 chooses whether a minimal drive stand-in answers the set-up SDO writes (so the
// master reaches Running and the fuzzed frames meet the running state machine) and whether commands
// ask to enable. Then operations, each one byte and its payload:
//   0: a frame, 11 bytes: which ID (byte 0: TPDO1/TPDO2/heartbeat/EMCY/SDO reply of node 1 or 2, or a
//      raw 11-bit ID from byte 1), dlc, 8 data bytes
//   1: a control cycle, 1 byte: milliseconds to advance the clock (0..255), then write() and read()
//   2: an operator reset (the next command's fault_reset changes)
//   3: an error frame, 4 + 8 bytes: error class bits and data (bus-off, passive, restarted, ...)
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/canopen/wheel_drives.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/socketcan/can_socket.hpp"

namespace {

using namespace robot;

// Drains what the master sent; with `answer`, acknowledges every SDO download (set-up write) and
// answers every upload (identity, mode read back, COB-IDs) as the default drive would.
void serve(int fd, bool answer) {
  can_frame f{};
  while (::recv(fd, &f, sizeof f, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof f)) {
    const std::uint32_t id = f.can_id & CAN_SFF_MASK;
    const bool download = (f.data[0] & 0xE0) == 0x20, upload = (f.data[0] & 0xE0) == 0x40;
    if (!answer || id < 0x601 || id > 0x67F || !(download || upload)) continue;
    can_frame r{};
    r.can_id = 0x580 + (id - 0x600);
    r.can_dlc = 8;
    r.data[0] = download ? 0x60 : 0x43;
    std::memcpy(r.data + 1, f.data + 1, 3);  // index, sub-index
    if (upload) {
      const std::uint16_t index = static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8);
      const drivers::canopen::WheelDriveParams p;
      const std::uint32_t v = index == 0x1018 ? (f.data[3] == 1 ? p.vendor_id : p.product_code) : index == 0x6061 ? 3u : 0u;
      std::memcpy(r.data + 4, &v, 4);
    }
    ::send(fd, &r, sizeof r, MSG_DONTWAIT | MSG_NOSIGNAL);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) return 0;
  const bool answer = data[0] & 1, enable = data[0] & 2;
  hal::SimClock clock(1'000'000'000);
  drivers::socketcan::CanSocket bus(clock);
  bus.adopt(fds[0]);  // closed with the socket
  drivers::canopen::WheelDrives drives({}, bus, clock);
  hal::BaseCommand cmd;
  cmd.enable = enable;
  cmd.wheel_rate_radps[0] = 1.0;
  cmd.wheel_rate_radps[1] = -0.5;
  hal::WheelState ws;
  auto cycle = [&](int ms) {
    clock.advance_to(clock.now() + ms * hal::kNsPerMs);
    drives.write(cmd);
    serve(fds[1], answer);
    drives.read(ws);
  };
  if (drives.configure() == hal::Status::Ok && drives.activate() == hal::Status::Ok) {
    // ~50 SDO round trips plus the two NMT waits (this stand-in sends no heartbeat: 0.3 s each).
    for (int i = 0; i < 200 && answer && drives.configuring(); ++i) cycle(10);
    static const std::uint32_t kBase[] = {0x180, 0x280, 0x700, 0x080, 0x580};
    std::size_t i = 1;
    while (i < size) {
      const std::uint8_t op = data[i++] % 4;
      if (op == 0 && size - i >= 11) {
        can_frame f{};
        const std::uint8_t which = data[i];
        f.can_id = which < 10 ? kBase[which % 5] + 1 + which / 5 : (static_cast<std::uint32_t>(which) << 3 | data[i + 1]) & CAN_SFF_MASK;
        f.can_dlc = data[i + 2] % 9;
        std::memcpy(f.data, data + i + 3, 8);
        ::send(fds[1], &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
        i += 11;
      } else if (op == 1 && size - i >= 1) {
        cycle(data[i++]);
      } else if (op == 2) {
        ++cmd.fault_reset;
      } else if (op == 3 && size - i >= 12) {
        can_frame f{};
        std::uint32_t cls = 0;
        std::memcpy(&cls, data + i, 4);
        f.can_id = CAN_ERR_FLAG | (cls & (CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_BUSERROR | CAN_ERR_TX_TIMEOUT));
        f.can_dlc = CAN_ERR_DLC;
        std::memcpy(f.data, data + i + 4, 8);
        ::send(fds[1], &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
        i += 12;
      } else {
        break;
      }
    }
    cycle(10);
    drives.deactivate();
  }
  ::close(fds[1]);
  return 0;
}
