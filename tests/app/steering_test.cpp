// A pipeline that claims the steering drives the robot instead of the waypoints: its command is
// shaped by the controller's limits, and a stale, held or non-finite command stops the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/config/robot_config.hpp"
#include "app/robotd/control_loop.hpp"
#include "app/robotd/steering.hpp"

using namespace robot;

namespace {
struct SteeredLoop {
  app::RobotConfig cfg = app::load_robot_config(ROBOT_SOURCE_DIR "/app/config/sim.yaml");
  hal::Mailbox<hal::WheelState> wheels;
  hal::Mailbox<hal::BaseCommand> commands;
  hal::Mailbox<app::ControlSnapshot> snapshots;
  app::SteeringClaim steering;
  hal::Mailbox<app::SteeringCommand>* out = steering.claim("test_pipeline");
  app::ControlLoop loop{cfg, wheels, commands, snapshots, nullptr, nullptr, &steering};
  hal::timestamp_ns now = hal::kNsPerS;
  hal::BaseCommand cmd;
  app::ControlSnapshot snap;

  void cycle() {
    now += 10 * hal::kNsPerMs;
    hal::WheelState ws;
    ws.timestamp_ns = now;
    wheels.publish(ws);
    loop.step(now);
    commands.read(cmd);
    snapshots.read(snap);
  }
  void publish(double v, double w, bool hold = false, hal::timestamp_ns stamp = 0) {
    app::SteeringCommand c;
    c.timestamp_ns = stamp ? stamp : now;
    c.linear_mps = v;
    c.angular_radps = w;
    c.hold = hold;
    out->publish(c);
  }
  double forward() const { return 0.5 * (cmd.wheel_rate_radps[0] + cmd.wheel_rate_radps[1]) * cfg.base.wheel_radius_m; }
};
}  // namespace

TEST(Steering, OnePipelineAtATime) {
  app::SteeringClaim claim;
  EXPECT_FALSE(claim.claimed());
  EXPECT_NE(claim.claim("a"), nullptr);
  EXPECT_EQ(claim.claim("b"), nullptr);
  EXPECT_EQ(claim.owner(), "a");
}

TEST(Steering, FreshCommandDrivesWithinTheLimits) {
  SteeredLoop s;
  ASSERT_NE(s.out, nullptr);
  for (int i = 0; i < 50; ++i) s.cycle();  // no command yet: the waypoints do not steer
  EXPECT_NEAR(s.forward(), 0.0, 1e-12);
  double prev = 0;
  for (int i = 0; i < 300; ++i) {
    s.publish(5.0, 0.0);  // far beyond the limit: shaped, never passed through
    s.cycle();
    EXPECT_LE(s.forward() - prev, s.cfg.limits.max_accel_mps2 * 0.01 + 1e-6);
    prev = s.forward();
  }
  EXPECT_NEAR(s.forward(), s.cfg.limits.max_speed_mps, 1e-3);
  EXPECT_TRUE(s.snap.steering_fresh);
}

TEST(Steering, StaleHeldOrNonFiniteCommandsStopTheRobot) {
  SteeredLoop s;
  for (int i = 0; i < 200; ++i) {
    s.publish(0.4, 0.0);
    s.cycle();
  }
  ASSERT_GT(s.forward(), 0.3);
  // The pipeline falls silent: after steering.timeout_s the robot brakes to a stop.
  const int timeout_cycles = static_cast<int>(s.cfg.steering_timeout_s / 0.01);
  for (int i = 0; i < timeout_cycles - 2; ++i) s.cycle();
  EXPECT_GT(s.forward(), 0.3);
  for (int i = 0; i < 200; ++i) s.cycle();
  EXPECT_NEAR(s.forward(), 0.0, 1e-9);
  EXPECT_EQ(s.snap.steering_timeouts, 1u);

  for (int i = 0; i < 200; ++i) { s.publish(0.4, 0.0); s.cycle(); }
  ASSERT_GT(s.forward(), 0.3);
  for (int i = 0; i < 200; ++i) { s.publish(0.4, 0.0, /*hold=*/true); s.cycle(); }
  EXPECT_NEAR(s.forward(), 0.0, 1e-9);

  for (int i = 0; i < 200; ++i) { s.publish(0.4, 0.0); s.cycle(); }
  for (int i = 0; i < 200; ++i) { s.publish(std::numeric_limits<double>::quiet_NaN(), 0.0); s.cycle(); }
  EXPECT_NEAR(s.forward(), 0.0, 1e-9);
  EXPECT_GE(s.snap.steering_rejected, 199u);

  // A command stamped far in the future is not trusted either.
  for (int i = 0; i < 200; ++i) { s.publish(0.4, 0.0, false, s.now + 10 * hal::kNsPerS); s.cycle(); }
  EXPECT_NEAR(s.forward(), 0.0, 1e-9);
}

TEST(Steering, DoneEndsTheMission) {
  SteeredLoop s;
  s.cycle();
  EXPECT_FALSE(s.snap.mission_done);
  app::SteeringCommand c;
  c.timestamp_ns = s.now;
  c.done = true;
  s.out->publish(c);
  s.cycle();
  EXPECT_TRUE(s.snap.mission_done);
  EXPECT_GT(s.snap.mission_done_ns, 0);
}
