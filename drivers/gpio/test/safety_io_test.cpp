// The safety lines on the emulated GPIO chip.
#include "drivers/gpio/safety_io.hpp"

#include <gtest/gtest.h>

#include "drivers/gpio/emulated_lines.hpp"

using namespace robot;
using namespace robot::drivers::gpio;

namespace {
struct Rig {
  hal::SimClock clock{1'000'000};
  EmulatedLines lines;
  SafetyIo io;
  Rig(bool estop_level_at_start = true) : io(SafetyIoParams{}, lines, clock) {
    lines.add_line("ESTOP", estop_level_at_start);  // high = chain closed = not pressed
    lines.add_line("MOTOR_EN", false);
  }
  bool pressed() {
    hal::DigitalInputs di;
    EXPECT_EQ(io.read(di), hal::Status::Ok);
    return di.estop_pressed;
  }
  void ms(int n) { clock.advance_to(clock.now() + n * hal::kNsPerMs); }
};
}  // namespace

TEST(SafetyIo, ReadsTheLevelRightAfterTheRequest) {
  Rig pressed_at_start(false);
  ASSERT_EQ(pressed_at_start.io.configure(), hal::Status::Ok);
  ASSERT_EQ(pressed_at_start.io.activate(), hal::Status::Ok);
  EXPECT_TRUE(pressed_at_start.pressed());
  Rig released(true);
  ASSERT_EQ(released.io.configure(), hal::Status::Ok);
  ASSERT_EQ(released.io.activate(), hal::Status::Ok);
  EXPECT_FALSE(released.pressed());
  EXPECT_FALSE(released.lines.output_level("MOTOR_EN"));  // motors stay off until asked
}

TEST(SafetyIo, PressCountsAtOnceReleaseOnlyWhenStable) {
  Rig r;
  ASSERT_EQ(r.io.configure(), hal::Status::Ok);
  ASSERT_EQ(r.io.activate(), hal::Status::Ok);
  ASSERT_FALSE(r.pressed());
  r.lines.set_input("ESTOP", false);  // pressed
  EXPECT_TRUE(r.pressed());           // on the very next read
  // A bouncy release: released, pressed, released within a few ms.
  r.lines.set_input("ESTOP", true);
  r.ms(3);
  EXPECT_TRUE(r.pressed());
  r.lines.set_input("ESTOP", false);
  r.lines.set_input("ESTOP", true);
  r.ms(10);
  EXPECT_TRUE(r.pressed());  // the last release is seen now: it has to last 20 ms from here
  r.ms(15);
  EXPECT_TRUE(r.pressed());
  r.ms(6);
  EXPECT_FALSE(r.pressed());
  EXPECT_EQ(r.io.counters()[0].get(), 1u);
}

TEST(SafetyIo, MotorEnableIsRefusedWhilePressedAndDroppedOnDeactivate) {
  Rig r;
  ASSERT_EQ(r.io.configure(), hal::Status::Ok);
  ASSERT_EQ(r.io.activate(), hal::Status::Ok);
  r.pressed();
  ASSERT_EQ(r.io.set_motor_enable(true), hal::Status::Ok);
  EXPECT_TRUE(r.lines.output_level("MOTOR_EN"));
  r.lines.set_input("ESTOP", false);
  r.pressed();
  r.io.set_motor_enable(true);
  EXPECT_FALSE(r.lines.output_level("MOTOR_EN"));
  r.io.deactivate();
  EXPECT_FALSE(r.lines.output_level("MOTOR_EN"));
}

TEST(SafetyIo, MissingLinesAreUnavailable) {
  hal::SimClock clock;
  EmulatedLines lines;
  lines.add_line("MOTOR_EN");
  SafetyIo io(SafetyIoParams{}, lines, clock);
  EXPECT_EQ(io.configure(), hal::Status::Unavailable);
  EXPECT_EQ(io.activate(), hal::Status::NotConfigured);
}
