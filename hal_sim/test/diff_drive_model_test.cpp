#include "hal_sim/diff_drive_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace robot::sim;

namespace {
DiffDriveModel make(double slip = 0.0, double tau = 0.05, double accel = 20.0) {
  DiffDriveModelParams p;
  p.wheel_slip_std = slip;
  p.motor_time_constant_s = tau;
  p.max_wheel_accel_radps2 = accel;
  DiffDriveModel m;
  m.configure(p, 1, {});
  return m;
}
}  // namespace

TEST(DiffDriveModel, MotorLagFollowsAFirstOrderResponse) {
  DiffDriveModel m = make(0.0, 0.1, 1e4);
  for (int i = 0; i < 100; ++i) m.step(0.001, 5.0, 5.0);  // one time constant
  EXPECT_NEAR(m.truth().wheel_rate_radps[0], 5.0 * (1 - std::exp(-1.0)), 0.01);
}

TEST(DiffDriveModel, AccelerationIsLimited) {
  DiffDriveModel m = make(0.0, 0.0, 10.0);
  m.step(0.01, 100.0, 100.0);
  EXPECT_NEAR(m.truth().wheel_rate_radps[0], 0.1, 1e-12);  // 10 rad/s^2 * 10 ms
}

TEST(DiffDriveModel, DrivesStraightWithoutSlipAndEncodersCountWheelTurns) {
  DiffDriveModel m = make(0.0, 0.0, 1e6);
  for (int i = 0; i < 1000; ++i) m.step(0.001, 10.0, 10.0);  // 1 s at 1 m/s
  EXPECT_NEAR(m.truth().pose.x_m, 1.0, 1e-9);
  EXPECT_NEAR(m.truth().pose.y_m, 0.0, 1e-12);
  const double turns = 10.0 / (2 * M_PI);
  EXPECT_NEAR(static_cast<double>(m.truth().encoder_counts[0]), turns * 16384, 1.0);
}

TEST(DiffDriveModel, SlipMakesTheFloorDisagreeWithTheWheels) {
  DiffDriveModel a = make(0.05), b = make(0.05);
  DiffDriveModelParams p;
  p.wheel_slip_std = 0.05;
  DiffDriveModel c;
  c.configure(p, 2, {});
  for (int i = 0; i < 5000; ++i) {
    a.step(0.001, 8.0, 8.0);
    b.step(0.001, 8.0, 8.0);
    c.step(0.001, 8.0, 8.0);
  }
  EXPECT_EQ(a.truth().pose.x_m, b.truth().pose.x_m);  // same seed: bit-identical
  EXPECT_NE(a.truth().pose.y_m, c.truth().pose.y_m);  // another seed: another path
  EXPECT_NE(a.truth().pose.y_m, 0.0);                 // slip bends a straight command
}
