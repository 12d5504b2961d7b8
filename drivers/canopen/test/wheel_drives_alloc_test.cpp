// No allocation in the wheel drives' steady state (write: RPDO + SYNC, read: TPDOs, heartbeats),
// counted by the allocation hooks; only the driver's calls are counted, not the twin's.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/canopen/wheel_drives.hpp"
#include "hal_sim/twins/cia402_drive_twin.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

TEST(WheelDrivesAllocations, SteadyStateWriteAndReadAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  hal::SimClock clock(1'000'000'000);
  drivers::socketcan::CanSocket bus(clock);
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  bus.adopt(fds[0]);
  sim::Cia402DriveTwin twin(fds[1], {1, 2});
  drivers::canopen::WheelDrives drives({}, bus, clock);
  ASSERT_EQ(drives.configure(), hal::Status::Ok);
  ASSERT_EQ(drives.activate(), hal::Status::Ok);
  std::uint64_t driver_allocs = 0, readings = 0;
  hal::WheelState ws;
  for (int i = 0; i < 3000; ++i) {
    clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
    hal::BaseCommand c;
    c.enable = true;
    c.wheel_rate_radps[0] = 1.0 + 0.001 * (i % 100);
    c.wheel_rate_radps[1] = -0.5;
    const std::uint64_t before = runtime::thread_allocations();
    drives.write(c);
    const std::uint64_t mid = runtime::thread_allocations();
    twin.step(clock.now());
    const std::uint64_t before_read = runtime::thread_allocations();
    if (drives.read(ws) == hal::Status::Ok) ++readings;
    if (i >= 100) driver_allocs += (mid - before) + (runtime::thread_allocations() - before_read);  // after start-up
  }
  EXPECT_TRUE(drives.enabled());
  EXPECT_GT(readings, 2900u);
  EXPECT_EQ(driver_allocs, 0u);
}
