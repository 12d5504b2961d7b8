// The CANopen master pieces against the CiA 402 drive twin on a socketpair bus: NMT, heartbeat,
// SDO, RPDO/TPDO on SYNC, the power state machine to operation enabled, EMCY and fault reset.
// These use the drive's factory mapping: RPDO4 (0x500 + node) carries controlword + target
// velocity, TPDO3 (0x380 + node, every SYNC) statusword + position actual.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <cstring>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "hal_sim/twins/cia402_drive_twin.hpp"

using namespace robot;
using namespace robot::drivers;

namespace {
struct Bus {
  hal::SimClock clock{1'000'000};
  socketcan::CanSocket master{clock};
  std::unique_ptr<sim::Cia402DriveTwin> twin;
  std::uint16_t statusword = 0;
  std::int32_t position = 0;
  int heartbeats = 0, emcy = 0;
  std::uint16_t emcy_code = 0;
  Bus() {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    master.adopt(fds[0]);
    twin = std::make_unique<sim::Cia402DriveTwin>(fds[1], std::vector<std::uint8_t>{1, 2});
  }
  void frame(std::uint32_t id, std::initializer_list<std::uint8_t> d) {
    socketcan::CanFrame f;
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(d.size());
    std::copy(d.begin(), d.end(), f.data);
    ASSERT_EQ(master.write(f), hal::Status::Ok);
  }
  void rpdo(std::uint8_t node, std::uint16_t cw, std::int32_t velocity) {
    socketcan::CanFrame f;
    f.id = 0x500u + node;
    f.dlc = 6;
    std::memcpy(f.data, &cw, 2);
    std::memcpy(f.data + 2, &velocity, 4);
    ASSERT_EQ(master.write(f), hal::Status::Ok);
  }
  // One 10 ms control cycle: SYNC, twin step, drain the bus.
  void cycle(canopen::SdoClient* sdo = nullptr) {
    clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
    frame(0x080, {});
    twin->step(clock.now());
    socketcan::CanFrame f;
    while (master.read(f) == hal::Status::Ok) {
      if (sdo && sdo->on_frame(f)) continue;
      if (f.id == 0x381) {
        std::memcpy(&statusword, f.data, 2);
        std::memcpy(&position, f.data + 2, 4);
      } else if (f.id == 0x701) {
        ++heartbeats;
      } else if (f.id == 0x081) {
        ++emcy;
        emcy_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      }
    }
    if (sdo) sdo->poll(clock.now());
  }
};
}  // namespace

TEST(Cia402DriveTwin, SdoNmtAndPowerStateMachineOverTheBus) {
  Bus b;
  canopen::SdoClient sdo(b.master, 1);
  ASSERT_EQ(sdo.read(0x1000, 0, b.clock.now()), hal::Status::Ok);
  b.cycle(&sdo);
  ASSERT_EQ(sdo.state(), canopen::SdoClient::State::Done);
  EXPECT_EQ(sdo.value(), 0x00020192u);  // a CiA 402 device
  ASSERT_EQ(sdo.write(0x6060, 0, 3, 1, b.clock.now()), hal::Status::Ok);  // profile velocity mode
  b.cycle(&sdo);
  EXPECT_EQ(sdo.state(), canopen::SdoClient::State::Done);
  ASSERT_EQ(sdo.write(0x6041, 0, 0, 2, b.clock.now()), hal::Status::Ok);  // statusword is read-only
  b.cycle(&sdo);
  EXPECT_EQ(sdo.state(), canopen::SdoClient::State::Aborted);
  EXPECT_EQ(sdo.abort_code(), 0x06010002u);

  b.frame(0x000, {0x01, 0x00});  // NMT: start all nodes
  canopen::PowerStateMachine psm;
  for (int i = 0; i < 10; ++i) {
    b.cycle();
    b.rpdo(1, psm.next(canopen::decode_statusword(b.statusword), canopen::PowerStateMachine::Target::Enabled), 4096);
  }
  b.cycle();
  EXPECT_EQ(canopen::decode_statusword(b.statusword), canopen::DriveState::OperationEnabled);
  EXPECT_EQ(b.twin->nmt_state(1), 0x05);
  EXPECT_EQ(b.twin->mode_display(1), 3);
  const std::int32_t p0 = b.position;
  for (int i = 0; i < 100; ++i) b.cycle();  // one second at 4096 counts/s
  EXPECT_NEAR(b.position - p0, 4096, 50);
  EXPECT_GE(b.heartbeats, 9);  // 100 ms heartbeat over ~1.1 s
}

