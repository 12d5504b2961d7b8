// What the drives do without their master, and how the master brings them back: the fail-safe
// objects written at start-up, fault classes, operator resets, reboots and slow boots.
#include <gtest/gtest.h>

#include <cmath>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "drivers/canopen/test/drive_rig.hpp"

using namespace robot;
using robot::test::Rig;
using C = drivers::canopen::WheelDrives::Counter;

namespace {
// 1 rad/s of wheel in motor counts/s (4096 counts per motor turn, gear 20).
constexpr double kCountsPerRad = 4096.0 * 20.0 / (2 * M_PI);

// Steps only the twins (the master is dead) for n ms; returns the first ms at which both motors
// stand still, or -1.
int twins_alone_until_standstill(Rig& r, int ms) {
  for (int i = 1; i <= ms; ++i) {
    r.clock.advance_to(r.clock.now() + hal::kNsPerMs);
    r.twin->step(r.clock.now());
    if (r.twin->velocity(1) == 0 && r.twin->velocity(2) == 0) return i;
  }
  return -1;
}
}  // namespace

TEST(WheelDrivesFailSafe, DrivesStopByThemselvesWhenTheMasterFallsSilent) {
  Rig r;
  r.start();
  r.cycles(100, 5.0, 5.0);  // 0.5 m/s on 0.1 m wheels
  ASSERT_NEAR(r.twin->velocity(1), 5.0 * kCountsPerRad, 2.0);
  // The master dies: no RPDO, no SYNC, no heartbeat. RPDO deadline 0.1 s, then quick stop at
  // 40 rad/s^2 from 5 rad/s: 0.125 s. Standstill by 0.25 s.
  const int ms = twins_alone_until_standstill(r, 1000);
  EXPECT_GT(ms, 100);  // not before the deadline: the drives cannot tell silence from a slow cycle
  EXPECT_LE(ms, 250);
  EXPECT_GE(r.twin->communication_losses(1), 1);
  EXPECT_GE(r.twin->communication_losses(2), 1);
  EXPECT_FALSE(r.twin->enabled(1));
}

TEST(WheelDrivesFailSafe, SlowlyBootingDriveIsSetUpOnceItAnswersWithoutARestart) {
  Rig r;
  r.twin->set_powered(2, false);  // drive 2 still booting: no SDO answers, no heartbeat
  ASSERT_EQ(r.drives->configure(), hal::Status::Ok);
  ASSERT_EQ(r.drives->activate(), hal::Status::Ok);
  r.cycles(300, 1.0, 1.0);  // 3 s of SDO timeouts
  EXPECT_FALSE(r.drives->enabled());
  EXPECT_FALSE(r.drives->fault_latched());  // transient: retried, not latched
  EXPECT_GE(r.count(C::SdoErrors), 2u);
  EXPECT_EQ(r.count(C::HeartbeatTimeouts), 0u);  // a drive still booting is not a lost drive
  r.twin->set_powered(2, true);
  r.cycles(200, 1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.ws.fault);
  EXPECT_NEAR(r.twin->target_velocity(1), kCountsPerRad, 1.0);
}

TEST(WheelDrivesFailSafe, WarningEmcyIsCountedAndDoesNotStop) {
  Rig r;
  r.start(1.0, 1.0);
  r.twin->inject_warning(1, 0x4210);  // temperature warning, error register 0
  r.cycles(5, 1.0, 1.0);
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_EQ(r.count(C::EmcyWarnings), 1u);
  EXPECT_EQ(r.count(C::Emcy), 0u);
  EXPECT_NEAR(r.twin->target_velocity(1), kCountsPerRad, 1.0);
}

TEST(WheelDrivesFailSafe, FaultWhoseCauseRemainsIsNotClearedByAReset) {
  Rig r;
  r.start(1.0, 1.0);
  r.twin->inject_fault(1, 0x2310, /*held=*/true);
  r.cycles(2, 1.0, 1.0);
  ASSERT_TRUE(r.drives->fault_latched());
  ++r.resets;  // operator reset while the drive still has its over-current
  r.cycles(100, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());  // the drive refused its fault reset: latched again
  EXPECT_FALSE(r.drives->enabled());
  EXPECT_EQ(r.twin->target_velocity(2), 0);
  r.twin->release_fault(1);
  r.cycles(10, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());  // the cause went, but nobody asked: still latched
  ++r.resets;
  r.cycles(60, 1.0, 1.0);
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_NEAR(r.twin->target_velocity(1), kCountsPerRad, 1.0);
}

