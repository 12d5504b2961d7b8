#pragma once
// A wheel-drive master against CiA 402 drive twins on a socketpair bus, on a simulated clock.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <memory>
#include <vector>

#include "drivers/canopen/wheel_drives.hpp"
#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::test {
struct Rig {
  using C = drivers::canopen::WheelDrives::Counter;
  hal::SimClock clock{1'000'000'000};
  drivers::socketcan::CanSocket bus{clock};
  std::unique_ptr<sim::Cia402DriveTwin> twin;
  std::unique_ptr<drivers::canopen::WheelDrives> drives;
  std::uint32_t resets = 0;  // operator reset requests, as the control loop counts them
  hal::WheelState ws;
  int readings = 0;
  explicit Rig(std::vector<std::uint8_t> twin_nodes = {1, 2}, drivers::canopen::WheelDriveParams params = {}) {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    bus.adopt(fds[0]);
    twin = std::make_unique<sim::Cia402DriveTwin>(fds[1], twin_nodes);
    drives = std::make_unique<drivers::canopen::WheelDrives>(params, bus, clock);
  }
  void cycles(int n, double left_radps, double right_radps, bool enable = true) {
    for (int i = 0; i < n; ++i) {
      clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
      hal::BaseCommand c;
      c.enable = enable;
      c.wheel_rate_radps[0] = left_radps;
      c.wheel_rate_radps[1] = right_radps;
      c.fault_reset = resets;
      drives->write(c);
      twin->step(clock.now());
      if (drives->read(ws) == hal::Status::Ok) ++readings;
    }
  }
  std::uint64_t count(C c) const { return drives->counters()[static_cast<int>(c)].get(); }
  // configure + activate, then cycles until both drives are enabled (start-up is ~27 SDO writes each).
  int start(double left_radps = 0, double right_radps = 0) {
    EXPECT_EQ(drives->configure(), hal::Status::Ok);
    EXPECT_EQ(drives->activate(), hal::Status::Ok);
    int n = 0;
    while (!drives->enabled() && n < 200) {
      cycles(1, left_radps, right_radps);
      ++n;
    }
    return n;
  }
};
}  // namespace robot::test