TEST(Cia402DriveTwin, EmcyFaultAndResetOnARisingEdge) {
  Bus b;
  b.frame(0x000, {0x01, 0x00});
  canopen::PowerStateMachine psm;
  auto drive = [&](int cycles) {
    for (int i = 0; i < cycles; ++i) {
      b.cycle();
      b.rpdo(1, psm.next(canopen::decode_statusword(b.statusword), canopen::PowerStateMachine::Target::Enabled), 1000);
    }
  };
  drive(10);
  ASSERT_EQ(canopen::decode_statusword(b.statusword), canopen::DriveState::OperationEnabled);
  b.twin->inject_fault(1, 0x2310);  // over-current
  b.cycle();
  EXPECT_EQ(b.emcy, 1);
  EXPECT_EQ(b.emcy_code, 0x2310);
  EXPECT_EQ(canopen::decode_statusword(b.statusword), canopen::DriveState::Fault);
  drive(12);  // the master's fault reset (rising edge) and the walk back up
  EXPECT_EQ(canopen::decode_statusword(b.statusword), canopen::DriveState::OperationEnabled);
}

TEST(Cia402DriveTwin, SilencedHeartbeatStopsArriving) {
  Bus b;
  for (int i = 0; i < 30; ++i) b.cycle();
  const int before = b.heartbeats;
  EXPECT_GE(before, 2);
  b.twin->silence_heartbeat(1, true);
  for (int i = 0; i < 50; ++i) b.cycle();
  EXPECT_EQ(b.heartbeats, before);
}

// The twin's own supervision of its master: without the fail-safe objects a silent master leaves
// the motor running at its last target (what a real drive with factory settings does); with a
// heartbeat consumer, an RPDO deadline and 0x6007 = quick stop it stops by itself.
namespace {
// Node 1 in profile velocity, started and driven at 20000 by a master that sends its heartbeat;
// with `failsafe` its heartbeat consumer, RPDO deadline and quick stop on communication loss set.
void drive_with_master(Bus& b, bool failsafe) {
  canopen::SdoClient sdo(b.master, 1);
  auto write = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    ASSERT_EQ(sdo.write(index, sub, v, size, b.clock.now()), hal::Status::Ok);
    b.cycle(&sdo);
    ASSERT_EQ(sdo.state(), canopen::SdoClient::State::Done) << std::hex << index;
  };
  write(0x6060, 0, 3, 1);  // profile velocity: without a mode the drive does not move
  if (failsafe) {
    write(0x1016, 1, 0x007F0000u | 150, 4);  // consume node 127's heartbeat, 150 ms
    write(0x1403, 5, 100, 2);                // RPDO4's deadline 100 ms
    write(0x6007, 0, 3, 2);                  // communication loss: quick stop
    write(0x605A, 0, 6, 2);                  // and stay in quick stop active
  }
  b.frame(0x000, {0x01, 0x01});
  canopen::PowerStateMachine psm;
  for (int i = 0; i < 50; ++i) {
    b.frame(0x77F, {0x05});  // the master's heartbeat
    b.cycle();
    b.rpdo(1, psm.next(canopen::decode_statusword(b.statusword), canopen::PowerStateMachine::Target::Enabled), 20000);
  }
}
}  // namespace

TEST(Cia402DriveTwin, SilentMasterStopsTheMotorOnlyWithTheFailSafeObjects) {
  for (bool failsafe : {false, true}) {
    Bus b;
    drive_with_master(b, failsafe);
    if (HasFatalFailure()) return;
    ASSERT_EQ(b.twin->velocity(1), 20000);
    for (int i = 0; i < 100; ++i) {  // the master is gone for a second
      b.clock.advance_to(b.clock.now() + 10 * hal::kNsPerMs);
      b.twin->step(b.clock.now());
    }
    EXPECT_EQ(b.twin->velocity(1), failsafe ? 0 : 20000) << (failsafe ? "with" : "without") << " the fail-safe objects";
    EXPECT_EQ(b.twin->communication_losses(1), failsafe ? 1 : 0);
  }
}

// A twin process that was itself not running (a loaded or frozen PC) could not watch the bus: the
// time it skipped does not count as the master's silence; silence it was awake for still does.
TEST(Cia402DriveTwin, TimeTheTwinWasNotRunningIsNotTheMastersSilence) {
  Bus b;
  drive_with_master(b, /*failsafe=*/true);
  if (HasFatalFailure()) return;
  ASSERT_EQ(b.twin->velocity(1), 20000);
  // Descheduled for half a second right after the master's last frames: forgiven.
  b.clock.advance_to(b.clock.now() + 500 * hal::kNsPerMs);
  b.twin->skip_unobserved(499 * hal::kNsPerMs);
  b.twin->step(b.clock.now());
  EXPECT_EQ(b.twin->communication_losses(1), 0);
  EXPECT_EQ(b.twin->velocity(1), 20000);
  EXPECT_EQ(b.twin->own_stalls(), 1u);
  // Awake, and the master silent beyond its heartbeat and RPDO deadlines: lost.
  for (int i = 0; i < 30; ++i) {
    b.clock.advance_to(b.clock.now() + 10 * hal::kNsPerMs);
    b.twin->step(b.clock.now());
  }
  EXPECT_EQ(b.twin->communication_losses(1), 1);
  EXPECT_EQ(b.twin->velocity(1), 0);
}
