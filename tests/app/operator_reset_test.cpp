// The operator reset in the control loop: a latched e-stop or drive fault is cleared only by an
// explicit request (reset button edge, enable switch edge, external request) and only once the
// cause has gone; the motor-enable output follows.
#include <gtest/gtest.h>

#include <atomic>

#include "app/config/robot_config.hpp"
#include "app/robotd/control_loop.hpp"

using namespace robot;

namespace {
class FakeInputs final : public hal::DigitalInputDevice {
 public:
  const char* name() const noexcept override { return "fake_inputs"; }
  hal::Status configure() noexcept override { return hal::Status::Ok; }
  hal::Status activate() noexcept override { return hal::Status::Ok; }
  hal::Status deactivate() noexcept override { return hal::Status::Ok; }
  hal::DeviceState state() const noexcept override { return hal::DeviceState::Active; }
  std::span<const hal::NamedCounter> counters() const noexcept override { return {}; }
  hal::Status read(hal::DigitalInputs& out) noexcept override {
    if (fail) return hal::Status::Fault;
    out = now;
    return hal::Status::Ok;
  }
  hal::Status set_motor_enable(bool on) noexcept override {
    motor = on;
    ++motor_writes;
    return hal::Status::Ok;
  }
  hal::DigitalInputs now;
  bool fail = false;
  bool motor = false;
  int motor_writes = 0;
};

struct Rig {
  app::RobotConfig cfg;
  hal::SimClock clock{1'000'000'000};
  FakeInputs inputs;
  std::atomic<std::uint32_t> external{0};
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  std::unique_ptr<app::ControlLoop> loop;
  hal::BaseCommand cmd;
  app::ControlSnapshot snap;
  bool drive_fault = false;
  std::uint32_t seq = 0;
  Rig() {
    cfg = app::load_robot_config(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
    app::apply_scenario(cfg, ROBOT_SOURCE_DIR "/hal_sim/scenarios/square.yaml");
    loop = std::make_unique<app::ControlLoop>(cfg, wheels, commands, snapshots, &inputs, &external);
  }
  bool feedback = true;  // false: the base has gone silent (bus, drives or their power lost)
  void cycles(int n) {
    for (int i = 0; i < n; ++i) {
      clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
      hal::WheelState ws;
      ws.timestamp_ns = clock.now();
      ws.sequence = ++seq;
      ws.fault = drive_fault;
      if (feedback) wheels.publish(ws);
      loop->step(clock.now());
      commands.read(cmd);
      snapshots.read(snap);
    }
  }
  void press_reset() {
    inputs.now.reset_button = true;
    cycles(2);
    inputs.now.reset_button = false;
  }
};
}  // namespace

TEST(OperatorReset, EStopDropsMotorEnableAndOnlyAResetAfterReleaseRestoresIt) {
  Rig r;
  r.cycles(100);
  ASSERT_TRUE(r.cmd.enable);
  ASSERT_TRUE(r.inputs.motor);
  r.inputs.now.estop_pressed = true;
  r.cycles(1);
  EXPECT_FALSE(r.cmd.enable);
  EXPECT_FALSE(r.inputs.motor);  // dropped on the very cycle of the press
  r.press_reset();               // still pressed: refused after its second
  r.cycles(120);
  EXPECT_EQ(r.snap.resets_refused, 1u);
  EXPECT_STREQ(r.snap.last_reset_refusal, "estop_pressed");
  r.inputs.now.estop_pressed = false;
  r.cycles(200);  // released: nothing happens by itself
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::EStopLatched);
  EXPECT_FALSE(r.inputs.motor);
  EXPECT_FALSE(r.cmd.enable);
  r.press_reset();
  r.cycles(50);
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  EXPECT_TRUE(r.inputs.motor);
  EXPECT_TRUE(r.cmd.enable);  // the mission resumes
  EXPECT_EQ(r.snap.motor_enable_drops, 1u);
}

TEST(OperatorReset, AResetPressedWithTheEStopDoesNotCountWhenTheEStopIsReleased) {
  Rig r;
  r.cycles(100);
  r.inputs.now.estop_pressed = true;
  r.inputs.now.reset_button = true;  // pressed with the e-stop, held ...
  r.cycles(50);
  r.inputs.now.estop_pressed = false;  // ... until the e-stop is released (within the second)
  r.cycles(2);
  r.inputs.now.reset_button = false;
  r.cycles(150);
  EXPECT_EQ(r.snap.resets_accepted, 0u);
  EXPECT_EQ(r.snap.resets_refused, 1u);
  EXPECT_STREQ(r.snap.last_reset_refusal, "estop_pressed");
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::EStopLatched);
  EXPECT_FALSE(r.inputs.motor);
  r.press_reset();  // a deliberate reset after the release restarts it
  r.cycles(50);
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  EXPECT_TRUE(r.inputs.motor);
}

