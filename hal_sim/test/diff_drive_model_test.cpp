#include "hal_sim/diff_drive_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/wheel_odometry.hpp"

using namespace robot::sim;

namespace {
// Exact kinematics unless a test asks for the systematic errors.
DiffDriveModel make(double slip = 0.0, double tau = 0.05, double accel = 20.0) {
  DiffDriveModelParams p;
  p.wheel_slip_std = slip;
  p.motor_time_constant_s = tau;
  p.max_wheel_accel_radps2 = accel;
  p.errors.enabled = false;
  DiffDriveModel m;
  m.configure(p, 1, {});
  return m;
}

// A base with instant motors and no white slip, so only the systematic errors (when on) separate
// the floor from the wheels, and the robot's own wheel odometry on the nominal geometry.
struct OdometryRun {
  DiffDriveModel model;
  robot::control::WheelOdometry odometry;

  OdometryRun(bool errors, std::uint64_t seed) {
    DiffDriveModelParams p;
    p.wheel_slip_std = 0;
    p.motor_time_constant_s = 0;
    p.max_wheel_accel_radps2 = 1e6;
    p.errors.enabled = errors;
    model.configure(p, seed, {});
    robot::control::WheelOdometryParams op;
    op.wheel_radius_m = p.wheel_radius_m;  // nominal: what the robot file says
    op.wheel_separation_m = p.wheel_separation_m;
    odometry.configure(op);
    read();
  }
  void read() {
    const double rad_per_count = 2 * std::numbers::pi / model.params().encoder_counts_per_rev;
    const auto& t = model.truth();
    odometry.update(static_cast<double>(t.encoder_counts[0]) * rad_per_count,
                    static_cast<double>(t.encoder_counts[1]) * rad_per_count, 0.01);
  }
  // `steps` ms at constant wheel rates, the odometry read at 100 Hz like the base I/O loop.
  void drive(int steps, double left_radps, double right_radps) {
    for (int i = 1; i <= steps; ++i) {
      model.step(0.001, left_radps, right_radps);
      if (i % 10 == 0) read();
    }
  }
};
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
  p.errors.enabled = false;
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

TEST(DiffDriveModel, SystematicErrorsAreOnByDefaultDrawnFromTheSeedAndBounded) {
  const DiffDriveModelParams p;  // defaults
  ASSERT_TRUE(p.errors.enabled);
  DiffDriveModel a, b, c;
  a.configure(p, 1, {});
  b.configure(p, 1, {});
  c.configure(p, 2, {});
  const DiffDriveGeometry &ga = a.true_geometry(), &gb = b.true_geometry(), &gc = c.true_geometry();
  EXPECT_EQ(ga.wheel_radius_m[0], gb.wheel_radius_m[0]);
  EXPECT_EQ(ga.wheel_radius_m[1], gb.wheel_radius_m[1]);
  EXPECT_EQ(ga.track_width_m, gb.track_width_m);
  EXPECT_NE(ga.wheel_radius_m[0], gc.wheel_radius_m[0]);
  EXPECT_NE(ga.track_width_m, gc.track_width_m);
  EXPECT_NE(ga.wheel_radius_m[0], ga.wheel_radius_m[1]);
  for (int seed = 1; seed <= 50; ++seed) {
    DiffDriveModel m;
    m.configure(p, static_cast<std::uint64_t>(seed), {});
    const DiffDriveGeometry& g = m.true_geometry();
    for (double r : g.wheel_radius_m) {
      const double e = r / p.wheel_radius_m - 1;
      EXPECT_NEAR(e, p.errors.wheel_radius_error, 3 * p.errors.wheel_radius_error_std + 1e-12) << seed;
    }
    EXPECT_NEAR(g.track_width_m / p.wheel_separation_m - 1, p.errors.track_width_error,
                3 * p.errors.track_width_error_std + 1e-12) << seed;
    EXPECT_EQ(g.turn_slip_per_radps, p.errors.turn_slip_per_radps);
  }
  // The robot still believes its nominal geometry.
  EXPECT_EQ(a.params().wheel_radius_m, p.wheel_radius_m);
  EXPECT_EQ(a.params().wheel_separation_m, p.wheel_separation_m);
}

TEST(DiffDriveModel, WithErrorsOffNominalWheelOdometryMatchesTheTruth) {
  OdometryRun r(false, 1);
  r.drive(3000, 10.0, 10.0);   // 3 m straight at 1 m/s
  r.drive(2000, -3.0, 3.0);    // in place, 1.33 rad/s for 2 s
  r.drive(2000, 10.0, 10.0);
  const auto& t = r.model.truth().pose;
  const auto& o = r.odometry.estimate().pose;
  EXPECT_NEAR(o.x_m, t.x_m, 1e-4);  // encoder quantisation only
  EXPECT_NEAR(o.y_m, t.y_m, 1e-4);
  EXPECT_NEAR(std::remainder(o.yaw_rad - t.yaw_rad, 2 * M_PI), 0.0, 1e-4);
}

TEST(DiffDriveModel, WithErrorsOnNominalWheelOdometryDriftsByTheSystematicAmount) {
  OdometryRun r(true, 7);
  const DiffDriveGeometry& g = r.model.true_geometry();
  const double rn = r.model.params().wheel_radius_m, bn = r.model.params().wheel_separation_m;
  const double rl = g.wheel_radius_m[0], rr = g.wheel_radius_m[1];

  // Straight: the floor covers the mean true radius per radian, the odometry the nominal one, and
  // the radius difference curves the path (which the odometry does not see at all).
  r.drive(3000, 10.0, 10.0);
  const double wheel_turn = r.model.truth().wheel_angle_rad[0];
  const double true_yaw = wheel_turn * (rr - rl) / g.track_width_m;  // well below 1 % of yaw: no skid term needed
  const double true_length = wheel_turn * 0.5 * (rl + rr);
  const auto& t1 = r.model.truth().pose;
  const auto& o1 = r.odometry.estimate().pose;
  EXPECT_NEAR(o1.x_m, wheel_turn * rn, 1e-4);
  EXPECT_NEAR(o1.yaw_rad, 0.0, 1e-4);
  EXPECT_NEAR(t1.yaw_rad, true_yaw, 1e-3 * std::abs(true_yaw) + 1e-6);
  const double chord = true_length * (1 - true_yaw * true_yaw / 24);
  EXPECT_NEAR(std::hypot(t1.x_m, t1.y_m), chord, 1e-5);
  const double length_error = o1.x_m - std::hypot(t1.x_m, t1.y_m);
  EXPECT_NEAR(length_error, wheel_turn * rn - chord, 1e-4);
  EXPECT_GT(std::abs(length_error), 0.005);  // millimetres per metre: a real base's scale error (seed 7)

  // In place: the odometry turns by r_n * dtheta / B_n, the floor by the true kinematics less the skid.
  const double yaw0_true = t1.yaw_rad, yaw0_odo = o1.yaw_rad;
  r.drive(1500, -3.0, 3.0);  // 1.5 s at 1.33 rad/s by the nominal geometry: 2 rad
  const double w_kin = 3.0 * (rl + rr) / g.track_width_m;
  const double expected_true_turn = w_kin * (1 - g.turn_slip_per_radps * w_kin) * 1.5;
  const double odo_turn = r.odometry.estimate().pose.yaw_rad - yaw0_odo;
  const double true_turn = r.model.truth().pose.yaw_rad - yaw0_true;
  EXPECT_NEAR(odo_turn, 2 * 3.0 * rn / bn * 1.5, 1e-3);
  EXPECT_NEAR(true_turn, expected_true_turn, 1e-3);
  EXPECT_GT(odo_turn - true_turn, 0.05 * odo_turn);  // wider track + skid: the wheels over-state a turn by > 5 %

  // The same seed drifts by the same amount, bit for bit.
  OdometryRun again(true, 7);
  again.drive(3000, 10.0, 10.0);
  again.drive(1500, -3.0, 3.0);
  EXPECT_EQ(again.model.truth().pose.x_m, r.model.truth().pose.x_m);
  EXPECT_EQ(again.model.truth().pose.yaw_rad, r.model.truth().pose.yaw_rad);
  EXPECT_EQ(again.odometry.estimate().pose.x_m, r.odometry.estimate().pose.x_m);
}

TEST(DiffDriveModel, SwitchingTheErrorsOffLeavesTheWhiteSlipStreamAlone) {
  DiffDriveModelParams p;
  p.wheel_slip_std = 0.05;
  DiffDriveModel on, off;
  on.configure(p, 3, {});
  p.errors.enabled = false;
  off.configure(p, 3, {});
  EXPECT_EQ(off.true_geometry().wheel_radius_m[0], p.wheel_radius_m);
  EXPECT_EQ(off.true_geometry().track_width_m, p.wheel_separation_m);
  EXPECT_EQ(off.true_geometry().turn_slip_per_radps, 0.0);
  for (int i = 0; i < 2000; ++i) {
    on.step(0.001, 8.0, 8.0);
    off.step(0.001, 8.0, 8.0);
  }
  // Same noise, scaled by the true (mean) radius: the distances differ by about that ratio only.
  const double ratio = 0.5 * (on.true_geometry().wheel_radius_m[0] + on.true_geometry().wheel_radius_m[1]) / p.wheel_radius_m;
  EXPECT_NEAR(on.truth().distance_m / off.truth().distance_m, ratio, 2e-4);
}
