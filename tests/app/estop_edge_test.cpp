// An e-stop edge on the GPIO line stops the robot on the very next control cycle: the control loop
// reads the safety lines (SafetyIo over emulated GPIO lines, as in a HIL run) every cycle.
#include <gtest/gtest.h>

#include "app/config/robot_config.hpp"
#include "app/robotd/control_loop.hpp"
#include "drivers/gpio/emulated_lines.hpp"
#include "drivers/gpio/safety_io.hpp"

using namespace robot;

TEST(EStopEdge, ZeroCommandOnTheNextControlCycle) {
  app::RobotConfig cfg = app::load_robot_config(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  app::apply_scenario(cfg, ROBOT_SOURCE_DIR "/hal_sim/scenarios/square.yaml");
  hal::SimClock clock(1'000'000'000);
  drivers::gpio::EmulatedLines lines;
  lines.add_line("ESTOP", true);  // normally closed chain: high = released
  lines.add_line("MOTOR_EN");
  drivers::gpio::SafetyIo io(cfg.drivers.safety_io, lines, clock);
  ASSERT_EQ(io.configure(), hal::Status::Ok);
  ASSERT_EQ(io.activate(), hal::Status::Ok);

  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  app::ControlLoop loop(cfg, wheels, commands, snapshots, &io);
  hal::BaseCommand cmd;
  auto cycle = [&](int i) {
    clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
    hal::WheelState ws;
    ws.timestamp_ns = clock.now();
    ws.sequence = static_cast<std::uint32_t>(i + 1);
    wheels.publish(ws);  // standing still, fresh feedback every cycle
    loop.step(clock.now());
    EXPECT_TRUE(commands.read(cmd));
  };
  int i = 0;
  for (; i < 100; ++i) cycle(i);  // one second: the mission starts moving
  ASSERT_TRUE(cmd.enable);
  ASSERT_GT(cmd.wheel_rate_radps[0] + cmd.wheel_rate_radps[1], 0.05);

  lines.set_input("ESTOP", false);  // pressed, between two cycles
  cycle(i++);
  EXPECT_FALSE(cmd.enable);
  EXPECT_EQ(cmd.wheel_rate_radps[0], 0.0);
  EXPECT_EQ(cmd.wheel_rate_radps[1], 0.0);
  app::ControlSnapshot snap;
  ASSERT_TRUE(snapshots.read(snap));
  EXPECT_EQ(snap.safety_state, control::SafetyState::EStopLatched);
}
