#include "control/safety_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace robot::control;
using robot::hal::kNsPerMs;

namespace {
SafetySupervisor make() {
  SafetySupervisor s;
  SafetyLimits l;
  l.max_speed_mps = 1.0;
  l.max_yaw_rate_radps = 1.0;
  l.command_timeout_s = 0.1;
  s.configure(l);
  return s;
}
}  // namespace

TEST(SafetySupervisor, PassesFreshCommandsAndStopsStaleOnes) {
  SafetySupervisor s = make();
  EXPECT_FALSE(s.step(0, false, false).enable);  // nothing commanded yet
  s.on_command({0.5, 0.1}, 0);
  SafetyOutput o = s.step(50 * kNsPerMs, false, false);
  EXPECT_TRUE(o.enable);
  EXPECT_DOUBLE_EQ(o.command.linear_mps, 0.5);
  o = s.step(150 * kNsPerMs, false, false);
  EXPECT_FALSE(o.enable);
  EXPECT_EQ(o.command.linear_mps, 0.0);
  EXPECT_EQ(o.state, SafetyState::CommandTimeout);
  EXPECT_EQ(s.counters().timeouts, 1u);
}

TEST(SafetySupervisor, ClampsToLimits) {
  SafetySupervisor s = make();
  s.on_command({3.0, -5.0}, 0);
  const SafetyOutput o = s.step(0, false, false);
  EXPECT_TRUE(o.clamped);
  EXPECT_DOUBLE_EQ(o.command.linear_mps, 1.0);
  EXPECT_DOUBLE_EQ(o.command.angular_radps, -1.0);
}

TEST(SafetySupervisor, EStopLatchesUntilReleasedAndReset) {
  SafetySupervisor s = make();
  s.on_command({0.5, 0}, 0);
  EXPECT_TRUE(s.step(0, false, false).enable);
  EXPECT_EQ(s.step(kNsPerMs, true, false).state, SafetyState::EStopLatched);
  s.on_command({0.5, 0}, 2 * kNsPerMs);
  SafetyOutput o = s.step(2 * kNsPerMs, false, false);  // released, but latched
  EXPECT_FALSE(o.enable);
  EXPECT_EQ(o.state, SafetyState::EStopLatched);
  EXPECT_FALSE(s.request_reset(true, false));  // still pressed: refused
  EXPECT_TRUE(s.request_reset(false, false));
  EXPECT_FALSE(s.step(3 * kNsPerMs, false, false).enable);  // needs a fresh command after reset
  s.on_command({0.5, 0}, 4 * kNsPerMs);
  EXPECT_TRUE(s.step(4 * kNsPerMs, false, false).enable);
  EXPECT_EQ(s.counters().estops, 1u);
}

TEST(SafetySupervisor, DriveFaultLatches) {
  SafetySupervisor s = make();
  s.on_command({0.5, 0}, 0);
  EXPECT_EQ(s.step(0, false, true).state, SafetyState::DriveFaultLatched);
  s.on_command({0.5, 0}, kNsPerMs);
  EXPECT_FALSE(s.step(kNsPerMs, false, false).enable);
}

TEST(SafetySupervisor, IgnoresNonFiniteCommands) {
  SafetySupervisor s = make();
  s.on_command({0.2, 0}, 0);
  s.on_command({std::nan(""), 0}, 50 * kNsPerMs);
  EXPECT_EQ(s.counters().rejected_non_finite, 1u);
  EXPECT_DOUBLE_EQ(s.step(60 * kNsPerMs, false, false).command.linear_mps, 0.2);
  EXPECT_FALSE(s.step(120 * kNsPerMs, false, false).enable);  // the NaN did not refresh the command
}

TEST(SafetySupervisor, ClampsReverseToItsOwnLimit) {
  SafetySupervisor s;
  SafetyLimits l;
  l.max_speed_mps = 1.0;
  l.max_reverse_speed_mps = 0.33;
  s.configure(l);
  s.on_command({-0.9, 0.0}, 0);
  SafetyOutput o = s.step(0, false, false);
  EXPECT_TRUE(o.clamped);
  EXPECT_DOUBLE_EQ(o.command.linear_mps, -0.33);
  s.on_command({-0.2, 0.0}, 0);
  o = s.step(0, false, false);
  EXPECT_FALSE(o.clamped);
  EXPECT_DOUBLE_EQ(o.command.linear_mps, -0.2);
}
