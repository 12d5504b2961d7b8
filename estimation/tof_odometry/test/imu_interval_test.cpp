// An MTi-class sample is the mean rate over the interval up to its stamp. Observations that land
// inside an interval (on real threads the wheels and the camera do, at any phase) must bring the
// filter there at the rate of the sample that ends the interval, which the merger already holds
// (TofOdometry::next_imu); a zero-order hold of the previous sample lags the rate all through a
// turn's acceleration, and the heading drifts by the sum of those lags.
#include <gtest/gtest.h>

#include <cmath>

#include "estimation/tof_odometry/tof_odometry.hpp"

namespace tof = robot::tof;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// A spin on the spot whose rate ramps up at 3 rad/s^2 for 1 s and then holds; IMU at 100 Hz with the
// exact mean rate of each interval, wheel readings 5 ms after each IMU sample. Wheel sigmas are so
// large that only the gyro sets the heading. Returns the heading error at the end (rad).
double heading_error(bool give_next_sample) {
  tof::TofOdometryParams p;
  p.use_camera = false;
  p.wheel_sigma_mps = p.wheel_sigma_radps = 1e3;
  tof::TofOdometry odo;
  odo.configure(p);
  odo.reset({0, 0, 0}, 0);
  auto rate = [](double t) { return t < 1.0 ? 3.0 * t : 3.0; };
  auto yaw = [](double t) { return t < 1.0 ? 1.5 * t * t : 1.5 + 3.0 * (t - 1.0); };
  const double half_track = 0.5 * p.wheel_separation_m;
  std::uint32_t seq = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.01 * k;
    robot::hal::ImuSample s;
    s.timestamp_ns = k * 10 * kMs;
    s.rate_of_turn_radps[2] = (yaw(t) - yaw(t - 0.01)) / 0.01;
    s.acceleration_mps2[2] = 9.81;
    robot::hal::WheelState w;
    w.timestamp_ns = s.timestamp_ns - 5 * kMs;  // inside the interval s ends
    w.sequence = ++seq;
    const double arc = yaw(t - 0.005) * half_track / p.wheel_radius_m;
    w.position_rad[robot::hal::kLeft] = -arc;
    w.position_rad[robot::hal::kRight] = arc;
    w.velocity_radps[robot::hal::kLeft] = -rate(t - 0.005) * half_track / p.wheel_radius_m;
    w.velocity_radps[robot::hal::kRight] = -w.velocity_radps[robot::hal::kLeft];
    if (give_next_sample) odo.next_imu(s);
    odo.on_wheels(w);
    odo.on_imu(s);
  }
  return std::remainder(odo.fused_pose().yaw_rad - yaw(2.0), 2 * M_PI);
}

}  // namespace

TEST(ImuInterval, ObservationsInsideAnIntervalIntegrateTheSampleThatEndsIt) {
  EXPECT_LT(std::abs(heading_error(true)), 2e-4);
}

TEST(ImuInterval, AZeroOrderHoldOfThePreviousSampleDriftsThroughATurn) {
  // What the test above guards against: the same turn without the next sample lags by 0.03 rad/s
  // for 5 ms in each of the ramp's 100 intervals: 0.015 rad (0.9 deg).
  EXPECT_GT(std::abs(heading_error(false)), 0.01);
}
