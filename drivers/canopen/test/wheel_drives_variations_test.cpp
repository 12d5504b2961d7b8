// The wheel-drive master against what real drives do differently from the drive it was written
// for: another device at the node ID, a mode that takes time (or never comes), PDOs left on by
// the factory, COB-ID flags the drive insists on, a slow NMT, a reboot during the set-up.
#include <gtest/gtest.h>

#include <string>

#include "drivers/canopen/test/drive_rig.hpp"

using namespace robot;
using robot::test::Rig;
using C = drivers::canopen::WheelDrives::Counter;

TEST(WheelDrivesVariations, AnotherDeviceAtTheNodeIdIsRefusedNamingBothIdentities) {
  Rig r;
  r.twin->set_identity(2, 0x000000AB, 0x00001234);
  r.start();
  EXPECT_FALSE(r.drives->enabled());
  ASSERT_NE(r.drives->refusal(), nullptr);
  const std::string why = r.drives->refusal();
  EXPECT_NE(why.find("CAN node 2 (right drive)"), std::string::npos) << why;
  EXPECT_NE(why.find("vendor_id 0x000000ab product_code 0x00001234"), std::string::npos) << why;
  EXPECT_NE(why.find("expects vendor_id 0x52425444 product_code 0x00000402"), std::string::npos) << why;
  EXPECT_EQ(r.count(C::WrongDevice), 1u);
  r.cycles(300, 1.0, 1.0);  // for good: no retry, nothing commanded
  EXPECT_EQ(r.count(C::WrongDevice), 1u);
  EXPECT_EQ(r.twin->nmt_state(2), 0x7F);
  EXPECT_EQ(r.twin->nmt_state(1), 0x7F);
  EXPECT_EQ(r.twin->target_velocity(1), 0);
}

TEST(WheelDrivesVariations, TheRightIdentityIsNoRefusal) {
  Rig r;
  r.start();
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_EQ(r.drives->refusal(), nullptr);
  EXPECT_EQ(r.count(C::WrongDevice), 0u);
}

TEST(WheelDrivesVariations, TheModeIsReadBackAndWaitedFor) {
  Rig r;
  r.twin->set_mode_switch(1, 120);  // 0x6061 shows the new mode 120 ms late
  r.start();
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_EQ(r.count(C::ModeMismatch), 0u);
  EXPECT_EQ(r.count(C::SdoErrors), 0u);
  r.cycles(50, 2.0, 2.0);
  EXPECT_NEAR(r.ws.velocity_radps[0], 2.0, 0.01);
}

TEST(WheelDrivesVariations, ADriveThatNeverTakesTheModeIsNotEnabled) {
  Rig r;
  r.twin->set_mode_switch(2, 0, /*follows=*/false);
  r.start();
  r.cycles(200, 1.0, 1.0);
  EXPECT_FALSE(r.drives->enabled());
  EXPECT_FALSE(r.drives->fault_latched());  // retried, as a refused write is
  EXPECT_GE(r.count(C::ModeMismatch), 2u);
  EXPECT_EQ(r.twin->target_velocity(1), 0);
  r.twin->set_mode_switch(2, 0, true);
  r.cycles(200, 1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
}

TEST(WheelDrivesVariations, PdosItDoesNotUseAreSwitchedOffAndFlagsKept) {
  Rig r;
  r.start();
  ASSERT_TRUE(r.drives->enabled());
  for (std::uint8_t node : {1, 2}) {
    for (int i = 1; i < 4; ++i) EXPECT_NE(r.twin->rpdo_cob_id(node, i) & 0x80000000u, 0u) << "RPDO" << i + 1;
    for (int i = 2; i < 4; ++i) EXPECT_NE(r.twin->tpdo_cob_id(node, i) & 0x80000000u, 0u) << "TPDO" << i + 1;
    EXPECT_EQ(r.twin->rpdo_cob_id(node, 0), 0x200u + node);
    EXPECT_EQ(r.twin->tpdo_cob_id(node, 0), 0x40000180u + node);  // "no RTR" kept: the drive insists
    EXPECT_EQ(r.twin->tpdo_cob_id(node, 1), 0x40000280u + node);
  }
  EXPECT_EQ(r.count(C::SdoErrors), 0u);
}

TEST(WheelDrivesVariations, SdosWaitForTheNodeToReportPreOperational) {
  Rig r;
  // The drives were left stopped (a previous robotd's clean stop) and take 40 ms over an NMT
  // command: an SDO sent with the NMT command would meet a stopped node and get no answer.
  drivers::socketcan::CanFrame stop;
  stop.id = 0x000;
  stop.dlc = 2;
  stop.data[0] = 0x02;
  ASSERT_EQ(r.bus.write(stop), hal::Status::Ok);
  r.twin->step(r.clock.now());
  ASSERT_EQ(r.twin->nmt_state(1), 0x04);
  r.twin->set_nmt_delay(1, 40);
  r.twin->set_nmt_delay(2, 40);
  const int n = r.start();
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_EQ(r.count(C::SdoErrors), 0u);  // not one request lost
  EXPECT_LT(n, 100);                      // no retry a second later either
}

TEST(WheelDrivesVariations, ANodeThatBootsDuringTheSetUpIsSetUpFromTheStart) {
  Rig r;
  ASSERT_EQ(r.drives->configure(), hal::Status::Ok);
  ASSERT_EQ(r.drives->activate(), hal::Status::Ok);
  r.cycles(30, 0, 0);  // part-way through the mapping
  ASSERT_FALSE(r.drives->running());
  r.twin->reboot(1);  // factory mapping again
  r.cycles(150, 1.0, 1.0);
  EXPECT_TRUE(r.drives->enabled());
  EXPECT_FALSE(r.drives->fault_latched());
  EXPECT_EQ(r.twin->tpdo_mapping(1, 0), (std::vector<std::uint32_t>{0x60410010, 0x60640020}));
  EXPECT_EQ(r.twin->tpdo_mapping(1, 1), (std::vector<std::uint32_t>{0x606C0020}));
  EXPECT_NE(r.twin->tpdo_cob_id(1, 2) & 0x80000000u, 0u);
  EXPECT_EQ(r.twin->mode_display(1), 3);
  EXPECT_NEAR(r.ws.velocity_radps[0], 1.0, 0.01);
}
