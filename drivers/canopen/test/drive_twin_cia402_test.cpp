// The drive twin's CiA 402 side as strict as a real drive: every transition of the power state
// machine (the fault reaction included), the statusword bits, modes validated against 0x6502 and
// motion only in the mode selected, the error objects and EMCY 0x0000 after a fault reset.
#include <gtest/gtest.h>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/test/twin_wire.hpp"

using robot::test::TwinWire;
using robot::drivers::canopen::DriveState;
using robot::drivers::canopen::decode_statusword;

namespace {
DriveState state(TwinWire& w) { return decode_statusword(w.statusword(1)); }
void cw(TwinWire& w, std::uint16_t v) {
  ASSERT_EQ(w.write(1, 0x6040, 0, v, 2), 0u);
  w.step();
}
}  // namespace

TEST(DriveTwinCia402, EveryPowerTransition) {
  TwinWire w;
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);  // 1: after initialisation, by itself
  cw(w, 0x06);
  EXPECT_EQ(state(w), DriveState::ReadyToSwitchOn);  // 2
  cw(w, 0x00);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);  // 7: disable voltage from ready to switch on
  cw(w, 0x06);
  cw(w, 0x0F);
  EXPECT_EQ(state(w), DriveState::OperationEnabled);  // 3 + 4: enable operation from ready to switch on
  EXPECT_EQ(w.statusword(1) & 0x10, 0x10);           // voltage enabled
  cw(w, 0x07);
  EXPECT_EQ(state(w), DriveState::SwitchedOn);  // 5
  EXPECT_EQ(w.statusword(1) & 0x10, 0x00);
  cw(w, 0x06);
  EXPECT_EQ(state(w), DriveState::ReadyToSwitchOn);  // 6
  cw(w, 0x07);
  cw(w, 0x00);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);  // 10: disable voltage from switched on
  cw(w, 0x06);
  cw(w, 0x07);
  cw(w, 0x02);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);  // 10: quick stop from switched on
  cw(w, 0x06);
  cw(w, 0x0F);
  cw(w, 0x06);
  EXPECT_EQ(state(w), DriveState::ReadyToSwitchOn);  // 8
  cw(w, 0x0F);
  cw(w, 0x00);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);  // 9
}

TEST(DriveTwinCia402, QuickStopEndsAsTheQuickStopOptionSays) {
  TwinWire w;
  // Factory option 2: quick-stop ramp, then switch on disabled by itself (12).
  cw(w, 0x06);
  cw(w, 0x0F);
  cw(w, 0x02);
  w.step();
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);
  // Option 6: stays in quick stop active until told; disable voltage leaves it (12), enable
  // operation returns to operation enabled (16).
  ASSERT_EQ(w.write(1, 0x605A, 0, 6, 2), 0u);
  cw(w, 0x06);
  cw(w, 0x0F);
  cw(w, 0x02);
  w.step();
  EXPECT_EQ(state(w), DriveState::QuickStopActive);
  EXPECT_EQ(w.statusword(1) & 0x20, 0x00);  // bit 5 low: quick stop active
  cw(w, 0x0F);
  EXPECT_EQ(state(w), DriveState::OperationEnabled);
  cw(w, 0x02);
  cw(w, 0x00);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);
  EXPECT_EQ(w.write(1, 0x605A, 0, 3, 2), 0x06090030u);  // current limit: not this drive
}

TEST(DriveTwinCia402, FaultReactionThenFaultThenResetWithEmcyNoError) {
  TwinWire w;
  ASSERT_EQ(w.write(1, 0x6060, 0, 3, 1), 0u);
  ASSERT_EQ(w.write(1, 0x6085, 0, 10000, 4), 0u);  // braking 10000 counts/s^2
  w.nmt(0x01, 1);
  cw(w, 0x06);
  cw(w, 0x0F);
  ASSERT_EQ(w.write(1, 0x60FF, 0, 2000, 4), 0u);
  w.step();
  ASSERT_EQ(w.twin->velocity(1), 2000);
  w.clear();
  w.twin->inject_fault(1, 0x2310);
  w.step(10);
  EXPECT_EQ(state(w), DriveState::FaultReactionActive);  // 13: braking
  EXPECT_EQ(w.statusword(1) & 0x1F, 0x1F);
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x603F, 0, &v), 0u);
  EXPECT_EQ(v, 0x2310u);
  EXPECT_EQ(w.read(1, 0x1001, 0, &v), 0u);
  EXPECT_EQ(v & 1u, 1u);
  for (int i = 0; i < 30; ++i) w.step(10);
  EXPECT_EQ(state(w), DriveState::Fault);  // 14: once stopped
  EXPECT_EQ(w.twin->velocity(1), 0);
  cw(w, 0x80);  // 15: fault reset
  const auto e = w.frames(0x081);
  EXPECT_EQ(state(w), DriveState::SwitchOnDisabled);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].data[0] | e[0].data[1] << 8, 0x0000);  // error reset / no error
  EXPECT_EQ(e[0].data[2], 0x00);
  EXPECT_EQ(w.read(1, 0x603F, 0, &v), 0u);
  EXPECT_EQ(v, 0u);
}

TEST(DriveTwinCia402, UnsupportedModesAreRefusedAndTheMotorMovesOnlyInTheModeSelected) {
  TwinWire w;
  EXPECT_EQ(w.write(1, 0x6060, 0, 1, 1), 0x06090030u);  // profile position: not in 0x6502
  EXPECT_EQ(w.write(1, 0x6060, 0, 0xFA, 1), 0x06090030u);  // a manufacturer's mode
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 0u);  // no mode yet
  w.nmt(0x01, 1);
  cw(w, 0x06);
  cw(w, 0x0F);
  ASSERT_EQ(state(w), DriveState::OperationEnabled);
  ASSERT_EQ(w.write(1, 0x60FF, 0, 3000, 4), 0u);
  for (int i = 0; i < 10; ++i) w.step();
  EXPECT_EQ(w.twin->velocity(1), 0);  // enabled, but in no velocity mode
  ASSERT_EQ(w.write(1, 0x6060, 0, 3, 1), 0u);
  for (int i = 0; i < 10; ++i) w.step();
  EXPECT_EQ(w.read(1, 0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 3u);
  EXPECT_EQ(w.twin->velocity(1), 3000);
}

TEST(DriveTwinCia402, ModeDisplayCanLagOrNeverFollow) {
  TwinWire w;
  w.twin->set_mode_switch(1, 50);
  ASSERT_EQ(w.write(1, 0x6060, 0, 3, 1), 0u);
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 0u);
  for (int i = 0; i < 6; ++i) w.step(10);
  EXPECT_EQ(w.read(1, 0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 3u);
  w.twin->set_mode_switch(1, 0, false);
  ASSERT_EQ(w.write(1, 0x6060, 0, 9, 1), 0u);
  for (int i = 0; i < 6; ++i) w.step(10);
  EXPECT_EQ(w.read(1, 0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 3u);
}

TEST(DriveTwinCia402, NmtStopWhileEnabledIsALostConnection) {
  TwinWire w;
  ASSERT_EQ(w.write(1, 0x6007, 0, 3, 2), 0u);  // quick stop
  ASSERT_EQ(w.write(1, 0x605A, 0, 6, 2), 0u);
  w.nmt(0x01, 1);
  cw(w, 0x06);
  cw(w, 0x0F);
  ASSERT_EQ(state(w), DriveState::OperationEnabled);
  w.nmt(0x02, 1);
  w.nmt(0x80, 1);
  EXPECT_EQ(state(w), DriveState::QuickStopActive);
}