TEST(OperatorReset, DriveFaultTravelsToTheDrivesAndClearsWhenTheirFaultHasGone) {
  Rig r;
  r.cycles(100);
  const std::uint32_t before = r.cmd.fault_reset;
  r.drive_fault = true;
  r.cycles(5);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::DriveFaultLatched);
  EXPECT_FALSE(r.inputs.motor);
  r.external.fetch_add(1);  // `robot reset` while the drive still reports its fault
  r.cycles(150);
  EXPECT_EQ(r.cmd.fault_reset, before + 1);  // asked the drives
  EXPECT_EQ(r.snap.resets_refused, 1u);
  EXPECT_EQ(r.snap.external_resets_done, 1u);
  r.drive_fault = false;  // the drives cleared (they got the request); the supervisor still holds
  r.cycles(100);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::DriveFaultLatched);
  r.external.fetch_add(1);
  r.cycles(20);
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  EXPECT_EQ(r.snap.external_resets_done, 2u);
  EXPECT_TRUE(r.cmd.enable);
}

TEST(OperatorReset, WheelFeedbackGoneForASecondIsALatchedDriveFaultAGlitchIsNot) {
  Rig r;
  r.cycles(100);
  r.feedback = false;  // a glitch: held still, not latched
  r.cycles(20);
  EXPECT_NE(r.snap.safety_state, control::SafetyState::DriveFaultLatched);
  EXPECT_FALSE(r.cmd.enable);
  r.feedback = true;
  r.cycles(20);
  EXPECT_TRUE(r.cmd.enable);
  r.feedback = false;  // the bus is gone: nothing, not even a fault, comes back
  r.cycles(120);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::DriveFaultLatched);
  EXPECT_FALSE(r.inputs.motor);
  r.external.fetch_add(1);  // `robot reset` while the base is still silent
  r.cycles(150);
  EXPECT_EQ(r.snap.resets_refused, 1u);
  EXPECT_STREQ(r.snap.last_reset_refusal, "no_wheel_feedback");
  r.feedback = true;  // the drives answer again: the operator's reset is accepted
  r.cycles(20);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::DriveFaultLatched);
  r.external.fetch_add(1);
  r.cycles(20);
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  EXPECT_TRUE(r.cmd.enable);
}

TEST(OperatorReset, AHeldButtonOrAnUnreadableLineIsNotARequest) {
  Rig r;
  r.cycles(50);
  r.inputs.now.estop_pressed = true;
  r.cycles(2);
  r.inputs.now.estop_pressed = false;
  r.inputs.now.reset_button = true;  // held down from here on
  r.cycles(2);
  r.cycles(300);
  EXPECT_EQ(r.snap.resets_requested, 1u);  // one edge, one request
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  r.inputs.now.reset_button = false;
  r.inputs.now.estop_pressed = true;
  r.cycles(2);
  r.inputs.now.estop_pressed = false;
  r.inputs.now.enable_switch = true;
  r.inputs.fail = true;  // the lines cannot be read for a while: e-stop assumed, enable off
  r.cycles(20);
  EXPECT_FALSE(r.cmd.enable);
  r.inputs.fail = false;  // back: the enable switch reads high again, but that is no edge
  r.cycles(200);
  EXPECT_EQ(r.snap.resets_requested, 1u);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::EStopLatched);
}

TEST(OperatorReset, EnableSwitchOffHoldsWithoutLatchingAndItsRisingEdgeResets) {
  Rig r;
  r.cycles(100);
  r.inputs.now.enable_switch = false;
  r.cycles(5);
  EXPECT_FALSE(r.cmd.enable);
  EXPECT_FALSE(r.inputs.motor);
  EXPECT_EQ(r.snap.safety_state, control::SafetyState::Ok);  // held, not latched
  r.inputs.now.estop_pressed = true;
  r.cycles(2);
  r.inputs.now.estop_pressed = false;
  r.cycles(10);
  r.inputs.now.enable_switch = true;  // the operator turns the key on again: a reset request
  r.cycles(50);
  EXPECT_EQ(r.snap.resets_accepted, 1u);
  EXPECT_TRUE(r.cmd.enable);
}
