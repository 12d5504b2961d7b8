#include "drivers/canopen/cia402.hpp"

#include <gtest/gtest.h>

using namespace robot::drivers::canopen;

TEST(Cia402, DecodesStatuswordsFromTheStandardsTable) {
  EXPECT_EQ(decode_statusword(0x0000), DriveState::NotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250), DriveState::SwitchOnDisabled);  // with "remote" and voltage bits set
  EXPECT_EQ(decode_statusword(0x0231), DriveState::ReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), DriveState::SwitchedOn);
  EXPECT_EQ(decode_statusword(0x0637), DriveState::OperationEnabled);  // target reached + remote
  EXPECT_EQ(decode_statusword(0x0217), DriveState::QuickStopActive);
  EXPECT_EQ(decode_statusword(0x021F), DriveState::FaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0218), DriveState::Fault);
}

TEST(Cia402, WalksAnIdealDriveToOperationEnabled) {
  // A drive that obeys each controlword at once, as the standard's transitions 2, 3, 4 describe.
  auto respond = [](DriveState s, std::uint16_t cw) {
    if ((cw & 0x0087) == 0x0006) return s == DriveState::SwitchOnDisabled || s == DriveState::SwitchedOn || s == DriveState::OperationEnabled ? DriveState::ReadyToSwitchOn : s;
    if ((cw & 0x008F) == 0x0007) return s == DriveState::ReadyToSwitchOn ? DriveState::SwitchedOn : s;
    if ((cw & 0x008F) == 0x000F) return s == DriveState::SwitchedOn ? DriveState::OperationEnabled : s;
    return s;
  };
  PowerStateMachine m;
  DriveState s = DriveState::SwitchOnDisabled;
  for (int i = 0; i < 5; ++i) s = respond(s, m.next(s, PowerStateMachine::Target::Enabled));
  EXPECT_EQ(s, DriveState::OperationEnabled);
  EXPECT_EQ(m.next(s, PowerStateMachine::Target::Enabled), controlword::kEnableOperation);  // hold
  EXPECT_EQ(m.next(s, PowerStateMachine::Target::QuickStop), controlword::kQuickStop);
}

TEST(Cia402, FaultResetIsARisingEdge) {
  PowerStateMachine m;
  const std::uint16_t a = m.next(DriveState::Fault, PowerStateMachine::Target::Enabled);
  const std::uint16_t b = m.next(DriveState::Fault, PowerStateMachine::Target::Enabled);
  EXPECT_NE(a & 0x80, b & 0x80);  // alternates, so the drive sees an edge
  EXPECT_TRUE(((a | b) & 0x80) != 0);
  EXPECT_EQ(m.next(DriveState::SwitchOnDisabled, PowerStateMachine::Target::Enabled), controlword::kShutdown);
}
