// libFuzzer target: arbitrary CAN frames (13 bytes each: id, dlc, data) into the CANopen handling:
// SDO responses for an outstanding request, statusword decoding and the 402 power state machine.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/sdo_client.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robot;
  static hal::SimClock clock;
  static drivers::socketcan::CanSocket bus(clock);
  static bool init = false;
  if (!init) {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) == 0) bus.adopt(fds[0]);  // fds[1] left open: writes succeed
    init = true;
  }
  drivers::canopen::SdoClient sdo(bus, 1);
  drivers::canopen::PowerStateMachine psm;
  sdo.read(0x6041, 0, 0);
  for (std::size_t off = 0; off + 13 <= size; off += 13) {
    drivers::socketcan::CanFrame f;
    std::memcpy(&f.id, data + off, 4);
    f.id &= 0x7FF;
    f.dlc = data[off + 4] % 9;
    std::memcpy(f.data, data + off + 5, 8);
    if (sdo.on_frame(f) && !sdo.busy()) sdo.write(0x6040, 0, f.data[0], 1 + (f.data[1] % 4), 0);
    const std::uint16_t sw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    psm.next(drivers::canopen::decode_statusword(sw), static_cast<drivers::canopen::PowerStateMachine::Target>(f.data[2] % 3));
  }
  return 0;
}
