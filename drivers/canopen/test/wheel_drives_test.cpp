// The wheel-drive master against two CiA 402 drive twins on a socketpair bus.
#include "drivers/canopen/wheel_drives.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>

#include <cmath>
#include <memory>

#include "drivers/canopen/test/drive_rig.hpp"

using namespace robot;
using namespace robot::drivers;
using C = canopen::WheelDrives::Counter;
using robot::test::Rig;


TEST(WheelDrives, StartsUpEnablesAndDrivesBothWheels) {
  Rig r;
  const int startup_cycles = r.start();
  ASSERT_TRUE(r.drives->enabled());
  // One SDO round trip per cycle, both drives in step: ~44 requests, and the NMT states'
  // heartbeats (pre-operational, operational) awaited.
  EXPECT_LT(startup_cycles, 60);
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_EQ(r.twin->nmt_state(1), 0x05);
  // 1 rad/s on both wheels: 4096 x 20 / (2 pi) counts/s, opposite signs on the mirrored motors.
  r.cycles(1, 1.0, 1.0);
  const double expect = 4096.0 * 20.0 / (2 * M_PI);
  EXPECT_NEAR(r.twin->target_velocity(1), expect, 1.0);
  EXPECT_NEAR(r.twin->target_velocity(2), -expect, 1.0);
  const double p0 = r.ws.position_rad[0];
  r.cycles(100, 1.0, 1.0);  // one second
  EXPECT_NEAR(r.ws.position_rad[0] - p0, 1.0, 0.03);
  EXPECT_NEAR(r.ws.position_rad[1] - p0, 1.0, 0.03);  // the sign flip puts both wheels forward
  EXPECT_GT(r.count(C::SyncSent), 100u);
  EXPECT_EQ(r.count(C::TpdoMissed), 0u);
}

TEST(WheelDrives, EmcyStopsWithinTwoCyclesAndLatchesUntilRecovery) {
  Rig r;
  r.start(1.0, 1.0);
  ASSERT_TRUE(r.drives->enabled());
  r.twin->inject_fault(2, 0x2310);
  r.cycles(2, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_TRUE(r.ws.fault);
  EXPECT_EQ(r.drives->last_emcy_code(), 0x2310);
  EXPECT_EQ(r.twin->target_velocity(1), 0);  // quick stop on the healthy drive too
  r.cycles(20, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());  // latched: no silent re-enable
  ASSERT_TRUE(r.drives->request_recovery());
  r.cycles(30, 0.0, 0.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.ws.fault);
  EXPECT_EQ(r.count(C::Recoveries), 1u);
}

TEST(WheelDrives, MissingHeartbeatMeansQuickStop) {
  Rig r;
  r.start(1.0, 1.0);
  ASSERT_FALSE(r.drives->fault_latched());
  r.twin->silence_heartbeat(1, true);
  r.cycles(40, 1.0, 1.0);  // 0.4 s > the 0.3 s timeout
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_GE(r.count(C::HeartbeatTimeouts), 1u);
  EXPECT_FALSE(r.drives->request_recovery());  // the node is still silent
  r.twin->silence_heartbeat(1, false);
  r.cycles(20, 0, 0);
  EXPECT_TRUE(r.drives->request_recovery());
}

TEST(WheelDrives, MapsItsPdosOverSdoAtStartUp) {
  Rig r;
  // Scramble the twin's mapping first, as a drive with someone else's configuration would have it:
  // TPDO1 carries velocity only, TPDO2 is invalid. The master must put its own mapping in place.
  r.twin->set_tpdo_mapping(1, 0, {0x606C0020});
  r.twin->set_tpdo_mapping(1, 1, {});
  r.start();
  ASSERT_TRUE(r.drives->enabled());
  for (std::uint8_t node : {1, 2}) {
    EXPECT_EQ(r.twin->tpdo_mapping(node, 0), (std::vector<std::uint32_t>{0x60410010, 0x60640020}));
    EXPECT_EQ(r.twin->tpdo_mapping(node, 1), (std::vector<std::uint32_t>{0x606C0020}));
    EXPECT_EQ(r.twin->rpdo_mapping(node), (std::vector<std::uint32_t>{0x60400010, 0x60FF0020}));
  }
  r.cycles(50, 2.0, 2.0);
  EXPECT_NEAR(r.ws.velocity_radps[0], 2.0, 0.01);  // TPDO2 decoded through the new mapping
  EXPECT_EQ(r.count(C::SdoErrors), 0u);
}

TEST(WheelDrives, BusOffStopsAndRecoversAfterTheRestart) {
  Rig r;
  r.start(1.0, 1.0);
  r.cycles(10, 1.0, 1.0);
  ASSERT_FALSE(r.drives->fault_latched());
  r.twin->inject_bus_off();
  r.cycles(1, 1.0, 1.0);
  EXPECT_TRUE(r.drives->fault_latched());
  EXPECT_EQ(r.bus.bus_state(), socketcan::BusState::BusOff);
  EXPECT_GE(r.count(C::BusOff), 1u);
  EXPECT_FALSE(r.drives->request_recovery());  // still bus-off
  // While off the bus the drives hear nothing: their own RPDO/heartbeat watchdogs stop the
  // motors (here: the twin's power stays, but no command reaches it).
  r.cycles(5, 1.0, 1.0);
  r.twin->bus_restart();
  r.cycles(2, 0.0, 0.0);
  EXPECT_NE(r.bus.bus_state(), socketcan::BusState::BusOff);
  ASSERT_TRUE(r.drives->request_recovery());
  r.cycles(30, 1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.ws.fault);
  EXPECT_GT(r.twin->target_velocity(1), 0);
}

TEST(WheelDrives, ARefusedSetUpWriteIsCountedAndRetried) {
  Rig r;
  r.twin->refuse_object(2, 0x6060);  // this drive has no profile velocity mode
  EXPECT_EQ(r.drives->configure(), hal::Status::Ok);
  EXPECT_EQ(r.drives->activate(), hal::Status::Ok);
  r.cycles(150, 0, 0);  // 1.5 s: the first attempt and one retry a second later
  EXPECT_FALSE(r.drives->enabled());
  EXPECT_TRUE(r.drives->configuring());
  EXPECT_FALSE(r.drives->fault_latched());  // never enabled, so nothing to latch: it keeps trying
  EXPECT_EQ(r.drives->last_sdo_abort(), 0x06090030u);  // value range of parameter exceeded
  EXPECT_EQ(r.count(C::SdoErrors), 2u);
  r.twin->refuse_object(2, 0);
  r.cycles(120, 0, 0);  // the next retry succeeds, with no recovery request
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.drives->fault_latched());
}