TEST(WheelDrivesFailSafe, RebootedDriveIsSetUpAgainAndWaitsForTheOperator) {
  Rig r;
  r.start(1.0, 1.0);
  r.cycles(50, 1.0, 1.0);
  const double before = r.ws.position_rad[0];
  r.twin->reboot(1);  // power glitch: factory mapping, pre-operational, encoder from zero
  r.cycles(3, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_EQ(r.count(C::NodeReboots), 1u);
  r.cycles(100, 1.0, 1.0);  // the set-up runs again by itself
  EXPECT_EQ(r.twin->nmt_state(1), 0x05);
  // The whole set-up again, mapping included: the reboot brought the factory PDOs back.
  EXPECT_EQ(r.twin->rpdo_mapping(1), (std::vector<std::uint32_t>{0x60400010, 0x60FF0020}));
  EXPECT_EQ(r.twin->tpdo_mapping(1, 0), (std::vector<std::uint32_t>{0x60410010, 0x60640020}));
  EXPECT_NE(r.twin->tpdo_cob_id(1, 3) & 0x80000000u, 0u);
  EXPECT_NE(r.twin->rpdo_cob_id(1, 3) & 0x80000000u, 0u);
  EXPECT_EQ(r.twin->mode_display(1), 3);
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_EQ(r.twin->target_velocity(1), 0);
  ++r.resets;
  r.cycles(60, 1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_NEAR(r.twin->target_velocity(1), kCountsPerRad, 1.0);
  // The odometry did not jump with the restarted encoder count.
  EXPECT_LT(std::abs(r.ws.position_rad[0] - before), 2.5);
}

TEST(WheelDrivesFailSafe, NmtReachesOurNodesOnly) {
  Rig r({1, 2, 3});  // node 3: another device on the bus
  r.start();
  EXPECT_EQ(r.twin->nmt_state(1), 0x05);
  EXPECT_EQ(r.twin->nmt_state(3), 0x7F);  // not started by us
  r.drives->deactivate();
  r.twin->step(r.clock.now());
  EXPECT_EQ(r.twin->nmt_state(1), 0x04);
  EXPECT_EQ(r.twin->nmt_state(3), 0x7F);  // not stopped either
}

TEST(WheelDrivesFailSafe, ResetRequestIsRefusedWhileADriveIsLost) {
  Rig r;
  r.start(1.0, 1.0);
  r.twin->silence_heartbeat(2, true);
  r.cycles(40, 1.0, 1.0);
  ASSERT_TRUE(r.drives->fault_latched());
  ++r.resets;
  r.cycles(5, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_EQ(r.count(C::RecoveriesRefused), 1u);
}

TEST(WheelDrivesFailSafe, ARestartedMasterFindsTheDrivesStoppedAndWaitsForTheOperator) {
  Rig r;
  r.start();
  r.cycles(100, 5.0, 5.0);
  ASSERT_GT(twins_alone_until_standstill(r, 1000), 0);  // robotd died; the drives stopped themselves
  // robotd restarts (systemd's Restart=on-failure): a new master on the same bus.
  r.drives = std::make_unique<drivers::canopen::WheelDrives>(drivers::canopen::WheelDriveParams{}, r.bus, r.clock);
  ASSERT_EQ(r.drives->configure(), hal::Status::Ok);
  ASSERT_EQ(r.drives->activate(), hal::Status::Ok);
  r.cycles(200, 5.0, 5.0);
  EXPECT_TRUE(r.drives->fault_latched());  // it does not drive off by itself
  EXPECT_EQ(r.count(C::FoundStopped), 2u);  // both drives
  EXPECT_EQ(r.twin->velocity(1), 0);
  ++r.resets;
  r.cycles(60, 5.0, 5.0);
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_NEAR(r.twin->target_velocity(1), 5.0 * kCountsPerRad, 2.0);
}

TEST(WheelDrivesFailSafe, AfterACleanStopTheNextMasterDrivesWithoutAReset) {
  Rig r;
  r.start();
  r.cycles(100, 5.0, 5.0);
  // A clean stop: the twins keep running while robotd's deactivate brakes and switches them off.
  std::thread twins([&] {
    for (int i = 0; i < 80; ++i) {
      r.clock.advance_to(r.clock.now() + 10 * hal::kNsPerMs);
      r.twin->step(r.clock.now());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  r.drives->deactivate();
  twins.join();
  EXPECT_EQ(r.twin->velocity(1), 0);
  EXPECT_FALSE(r.twin->enabled(1));
  r.drives = std::make_unique<drivers::canopen::WheelDrives>(drivers::canopen::WheelDriveParams{}, r.bus, r.clock);
  r.start(1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_EQ(r.count(C::FoundStopped), 0u);
}
